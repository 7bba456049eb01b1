// SPDX-License-Identifier: BSD-3-Clause
// Ties in the cheapest answer: the order-statistics interval of a median against exact binomial
// sums and a seeded coverage experiment, the tie decision on synthetic samples, a study whose
// confirmation cannot run (a tie by rule), and the crossover lines with a tie of both kinds.
#define BOOST_TEST_MODULE work_precision_ties
#include "ordo/studies/work_precision.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <functional>
#include <random>
#include <utility>

#include "ordo/core/errors.hpp"
#include "ordo/studies/crossover.hpp"

namespace tt = boost::test_tools;
using Samples = std::vector<std::vector<double>>;

namespace {

/// n values base + spread * (i mod 5): a deterministic sample with five distinct levels.
std::vector<double> levels(double base, double spread, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(base + spread * (i % 5));
  return v;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(median_intervals)

BOOST_AUTO_TEST_CASE(ranks_and_coverage_are_the_exact_binomial_ones) {
  // n = 6: 2 P(Bin(6, 1/2) = 0) = 2/64 <= 0.05, so [x_(1), x_(6)], coverage 62/64.
  const ordo::MedianInterval six = ordo::median_interval({6, 1, 5, 2, 4, 3}, 0.95);
  BOOST_TEST(six.valid());
  BOOST_TEST(six.lo == 1.0);
  BOOST_TEST(six.hi == 6.0);
  BOOST_TEST(six.median == 3.5);
  BOOST_TEST(six.coverage == 62.0 / 64, tt::tolerance(1e-12));
  // n = 10: P(Bin <= 1) = 11/1024 passes (x2), P(Bin <= 2) = 56/1024 does not: [x_(2), x_(9)].
  std::vector<double> ten;
  for (int i = 10; i >= 1; --i) ten.push_back(i);
  const ordo::MedianInterval m10 = ordo::median_interval(ten, 0.95);
  BOOST_TEST(m10.lo == 2.0);
  BOOST_TEST(m10.hi == 9.0);
  BOOST_TEST(m10.coverage == 1 - 22.0 / 1024, tt::tolerance(1e-12));
  // n = 16: P(Bin <= 3) = 697/65536: [x_(4), x_(13)].
  std::vector<double> sixteen;
  for (int i = 1; i <= 16; ++i) sixteen.push_back(i);
  const ordo::MedianInterval m16 = ordo::median_interval(sixteen, 0.95);
  BOOST_TEST(m16.lo == 4.0);
  BOOST_TEST(m16.hi == 13.0);
  BOOST_TEST(m16.coverage == 1 - 2 * 697.0 / 65536, tt::tolerance(1e-12));
  // n = 5 has no 95% interval (2/32 > 0.05); 6 is the fewest, 8 at 99% (2/256 <= 0.01).
  const ordo::MedianInterval five = ordo::median_interval({1, 2, 3, 4, 5}, 0.95);
  BOOST_TEST(!five.valid());
  BOOST_TEST(five.median == 3.0);
  BOOST_TEST(ordo::min_sample_for_interval(0.95) == 6u);
  BOOST_TEST(ordo::min_sample_for_interval(0.99) == 8u);
  BOOST_TEST(!ordo::median_interval({}, 0.95).valid());
}

BOOST_AUTO_TEST_CASE(coverage_holds_for_a_skewed_distribution) {
  // Samples of 20 exponential times (median ln 2), from a seeded mt19937 (its sequence is fixed
  // by the standard; the transform is ours). The interval is [x_(6), x_(15)] with coverage
  // 1 - 2 P(Bin(20, 1/2) <= 5) = 0.9586; over 20000 trials the observed fraction has a standard
  // error of sqrt(0.9586 * 0.0414 / 20000) = 0.0014, so 0.006 is a 4-sigma tolerance.
  std::mt19937 rng(14);
  const int trials = 20000;
  int covered = 0;
  double coverage = 0;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> s;
    for (int i = 0; i < 20; ++i) s.push_back(-std::log((rng() + 0.5) / 4294967296.0));
    const ordo::MedianInterval m = ordo::median_interval(s, 0.95);
    covered += m.lo <= std::log(2.0) && std::log(2.0) <= m.hi;
    coverage = m.coverage;
  }
  BOOST_TEST(coverage == 0.958610534667969, tt::tolerance(1e-12));
  BOOST_TEST(static_cast<double>(covered) / trials == coverage, tt::tolerance(0.006 / coverage));
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(tie_decision)

BOOST_AUTO_TEST_CASE(separated_samples_name_the_faster_one) {
  // Medians 102 and 122 with intervals [101, 103] and [121, 123] at n = 16: 103 * 1.05 < 121.
  const ordo::TieDecision d =
      ordo::decide_tie(Samples{levels(120, 1, 16), levels(100, 1, 16)}, 0.95, 0.05);
  BOOST_TEST(d.tied == 1u);
  BOOST_TEST(d.order == (std::vector<std::size_t>{1, 0}), tt::per_element());
  BOOST_TEST(d.intervals[1].hi * 1.05 < d.intervals[0].lo);
}

BOOST_AUTO_TEST_CASE(a_difference_inside_the_margin_is_a_tie_even_when_the_intervals_separate) {
  // 3% apart, intervals 0.04 wide: separated at margin 0.01, a tie at 0.05.
  const Samples s{levels(100, 0.01, 32), levels(103, 0.01, 32)};
  BOOST_TEST(ordo::decide_tie(s, 0.95, 0.05).tied == 2u);
  BOOST_TEST(ordo::decide_tie(s, 0.95, 0.01).tied == 1u);
  BOOST_TEST(ordo::decide_tie(s, 0.95, 0).tied == 1u);
}

BOOST_AUTO_TEST_CASE(overlapping_intervals_or_too_few_runs_are_a_tie) {
  // Overlapping: [100, 104] against [102, 106].
  BOOST_TEST(ordo::decide_tie(Samples{levels(100, 1, 16), levels(102, 1, 16)}, 0.95, 0).tied == 2u);
  // Five runs give no 95% interval, however far apart.
  const ordo::TieDecision few =
      ordo::decide_tie(Samples{levels(1, 0, 5), levels(1000, 0, 5)}, 0.95, 0.05);
  BOOST_TEST(few.tied == 2u);
  BOOST_TEST(few.order == (std::vector<std::size_t>{0, 1}), tt::per_element());
  // No runs at all (a confirmation of 0 rounds): a tie in the order given.
  const ordo::TieDecision none = ordo::decide_tie(Samples{{}, {}, {}}, 0.95, 0.05);
  BOOST_TEST(none.tied == 3u);
  BOOST_TEST(none.order == (std::vector<std::size_t>{0, 1, 2}), tt::per_element());
}

BOOST_AUTO_TEST_CASE(tied_contenders_come_before_separated_ones_with_a_smaller_median) {
  // 0: the fastest (100, tight); 1: half its runs at 100, half at 200 (median 150, interval
  // reaching down to 100: tied); 2: 130, tight (separated, though its median is below 1's).
  std::vector<double> bimodal;
  for (int i = 0; i < 32; ++i) bimodal.push_back(i % 2 ? 200 + 0.01 * i : 100 + 0.01 * i);
  const ordo::TieDecision d =
      ordo::decide_tie(Samples{levels(100, 0.01, 32), bimodal, levels(130, 0.01, 32)}, 0.95, 0.05);
  BOOST_TEST(d.tied == 2u);
  BOOST_TEST(d.order == (std::vector<std::size_t>{0, 1, 2}), tt::per_element());
  BOOST_TEST(d.intervals[2].median < d.intervals[1].median);
}

BOOST_AUTO_TEST_CASE(bad_tie_options_name_their_field) {
  const auto field_of = [](const ordo::TieOptions& t) {
    try {
      t.validate();
    } catch (const ordo::OptionError& e) {
      return e.field();
    }
    return std::string();
  };
  BOOST_TEST(field_of(ordo::TieOptions{}).empty());
  const std::vector<std::pair<std::function<void(ordo::TieOptions&)>, std::string>> bad = {
      {[](ordo::TieOptions& t) { t.max_rounds = -1; }, "tie_rounds"},
      {[](ordo::TieOptions& t) { t.budget_s = 0; }, "tie_budget"},
      {[](ordo::TieOptions& t) { t.margin = 1.5; }, "tie_margin"},
      {[](ordo::TieOptions& t) { t.level = 1; }, "tie_level"},
      {[](ordo::TieOptions& t) { t.contender_factor = 0.5; }, "tie_contender_factor"}};
  for (const auto& [spoil, field] : bad) {
    ordo::TieOptions t;
    spoil(t);
    BOOST_TEST(field_of(t) == field);
  }
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(confirmed_studies)

namespace {
/// rk4 and verlet on the harmonic oscillator, both reaching a loose target.
ordo::WorkPrecisionOptions two_methods() {
  ordo::WorkPrecisionOptions o;
  o.methods = {"rk4", "verlet"};
  o.steps = {0.01};
  o.repeat = 1;
  o.warmup = 0;
  o.isolate = false;
  o.output_times = 0;
  o.target_error = 1e-1;
  return o;
}
}  // namespace

BOOST_AUTO_TEST_CASE(without_confirmation_runs_two_methods_at_the_target_are_a_tie) {
  ordo::WorkPrecisionOptions o = two_methods();
  o.ties.max_rounds = 0;
  const ordo::WorkPrecisionResult r = ordo::run_work_precision(ordo::make_problem("harmonic"), o);
  BOOST_TEST_REQUIRE(r.answers.size() == 1u);
  const ordo::CheapestAnswer& a = r.answers.front();
  BOOST_TEST_REQUIRE(a.ranked.size() == 2u);
  BOOST_TEST(a.tie());
  BOOST_TEST(a.tied == 2u);
  BOOST_TEST(a.rounds == 0);
  BOOST_TEST(a.contenders() == 2u);
  BOOST_TEST(r.cheapest.size() == 2u);
  const std::string s = r.cheapest_sentence();
  BOOST_TEST(s.find("tie between ") != std::string::npos, s);
  BOOST_TEST(s.find("rk4 at dt=0.01 (") != std::string::npos, s);
  BOOST_TEST(s.find("verlet at dt=0.01 (") != std::string::npos, s);
  BOOST_TEST(s.find("nan") == std::string::npos, s);  // the study's medians, not confirmed ones
  BOOST_TEST(s.find("after 0 interleaved rounds") != std::string::npos, s);
  BOOST_TEST(s.find("6 give the first interval") != std::string::npos, s);
}

BOOST_AUTO_TEST_CASE(confirmation_runs_are_interleaved_and_decide_the_ranking) {
  // The outcome depends on the machine's timing; what must hold whatever it is: every
  // contender has as many runs as rounds (interleaved rounds), valid intervals after >= 8
  // rounds, the ranking follows the decision, and the sentence says "tie" exactly when tied.
  ordo::WorkPrecisionOptions o = two_methods();
  o.ties.max_rounds = 16;
  const ordo::WorkPrecisionResult r = ordo::run_work_precision(ordo::make_problem("harmonic"), o);
  const ordo::CheapestAnswer& a = r.answers.front();
  BOOST_TEST_REQUIRE(a.contenders() == 2u);
  BOOST_TEST(a.rounds >= 8);
  BOOST_TEST(a.rounds <= 16);
  for (std::size_t k = 0; k < 2; ++k) {
    BOOST_TEST(a.times_s[k].size() == static_cast<std::size_t>(a.rounds));
    BOOST_TEST(a.intervals[k].valid());
  }
  BOOST_TEST(a.intervals[0].median <= a.intervals[1].median);
  BOOST_TEST((a.tied == 1u) == (a.stop == ordo::TieStop::separated));
  BOOST_TEST((r.cheapest_sentence().find("tie between") != std::string::npos) == a.tie());
}

BOOST_AUTO_TEST_CASE(one_method_at_the_target_needs_no_confirmation) {
  ordo::WorkPrecisionOptions o = two_methods();
  o.methods = {"rk4"};
  const ordo::WorkPrecisionResult r = ordo::run_work_precision(ordo::make_problem("harmonic"), o);
  const ordo::CheapestAnswer& a = r.answers.front();
  BOOST_TEST(a.tied == 1u);
  BOOST_TEST(a.contenders() == 0u);
  BOOST_TEST((a.stop == ordo::TieStop::not_needed));
  BOOST_TEST(r.cheapest_sentence().find("the cheapest method is rk4 at dt=0.01") !=
             std::string::npos);
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(crossover_ties)

namespace {
ordo::CrossoverAnswer answer(char letter) {
  ordo::CrossoverAnswer a;
  if (letter == '-') return a;
  a.cheapest = ordo::CrossoverChoice{};
  a.cheapest->kind =
      letter == 'E' ? ordo::MethodKind::explicit_method : ordo::MethodKind::implicit_method;
  a.tied = letter == '=' ? 2 : 1;
  a.kinds_tied = letter == '=';
  return a;
}

std::string summary(const std::string& letters) {
  ordo::CrossoverResult x;
  x.sweeps = {ordo::ParameterSweep{"k", 1e3, 1e3 * std::pow(10.0, letters.size() - 1.0),
                                   static_cast<int>(letters.size())}};
  x.target_errors = {1e-4};
  for (char c : letters) {
    ordo::CrossoverPoint p;
    p.answers.push_back(answer(c));
    x.points.push_back(p);
  }
  return ordo::crossover_lines(x).at(0).summary;
}
}  // namespace

BOOST_AUTO_TEST_CASE(every_target_error_of_a_crossover_carries_its_tie) {
  // rk4 (explicit) and cvode-bdf (implicit) both reach 1e-1 and 1e-2 on the oscillator; with no
  // confirmation rounds each answer is a tie of the two kinds, so the crossover line says so.
  ordo::CrossoverOptions o;
  o.sweeps = {ordo::parse_sweep("k=1:4:2")};
  o.target_errors = {1e-1, 1e-2};
  o.study.methods = {"rk4", "cvode-bdf"};
  o.study.steps = {1e-3};
  o.study.tolerances = {1e-6};
  o.study.repeat = 1;
  o.study.warmup = 0;
  o.study.isolate = false;
  o.study.ties.max_rounds = 0;
  const ordo::CrossoverResult x = ordo::run_crossover("harmonic", {}, o);
  BOOST_TEST_REQUIRE(x.points.size() == 2u);
  for (const auto& p : x.points) {
    BOOST_TEST_REQUIRE(p.answers.size() == 2u);
    BOOST_TEST(p.study.answers.size() == 2u);  // both targets confirmed by the study
    for (const auto& a : p.answers) {
      BOOST_TEST(a.tie());
      BOOST_TEST(a.kinds_tied);
      BOOST_TEST(a.tied_methods.size() == 2u);
      BOOST_TEST_REQUIRE(a.runner_up.has_value());
      BOOST_TEST(!a.cheapest->confirmed.valid());  // no runs, no interval
    }
  }
  for (const auto& line : x.lines)
    BOOST_TEST(line.summary.find("explicit and implicit tie at every k") == 0u, line.summary);
}

BOOST_AUTO_TEST_CASE(a_tie_of_both_kinds_is_left_out_of_the_crossover) {
  const std::string crossing = summary("EE=II");
  BOOST_TEST(crossing.find("explicit up to k = 10000, implicit from k = 1000000") == 0u, crossing);
  BOOST_TEST(crossing.find("k=100000 =") != std::string::npos, crossing);
  const std::string all_explicit = summary("E=E");
  BOOST_TEST(all_explicit.find("explicit at every k where no kinds tie") == 0u, all_explicit);
  const std::string only_ties = summary("==");
  BOOST_TEST(only_ties.find("explicit and implicit tie at every k") == 0u, only_ties);
}

BOOST_AUTO_TEST_SUITE_END()
