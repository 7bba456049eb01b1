// SPDX-License-Identifier: BSD-3-Clause
// CvodeIntegrator: tolerance-proportional accuracy of BDF and Adams on a stiff problem with an
// exact solution, agreement of the linear solvers, exact landing on output times, the error
// paths (throwing rhs, SUNDIALS failures, step budget), re-initialisation and the counters.
#define BOOST_TEST_MODULE cvode_integrator
#include "ordo/sundials/cvode_integrator.hpp"

#include "ordo/linear/newton_system.hpp"

#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <limits>
#include <string>

#include "ordo/core/errors.hpp"
#include "sundials_test_systems.hpp"

namespace {

using namespace ordo;
using namespace ordo::sundials_test;

constexpr CvodeMethod both_methods[] = {CvodeMethod::bdf, CvodeMethod::adams};

IntegratorOptions tolerances(Real rtol, std::string linsol = "") {
  IntegratorOptions options;
  options.rtol = rtol;
  options.atol = rtol;  // the solutions are O(1): the error is measured absolutely
  options.linsol = ordo::sundials_test::linsol_of(std::move(linsol));
  return options;
}

/// Runs from 0 to t_end and returns the integrator for inspection.
CvodeIntegrator run(CvodeMethod method, const IntegratorOptions& options, const OdeSystem& sys,
                    const Vector& y0, Real t_end) {
  CvodeIntegrator integrator(method, options);
  integrator.init(sys, 0.0, y0);
  integrator.advance_to(t_end);
  return integrator;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(cvode_integrator)

BOOST_AUTO_TEST_CASE(names_are_the_registry_ids) {
  BOOST_TEST(CvodeIntegrator(CvodeMethod::bdf, {}).name() == "cvode-bdf");
  BOOST_TEST(CvodeIntegrator(CvodeMethod::adams, {}).name() == "cvode-adams");
  const auto names = sundials_linsol_names();
  BOOST_TEST(names == (std::vector<std::string>{"dense", "band", "klu", "gmres", "reduced-klu",
                                                "reduced-cg"}),
             boost::test_tools::per_element());
}

// CVODE controls the local error per step to about rtol |y| + atol in the WRMS norm. On the
// dissipative heat problem local errors are damped rather than accumulated, so the global error
// at t_end stays within a small multiple of the tolerance (measured: 0.2-1.7 rtol for both
// methods at rtol 1e-6 and 1e-8); C = 10 leaves a factor 6 of margin. Shrinking rtol 100-fold
// must shrink the error at least 10-fold: a method of order q under local error control gives
// error ~ tol^(q/(q+1)), i.e. at least 100^(1/2) = 10 for any q >= 1 (measured: 50-160).
BOOST_AUTO_TEST_CASE(error_is_proportional_to_rtol_on_stiff_heat_equation) {
  const Heat heat;
  const Real t_end = 0.1;
  for (const CvodeMethod method : both_methods) {
    Real previous_error = 0;
    for (const Real rtol : {1e-6, 1e-8}) {
      const auto integrator = run(method, tolerances(rtol), heat, heat.y0(), t_end);
      const Real error = max_error(heat, t_end, integrator.state());
      BOOST_TEST_CONTEXT(integrator.name() << " rtol " << rtol << " error " << error) {
        BOOST_TEST(integrator.time() == t_end);
        BOOST_TEST(error < 10 * rtol);
        if (previous_error > 0) BOOST_TEST(error < previous_error / 10);
      }
      previous_error = error;
    }
  }
}

// On the undamped oscillator global errors accumulate over the 3.2 periods of [0, 10] (measured:
// 40-460 rtol for BDF and Adams); the bound 2000 rtol still rejects a solver that ignores rtol
// (at the default rtol 1e-6 the error at rtol 1e-8 would be ~1e-4 = 1e4 rtol).
BOOST_AUTO_TEST_CASE(error_is_bounded_by_rtol_on_oscillator) {
  const Oscillator osc;
  const Real t_end = 10.0;
  for (const CvodeMethod method : both_methods) {
    for (const Real rtol : {1e-6, 1e-8}) {
      const auto integrator = run(method, tolerances(rtol), osc, osc.y0(), t_end);
      const Real error = max_error(osc, t_end, integrator.state());
      BOOST_TEST_CONTEXT(integrator.name() << " rtol " << rtol << " error " << error) {
        BOOST_TEST(error < 2000 * rtol);
      }
    }
  }
}

// The linear solver changes only how Newton's linear systems are solved: the direct ones solve
// them exactly (same step sequence, same result to round-off), GMRES to its own tolerance, and a
// difference-quotient Jacobian differs from the analytic one by O(sqrt(eps)). Each end state is
// within the global error (< 10 rtol, see above) of the exact one, so two of them differ by at
// most 20 rtol; the required 100 rtol is the brief's bound.
BOOST_AUTO_TEST_CASE(linear_solvers_agree_on_stiff_heat_equation) {
  const Heat heat;
  const WithoutJacobian heat_dq(heat);
  const Real t_end = 0.1;
  const Real rtol = 1e-8;
  for (const CvodeMethod method : both_methods) {
    const auto reference = run(method, tolerances(rtol, "dense"), heat, heat.y0(), t_end);
    BOOST_TEST(max_error(heat, t_end, reference.state()) < 10 * rtol);
    for (const auto& linsol : sundials_linsol_names()) {
      // the reduced solvers need y = [x; v] (tests/sundials/test_reduced_linear_solvers.cpp)
      if (is_reduced_linsol(linsol)) continue;
      for (const bool analytic : {true, false}) {
        if (!analytic && linsol == "klu") continue;  // klu needs the analytic Jacobian
        const OdeSystem& sys = analytic ? static_cast<const OdeSystem&>(heat) : heat_dq;
        const auto integrator = run(method, tolerances(rtol, linsol), sys, heat.y0(), t_end);
        BOOST_TEST_CONTEXT(integrator.name() << " " << linsol << (analytic ? "" : " (DQ)")) {
          BOOST_TEST(ordo::to_string(integrator.linsol()) == linsol);
          BOOST_TEST((integrator.state() - reference.state()).lpNorm<Eigen::Infinity>() <
                     100 * rtol);
          const auto stats = integrator.stats();
          if (linsol == "gmres") {
            BOOST_TEST(stats.jac_evals == 0);
          } else {
            BOOST_TEST(stats.jac_evals > 0);
          }
          if (!analytic && linsol == "dense") {
            // each difference-quotient Jacobian costs n evaluations of f, counted in rhs_evals
            BOOST_TEST(stats.rhs_evals >= stats.steps + stats.jac_evals * heat.size());
          }
        }
      }
    }
  }
}

// The oscillator's Jacobian has no diagonal entries: the KLU matrix gets them added so that
// I - gamma J fits its pattern. The result must equal the dense solver's to round-off (same
// Newton systems, solved exactly); 1e-12 allows for the different elimination order.
BOOST_AUTO_TEST_CASE(klu_handles_jacobian_without_diagonal) {
  const Oscillator osc;
  const auto dense = run(CvodeMethod::bdf, tolerances(1e-8, "dense"), osc, osc.y0(), 5.0);
  const auto klu = run(CvodeMethod::bdf, tolerances(1e-8, "klu"), osc, osc.y0(), 5.0);
  BOOST_TEST((klu.state() - dense.state()).lpNorm<Eigen::Infinity>() < 1e-12);
  BOOST_TEST(klu.stats().steps == dense.stats().steps);
  BOOST_TEST(klu.stats().jac_evals > 0);
}

BOOST_AUTO_TEST_CASE(default_linsol_is_klu_with_jacobian_else_dense) {
  const Heat heat;
  const WithoutJacobian heat_dq(heat);
  CvodeIntegrator integrator(CvodeMethod::bdf, {});
  BOOST_TEST((integrator.linsol() == ordo::LinearSolver::automatic));
  integrator.init(heat, 0.0, heat.y0());
  BOOST_TEST(ordo::to_string(integrator.linsol()) == "klu");
  integrator.init(heat_dq, 0.0, heat.y0());
  BOOST_TEST(ordo::to_string(integrator.linsol()) == "dense");
}

// advance_to() must stop exactly at each output time with the solver's own solution: CVODE runs
// with the stop time t_out, so f is never evaluated past t_out (an interpolated output would
// come from a step that went beyond it).
BOOST_AUTO_TEST_CASE(advance_to_lands_exactly_without_passing_t_out) {
  const Oscillator osc;
  const TimeRecorder recorder(osc);
  for (const CvodeMethod method : both_methods) {
    CvodeIntegrator integrator(method, tolerances(1e-6));
    recorder.t_max = -std::numeric_limits<Real>::infinity();
    integrator.init(recorder, 0.0, osc.y0());
    for (int i = 1; i <= 7; ++i) {
      const Real t_out = 0.3 * i;  // not representable exactly: equality must still hold
      integrator.advance_to(t_out);
      BOOST_TEST_CONTEXT(integrator.name() << " t_out " << t_out) {
        BOOST_TEST(integrator.time() == t_out);
        BOOST_TEST(recorder.t_max <= t_out);
        BOOST_TEST(max_error(osc, t_out, integrator.state()) < 1e-4);
      }
    }
  }
}

// step(t_stop): one internal step, never past t_stop; repeated with the same t_stop it goes on
// until t_stop, then step(time()) is a no-op; a new, later t_stop continues from there.
BOOST_AUTO_TEST_CASE(step_never_passes_t_stop_and_repeats_cleanly) {
  const Oscillator osc;
  CvodeIntegrator integrator(CvodeMethod::bdf, tolerances(1e-6));
  integrator.init(osc, 0.0, osc.y0());
  for (const Real t_stop : {0.5, 0.5, 1.25}) {
    Real t_previous = integrator.time();
    int steps = 0;
    while (integrator.time() < t_stop) {
      const Real t = integrator.step(t_stop);
      BOOST_TEST(t > t_previous);
      BOOST_TEST(t <= t_stop);
      BOOST_TEST(t == integrator.time());
      t_previous = t;
      ++steps;
    }
    BOOST_TEST(integrator.time() == t_stop);
    if (t_stop == 0.5 && steps == 0) BOOST_TEST_MESSAGE("second pass to 0.5: already there");
  }
  const auto steps_before = integrator.stats().steps;
  BOOST_TEST(integrator.step(1.25) == 1.25);  // at t_stop already: no step
  BOOST_TEST(integrator.stats().steps == steps_before);
  BOOST_CHECK_THROW(integrator.step(1.0), InputError);  // behind time()
}

BOOST_AUTO_TEST_CASE(throwing_rhs_becomes_solver_error_with_its_message) {
  const Throwing sys(0.5);
  for (const CvodeMethod method : both_methods) {
    CvodeIntegrator integrator(method, tolerances(1e-6, "dense"));
    integrator.init(sys, 0.0, sys.y0());
    try {
      integrator.advance_to(2.0);
      BOOST_FAIL("no exception");
    } catch (const SolverError& e) {
      const std::string what = e.what();
      BOOST_TEST_CONTEXT(what) {
        BOOST_TEST(what.find("deliberate failure in rhs") != std::string::npos);
        BOOST_TEST(what.find("rhs()") != std::string::npos);
      }
    }
    BOOST_TEST(integrator.time() <= 0.5 + 1e-12);
  }
}

BOOST_AUTO_TEST_CASE(throwing_jacobian_becomes_solver_error_with_its_message) {
  const Throwing sys(1e9, /*jacobian_throws=*/true);
  for (const std::string linsol : {"dense", "band", "klu"}) {
    CvodeIntegrator integrator(CvodeMethod::bdf, tolerances(1e-6, linsol));
    integrator.init(sys, 0.0, sys.y0());
    try {
      integrator.advance_to(1.0);
      BOOST_FAIL("no exception");
    } catch (const SolverError& e) {
      BOOST_TEST(std::string(e.what()).find("deliberate failure in jacobian") != std::string::npos,
                 linsol << ": " << e.what());
    }
  }
}

// rtol = atol = 0 gives zero error weights, which CVODE rejects on its first step.
BOOST_AUTO_TEST_CASE(sundials_failure_names_function_and_flag) {
  const Oscillator osc;
  IntegratorOptions options = tolerances(0.0);
  CvodeIntegrator integrator(CvodeMethod::bdf, options);
  integrator.init(osc, 0.0, osc.y0());
  try {
    integrator.advance_to(1.0);
    BOOST_FAIL("no exception");
  } catch (const SolverError& e) {
    const std::string what = e.what();
    BOOST_TEST_CONTEXT(what) {
      BOOST_TEST(what.find("cvode-bdf: CVode failed with CV_ILL_INPUT") == 0);
      BOOST_TEST(what.find("ewt") != std::string::npos);  // SUNDIALS' own message
    }
  }
  // an option SUNDIALS rejects at init(): a negative maximum step
  options = tolerances(1e-6);
  options.h_max = -1.0;
  CvodeIntegrator bad(CvodeMethod::bdf, options);
  try {
    bad.init(osc, 0.0, osc.y0());
    BOOST_FAIL("no exception");
  } catch (const SolverError& e) {
    BOOST_TEST(
        std::string(e.what()).find("CVodeSetMaxStep failed with CV_ILL_INPUT") != std::string::npos,
        e.what());
  }
  BOOST_CHECK_THROW(bad.step(1.0), SolverError);  // the half-built solver was dropped
}

BOOST_AUTO_TEST_CASE(step_budget_is_enforced) {
  const Oscillator osc;
  IntegratorOptions options = tolerances(1e-8);
  options.max_steps = 10;
  CvodeIntegrator integrator(CvodeMethod::bdf, options);
  integrator.init(osc, 0.0, osc.y0());
  try {
    integrator.advance_to(100.0);
    BOOST_FAIL("no exception");
  } catch (const SolverError& e) {
    BOOST_TEST(std::string(e.what()).find("step budget of 10 steps exhausted at t = ") !=
                   std::string::npos,
               e.what());
  }
  const auto stats = integrator.stats();
  BOOST_TEST(stats.steps + stats.failed_steps == 10);
}

BOOST_AUTO_TEST_CASE(bad_linsol_is_input_error) {
  BOOST_CHECK_THROW(CvodeIntegrator(CvodeMethod::bdf, tolerances(1e-6, "lapack")), InputError);
  IntegratorOptions with_table;
  with_table.table = "ARKODE_SDIRK_5_3_4";
  BOOST_CHECK_THROW(CvodeIntegrator(CvodeMethod::bdf, with_table), InputError);
  const Heat heat;
  const WithoutJacobian heat_dq(heat);
  CvodeIntegrator integrator(CvodeMethod::bdf, tolerances(1e-6, "klu"));
  try {
    integrator.init(heat_dq, 0.0, heat.y0());
    BOOST_FAIL("no exception");
  } catch (const InputError& e) {
    BOOST_TEST(std::string(e.what()) ==
               "linsol: klu needs an analytic Jacobian; system test-without-jacobian has none");
  }
  BOOST_CHECK_THROW(integrator.init(heat, 0.0, Vector::Zero(3)), InputError);  // wrong size
}

// A re-init rebuilds the solver: the same system and state give the same run bit for bit, and
// another system (of another size) works as if the integrator were new.
BOOST_AUTO_TEST_CASE(reinit_repeats_the_run_and_accepts_another_system) {
  const Heat heat;
  const Oscillator osc;
  CvodeIntegrator integrator(CvodeMethod::bdf, tolerances(1e-8));
  integrator.init(heat, 0.0, heat.y0());
  integrator.advance_to(0.1);
  const Vector first = integrator.state();
  const auto first_stats = integrator.stats();

  integrator.init(osc, 0.0, osc.y0());
  BOOST_TEST(integrator.time() == 0.0);
  BOOST_TEST(integrator.stats().steps == 0);
  BOOST_TEST(integrator.stats().wall_s == 0.0);
  integrator.advance_to(1.0);
  BOOST_TEST(max_error(osc, 1.0, integrator.state()) < 1e-6);

  integrator.init(heat, 0.0, heat.y0());
  integrator.advance_to(0.1);
  BOOST_TEST((integrator.state() - first).lpNorm<Eigen::Infinity>() == 0.0);
  const auto again = integrator.stats();
  BOOST_TEST(again.steps == first_stats.steps);
  BOOST_TEST(again.rhs_evals == first_stats.rhs_evals);
  BOOST_TEST(again.jac_evals == first_stats.jac_evals);
}

// Counter plausibility for BDF with KLU on the heat problem: every step costs at least one f
// evaluation and one Newton iteration, a Jacobian is evaluated and factorised at least once, and
// there are no more Jacobian evaluations than setups (CVODE reuses Jacobians across setups).
BOOST_AUTO_TEST_CASE(stats_are_plausible) {
  const Heat heat;
  const auto integrator = run(CvodeMethod::bdf, tolerances(1e-6, "klu"), heat, heat.y0(), 0.1);
  const auto s = integrator.stats();
  BOOST_TEST(s.steps > 0);
  BOOST_TEST(s.rhs_evals >= s.steps);
  BOOST_TEST(s.lin_solves >= s.steps);
  BOOST_TEST(s.jac_evals > 0);
  BOOST_TEST(s.lin_setups >= s.jac_evals);
  BOOST_TEST(s.failed_steps >= 0);
  BOOST_TEST(s.wall_s > 0.0);
  BOOST_TEST_MESSAGE("cvode-bdf klu heat: " << s.brief_report());
}

BOOST_AUTO_TEST_SUITE_END()
