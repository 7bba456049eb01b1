// SPDX-License-Identifier: BSD-3-Clause
// The fixed-step driver (grid times, exact landing) and step doubling (error control).
#define BOOST_TEST_MODULE integrators
#include "ordo/integrate/fixed_step_integrator.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <vector>

#include "ordo/core/errors.hpp"
#include "ordo/integrate/run.hpp"
#include "ordo/integrate/step_doubling_integrator.hpp"
#include "ordo/methods/registry.hpp"
#include "test_systems.hpp"

using ordo::Real;
using ordo::Vector;

namespace {
struct Times final : ordo::Observer {
  std::vector<Real> t;
  bool observe(std::int64_t, Real time, const Vector&) override {
    t.push_back(time);
    return true;
  }
};
Vector one(Real v) {
  Vector y(1);
  y << v;
  return y;
}
}  // namespace

BOOST_AUTO_TEST_SUITE(integrators)

BOOST_AUTO_TEST_CASE(fixed_step_times_are_t0_plus_i_h_and_land_on_t_end) {
  const ordo::test::ForcedDecay sys;
  const Real t0 = 0.1, h = 0.1;  // 0.1 is inexact in binary: accumulation would drift
  ordo::FixedStepIntegrator integrator(ordo::make_stepper("euler"), h);
  integrator.init(sys, t0, one(1.0));
  Times times;
  ordo::run_to(integrator, 1.05, &times);
  // steps at 0.2, ..., 1.0 on the grid, then one short step to 1.05
  BOOST_TEST(times.t.size() == 11u);
  for (std::size_t i = 0; i + 1 < times.t.size(); ++i) BOOST_TEST(times.t[i] == t0 + i * h);
  BOOST_TEST(times.t.back() == 1.05);
  BOOST_TEST(integrator.stats().steps == 10);
}

BOOST_AUTO_TEST_CASE(fixed_step_merges_a_sliver_into_the_last_step) {
  // (1 - 0) / 0.1 is 10 up to round-off: exactly 10 steps, not 10 plus one of 1e-16.
  const ordo::test::ForcedDecay sys;
  ordo::FixedStepIntegrator integrator(ordo::make_stepper("rk4"), 0.1);
  integrator.init(sys, 0.0, one(1.0));
  integrator.advance_to(1.0);
  BOOST_TEST(integrator.time() == 1.0);
  BOOST_TEST(integrator.stats().steps == 10);
  BOOST_TEST(integrator.stats().rhs_evals == 40);
}

BOOST_AUTO_TEST_CASE(fixed_step_advance_to_several_outputs_lands_on_each) {
  const ordo::test::ForcedDecay sys;
  ordo::FixedStepIntegrator integrator(ordo::make_stepper("rk4"), 0.03);
  integrator.init(sys, 0.0, one(1.0));
  for (Real t_out : {0.1, 0.25, 0.7}) {
    integrator.advance_to(t_out);
    BOOST_TEST(integrator.time() == t_out);
    // rk4 with h = 0.03: error ~ 1e-8 per unit time at most
    BOOST_TEST(std::abs(integrator.state()[0] - ordo::test::ForcedDecay::exact(t_out, 1.0)) < 1e-8);
  }
}

BOOST_AUTO_TEST_CASE(fixed_step_rejects_a_nonpositive_step) {
  BOOST_CHECK_THROW(ordo::FixedStepIntegrator(ordo::make_stepper("rk4"), 0.0), ordo::InputError);
  BOOST_CHECK_THROW(ordo::FixedStepIntegrator(ordo::make_stepper("rk4"), -1.0), ordo::InputError);
}

BOOST_AUTO_TEST_CASE(step_doubling_error_follows_tolerance_as_theory_says) {
  // Error-per-step control: each accepted step has local error ~ tol, so h ~ tol^(1/(p+1)) and
  // the global error, ~ (number of steps) x tol, scales as tol^(p/(p+1)) (Hairer, Norsett,
  // Wanner I, sec. II.4). Per decade of tolerance the error must fall by 10^(p/(p+1))
  // (3.2 for Euler, 4.6 for midpoint, 6.3 for RK4), here within a factor 1.5 either way since
  // the controller's constant varies a little from run to run.
  const ordo::test::ForcedDecay sys;
  for (const char* name : {"euler", "midpoint", "rk4"}) {
    const int p = ordo::make_stepper(name)->order();
    const Real expected_ratio = std::pow(10.0, static_cast<Real>(p) / (p + 1));
    Real previous = 0;
    for (Real tol : {1e-4, 1e-5, 1e-6, 1e-7}) {
      ordo::IntegratorOptions options;
      options.rtol = tol;
      options.atol = tol;
      ordo::StepDoublingIntegrator integrator(ordo::make_stepper(name), options);
      integrator.init(sys, 0.0, one(1.0));
      integrator.advance_to(5.0);
      BOOST_TEST(integrator.time() == 5.0);
      const Real error = std::abs(integrator.state()[0] - ordo::test::ForcedDecay::exact(5.0, 1.0));
      if (previous > 0) {
        const Real ratio = previous / error;
        BOOST_TEST(ratio > expected_ratio / 1.5, name << " tol " << tol << " ratio " << ratio);
        BOOST_TEST(ratio < expected_ratio * 1.5, name << " tol " << tol << " ratio " << ratio);
      }
      previous = error;
      // 3 method steps per attempt plus 2 evaluations for the starting step
      const auto stats = integrator.stats();
      const auto stages = ordo::make_stepper(name)->stages();
      BOOST_TEST(stats.rhs_evals == 3 * stages * (stats.steps + stats.failed_steps) + 2);
    }
  }
}

BOOST_AUTO_TEST_CASE(step_doubling_rejects_a_too_large_initial_step) {
  const ordo::test::ForcedDecay sys;
  ordo::IntegratorOptions options;
  options.rtol = options.atol = 1e-8;
  options.h_init = 1.0;
  ordo::StepDoublingIntegrator integrator(ordo::make_stepper("rk4"), options);
  integrator.init(sys, 0.0, one(1.0));
  integrator.advance_to(1.0);
  BOOST_TEST(integrator.stats().failed_steps > 0);
  BOOST_TEST(std::abs(integrator.state()[0] - ordo::test::ForcedDecay::exact(1.0, 1.0)) < 1e-7);
}

BOOST_AUTO_TEST_CASE(step_doubling_exhausted_budget_throws) {
  const ordo::test::ForcedDecay sys;
  ordo::IntegratorOptions options;
  options.rtol = options.atol = 1e-10;
  options.max_steps = 20;
  ordo::StepDoublingIntegrator integrator(ordo::make_stepper("euler"), options);
  integrator.init(sys, 0.0, one(1.0));
  BOOST_CHECK_THROW(integrator.advance_to(10.0), ordo::SolverError);
}

BOOST_AUTO_TEST_SUITE_END()
