// SPDX-License-Identifier: BSD-3-Clause
// The crossover study: exact log-spaced sweep values, the grid (row-major, parameters, errors),
// the step budget as a cost guard (not run, exhausted), the answers on a grid whose outcome
// theory fixes (rk4 against explicit Euler on the oscillator), and the crossover lines.
#define BOOST_TEST_MODULE crossover
#include "ordo/studies/crossover.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "ordo/core/errors.hpp"

using ordo::Real;
namespace tt = boost::test_tools;

namespace {

/// A study that theory decides: on x'' = -(k/m) x over [0, 10], explicit Euler grows the
/// amplitude by (1 + h^2 w^2)^(n/2), about e^(5 h w^2) here: at h <= 1e-2 and w >= 1 it keeps
/// an error of 1e-3 or more, so it never reaches 1e-4, while rk4 (error about
/// 10 w (h w)^4 / 120) reaches 1e-6 at h = 1e-2 for w <= 3.
ordo::CrossoverOptions oscillator_options() {
  ordo::CrossoverOptions o;
  o.sweeps = {ordo::parse_sweep("k=1:9:3")};  // w = 1, sqrt(3), 3
  o.study.methods = {"euler", "rk4"};
  o.study.steps = {1e-2, 5e-3};
  o.study.repeat = 1;
  o.study.warmup = 0;
  o.study.isolate = false;
  return o;
}

ordo::CrossoverAnswer answer(char kind, Real target) {
  ordo::CrossoverAnswer a;
  a.target_error = target;
  if (kind == '-') return a;
  a.cheapest = ordo::CrossoverChoice{};
  a.cheapest->method = kind == 'E' ? "rk4" : "cvode-bdf";
  a.cheapest->kind =
      kind == 'E' ? ordo::MethodKind::explicit_method : ordo::MethodKind::implicit_method;
  return a;
}

/// A finished one-sweep grid with the given kinds (E, I, -) along k = 10, 100, ...
ordo::CrossoverResult grid_of(const std::string& kinds) {
  ordo::CrossoverResult r;
  r.sweeps = {ordo::parse_sweep("k=10:1e" + std::to_string(kinds.size()) + ":" +
                                std::to_string(kinds.size()))};
  r.target_errors = {1e-4};
  const auto values = r.sweeps[0].values();
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    ordo::CrossoverPoint p;
    p.values = {values[i]};
    p.answers = {answer(kinds[i], 1e-4)};
    r.points.push_back(p);
  }
  return r;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(crossover)

BOOST_AUTO_TEST_CASE(log_spaced_values_are_exact_at_round_numbers) {
  const std::vector<Real> k = {1e3, 1e4, 1e5, 1e6, 1e7};
  BOOST_TEST(ordo::parse_sweep("k=1e3:1e7:5").values() == k, tt::per_element());
  const std::vector<Real> c = {0.01, 0.1, 1, 10};  // 0.01 * 1000^(1/3) is 0.09999999999999998
  BOOST_TEST(ordo::parse_sweep("c=0.01:10:4").values() == c, tt::per_element());
  const std::vector<Real> down = {1e-3, 1e-5, 1e-7};
  BOOST_TEST(ordo::parse_sweep("r=1e-3:1e-7:3").values() == down, tt::per_element());
  // A value that is not round stays the log-spaced one.
  const auto odd = ordo::parse_sweep("k=1e2:1e3:3").values();
  BOOST_TEST(odd[1] == 1e2 * std::pow(10.0, 0.5));
  BOOST_TEST(ordo::format_param_value(c[1]) == "0.1");
}

BOOST_AUTO_TEST_CASE(the_grid_is_row_major_with_every_problem_built) {
  const auto grid = ordo::sweep_grid(
      "harmonic", {{"m", "2"}}, {ordo::parse_sweep("k=1:100:3"), ordo::parse_sweep("m=1:4:2")});
  BOOST_TEST_REQUIRE(grid.size() == 6u);
  const std::vector<std::vector<Real>> expected = {{1, 1},  {1, 4},   {10, 1},
                                                   {10, 4}, {100, 1}, {100, 4}};
  for (std::size_t i = 0; i < grid.size(); ++i) {
    BOOST_TEST(grid[i].values == expected[i], tt::per_element());
    BOOST_TEST(grid[i].problem.params.at("k") == expected[i][0]);
    BOOST_TEST(grid[i].problem.params.at("m") == expected[i][1]);  // the sweep overrides --param
  }
  BOOST_TEST(grid[2].params.at("k") == "10");
  BOOST_CHECK_THROW(ordo::sweep_grid("harmonic", {}, {ordo::parse_sweep("c=1:2:2")}),
                    ordo::InputError);  // not a parameter of harmonic
  BOOST_CHECK_THROW(ordo::sweep_grid("harmonic", {},
                                     {ordo::parse_sweep("k=1:2:2"), ordo::parse_sweep("k=3:4:2")}),
                    ordo::InputError);  // swept twice
  BOOST_CHECK_THROW(ordo::sweep_grid("membrane", {}, {ordo::parse_sweep("N=2.5:3.5:2")}),
                    ordo::InputError);  // a value make_problem rejects
  try {
    ordo::sweep_grid("harmonic", {}, {ordo::parse_sweep("c=1:2:2")});
    BOOST_FAIL("no error");
  } catch (const ordo::OptionError& e) {
    BOOST_TEST(e.field() == "sweeps");
    BOOST_TEST(e.message().rfind("'c' is not a parameter of harmonic", 0) == 0);
  }
}

BOOST_AUTO_TEST_CASE(rk4_is_the_cheapest_where_euler_never_reaches_the_target) {
  const ordo::CrossoverResult r = ordo::run_crossover("harmonic", {}, oscillator_options());
  BOOST_TEST(r.problem == "harmonic");
  BOOST_TEST_REQUIRE(r.points.size() == 3u);
  BOOST_TEST(r.target_errors == (std::vector<Real>{1e-4, 1e-6}), tt::per_element());
  const std::vector<Real> k = {1, 3, 9};
  for (std::size_t i = 0; i < 3; ++i) {
    const ordo::CrossoverPoint& p = r.points[i];
    BOOST_TEST(p.values == std::vector<Real>{k[i]}, tt::per_element());
    BOOST_TEST(p.study.methods.size() == 2u);
    BOOST_TEST(p.over_budget == 0u);
    BOOST_TEST(p.study.target_error == 1e-4);  // the study's own answer is the first target's
    BOOST_TEST_REQUIRE(p.answers.size() == 2u);
    for (const ordo::CrossoverAnswer& a : p.answers) {
      BOOST_TEST_REQUIRE(a.cheapest.has_value());
      BOOST_TEST(a.cheapest->method == "rk4");
      BOOST_TEST((a.cheapest->kind == ordo::MethodKind::explicit_method));
      BOOST_TEST(a.cheapest->error <= a.target_error);
      BOOST_TEST(!a.runner_up.has_value());  // euler reaches neither target
    }
    // The answer is the study's own cheapest point (one piece of logic).
    const auto refs = ordo::cheapest_at(p.study, 1e-4);
    BOOST_TEST_REQUIRE(refs.size() == 1u);
    BOOST_TEST(p.study.at(refs[0]).setting() == p.answers[0].cheapest->setting);
  }
  BOOST_TEST_REQUIRE(r.lines.size() == 2u);  // one per target error, no other sweep
  for (const auto& line : r.lines) {
    BOOST_TEST(!line.implicit_from.has_value());
    BOOST_TEST(line.summary == "explicit at every k (k=1 E, k=3 E, k=9 E)");
  }
}

BOOST_AUTO_TEST_CASE(settings_over_the_step_budget_are_omitted_not_run) {
  ordo::CrossoverOptions o = oscillator_options();
  o.sweeps = {ordo::parse_sweep("k=1:4:2")};
  o.study.steps = {1e-2, 1e-3};  // 1000 and 10000 steps over [0, 10]
  o.study.max_steps = 5000;
  o.target_errors = {1e-4};
  const ordo::CrossoverResult r = ordo::run_crossover("harmonic", {}, o);
  for (const auto& p : r.points) {
    BOOST_TEST(p.over_budget == 2u);  // dt=0.001 of euler and of rk4
    for (const auto& omitted : p.study.omitted)
      if (omitted.setting == "dt=0.001") {
        BOOST_TEST(omitted.over_budget);
        BOOST_TEST(omitted.reason.rfind("not run: needs 10000 steps", 0) == 0);
      }
    BOOST_TEST(p.answers[0].cheapest->setting == "dt=0.01");
  }
}

BOOST_AUTO_TEST_CASE(an_adaptive_method_that_exhausts_the_budget_skips_tighter_tolerances) {
  for (const bool isolate : {false, true}) {  // the forked child reports the budget too
    ordo::WorkPrecisionOptions o;
    o.methods = {"cvode-bdf"};
    o.tolerances = {1e-3, 1e-6, 1e-9};
    o.max_steps = 5;
    o.repeat = 1;
    o.warmup = 0;
    o.isolate = isolate;
    const ordo::WorkPrecisionResult r = ordo::run_work_precision(ordo::make_problem("harmonic"), o);
    BOOST_TEST_REQUIRE(r.omitted.size() == 3u);
    BOOST_TEST(r.omitted[0].over_budget);
    BOOST_TEST(r.omitted[0].reason.find("step budget of 5 steps exhausted") != std::string::npos);
    for (std::size_t i = 1; i < 3; ++i) {
      BOOST_TEST(r.omitted[i].over_budget);
      BOOST_TEST(r.omitted[i].reason.rfind("not run: a looser tolerance exhausted", 0) == 0);
    }
    const ordo::CrossoverAnswer a = ordo::crossover_answer(r, 1e-4);
    BOOST_TEST(!a.cheapest.has_value());
    BOOST_TEST(!a.runner_up.has_value());
  }
}

BOOST_AUTO_TEST_CASE(the_lines_say_where_explicit_gives_way_to_implicit) {
  {
    const auto lines = ordo::crossover_lines(grid_of("EEII"));
    BOOST_TEST_REQUIRE(lines.size() == 1u);
    BOOST_TEST_REQUIRE(lines[0].implicit_from.has_value());
    BOOST_TEST(*lines[0].implicit_from == 1000.0);
    BOOST_TEST(lines[0].summary ==
               "explicit up to k = 100, implicit from k = 1000 "
               "(k=10 E, k=100 E, k=1000 I, k=10000 I)");
  }
  BOOST_TEST(ordo::crossover_lines(grid_of("E-I")).at(0).implicit_from.value_or(0) == 1000.0);
  BOOST_TEST(ordo::crossover_lines(grid_of("EIE")).at(0).summary.rfind("mixed (", 0) == 0);
  BOOST_TEST(!ordo::crossover_lines(grid_of("EIE")).at(0).implicit_from.has_value());
  BOOST_TEST(ordo::crossover_lines(grid_of("II")).at(0).summary.rfind("implicit at every k", 0) ==
             0);
  BOOST_TEST(!ordo::crossover_lines(grid_of("II")).at(0).implicit_from.has_value());
  BOOST_TEST(ordo::crossover_lines(grid_of("--")).at(0).summary.rfind("no method reaches it", 0) ==
             0);
  BOOST_TEST(ordo::crossover_lines(grid_of("E-"))
                 .at(0)
                 .summary.rfind("explicit at every k where a method reaches it", 0) == 0);

  // Two sweeps: one line per value of the second, along the first.
  ordo::CrossoverResult r;
  r.sweeps = {ordo::parse_sweep("k=1e3:1e4:2"), ordo::parse_sweep("c=0.1:1:2")};
  r.target_errors = {1e-4};
  const char kinds[] = "EEIE";  // (1e3, 0.1) E, (1e3, 1) E, (1e4, 0.1) I, (1e4, 1) E
  for (int i = 0; i < 4; ++i) {
    ordo::CrossoverPoint p;
    p.values = {i < 2 ? 1e3 : 1e4, i % 2 ? 1.0 : 0.1};
    p.answers = {answer(kinds[i], 1e-4)};
    r.points.push_back(p);
  }
  const auto lines = ordo::crossover_lines(r);
  BOOST_TEST_REQUIRE(lines.size() == 2u);
  BOOST_TEST(lines[0].fixed.at(0).first == "c");
  BOOST_TEST(lines[0].fixed.at(0).second == 0.1);
  BOOST_TEST(lines[0].implicit_from.value_or(0) == 1e4);
  BOOST_TEST(lines[0].points == (std::vector<std::size_t>{0, 2}), tt::per_element());
  BOOST_TEST(lines[1].summary.rfind("explicit at every k", 0) == 0);
}

BOOST_AUTO_TEST_CASE(bad_options_are_rejected_before_any_run) {
  ordo::CrossoverOptions o = oscillator_options();
  std::string why;
  o.sweeps.clear();
  BOOST_TEST(!o.is_valid(&why));
  BOOST_TEST(why.rfind("sweeps:", 0) == 0);
  o = oscillator_options();
  o.target_errors = {1e-4, -1};
  BOOST_TEST(!o.is_valid(&why));
  BOOST_TEST(why.rfind("target_errors:", 0) == 0);
  o = oscillator_options();
  o.study.reference.kind = ordo::ReferenceKind::file;
  BOOST_CHECK_THROW(ordo::run_crossover("harmonic", {}, o), ordo::InputError);
  o = oscillator_options();
  o.study.methods = {"verlet", "nosuchmethod"};
  BOOST_CHECK_THROW(ordo::run_crossover("harmonic", {}, o), ordo::InputError);
  BOOST_TEST(ordo::CrossoverOptions{}.study.max_steps == ordo::CrossoverOptions::default_max_steps);
}

BOOST_AUTO_TEST_SUITE_END()
