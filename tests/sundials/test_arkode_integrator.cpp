// SPDX-License-Identifier: BSD-3-Clause
// ArkodeIntegrator: tolerance-proportional accuracy of ERK, DIRK and IMEX on problems with exact
// solutions, table selection by name, agreement of the linear solvers, exact landing on output
// times, the error paths, re-initialisation and the counters (no Jacobian work for ERK).
#define BOOST_TEST_MODULE arkode_integrator
#include "ordo/sundials/arkode_integrator.hpp"

#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <functional>
#include <limits>
#include <string>

#include "ordo/core/errors.hpp"
#include "ordo/linear/newton_system.hpp"
#include "sundials_test_systems.hpp"

namespace {

using namespace ordo;
using namespace ordo::sundials_test;

IntegratorOptions tolerances(Real rtol, std::string linsol = "", std::string table = "") {
  IntegratorOptions options;
  options.rtol = rtol;
  options.atol = rtol;  // the solutions are O(1): the error is measured absolutely
  options.linsol = ordo::sundials_test::linsol_of(std::move(linsol));
  options.table = std::move(table);
  return options;
}

ArkodeIntegrator run(ArkodeMethod method, const IntegratorOptions& options, const OdeSystem& sys,
                     const Vector& y0, Real t_end) {
  ArkodeIntegrator integrator(method, options);
  integrator.init(sys, 0.0, y0);
  integrator.advance_to(t_end);
  return integrator;
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string what_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

}  // namespace

BOOST_AUTO_TEST_SUITE(arkode_integrator)

BOOST_AUTO_TEST_CASE(names_and_default_tables) {
  const ArkodeIntegrator erk(ArkodeMethod::erk, {});
  const ArkodeIntegrator dirk(ArkodeMethod::dirk, {});
  const ArkodeIntegrator imex(ArkodeMethod::imex, {});
  BOOST_TEST(erk.name() == "arkode-erk");
  BOOST_TEST(dirk.name() == "arkode-dirk");
  BOOST_TEST(imex.name() == "arkode-imex");
  BOOST_TEST(erk.table() == "ARKODE_ZONNEVELD_5_3_4");
  BOOST_TEST(dirk.table() == "ARKODE_SDIRK_5_3_4");
  BOOST_TEST(imex.table() == "ARKODE_ARK436L2SA_ERK_6_3_4 + ARKODE_ARK436L2SA_DIRK_6_3_4");
}

BOOST_AUTO_TEST_CASE(table_names_list_the_usable_tables) {
  const auto erk = arkode_erk_table_names();
  const auto dirk = arkode_dirk_table_names();
  BOOST_TEST(erk.size() == 14u);  // SUNDIALS 6.4's 15 ERK tables but Knoth-Wolke (no embedding)
  BOOST_TEST(dirk.size() == 23u);
  BOOST_TEST(contains(erk, "ARKODE_ZONNEVELD_5_3_4"));
  BOOST_TEST(contains(erk, "ARKODE_DORMAND_PRINCE_7_4_5"));
  BOOST_TEST(!contains(erk, "ARKODE_KNOTH_WOLKE_3_3"));
  BOOST_TEST(contains(dirk, "ARKODE_SDIRK_5_3_4"));
  BOOST_TEST(contains(dirk, "ARKODE_ARK436L2SA_DIRK_6_3_4"));
}

// Every listed table must run as an adaptive method. ERK tables on the oscillator over [0, 10]
// at rtol 1e-8: measured errors 0.02-160 rtol (the ARK*_ERK tables' embeddings, tuned for IMEX
// use, are the least accurate); 1000 rtol rejects the results SUNDIALS 6.4 gives without ordo's
// FSAL workaround (up to 7e4 rtol for Sayfy-Aburub, 5e3 for ARK324). For the DIRK tables the
// bound is a sanity check only: ARKODE's lagged Newton makes some tables erratic (up to ~500
// rtol, measured); accuracy proper is tested with the defaults below.
BOOST_AUTO_TEST_CASE(every_listed_table_integrates) {
  const Oscillator osc;
  for (const auto& table : arkode_erk_table_names()) {
    const auto integrator =
        run(ArkodeMethod::erk, tolerances(1e-8, "", table), osc, osc.y0(), 10.0);
    BOOST_TEST(integrator.table() == table);
    BOOST_TEST(max_error(osc, 10.0, integrator.state()) < 1000 * 1e-8, table);
  }
  const Heat heat(10);
  for (const auto& table : arkode_dirk_table_names()) {
    const auto integrator =
        run(ArkodeMethod::dirk, tolerances(1e-6, "", table), heat, heat.y0(), 0.1);
    BOOST_TEST(integrator.table() == table);
    BOOST_TEST(max_error(heat, 0.1, integrator.state()) < 1e-2, table);
  }
}

// The table really is the one named: at the same tolerance the 2nd-order Heun-Euler pair needs
// far more steps than the 5th-order Dormand-Prince pair (steps ~ tol^(-1/p): at rtol 1e-6 about
// 100x more; measured 12231 vs 108 on [0, 10]).
BOOST_AUTO_TEST_CASE(table_option_selects_the_method) {
  const Oscillator osc;
  const auto heun =
      run(ArkodeMethod::erk, tolerances(1e-6, "", "ARKODE_HEUN_EULER_2_1_2"), osc, osc.y0(), 2.0);
  const auto dopri = run(ArkodeMethod::erk, tolerances(1e-6, "", "ARKODE_DORMAND_PRINCE_7_4_5"),
                         osc, osc.y0(), 2.0);
  BOOST_TEST(heun.stats().steps > 10 * dopri.stats().steps);
}

// SUNDIALS 6.4's ERKStep reuses the last stage as the next first stage whenever c_s = 1
// (llnl/sundials#311); Verner 8(5)6 has c_8 = 1 but is not FSAL, so without ordo's workaround it
// loses accuracy (measured 2300 rtol at rtol 1e-8) and spends 7 instead of 8 evaluations per
// step. With it: 0.02 rtol (bound 10 rtol) and exactly 8 per attempted step, plus the start
// (f(t0) and the initial step estimate: 6 evaluations here, bound 10).
BOOST_AUTO_TEST_CASE(erk_tables_with_last_node_one_are_computed_correctly) {
  const Oscillator osc;
  const auto integrator =
      run(ArkodeMethod::erk, tolerances(1e-8, "", "ARKODE_VERNER_8_5_6"), osc, osc.y0(), 10.0);
  BOOST_TEST(max_error(osc, 10.0, integrator.state()) < 10 * 1e-8);
  const auto s = integrator.stats();
  const auto attempts = s.steps + s.failed_steps;
  BOOST_TEST(s.rhs_evals >= 8 * attempts);
  BOOST_TEST(s.rhs_evals <= 8 * attempts + 10, "rhs " << s.rhs_evals << ", attempts " << attempts);
}

BOOST_AUTO_TEST_CASE(bad_tables_and_options_are_input_errors) {
  const std::string unknown =
      what_of([] { ArkodeIntegrator(ArkodeMethod::erk, tolerances(1e-6, "", "RK4")); });
  BOOST_TEST(unknown.find("table: unknown explicit table 'RK4' for arkode-erk (valid: ") == 0u,
             unknown);
  BOOST_TEST(unknown.find("ARKODE_DORMAND_PRINCE_7_4_5") != std::string::npos);
  BOOST_CHECK_THROW(ArkodeIntegrator(ArkodeMethod::erk, tolerances(1e-6, "", "RK4")), InputError);
  BOOST_CHECK_THROW(
      ArkodeIntegrator(ArkodeMethod::erk, tolerances(1e-6, "", "ARKODE_KNOTH_WOLKE_3_3")),
      InputError);
  // an explicit table is not a DIRK table, and the reverse
  BOOST_CHECK_THROW(
      ArkodeIntegrator(ArkodeMethod::dirk, tolerances(1e-6, "", "ARKODE_ZONNEVELD_5_3_4")),
      InputError);
  BOOST_CHECK_THROW(ArkodeIntegrator(ArkodeMethod::erk, tolerances(1e-6, "", "ARKODE_SDIRK_5_3_4")),
                    InputError);
  BOOST_CHECK_THROW(
      ArkodeIntegrator(ArkodeMethod::imex, tolerances(1e-6, "", "ARKODE_SDIRK_5_3_4")), InputError);
  BOOST_CHECK_THROW(ArkodeIntegrator(ArkodeMethod::erk, tolerances(1e-6, "dense")), InputError);
  BOOST_CHECK_THROW(ArkodeIntegrator(ArkodeMethod::dirk, tolerances(1e-6, "superlu")), InputError);

  const Heat heat;
  const WithoutJacobian no_split(heat);
  ArkodeIntegrator imex(ArkodeMethod::imex, {});
  BOOST_TEST(what_of([&] { imex.init(no_split, 0.0, heat.y0()); }) ==
             "arkode-imex needs a system with an explicit/implicit split; system "
             "test-without-jacobian has none");
  ArkodeIntegrator dirk_klu(ArkodeMethod::dirk, tolerances(1e-6, "klu"));
  BOOST_TEST(what_of([&] { dirk_klu.init(no_split, 0.0, heat.y0()); }) ==
             "linsol: klu needs an analytic Jacobian; system test-without-jacobian has none");
}

// Accuracy with the default tables (all of order 4, local error control per step): on the
// dissipative heat problem the global error stays within a small multiple of rtol (measured:
// ERK 0.02-0.1, DIRK 0.01, IMEX 0.4 rtol); on the undamped oscillator ERK's error accumulates
// over 3.2 periods (measured 2.7-3.8 rtol). C = 10 (heat) and 20 (oscillator) leave margins of
// 5 or more. A 100-fold smaller rtol must give an at least 10-fold smaller error (order-4
// methods under local error control: ~ tol^(4/5), i.e. about 40; measured 50-150).
BOOST_AUTO_TEST_CASE(error_is_proportional_to_rtol) {
  const Heat heat;
  const Oscillator osc;
  struct Case {
    ArkodeMethod method;
    const OdeSystem* sys;
    const ExactSolution* exact;
    Vector y0;
    Real t_end, c;
  };
  const Case cases[] = {
      {ArkodeMethod::erk, &osc, &osc, osc.y0(), 10.0, 20.0},
      {ArkodeMethod::erk, &heat, &heat, heat.y0(), 0.1, 10.0},
      {ArkodeMethod::dirk, &heat, &heat, heat.y0(), 0.1, 10.0},
      {ArkodeMethod::imex, &heat, &heat, heat.y0(), 0.1, 10.0},
  };
  for (const auto& c : cases) {
    Real previous_error = 0;
    for (const Real rtol : {1e-6, 1e-8}) {
      const auto integrator = run(c.method, tolerances(rtol), *c.sys, c.y0, c.t_end);
      const Real error = max_error(*c.exact, c.t_end, integrator.state());
      BOOST_TEST_CONTEXT(integrator.name()
                         << " on " << c.sys->name() << " rtol " << rtol << " error " << error) {
        BOOST_TEST(integrator.time() == c.t_end);
        BOOST_TEST(error < c.c * rtol);
        if (previous_error > 0) BOOST_TEST(error < previous_error / 10);
      }
      previous_error = error;
    }
  }
}

// As for CVODE: the linear solver only changes how Newton's linear systems are solved. The end
// states are each within 10 rtol of the exact one (above), so they agree within 100 rtol.
BOOST_AUTO_TEST_CASE(linear_solvers_agree_on_stiff_heat_equation) {
  const Heat heat;
  const WithoutJacobian heat_dq(heat);
  const Real t_end = 0.1;
  const Real rtol = 1e-8;
  for (const ArkodeMethod method : {ArkodeMethod::dirk, ArkodeMethod::imex}) {
    const auto reference = run(method, tolerances(rtol, "dense"), heat, heat.y0(), t_end);
    for (const auto& linsol : sundials_linsol_names()) {
      // the reduced solvers need y = [x; v] (tests/sundials/test_reduced_linear_solvers.cpp)
      if (is_reduced_linsol(linsol)) continue;
      for (const bool analytic : {true, false}) {
        // klu needs the analytic Jacobian; IMEX needs the split that the wrapper hides
        if (!analytic && (linsol == "klu" || method == ArkodeMethod::imex)) continue;
        const OdeSystem& sys = analytic ? static_cast<const OdeSystem&>(heat) : heat_dq;
        const auto integrator = run(method, tolerances(rtol, linsol), sys, heat.y0(), t_end);
        BOOST_TEST_CONTEXT(integrator.name() << " " << linsol << (analytic ? "" : " (DQ)")) {
          BOOST_TEST(ordo::to_string(integrator.linsol()) == linsol);
          BOOST_TEST((integrator.state() - reference.state()).lpNorm<Eigen::Infinity>() <
                     100 * rtol);
          BOOST_TEST(max_error(heat, t_end, integrator.state()) < 10 * rtol);
          if (linsol != "gmres") BOOST_TEST(integrator.stats().jac_evals > 0);
        }
      }
    }
  }
}

// ERK builds no matrix and never asks for a Jacobian: a system whose jacobian() throws runs fine.
BOOST_AUTO_TEST_CASE(erk_does_no_jacobian_or_linear_algebra_work) {
  const Throwing sys(1e9, /*jacobian_throws=*/true);
  const auto integrator = run(ArkodeMethod::erk, tolerances(1e-6), sys, sys.y0(), 2.0);
  const auto s = integrator.stats();
  BOOST_TEST((integrator.linsol() == ordo::LinearSolver::automatic));
  BOOST_TEST(s.steps > 0);
  BOOST_TEST(s.jac_evals == 0);
  BOOST_TEST(s.lin_setups == 0);
  BOOST_TEST(s.lin_solves == 0);
  // Zonneveld 5(3)4 is not FSAL: 5 evaluations of f per attempted step, plus the start
  BOOST_TEST(s.rhs_evals >= 5 * (s.steps + s.failed_steps));
}

// Counter plausibility for DIRK with KLU: SDIRK 5(3)4 has 5 implicit stages, each needing at
// least one Newton iteration (a linear solve) per attempted step.
BOOST_AUTO_TEST_CASE(dirk_stats_are_plausible) {
  const Heat heat;
  const auto integrator = run(ArkodeMethod::dirk, tolerances(1e-6, "klu"), heat, heat.y0(), 0.1);
  const auto s = integrator.stats();
  BOOST_TEST(s.steps > 0);
  BOOST_TEST(s.jac_evals > 0);
  BOOST_TEST(s.lin_setups >= s.jac_evals);
  BOOST_TEST(s.lin_solves >= 5 * s.steps);
  BOOST_TEST(s.rhs_evals >= s.lin_solves);  // each Newton iteration evaluates f_I
  BOOST_TEST(s.wall_s > 0.0);
  BOOST_TEST_MESSAGE("arkode-dirk klu heat: " << s.brief_report());
}

// advance_to() stops exactly at each output time with ARKODE's own solution: the stop time is
// t_out, so f is never evaluated past it (an interpolated output would come from a step beyond).
BOOST_AUTO_TEST_CASE(advance_to_lands_exactly_without_passing_t_out) {
  const Oscillator osc;
  const TimeRecorder recorder(osc);
  for (const ArkodeMethod method : {ArkodeMethod::erk, ArkodeMethod::dirk}) {
    ArkodeIntegrator integrator(method, tolerances(1e-6));
    recorder.t_max = -std::numeric_limits<Real>::infinity();
    integrator.init(recorder, 0.0, osc.y0());
    for (int i = 1; i <= 7; ++i) {
      const Real t_out = 0.3 * i;
      integrator.advance_to(t_out);
      BOOST_TEST_CONTEXT(integrator.name() << " t_out " << t_out) {
        BOOST_TEST(integrator.time() == t_out);
        BOOST_TEST(recorder.t_max <= t_out);
        // sanity only: on this undamped problem ARKODE's DIRK with its default lagged Newton
        // setups reaches ~300 rtol (measured), ERK ~4 rtol
        BOOST_TEST(max_error(osc, t_out, integrator.state()) < 1e-3);
      }
    }
    const auto steps = integrator.stats().steps;
    BOOST_TEST(integrator.step(integrator.time()) == integrator.time());  // no-op
    BOOST_TEST(integrator.stats().steps == steps);
    BOOST_CHECK_THROW(integrator.step(1.0), InputError);  // behind time()
  }
}

BOOST_AUTO_TEST_CASE(throwing_callbacks_become_solver_errors_with_their_message) {
  const Throwing rhs_throws(0.5);
  const Throwing jacobian_throws(1e9, /*jacobian_throws=*/true);
  for (const ArkodeMethod method : {ArkodeMethod::erk, ArkodeMethod::dirk, ArkodeMethod::imex}) {
    ArkodeIntegrator integrator(method, tolerances(1e-6));
    integrator.init(rhs_throws, 0.0, rhs_throws.y0());
    BOOST_CHECK_THROW(integrator.advance_to(2.0), SolverError);
    integrator.init(rhs_throws, 0.0, rhs_throws.y0());
    const std::string what = what_of([&] { integrator.advance_to(2.0); });
    BOOST_TEST(what.find("deliberate failure in rhs") != std::string::npos, what);
    if (method == ArkodeMethod::erk) continue;
    integrator.init(jacobian_throws, 0.0, jacobian_throws.y0());
    const std::string jac_what = what_of([&] { integrator.advance_to(2.0); });
    BOOST_TEST(jac_what.find("deliberate failure in jacobian") != std::string::npos, jac_what);
  }
}

// rtol = atol = 0 gives zero error weights, which ARKODE rejects on its first step; a step
// budget of 10 cannot cover 16 periods.
BOOST_AUTO_TEST_CASE(sundials_failures_and_budget_are_solver_errors) {
  const Oscillator osc;
  for (const ArkodeMethod method : {ArkodeMethod::erk, ArkodeMethod::dirk}) {
    ArkodeIntegrator zero_tol(method, tolerances(0.0));
    zero_tol.init(osc, 0.0, osc.y0());
    BOOST_CHECK_THROW(zero_tol.advance_to(1.0), SolverError);
    zero_tol.init(osc, 0.0, osc.y0());
    const std::string what = what_of([&] { zero_tol.advance_to(1.0); });
    const std::string evolve = method == ArkodeMethod::erk ? "ERKStepEvolve" : "ARKStepEvolve";
    BOOST_TEST(what.find(std::string(zero_tol.name()) + ": " + evolve +
                         " failed with ARK_ILL_INPUT: ") == 0u,
               what);
    BOOST_TEST(what.find("ewt") != std::string::npos, what);  // SUNDIALS' own message

    IntegratorOptions options = tolerances(1e-8);
    options.max_steps = 10;
    ArkodeIntegrator budget(method, options);
    budget.init(osc, 0.0, osc.y0());
    const std::string budget_what = what_of([&] { budget.advance_to(50.0); });
    BOOST_TEST(budget_what.find("step budget of 10 steps exhausted at t = ") != std::string::npos,
               budget_what);
    BOOST_TEST(budget.stats().steps + budget.stats().failed_steps == 10);
  }
}

// A re-init rebuilds the solver: the same system and state repeat the run bit for bit, and
// another system (of another size) works as if the integrator were new.
BOOST_AUTO_TEST_CASE(reinit_repeats_the_run_and_accepts_another_system) {
  const Heat heat;
  const Oscillator osc;
  for (const ArkodeMethod method : {ArkodeMethod::erk, ArkodeMethod::dirk, ArkodeMethod::imex}) {
    ArkodeIntegrator integrator(method, tolerances(1e-8));
    integrator.init(heat, 0.0, heat.y0());
    integrator.advance_to(0.1);
    const Vector first = integrator.state();
    const auto first_stats = integrator.stats();
    if (method != ArkodeMethod::imex) {  // the oscillator has no split
      integrator.init(osc, 0.0, osc.y0());
      BOOST_TEST(integrator.stats().steps == 0);
      BOOST_TEST(integrator.stats().wall_s == 0.0);
      integrator.advance_to(1.0);
      BOOST_TEST(max_error(osc, 1.0, integrator.state()) < 1e-6);
    }
    integrator.init(heat, 0.0, heat.y0());
    integrator.advance_to(0.1);
    BOOST_TEST((integrator.state() - first).lpNorm<Eigen::Infinity>() == 0.0);
    BOOST_TEST(integrator.stats().steps == first_stats.steps);
    BOOST_TEST(integrator.stats().rhs_evals == first_stats.rhs_evals);
  }
}

BOOST_AUTO_TEST_SUITE_END()
