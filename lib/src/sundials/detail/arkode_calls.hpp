// SPDX-License-Identifier: BSD-3-Clause
// Every ERKStep* and ARKStep* function of the ARKODE adapter, in one table of calls per time
// stepper (ArkodeCalls: erkstep_calls, arkstep_calls). arkode_integrator.cpp and SolverCore name
// no stepper-specific function: they write each call sequence once against ArkodeCalls, and the
// method picks the table. With compat.hpp this is the version seam. SUNDIALS 7 names the calls
// ARKode* (ARKodeSetMinStep(mem, ...) for either stepper; ARKStep's stage-solve and linear-solver
// calls too), keeping ERKStepCreate, ARKStepCreate and *SetTableNum: a port changes the tables
// below and the flag names, and here too the two calls that change shape in 7.x
// (*SetAdaptivityMethod becomes a SUNAdaptController, *SetErrHandlerFn SUNContext_PushErrHandler).
#pragma once

#include <string>

#include <arkode/arkode.h>
#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_butcher_dirk.h>
#include <arkode/arkode_butcher_erk.h>
#include <arkode/arkode_erkstep.h>
#include <arkode/arkode_ls.h>

#include "sundials/detail/compat.hpp"
#include "sundials/detail/settings_table.hpp"
#include "sundials/detail/solver_core.hpp"

namespace ordo::sundials_detail {

static_assert(std::is_same_v<LsJacFn, ARKLsJacFn> &&
              std::is_same_v<LsPrecSetupFn, ARKLsPrecSetupFn> &&
              std::is_same_v<LsPrecSolveFn, ARKLsPrecSolveFn>);

/// ARKODE's flag names (ARKStep's functions name ERKStep's flags too: the codes are shared).
inline std::string arkode_flag_name(long flag) {
  return take_flag_name(ARKStepGetReturnFlagName(flag));
}
inline std::string arkode_ls_flag_name(long flag) {
  return take_flag_name(ARKStepGetLinReturnFlagName(flag));
}

// ERKStep's calls with ARKStep's signatures, so that one sequence serves both.
/// ERKStepCreate(f = fe, ...): ERKStep has no implicit part (fi is null).
inline void* erkstep_create(ARKRhsFn fe, ARKRhsFn /*fi*/, sunrealtype t0, N_Vector y0,
                            SUNContext ctx) {
  return ERKStepCreate(fe, t0, y0, ctx);
}
/// ERKStepSetTableNum(etable): ERKStep has no implicit table.
inline int erkstep_set_table_num(void* mem, ARKODE_DIRKTableID /*itable*/,
                                 ARKODE_ERKTableID etable) {
  return ERKStepSetTableNum(mem, etable);
}
/// ERKStepGetNumRhsEvals as f_E evaluations; no f_I.
inline int erkstep_get_num_rhs_evals(void* mem, long* nfe, long* nfi) {
  *nfi = 0;
  return ERKStepGetNumRhsEvals(mem, nfe);
}

/// *SetAdaptivityMethod with the controller's three parameters as values (not an array).
template <int (*set_adaptivity_method)(void*, int, int, int, sunrealtype*)>
int adaptivity_method(void* mem, int imethod, int idefault, int pq, sunrealtype k1, sunrealtype k2,
                      sunrealtype k3) {
  sunrealtype k[3] = {k1, k2, k3};
  return set_adaptivity_method(mem, imethod, idefault, pq, k);
}

using RealSetter = int(void*, sunrealtype);
using IntSetter = int(void*, int);

/// @brief The calls of one ARKODE time stepper: those both steppers have, then those only
/// ARKStep has (null in erkstep_calls).
struct ArkodeCalls {
  SolverCalls solver;  ///< what SolverCore drives
  Call<void*(ARKRhsFn fe, ARKRhsFn fi, sunrealtype t0, N_Vector y0, SUNContext)> create;
  Call<int(void*, ARKODE_DIRKTableID, ARKODE_ERKTableID)> set_table_num;
  Call<int(void*, long*, long*)> get_num_rhs_evals;  ///< of f_E and f_I
  Call<int(void*, sunrealtype, N_Vector)> reset;
  Call<int(void*, sunrealtype, sunrealtype)> sstolerances;
  Call<int(void*, sunrealtype, N_Vector)> svtolerances;  ///< per-component atol
  Call<RealSetter> set_init_step, set_max_step, set_min_step;
  Call<int(void*, long)> set_max_num_steps;
  Call<IntSetter> set_max_hnil_warns, set_max_err_test_fails, set_interpolant_type,
      set_interpolant_degree;
  Call<int(void*, int, int, int, sunrealtype, sunrealtype, sunrealtype)> set_adaptivity_method;
  Call<RealSetter> set_safety_factor, set_error_bias, set_max_growth, set_min_reduction;
  Call<int(void*, sunrealtype, sunrealtype)> set_fixed_step_bounds;
  Call<RealSetter> set_max_first_growth, set_max_efail_growth;
  Call<IntSetter> set_small_num_efails;
  Call<RealSetter> set_cfl_fraction;
  // ARKStep only:
  Call<RealSetter> set_max_cfail_growth;
  Call<int(void*)> set_nonlinear;
  Call<IntSetter> set_predictor_method, set_max_nonlin_iters;
  Call<RealSetter> set_nonlin_conv_coef, set_nonlin_crdown, set_nonlin_rdiv, set_delta_gamma_max;
  Call<IntSetter> set_lsetup_frequency, set_max_conv_fails;
  Call<int(void*, sunbooleantype)> set_deduce_implicit_rhs;
  Call<int(void*, long)> set_jac_eval_frequency;  ///< linear-solver interface
  Call<RealSetter> set_eps_lin;                   ///< linear-solver interface
};

/// Sets the call `member` of c to the stepper's function Name: {ERKStepSetMinStep,
/// "ERKStepSetMinStep"} (in 7.x, {ARKodeSetMinStep, "ARKodeSetMinStep"} for either stepper).
#define ORDO_ARKODE_CALL(c, member, stepper, Name) c.member = {stepper##Name, #stepper #Name}

/// @brief The calls both steppers have, ERKStep's or ARKStep's (stepper).
/// The three that differ in shape (create, set_table_num, get_num_rhs_evals) are set apart.
#define ORDO_ARKODE_SHARED_CALLS(c, stepper)                                             \
  c.solver.free = stepper##Free;                                                         \
  c.solver.flag_name = arkode_flag_name;                                                 \
  c.solver.ls_flag_name = arkode_ls_flag_name;                                           \
  c.solver.one_step = ARK_ONE_STEP;                                                      \
  ORDO_ARKODE_CALL(c, solver.set_error_handler, stepper, SetErrHandlerFn);               \
  ORDO_ARKODE_CALL(c, solver.set_user_data, stepper, SetUserData);                       \
  ORDO_ARKODE_CALL(c, solver.set_stop_time, stepper, SetStopTime);                       \
  ORDO_ARKODE_CALL(c, solver.evolve, stepper, Evolve);                                   \
  ORDO_ARKODE_CALL(c, solver.get_num_steps, stepper, GetNumSteps);                       \
  ORDO_ARKODE_CALL(c, solver.get_num_err_test_fails, stepper, GetNumErrTestFails);       \
  ORDO_ARKODE_CALL(c, reset, stepper, Reset);                                            \
  ORDO_ARKODE_CALL(c, solver.reinit, stepper, Reset);                                    \
  ORDO_ARKODE_CALL(c, solver.get_dky, stepper, GetDky);                                  \
  ORDO_ARKODE_CALL(c, solver.root_init, stepper, RootInit);                              \
  ORDO_ARKODE_CALL(c, solver.set_root_direction, stepper, SetRootDirection);             \
  ORDO_ARKODE_CALL(c, solver.set_no_inactive_root_warn, stepper, SetNoInactiveRootWarn); \
  ORDO_ARKODE_CALL(c, solver.get_root_info, stepper, GetRootInfo);                       \
  ORDO_ARKODE_CALL(c, sstolerances, stepper, SStolerances);                              \
  ORDO_ARKODE_CALL(c, svtolerances, stepper, SVtolerances);                              \
  ORDO_ARKODE_CALL(c, set_init_step, stepper, SetInitStep);                              \
  ORDO_ARKODE_CALL(c, set_max_step, stepper, SetMaxStep);                                \
  ORDO_ARKODE_CALL(c, set_min_step, stepper, SetMinStep);                                \
  ORDO_ARKODE_CALL(c, set_max_num_steps, stepper, SetMaxNumSteps);                       \
  ORDO_ARKODE_CALL(c, set_max_hnil_warns, stepper, SetMaxHnilWarns);                     \
  ORDO_ARKODE_CALL(c, set_max_err_test_fails, stepper, SetMaxErrTestFails);              \
  ORDO_ARKODE_CALL(c, set_interpolant_type, stepper, SetInterpolantType);                \
  ORDO_ARKODE_CALL(c, set_interpolant_degree, stepper, SetInterpolantDegree);            \
  c.set_adaptivity_method = {adaptivity_method<stepper##SetAdaptivityMethod>,            \
                             #stepper "SetAdaptivityMethod"};                            \
  ORDO_ARKODE_CALL(c, set_safety_factor, stepper, SetSafetyFactor);                      \
  ORDO_ARKODE_CALL(c, set_error_bias, stepper, SetErrorBias);                            \
  ORDO_ARKODE_CALL(c, set_max_growth, stepper, SetMaxGrowth);                            \
  ORDO_ARKODE_CALL(c, set_min_reduction, stepper, SetMinReduction);                      \
  ORDO_ARKODE_CALL(c, set_fixed_step_bounds, stepper, SetFixedStepBounds);               \
  ORDO_ARKODE_CALL(c, set_max_first_growth, stepper, SetMaxFirstGrowth);                 \
  ORDO_ARKODE_CALL(c, set_max_efail_growth, stepper, SetMaxEFailGrowth);                 \
  ORDO_ARKODE_CALL(c, set_small_num_efails, stepper, SetSmallNumEFails);                 \
  ORDO_ARKODE_CALL(c, set_cfl_fraction, stepper, SetCFLFraction)

/// ERKStep's calls (arkode-erk): the shared ones; no stage solves, no linear solver.
constexpr ArkodeCalls make_erkstep_calls() {
  ArkodeCalls c{};
  ORDO_ARKODE_SHARED_CALLS(c, ERKStep);
  c.create = {erkstep_create, "ERKStepCreate"};
  c.set_table_num = {erkstep_set_table_num, "ERKStepSetTableNum"};
  c.get_num_rhs_evals = {erkstep_get_num_rhs_evals, "ERKStepGetNumRhsEvals"};
  return c;
}

/// ARKStep's calls (arkode-dirk, arkode-imex): the shared ones, the stage solves' and the
/// linear solver's.
constexpr ArkodeCalls make_arkstep_calls() {
  ArkodeCalls c{};
  ORDO_ARKODE_SHARED_CALLS(c, ARKStep);
  ORDO_ARKODE_CALL(c, create, ARKStep, Create);
  ORDO_ARKODE_CALL(c, set_table_num, ARKStep, SetTableNum);
  ORDO_ARKODE_CALL(c, get_num_rhs_evals, ARKStep, GetNumRhsEvals);
  ORDO_ARKODE_CALL(c, solver.get_num_step_solve_fails, ARKStep, GetNumStepSolveFails);
  ORDO_ARKODE_CALL(c, solver.set_linear_solver, ARKStep, SetLinearSolver);
  ORDO_ARKODE_CALL(c, solver.set_jac_fn, ARKStep, SetJacFn);
  ORDO_ARKODE_CALL(c, solver.set_preconditioner, ARKStep, SetPreconditioner);
  ORDO_ARKODE_CALL(c, solver.set_ls_norm_factor, ARKStep, SetLSNormFactor);
  ORDO_ARKODE_CALL(c, solver.set_linear_solution_scaling, ARKStep, SetLinearSolutionScaling);
  ORDO_ARKODE_CALL(c, solver.get_num_lin_rhs_evals, ARKStep, GetNumLinRhsEvals);
  ORDO_ARKODE_CALL(c, solver.get_num_jac_evals, ARKStep, GetNumJacEvals);
  ORDO_ARKODE_CALL(c, solver.get_num_lin_solv_setups, ARKStep, GetNumLinSolvSetups);
  ORDO_ARKODE_CALL(c, solver.get_num_nonlin_solv_iters, ARKStep, GetNumNonlinSolvIters);
  ORDO_ARKODE_CALL(c, solver.get_num_lin_iters, ARKStep, GetNumLinIters);
  ORDO_ARKODE_CALL(c, set_max_cfail_growth, ARKStep, SetMaxCFailGrowth);
  ORDO_ARKODE_CALL(c, set_nonlinear, ARKStep, SetNonlinear);
  ORDO_ARKODE_CALL(c, set_predictor_method, ARKStep, SetPredictorMethod);
  ORDO_ARKODE_CALL(c, set_max_nonlin_iters, ARKStep, SetMaxNonlinIters);
  ORDO_ARKODE_CALL(c, set_nonlin_conv_coef, ARKStep, SetNonlinConvCoef);
  ORDO_ARKODE_CALL(c, set_nonlin_crdown, ARKStep, SetNonlinCRDown);
  ORDO_ARKODE_CALL(c, set_nonlin_rdiv, ARKStep, SetNonlinRDiv);
  ORDO_ARKODE_CALL(c, set_delta_gamma_max, ARKStep, SetDeltaGammaMax);
  ORDO_ARKODE_CALL(c, set_lsetup_frequency, ARKStep, SetLSetupFrequency);
  ORDO_ARKODE_CALL(c, set_max_conv_fails, ARKStep, SetMaxConvFails);
  ORDO_ARKODE_CALL(c, set_deduce_implicit_rhs, ARKStep, SetDeduceImplicitRhs);
  ORDO_ARKODE_CALL(c, set_jac_eval_frequency, ARKStep, SetJacEvalFrequency);
  ORDO_ARKODE_CALL(c, set_eps_lin, ARKStep, SetEpsLin);
  return c;
}

#undef ORDO_ARKODE_SHARED_CALLS
#undef ORDO_ARKODE_CALL

inline constexpr ArkodeCalls erkstep_calls = make_erkstep_calls();
inline constexpr ArkodeCalls arkstep_calls = make_arkstep_calls();

}  // namespace ordo::sundials_detail
