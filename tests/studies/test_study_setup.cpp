// SPDX-License-Identifier: BSD-3-Clause
// The setup the convergence and the work-precision studies share: the same bad input is the same
// OptionError (field and message) in both, a reference file is checked alike, and both measure
// the solution's size alike. The stability study shares the interval check.
#define BOOST_TEST_MODULE study_setup
#include "ordo/studies/convergence.hpp"

#include <boost/test/unit_test.hpp>
#include <functional>
#include <limits>
#include <string>

#include "ordo/core/errors.hpp"
#include "ordo/studies/stability.hpp"
#include "ordo/studies/work_precision.hpp"

using ordo::Real;

namespace {

/// The OptionError that run throws; fails the test when it throws none.
ordo::OptionError option_error(const std::function<void()>& run) {
  try {
    run();
  } catch (const ordo::OptionError& e) {
    return e;
  }
  BOOST_FAIL("no OptionError");
  return ordo::OptionError("", "");
}

template <class Options>
Options valid_options() {
  Options o;
  o.methods = {"rk4"};
  o.steps = {0.1, 0.05, 0.025};
  return o;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(study_setup)

BOOST_AUTO_TEST_CASE(both_studies_reject_the_same_input_on_the_same_field_with_the_same_words) {
  const ordo::Problem harmonic = ordo::make_problem("harmonic");
  const ordo::Problem rope = ordo::make_problem("rope", {{"N", "3"}});
  const auto both = [](auto change) {
    return std::pair{std::function<void(ordo::ConvergenceOptions&)>(change),
                     std::function<void(ordo::WorkPrecisionOptions&)>(change)};
  };
  struct Case {
    std::string what, field;
    std::pair<std::function<void(ordo::ConvergenceOptions&)>,
              std::function<void(ordo::WorkPrecisionOptions&)>>
        change;
    const ordo::Problem* problem;
  };
  const std::vector<Case> cases = {
      {"no method", "methods", both([](auto& o) { o.methods.clear(); }), &harmonic},
      {"a method twice", "methods", both([](auto& o) {
         o.methods = {"rk4", "rk4"};
       }),
       &harmonic},
      {"an unknown method", "methods", both([](auto& o) { o.methods = {"rk5"}; }), &harmonic},
      {"a zero step", "steps", both([](auto& o) { o.steps.back() = 0; }), &harmonic},
      {"a step over the span", "steps", both([](auto& o) { o.steps.front() = 100; }), &harmonic},
      {"a negative atol ratio", "atol_ratio", both([](auto& o) { o.atol_ratio = -1; }), &harmonic},
      {"t_end before t0", "t_end", both([](auto& o) { o.t_end = -1; }), &harmonic},
      {"an infinite t_end", "t_end",
       both([](auto& o) { o.t_end = std::numeric_limits<Real>::infinity(); }), &harmonic},
      {"position on a non-scene", "norm", both([](auto& o) { o.norm = ordo::ErrorNorm::position; }),
       &harmonic},
      {"analytic without an exact solution", "reference", both([](auto&) {}), &rope},
      {"a file reference without a file", "reference",
       both([](auto& o) { o.reference.kind = ordo::ReferenceKind::file; }), &harmonic},
      {"a reference rtol of 0", "reference.rtol", both([](auto& o) { o.reference.rtol = 0; }),
       &harmonic},
      {"an unknown reference method", "reference.method", both([](auto& o) {
         o.reference.kind = ordo::ReferenceKind::sundials;
         o.reference.method = "rk5";
       }),
       &harmonic},
  };
  for (const Case& c : cases) {
    BOOST_TEST_CONTEXT(c.what) {
      auto converge = valid_options<ordo::ConvergenceOptions>();
      auto bench = valid_options<ordo::WorkPrecisionOptions>();
      c.change.first(converge);
      c.change.second(bench);
      const ordo::OptionError a =
          option_error([&] { ordo::run_convergence_study(*c.problem, converge); });
      const ordo::OptionError b =
          option_error([&] { ordo::run_work_precision(*c.problem, bench); });
      BOOST_TEST(a.field() == c.field);
      BOOST_TEST(b.field() == c.field);
      if (c.what == "analytic without an exact solution")  // the advice differs: no richardson
        BOOST_TEST(a.message() ==
                   b.message().substr(0, b.message().size() - 1) + " or richardson)");
      else
        BOOST_TEST(a.message() == b.message());
    }
  }
}

BOOST_AUTO_TEST_CASE(a_reference_file_needs_t_end_and_the_problem_size_in_both_studies) {
  const ordo::Problem harmonic = ordo::make_problem("harmonic");  // y = [x, v]
  const auto file_of = [](Real t, ordo::Vector y) {
    return ordo::ReferenceSolution::from_states(ordo::ReferenceKind::file, "test", {t}, {y});
  };
  for (const auto& [file, words] :
       {std::pair{file_of(harmonic.t_end, ordo::Vector::Zero(3)), "3 components"},
        std::pair{file_of(harmonic.t_end / 2, ordo::Vector::Zero(2)), "no state at t_end"}}) {
    auto converge = valid_options<ordo::ConvergenceOptions>();
    auto bench = valid_options<ordo::WorkPrecisionOptions>();
    converge.reference.kind = bench.reference.kind = ordo::ReferenceKind::file;
    const ordo::OptionError a =
        option_error([&] { ordo::run_convergence_study(harmonic, converge, &file); });
    const ordo::OptionError b =
        option_error([&] { ordo::run_work_precision(harmonic, bench, &file); });
    BOOST_TEST(a.field() == "reference");
    BOOST_TEST(a.message() == b.message());
    BOOST_TEST(a.message().find(words) != std::string::npos, a.message());
  }
}

BOOST_AUTO_TEST_CASE(both_studies_measure_the_solution_size_alike) {
  // The convergence study's round-off floor is 1e3 eps times the scale the benchmark reports.
  const ordo::Problem kepler = ordo::make_problem("kepler");
  auto converge = valid_options<ordo::ConvergenceOptions>();
  auto bench = valid_options<ordo::WorkPrecisionOptions>();
  bench.repeat = 1;
  bench.warmup = 0;
  bench.isolate = false;
  const ordo::ConvergenceResult c = ordo::run_convergence_study(kepler, converge);
  const ordo::WorkPrecisionResult w = ordo::run_work_precision(kepler, bench);
  BOOST_TEST(w.scale > 1);  // kepler's |y| exceeds 1: not the fallback scale
  BOOST_TEST(c.error_floor == 1e3 * std::numeric_limits<Real>::epsilon() * w.scale);
}

BOOST_AUTO_TEST_CASE(the_stability_study_checks_the_interval_alike) {
  const ordo::Problem harmonic = ordo::make_problem("harmonic");
  ordo::StabilityOptions s;
  s.t_end = -1;
  auto converge = valid_options<ordo::ConvergenceOptions>();
  converge.t_end = -1;
  const ordo::OptionError a = option_error([&] { ordo::study_stability(harmonic, {"rk4"}, s); });
  const ordo::OptionError b =
      option_error([&] { ordo::run_convergence_study(harmonic, converge); });
  BOOST_TEST(a.field() == "t_end");
  BOOST_TEST(a.message() == b.message());
  BOOST_TEST(a.message() == "must be > t0 = 0 (got -1)");
}

BOOST_AUTO_TEST_SUITE_END()
