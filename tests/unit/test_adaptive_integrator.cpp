// SPDX-License-Identifier: BSD-3-Clause
// The PI-controlled driver of the methods with their own error estimate (AdaptiveIntegrator), on
// the Bogacki-Shampine 3(2) pair: error against tolerance, the FSAL evaluation count, rejections,
// budgets and settings.
#define BOOST_TEST_MODULE adaptive_integrator
#include "ordo/integrate/adaptive_integrator.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <stdexcept>

#include "ordo/core/errors.hpp"
#include "ordo/integrate/fixed_step_integrator.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/steppers/explicit_rk.hpp"
#include "test_systems.hpp"

using ordo::Real;
using ordo::Vector;

namespace {
Vector one(Real v) {
  Vector y(1);
  y << v;
  return y;
}
ordo::IntegratorOptions tolerances(Real tol) {
  ordo::IntegratorOptions options;
  options.rtol = tol;
  options.atol = tol;
  return options;
}
/// The max-norm error of bs3 at t_end on kepler (e = 0.5, t in [0, 2.5]) for rtol = atol = tol.
Real bs3_error(Real tol, ordo::IntegrationStats* stats = nullptr) {
  const ordo::Problem p = ordo::make_problem("kepler");
  const auto integrator = ordo::make_integrator("bs3", tolerances(tol));
  integrator->init(*p.system, p.t0, p.y0);
  integrator->advance_to(p.t_end);
  BOOST_TEST(integrator->time() == p.t_end);
  if (stats) *stats = integrator->stats();
  Vector exact(p.y0.size());
  p.exact->exact(p.t_end, exact);
  return (integrator->state() - exact).lpNorm<Eigen::Infinity>();
}
}  // namespace

BOOST_AUTO_TEST_SUITE(adaptive_integrator)

BOOST_AUTO_TEST_CASE(the_table_runs_bs3_under_the_pi_controller) {
  const ordo::MethodInfo& info = ordo::method_info("bs3");
  BOOST_TEST(info.adaptive);
  BOOST_TEST(info.order == 3);
  BOOST_TEST(info.fsal);
  BOOST_TEST(!ordo::method_info("bs3-fixed").adaptive);
  const auto integrator = ordo::make_integrator("bs3", {});
  BOOST_TEST((dynamic_cast<ordo::AdaptiveIntegrator*>(integrator.get()) != nullptr));
  bool pi = false;
  for (const auto& [key, value] : integrator->settings())
    if (key == "controller") pi = value == "pi";
  BOOST_TEST(pi);
}

BOOST_AUTO_TEST_CASE(error_is_proportional_to_the_tolerance) {
  // Error per step with local extrapolation: the estimate is the local error of the embedded
  // second-order solution, C h^3 = tol, so h ~ tol^(1/3); the kept third-order solution's local
  // error is O(h^4) and the global one ~ (1/h) h^4 = h^3 ~ tol. Per decade of tolerance the
  // error must fall by about 10; the PI controller's constants vary a little with tol, so the
  // ratio is asserted within a factor 2 either way, and the error stays within 10 tol (measured:
  // 1.6 to 2.2 tol, ratios 7.7 to 10.1).
  Real previous = 0;
  for (Real tol : {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9}) {
    const Real error = bs3_error(tol);
    BOOST_TEST(error < 10 * tol, "tol " << tol << " error " << error);
    if (previous > 0) {
      const Real ratio = previous / error;
      BOOST_TEST(ratio > 10.0 / 2, "tol " << tol << " ratio " << ratio);
      BOOST_TEST(ratio < 10.0 * 2, "tol " << tol << " ratio " << ratio);
    }
    previous = error;
  }
}

BOOST_AUTO_TEST_CASE(fsal_costs_three_evaluations_per_attempt) {
  // f(t0, y0) and the starting-step estimate's one evaluation, then stages 2..4 of each attempt
  // (stage 1 is the previous step's last, or the same f(t_n, y_n) after a rejection).
  ordo::IntegrationStats stats;
  bs3_error(1e-6, &stats);
  BOOST_TEST(stats.steps > 10);
  BOOST_TEST(stats.rhs_evals == 3 * (stats.steps + stats.failed_steps) + 2);
}

BOOST_AUTO_TEST_CASE(a_too_large_first_step_is_rejected_and_the_result_is_still_accurate) {
  const ordo::test::ForcedDecay sys;
  ordo::IntegratorOptions options = tolerances(1e-8);
  options.h_init = 4.0;
  ordo::AdaptiveIntegrator integrator(ordo::make_stepper("bs3-fixed"), options);
  integrator.init(sys, 0.0, one(1.0));
  integrator.advance_to(5.0);
  BOOST_TEST(integrator.stats().failed_steps >= 1);
  BOOST_TEST(std::abs(integrator.state()[0] - ordo::test::ForcedDecay::exact(5.0, 1.0)) < 1e-7);
}

BOOST_AUTO_TEST_CASE(fixed_step_twin_has_order_three) {
  // Global error C h^3: halving h divides it by 8 (log2 ratio 3 within 0.15 in the asymptotic
  // range h = 0.1 .. 0.025, where the next term is ~h/10 relatively).
  const ordo::test::ForcedDecay sys;
  Real previous = 0;
  for (Real h : {0.1, 0.05, 0.025}) {
    ordo::FixedStepIntegrator integrator(ordo::make_stepper("bs3-fixed"), h);
    integrator.init(sys, 0.0, one(1.0));
    integrator.advance_to(5.0);
    const Real error = std::abs(integrator.state()[0] - ordo::test::ForcedDecay::exact(5.0, 1.0));
    if (previous > 0) BOOST_TEST(std::abs(std::log2(previous / error) - 3) < 0.15);
    previous = error;
  }
}

BOOST_AUTO_TEST_CASE(budget_and_refusals) {
  const ordo::test::ForcedDecay sys;
  ordo::IntegratorOptions options = tolerances(1e-10);
  options.max_steps = 5;
  const auto integrator = ordo::make_integrator("bs3", options);
  integrator->init(sys, 0.0, one(1.0));
  BOOST_CHECK_THROW(integrator->advance_to(5.0), ordo::SolverError);
  BOOST_CHECK_THROW(ordo::AdaptiveIntegrator(ordo::make_stepper("rk4"), {}),
                    std::invalid_argument);  // rk4 has no error estimate
}

BOOST_AUTO_TEST_SUITE_END()
