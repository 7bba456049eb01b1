// SPDX-License-Identifier: BSD-3-Clause
// What an order alone does not show: energy behaviour over many periods (symplectic methods
// bounded: max |E - E0| grows < 1.3x when the span doubles; others drifting: > 1.5x), explicit
// methods on the stiff stiff-decay problem reported as unstable or pre-asymptotic rather than given
// a wrong order, cvode-bdf meeting its tolerance, round-off points marked, and an ill-conditioned
// scene reported instead of fitted.
#define BOOST_TEST_MODULE convergence_structure
#include "ordo/studies/convergence.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <string>
#include <vector>

using ordo::Real;

namespace {
/// max |E(t) - E(t0)| over the output times of each method's finest run, over [0, t_end].
std::vector<Real> drift_max(const std::string& problem, Real t_end,
                            const std::vector<std::string>& methods, Real h) {
  ordo::ConvergenceOptions o;
  o.methods = methods;
  o.steps = {2 * h, h};
  o.t_end = t_end;
  o.output_times = 50;
  o.jobs = 2;
  const auto r = ordo::run_convergence_study(ordo::make_problem(problem), o);
  std::vector<Real> d;
  for (const auto& m : r.methods) d.push_back(m.points.back().energy_drift_max);
  return d;
}
}  // namespace

BOOST_AUTO_TEST_CASE(symplectic_energy_stays_bounded_while_others_drift) {
  struct Case {
    const char* problem;
    Real t, h;
    std::vector<std::string> methods;
  };
  // euler on kepler spirals out of the orbit within a few periods at h = 1e-2 (its energy then
  // saturates), so it gets a finer step and a shorter span.
  const std::vector<Case> cases = {
      {"harmonic", 200.0, 2e-2, {"symplectic-euler", "verlet", "euler", "rk4"}},
      {"kepler", 100.0, 1e-2, {"symplectic-euler", "verlet", "rk4"}},
      {"kepler", 30.0, 1e-3, {"euler"}}};
  for (const auto& c : cases) {
    const auto one = drift_max(c.problem, c.t, c.methods, c.h);
    const auto two = drift_max(c.problem, 2 * c.t, c.methods, c.h);
    for (std::size_t i = 0; i < c.methods.size(); ++i) {
      const std::string& m = c.methods[i];
      BOOST_TEST_MESSAGE(c.problem << " " << m << ": max |E - E0| " << one[i] << " over [0, " << c.t
                                   << "], " << two[i] << " over twice that");
      const Real growth = two[i] / one[i];
      if (m == "symplectic-euler" || m == "verlet")
        BOOST_TEST(growth < 1.3, c.problem << " " << m << " growth " << growth);
      else
        BOOST_TEST(growth > 1.5, c.problem << " " << m << " growth " << growth);
    }
  }
}

BOOST_AUTO_TEST_CASE(stiff_decay_explicit_methods_are_reported_not_misfitted) {
  ordo::ConvergenceOptions o;
  o.methods = {"euler", "midpoint", "rk4", "cvode-bdf"};
  o.steps = {1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5};
  o.tolerances = {1e-4, 1e-5, 1e-6, 1e-7, 1e-8};
  const auto r = ordo::run_convergence_study(ordo::make_problem("stiff-decay"), o);
  for (const auto& m : r.methods) {
    BOOST_TEST_CONTEXT(m.method << ": " << ordo::to_string(m.verdict) << " - " << m.note) {
      if (m.method == "cvode-bdf") {  // judged by its tolerance, its order informative
        BOOST_TEST_REQUIRE(m.tolerance.has_value());
        BOOST_TEST((m.tolerance->verdict == ordo::Verdict::pass));
        BOOST_TEST((m.verdict == ordo::Verdict::informative));
        for (const auto& p : m.points) BOOST_TEST(p.tolerance_ratio <= 10);
        continue;
      }
      // h lambda = -10 at the coarsest step: outside every explicit stability region
      BOOST_TEST((m.points.front().excluded.kind == ordo::Exclusion::diverged));
      BOOST_TEST((m.verdict != ordo::Verdict::fail));  // never a wrong order
      if (m.verdict == ordo::Verdict::pass)
        BOOST_TEST(std::abs(m.observed_order - m.expected_order) <= 0.15);
    }
  }
}

BOOST_AUTO_TEST_CASE(round_off_points_are_excluded_not_fitted) {
  ordo::ConvergenceOptions o;
  o.methods = {"rk4"};
  for (int k = 0; k < 7; ++k) o.steps.push_back(1e-2 / std::pow(3.0, k));  // refine 3
  const auto r = ordo::run_convergence_study(ordo::make_problem("harmonic"), o);
  const auto& m = r.methods.front();
  BOOST_TEST((m.verdict == ordo::Verdict::pass));
  BOOST_TEST(std::abs(m.observed_order - 4) <= 0.15);
  const ordo::Exclusion last = m.points.back().excluded.kind;
  BOOST_TEST((last == ordo::Exclusion::round_off || last == ordo::Exclusion::approaching_floor));
  BOOST_TEST(m.fitted_points < 7);
}

BOOST_AUTO_TEST_CASE(cloth_n32_is_reported_ill_conditioned) {
  // docs/problems.md: the N = 32 sheet buckles from round-off. Over [0, 0.4] (saturated), with a
  // rtol 1e-8 reference to keep the check fast.
  ordo::ConvergenceOptions o;
  o.methods = {"rk4"};
  o.steps = {5e-4, 2.5e-4};
  o.t_end = 0.4;
  o.reference.kind = ordo::ReferenceKind::sundials;
  o.reference.rtol = 1e-8;
  o.jobs = 2;
  const auto r = ordo::run_convergence_study(ordo::make_problem("cloth"), o);
  BOOST_TEST(r.ill_conditioned);
  BOOST_TEST((r.methods.front().verdict == ordo::Verdict::ill_conditioned));
  BOOST_TEST(std::isnan(r.methods.front().observed_order));
}
