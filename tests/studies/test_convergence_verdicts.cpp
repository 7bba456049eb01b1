// SPDX-License-Identifier: BSD-3-Clause
// Typed verdicts of the convergence study: exclusion kinds (never English text to match), the
// tolerance proportionality verdict of adaptive methods (synthetic sweeps for each rule, and
// cvode-bdf on the stiff rope, which misses its tolerance 10x and more yet follows it), and the
// methods a `--check` fails on.
#define BOOST_TEST_MODULE convergence_verdicts
#include "ordo/studies/convergence.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <set>
#include <string>
#include <vector>

using ordo::Exclusion;
using ordo::Real;
using ordo::Verdict;

namespace {

/// An adaptive point at rtol with the given error, scale 1 and atol = rtol: error / tolerance
/// = error / (2 rtol).
ordo::ConvergencePoint point(Real rtol, Real error, Exclusion kind = Exclusion::none) {
  ordo::ConvergencePoint p;
  p.tolerance = rtol;
  p.error = error;
  p.tolerance_ratio = error / (2 * rtol);
  p.excluded.kind = kind;
  if (kind != Exclusion::none) p.excluded.detail = std::string(ordo::to_string(kind));
  p.diverged = kind == Exclusion::diverged || kind == Exclusion::solver_failed;
  return p;
}

/// A sweep rtol = 1e-3 ... 1e-(2 + n) with error = c rtol^slope.
std::vector<ordo::ConvergencePoint> sweep(int n, Real c, Real slope) {
  std::vector<ordo::ConvergencePoint> points;
  for (int k = 0; k < n; ++k) {
    const Real rtol = 1e-3 * std::pow(10.0, -k);
    points.push_back(point(rtol, c * std::pow(rtol, slope)));
  }
  return points;
}

const std::vector<Exclusion> all_kinds = {Exclusion::none,
                                          Exclusion::diverged,
                                          Exclusion::solver_failed,
                                          Exclusion::no_finite_error,
                                          Exclusion::round_off,
                                          Exclusion::reference_accuracy,
                                          Exclusion::no_correct_digit,
                                          Exclusion::approaching_floor,
                                          Exclusion::pre_asymptotic,
                                          Exclusion::ill_conditioned};

}  // namespace

BOOST_AUTO_TEST_CASE(every_exclusion_kind_has_its_own_stable_word) {
  std::set<std::string> words;
  for (Exclusion k : all_kinds) words.insert(std::string(ordo::to_string(k)));
  BOOST_TEST(words.size() == all_kinds.size());
  BOOST_TEST(ordo::to_string(Exclusion::pre_asymptotic) == "pre-asymptotic");
  BOOST_TEST(ordo::to_string(Exclusion::reference_accuracy) == "reference-accuracy");
  // Only a failed run, no error, a floor or ill-conditioning leave the error untrusted.
  BOOST_TEST(!ordo::untrusted_error(Exclusion::none));
  BOOST_TEST(!ordo::untrusted_error(Exclusion::pre_asymptotic));
  BOOST_TEST(!ordo::untrusted_error(Exclusion::no_correct_digit));
  BOOST_TEST(ordo::untrusted_error(Exclusion::round_off));
  BOOST_TEST(ordo::untrusted_error(Exclusion::solver_failed));
  BOOST_TEST(ordo::confirms(Verdict::pass));
  BOOST_TEST(ordo::confirms(Verdict::exact));
  for (Verdict v : {Verdict::fail, Verdict::pre_asymptotic, Verdict::no_fit,
                    Verdict::ill_conditioned, Verdict::informative})
    BOOST_TEST(!ordo::confirms(v), ordo::to_string(v));
}

BOOST_AUTO_TEST_CASE(a_study_gives_each_excluded_point_a_kind_and_a_sentence) {
  // stiff-decay (lambda = -1e4): euler at h = 1e-3 has h lambda = -10, outside its stability
  // interval [-2, 0], so the coarsest run diverges; at 2.5e-5 (h lambda = -0.25) it is resolved.
  ordo::ConvergenceOptions o;
  o.methods = {"euler"};
  o.steps = {1e-3, 1e-4, 5e-5, 2.5e-5, 1.25e-5};
  const auto r = ordo::run_convergence_study(ordo::make_problem("stiff-decay"), o);
  const auto& m = r.methods.front();
  BOOST_TEST((m.points.front().excluded.kind == Exclusion::diverged));
  BOOST_TEST(m.points.front().diverged);
  for (const auto& p : m.points) {
    BOOST_TEST(static_cast<bool>(p.excluded) == (p.excluded.kind != Exclusion::none));
    BOOST_TEST(p.excluded.detail.empty() == !p.excluded);  // a sentence exactly when excluded
  }
  BOOST_TEST(!m.tolerance.has_value());  // fixed steps: judged by the order only
  BOOST_TEST((m.decisive_verdict() == m.verdict));
}

BOOST_AUTO_TEST_CASE(tolerance_proportional_errors_pass_whatever_their_calibration) {
  // error = 40 rtol: slope 1, error / tolerance 20 everywhere (a calibration, as on the rope).
  const auto t = ordo::judge_tolerance(sweep(5, 40, 1));
  BOOST_TEST((t.verdict == Verdict::pass), t.note);
  BOOST_TEST(t.slope == 1.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(t.error_over_tol_max == 20.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(t.error_over_tol_median == 20.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(t.points == 5);
  // error-per-step control of an order-1 method: global error ~ tol^(1/2), inside the band
  // (error / tolerance 0.16 ... 16)
  BOOST_TEST((ordo::judge_tolerance(sweep(5, 0.01, 0.5)).verdict == Verdict::pass));
}

BOOST_AUTO_TEST_CASE(an_error_within_its_tolerance_is_never_a_failure) {
  // The same error 1e-9 at every rtol (slope 0): not proportional, but accurate everywhere.
  const auto t = ordo::judge_tolerance(sweep(5, 1e-9, 0));
  BOOST_TEST(std::abs(t.slope) < 1e-12);
  BOOST_TEST((t.verdict == Verdict::pass), t.note);
  BOOST_TEST(t.error_over_tol_max <= 1);
}

BOOST_AUTO_TEST_CASE(an_error_that_does_not_follow_the_tolerance_fails) {
  // The same error 1e-4 at rtol 1e-3 ... 1e-6 (slope 0; error / tolerance 0.05 ... 50, so
  // within the 1e3 margin): tightening rtol does not help.
  const auto flat = ordo::judge_tolerance(sweep(4, 1e-4, 0));
  BOOST_TEST((flat.verdict == Verdict::fail), flat.note);
  // error falling as rtol^2 (slope 2 > 1.6): the loose tolerances do not control the error
  // (error / tolerance 10 at rtol 1e-3, then 1, 0.1, 0.01)
  const auto steep = ordo::judge_tolerance(sweep(4, 2e4, 2));
  BOOST_TEST(steep.error_over_tol_max == 10.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST((steep.verdict == Verdict::fail), steep.note);
}

BOOST_AUTO_TEST_CASE(missing_the_tolerance_by_over_1e3_fails_a_failed_run_fails) {
  const auto wide = ordo::judge_tolerance(sweep(4, 4e3, 1));  // error / tolerance 2e3
  BOOST_TEST((wide.verdict == Verdict::fail), wide.note);
  auto points = sweep(4, 4, 1);  // error / tolerance 2, proportional ...
  points[3] =
      point(1e-6, ordo::ErrorMeasures::none, Exclusion::solver_failed);  // ... but one fails
  BOOST_TEST((ordo::judge_tolerance(points).verdict == Verdict::fail));
}

BOOST_AUTO_TEST_CASE(points_within_their_tolerance_may_flatten_the_slope) {
  // Stability-limited steps at loose rtol: the same error 1e-5 at rtol 1e-3, 1e-4, 1e-5 (within
  // tolerance), then error = 0.05 rtol^(2/3) (error-per-step control of order 2; error /
  // tolerance 2.5 ... 25) at 1e-6 ... 1e-8: the slope over all is 0.325, outside the band; over
  // the points that miss their tolerance, 2/3.
  std::vector<ordo::ConvergencePoint> points = {point(1e-3, 1e-5), point(1e-4, 1e-5),
                                                point(1e-5, 1e-5)};
  for (Real rtol : {1e-6, 1e-7, 1e-8}) points.push_back(point(rtol, 0.05 * std::cbrt(rtol * rtol)));
  const auto t = ordo::judge_tolerance(points);
  BOOST_TEST(t.slope == 0.325, boost::test_tools::tolerance(1e-3));
  BOOST_TEST((t.verdict == Verdict::pass), t.note);
}

BOOST_AUTO_TEST_CASE(untrusted_points_are_not_judged) {
  // Every point at the reference's accuracy, above its tolerance: nothing to fit (no-fit), not a
  // failure; a point at round-off with error / tolerance above 1e3 does not fail a sweep.
  std::vector<ordo::ConvergencePoint> floors;
  for (Real rtol : {1e-9, 1e-10, 1e-11})
    floors.push_back(point(rtol, 1e-8, Exclusion::reference_accuracy));
  BOOST_TEST((ordo::judge_tolerance(floors).verdict == Verdict::no_fit));
  auto points = sweep(4, 4, 1);
  points.push_back(point(1e-14, 1e-10, Exclusion::round_off));  // error / tolerance 5e3
  const auto t = ordo::judge_tolerance(points);
  BOOST_TEST((t.verdict == Verdict::pass), t.note);
  BOOST_TEST(t.points == 4);
  BOOST_TEST(t.error_over_tol_max == 2.0, boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(cvode_bdf_on_the_stiff_rope_follows_its_tolerance) {
  // The rope (k = 1e3, spring frequencies up to about 280 rad/s): cvode-bdf's global error is
  // 25 ... 55 times rtol scale + atol, which the former measure ("error <= 10 (rtol scale +
  // atol)") called a failure, but it falls with rtol at a slope of 0.93 (measured): tolerance
  // proportional, within the band 1 +- 0.6 by a wide margin.
  ordo::ConvergenceOptions o;
  o.methods = {"cvode-bdf"};
  o.tolerances = {1e-3, 1e-4, 1e-5, 1e-6, 1e-7};
  o.reference.kind = ordo::ReferenceKind::sundials;
  o.jobs = 2;
  const auto r = ordo::run_convergence_study(ordo::make_problem("rope"), o);
  const auto& m = r.methods.front();
  BOOST_TEST_REQUIRE(m.tolerance.has_value());
  const ordo::ToleranceProportionality& t = *m.tolerance;
  BOOST_TEST_MESSAGE("cvode-bdf on rope: " << t.note);
  BOOST_TEST(t.error_over_tol_max > 10);  // what was reported as "misses its tolerance"
  BOOST_TEST(std::abs(t.slope - 1) <= 0.3);
  BOOST_TEST((t.verdict == Verdict::pass), t.note);
  BOOST_TEST((m.verdict == Verdict::informative), m.note);  // the order: reported, not judged
  BOOST_TEST(std::isfinite(m.observed_order));
  BOOST_TEST((m.decisive_verdict() == Verdict::pass));
  BOOST_TEST(r.unconfirmed().empty());
}

BOOST_AUTO_TEST_CASE(unconfirmed_lists_the_methods_a_check_fails_on) {
  // rk4 on harmonic has order 4.02 over h = 0.1 ... 0.0125: a declared order tolerance of 1e-3
  // fails it; euler-adaptive's error there is up to 3e3 times its tolerance (a wide miss).
  ordo::ConvergenceOptions o;
  o.methods = {"rk4", "euler-adaptive"};
  o.steps = {0.1, 0.05, 0.025, 0.0125};
  o.tolerances = {1e-3, 1e-4, 1e-5, 1e-6};
  o.order_tol = 1e-3;
  const auto r = ordo::run_convergence_study(ordo::make_problem("harmonic"), o);
  const auto bad = r.unconfirmed();
  std::vector<std::string> names;
  for (const auto* m : bad) names.push_back(m->method);
  BOOST_TEST_REQUIRE(names.size() == 2u);
  BOOST_TEST(names[0] == "rk4");
  BOOST_TEST((r.methods[0].verdict == Verdict::fail), r.methods[0].note);
  BOOST_TEST(names[1] == "euler-adaptive");
  BOOST_TEST((r.methods[1].tolerance->verdict == Verdict::fail), r.methods[1].tolerance->note);
  BOOST_TEST((r.methods[1].verdict == Verdict::informative));  // its order is not what fails
}
