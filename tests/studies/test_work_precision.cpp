// SPDX-License-Identifier: BSD-3-Clause
// The work-precision study: the Pareto front and the cheapest points on constructed sets, timing
// by the median (an injected clock), errors equal to the convergence study's for the same
// settings, and a diverging setting listed as omitted with its reason.
#define BOOST_TEST_MODULE work_precision
#include "ordo/studies/work_precision.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <memory>

#include "ordo/core/errors.hpp"
#include "ordo/studies/convergence.hpp"

using ordo::Cost;
using ordo::Real;
namespace tt = boost::test_tools;

BOOST_AUTO_TEST_SUITE(work_precision)

BOOST_AUTO_TEST_CASE(pareto_front_keeps_exactly_the_non_dominated_points) {
  //                         error  time  group
  const std::vector<Cost> pts = {{1e-2, 1.0, 0},    // 0: front (fastest)
                                 {1e-3, 2.0, 0},    // 1: front
                                 {2e-3, 3.0, 1},    // 2: dominated by 1
                                 {1e-4, 3.0, 1},    // 3: front
                                 {1e-4, 4.0, 0},    // 4: dominated by 3 (same error, slower)
                                 {NAN, 0.1, 1},     // 5: never on the front
                                 {1e-6, 10.0, 0}};  // 6: front (most accurate)
  const std::vector<std::size_t> front = ordo::pareto_front(pts);
  BOOST_TEST(front == (std::vector<std::size_t>{0, 1, 3, 6}), tt::per_element());
}

BOOST_AUTO_TEST_CASE(cheapest_is_the_fastest_point_reaching_the_target_per_method) {
  const std::vector<Cost> pts = {{1e-2, 1.0, 0}, {1e-5, 5.0, 0}, {1e-4, 3.0, 1},
                                 {1e-6, 4.0, 1}, {1e-3, 0.5, 2}, {2e-3, 0.2, 2}};
  const std::vector<std::size_t> c = ordo::cheapest_points(pts, 1e-4);
  BOOST_TEST(c == (std::vector<std::size_t>{2, 1}), tt::per_element());  // group 2 never reaches
  BOOST_TEST(ordo::cheapest_points(pts, 1e-9).empty());
  BOOST_TEST(ordo::default_target_error(pts) == std::sqrt(1e-6 * 1e-2), tt::tolerance(1e-12));
  BOOST_TEST(ordo::median({3.0, 1.0, 100.0}) == 3.0);
  BOOST_TEST(ordo::median({4.0, 1.0, 2.0, 100.0}) == 3.0);
}

namespace {
ordo::WorkPrecisionOptions harmonic_options() {
  ordo::WorkPrecisionOptions o;
  o.methods = {"rk4", "cvode-bdf"};
  o.steps = {0.05, 0.02, 0.01};
  o.tolerances = {1e-4, 1e-6, 1e-8};
  return o;
}
}  // namespace

BOOST_AUTO_TEST_CASE(timing_is_the_median_of_the_repeats_after_the_warmups) {
  // A clock whose k-th run lasts durations[k] (warm-up first): the median must be chosen, not
  // the mean, the minimum or the warm-up.
  const ordo::Problem problem = ordo::make_problem("harmonic");
  ordo::WorkPrecisionOptions o;
  o.methods = {"rk4"};
  o.steps = {0.01};
  o.warmup = 1;
  o.repeat = 5;
  o.isolate = false;
  auto calls = std::make_shared<int>(0);
  const std::vector<double> durations = {0.9, 0.3, 0.1, 0.5, 0.2, 0.05};
  o.clock = [calls, durations] {
    const int k = (*calls)++;
    double t = 0;  // start of run j at 10 j, its end at 10 j + durations[j]
    if (k % 2) t = durations[static_cast<std::size_t>(k / 2)];
    return 10.0 * (k / 2) + t;
  };
  const ordo::WorkPrecisionResult r = ordo::run_work_precision(problem, o);
  const auto& p = r.methods.at(0).points.at(0);
  BOOST_TEST(p.times_s.size() == 5u);
  BOOST_TEST(p.median_s == 0.2, tt::tolerance(1e-9));
  BOOST_TEST(p.min_s == 0.05, tt::tolerance(1e-9));
  BOOST_TEST(p.max_s == 0.5, tt::tolerance(1e-9));
}

BOOST_AUTO_TEST_CASE(errors_equal_the_convergence_study_for_the_same_settings) {
  const ordo::Problem problem = ordo::make_problem("harmonic");
  ordo::WorkPrecisionOptions o = harmonic_options();
  o.repeat = 1;
  o.warmup = 0;
  const ordo::WorkPrecisionResult wp = ordo::run_work_precision(problem, o);
  ordo::ConvergenceOptions c;
  c.methods = o.methods;
  c.steps = o.steps;
  c.tolerances = o.tolerances;
  c.output_times = 1;  // adaptive runs then go straight to t_end, as in the benchmark
  const ordo::ConvergenceResult cr = ordo::run_convergence_study(problem, c);
  BOOST_TEST(to_string(wp.norm) == to_string(cr.norm));
  BOOST_TEST_REQUIRE(wp.omitted.empty());
  for (std::size_t m = 0; m < 2; ++m) {
    BOOST_TEST_REQUIRE(wp.methods[m].points.size() == cr.methods[m].points.size());
    for (std::size_t i = 0; i < wp.methods[m].points.size(); ++i) {
      BOOST_TEST(wp.methods[m].points[i].error == cr.methods[m].points[i].error);
      BOOST_TEST(wp.methods[m].points[i].rhs_evals == cr.methods[m].points[i].rhs_evals);
      BOOST_TEST(wp.methods[m].points[i].peak_rss_kb > 0);  // measured in a forked child
    }
  }
  BOOST_TEST(!wp.pareto.empty());
  BOOST_TEST(std::isfinite(wp.target_error));
  BOOST_TEST(!wp.cheapest.empty());
}

BOOST_AUTO_TEST_CASE(a_diverging_setting_is_omitted_with_its_reason) {
  // Explicit Euler on y' = -lambda y is unstable for h lambda > 2.
  const ordo::Problem problem = ordo::make_problem("stiff-decay");
  ordo::WorkPrecisionOptions o;
  o.methods = {"euler"};
  o.steps = {1e-2, 1e-4};
  o.repeat = 1;
  o.warmup = 0;
  const ordo::WorkPrecisionResult r = ordo::run_work_precision(problem, o);
  BOOST_TEST_REQUIRE(r.omitted.size() == 1u);
  BOOST_TEST(r.omitted[0].method == "euler");
  BOOST_TEST(r.omitted[0].setting == "dt=0.01");
  BOOST_TEST((r.omitted[0].kind == ordo::Omission::diverged));  // a kind, the text its detail
  BOOST_TEST(r.omitted[0].reason.find("diverged") != std::string::npos);
  BOOST_TEST(!r.omitted[0].over_budget);
  BOOST_TEST(r.methods[0].points.size() == 1u);
}

BOOST_AUTO_TEST_CASE(bad_options_throw_naming_the_flag) {
  const ordo::Problem problem = ordo::make_problem("harmonic");
  ordo::WorkPrecisionOptions o = harmonic_options();
  o.repeat = 0;
  BOOST_CHECK_THROW(ordo::run_work_precision(problem, o), ordo::InputError);
  o = harmonic_options();
  o.methods = {"rk5"};
  BOOST_CHECK_THROW(ordo::run_work_precision(problem, o), ordo::InputError);
}

BOOST_AUTO_TEST_SUITE_END()
