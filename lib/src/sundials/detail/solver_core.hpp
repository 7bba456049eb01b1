// SPDX-License-Identifier: BSD-3-Clause
// What the CVODE and ARKODE adapters share: the SUNDIALS context, the state and its N_Vector, the
// bridge to the system, the solver memory, and the code that drives a solver through its table
// of calls (SolverCalls: CVODE's in cvode_integrator.cpp, ERKStep's and ARKStep's in
// arkode_calls.hpp): checks, (re)initialisation, the linear solver, one step, stats, settings.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>
#include <sundials/sundials_types.h>
#include <sundials/sundials_context.hpp>

#include "ordo/core/ode_system.hpp"
#include "ordo/core/stats.hpp"
#include "ordo/integrate/options.hpp"
#include "sundials/detail/check.hpp"
#include "sundials/detail/compat.hpp"
#include "sundials/detail/linear_system.hpp"
#include "sundials/detail/nvector_eigen.hpp"
#include "sundials/detail/settings_table.hpp"
#include "sundials/detail/system_bridge.hpp"

namespace ordo::sundials_detail {

/// A counter's getter: CVodeGetNumSteps(mem, &n) and the like.
using CounterFn = int(void*, long*);
/// The linear-solver callbacks: CVLsJacFn / ARKLsJacFn, CVLsPrecSetupFn / ARKLsPrecSetupFn,
/// CVLsPrecSolveFn / ARKLsPrecSolveFn (each pair is one type in SUNDIALS 6).
using LsJacFn = int (*)(sunrealtype, N_Vector, N_Vector, SUNMatrix, void*, N_Vector, N_Vector,
                        N_Vector);
using LsPrecSetupFn = int (*)(sunrealtype, N_Vector, N_Vector, sunbooleantype, sunbooleantype*,
                              sunrealtype, void*);
using LsPrecSolveFn = int (*)(sunrealtype, N_Vector, N_Vector, N_Vector, N_Vector, sunrealtype,
                              sunrealtype, int, void*);
/// CVRootFn / ARKRootFn: gout = g(t, y).
using RootFn = int (*)(sunrealtype, N_Vector, sunrealtype*, void*);

/// @brief The SUNDIALS calls through which SolverCore drives a solver (the same signatures in
/// CVODE, ERKStep and ARKStep). The implicit solvers' part is null for ERKStep, which solves no
/// stages.
struct SolverCalls {
  void (*free)(void**) = nullptr;     ///< CVodeFree, ERKStepFree, ARKStepFree
  FlagNameFn flag_name = nullptr;     ///< the solver's flag names (CV_..., ARK_...)
  FlagNameFn ls_flag_name = nullptr;  ///< its linear-solver interface's (CVLS_..., ARKLS_...)
  int one_step = 0;                   ///< the one-step task: CV_ONE_STEP, ARK_ONE_STEP
  Call<int(void*, ErrorHandlerFn, void*)> set_error_handler;
  Call<int(void*, void*)> set_user_data;
  Call<int(void*, sunrealtype)> set_stop_time;
  Call<int(void*, sunrealtype, N_Vector, sunrealtype*, int)> evolve;
  Call<CounterFn> get_num_steps;
  Call<CounterFn> get_num_err_test_fails;
  // Dense output, root finding and restarts:
  Call<int(void*, sunrealtype, int, N_Vector)> get_dky;  ///< *GetDky(mem, t, k, dky)
  Call<int(void*, int, RootFn)> root_init;
  Call<int(void*, int*)> set_root_direction;
  Call<int(void*)> set_no_inactive_root_warn;
  Call<int(void*, int*)> get_root_info;
  /// CVodeReInit, ERKStepReset, ARKStepReset: continue from (t, y) with every option and the
  /// root functions kept; CVodeReInit also zeroes the counters (reinit_zeroes_counters).
  Call<int(void*, sunrealtype, N_Vector)> reinit;
  bool reinit_zeroes_counters = false;
  // Implicit solvers only:
  Call<CounterFn> get_num_step_solve_fails;
  Call<int(void*, SUNLinearSolver, SUNMatrix)> set_linear_solver;  ///< linear-solver interface
  Call<int(void*, LsJacFn)> set_jac_fn;                            ///< (as are the next three)
  Call<int(void*, LsPrecSetupFn, LsPrecSolveFn)> set_preconditioner;
  Call<int(void*, sunrealtype)> set_ls_norm_factor;
  Call<int(void*, sunbooleantype)> set_linear_solution_scaling;
  Call<CounterFn> get_num_lin_rhs_evals;  ///< linear-solver interface
  Call<CounterFn> get_num_jac_evals;      ///< linear-solver interface
  Call<CounterFn> get_num_lin_solv_setups;
  Call<CounterFn> get_num_nonlin_solv_iters;
  Call<CounterFn> get_num_lin_iters;  ///< linear-solver interface

  bool implicit() const { return set_linear_solver.fn != nullptr; }
};

/// Frees solver memory with the solver's own free function.
struct SolverMemoryDeleter {
  void (*free)(void**) = nullptr;
  void operator()(void* mem) const noexcept { free(&mem); }
};
using SolverMemoryPtr = std::unique_ptr<void, SolverMemoryDeleter>;

/// @brief True when the solver scales direct solutions for a changed gamma
/// (*SetLinearSolutionScaling, on by default where it applies): with a matrix-based solver, and
/// only where the method does (CVODE: BDF, not Adams; ARKStep: always). ordo's reduced-klu
/// follows the same rule.
bool solution_scaling(LinearSolver kind, bool method_scales);

/// "method" and "sundials_version" (of the library in use): the first two settings.
Settings identity_settings(std::string_view method);

/// @brief The state, the solver and what it uses, of one adapter (its Impl holds one).
struct SolverCore {
  SolverCore(std::string_view method, const SolverCalls& solver_calls)
      : name(method), calls(&solver_calls) {}

  ::sundials::Context context;  // declared first: destroyed last, after everything using it
  std::string_view name;        // the method, for messages
  const SolverCalls* calls;
  Vector y;  // the state; y_nv is a view of its memory, the solver writes its solution here
  NVectorPtr y_nv;
  SystemBridge bridge;  // user_data of every callback; owns matrix and linear solver
  SolverMemoryPtr mem;  // declared last: freed first (it uses the linear solver)
  Real t = 0;
  Real t_start = 0;          // where the last step began (dense output's interval)
  bool at_root = false;      // the last step returned at a root (*_ROOT_RETURN)
  IntegrationStats carried;  // counters zeroed by reinit (CVodeReInit), added by stats()
  Vector dky;                // interpolate()'s output, and its N_Vector view
  NVectorPtr dky_nv;
  std::vector<int> root_flags;  // *GetRootInfo's output

  /// check() with the solver's flag names, or those of its linear-solver interface.
  void check(int flag, const char* function);
  void check_ls(int flag, const char* function);
  /// Calls c on the solver memory and checks it.
  template <class F, class... Args>
  void call(const Call<F>& c, Args... args) {
    check(c.fn(mem.get(), args...), c.name);
  }
  template <class F, class... Args>
  void call_ls(const Call<F>& c, Args... args) {
    check_ls(c.fn(mem.get(), args...), c.name);
  }
  /// The value of a counter (linear_solver: a getter of the linear-solver interface).
  long counter(const Call<CounterFn>& get, bool linear_solver = false);

  /// @throws InputError unless y0 has the size of sys.
  void check_size(const OdeSystem& sys, ConstVectorRef y0) const;
  /// Tears down in dependency order and starts afresh at (t0, y0), so that a re-init gives the
  /// same run as a first init; makes the N_Vector over y (of the implementation kind).
  void restart(const OdeSystem& sys, Real t0, ConstVectorRef y0, NVectorKind kind);
  /// @brief Builds the solver with build(): on an exception the half-built solver is dropped
  /// (step() then asks for init() again) and the exception rethrown.
  template <class Build>
  void build(Build&& build) {
    try {
      build();
    } catch (...) {
      mem.reset();
      bridge.linear.reset();
      throw;
    }
  }
  /// Owns new solver memory (from function; null: out of memory) and routes its messages to
  /// bridge.diag.
  void own(void* created, const char* function);
  /// Sets every entry of table on interface for config.
  template <class Config>
  void apply(std::span<const Setting<Config>> table, Interface interface, const Config& config) {
    sundials_detail::apply(table, interface, config, mem.get(),
                           [this](int flag, const char* function, Interface where) {
                             if (where == Interface::linear_solver) {
                               check_ls(flag, function);
                             } else {
                               check(flag, function);
                             }
                           });
  }
  /// @brief Creates the linear system (LinearSystem::create()) and attaches it: the linear solver
  /// and matrix, the Jacobian (analytic) or the reduced solvers' setup and solve. The
  /// linear-solver interface's options are reset by this: set them afterwards.
  /// With gmres and a preconditioner other than none, its setup and solve too.
  void attach_linear_solver(LinearSolver kind, JacobianOf which, KluOrdering ordering,
                            bool scale_for_gamma, Preconditioner preconditioner);
  /// After the interface's options: the norm factor sqrt(N) (iterative solvers) and, with a
  /// matrix and a method that scales (method_scales), the solution scaling.
  void finish_linear_solver(bool method_scales);

  /// @brief Before a step: throws without a solver, for t_stop behind t and when the budget
  /// max_steps (accepted + failed steps) is used up.
  /// @return false when t_stop == t (nothing to do)
  bool begin_step(Real t_stop, std::int64_t max_steps);
  /// One internal step (the one-step task) with the stop time t_stop; returns the new t.
  Real evolve_to(Real t_stop);
  /// Accepted steps, and steps failed by error tests or (implicit solvers) by the stage solve,
  /// since init() (counting on over restarts).
  std::int64_t steps();
  std::int64_t attempts_failed();

  /// y(t) for t in [t_start, t] from the solver's interpolant (*GetDky).
  void interpolate(Real at, VectorRef out);
  /// Continues from (t0, y0) (reinit), keeping every option and root function; counters carry.
  void restart_at(Real t0, ConstVectorRef y0);
  /// Root finding on events (after the solver is built): *RootInit with the directions.
  void attach_events(const Events& events);
  /// The events at t when the last step returned at a root, with their directions.
  std::vector<std::pair<std::size_t, int>> events_found();

  /// @brief stats() of an initialised solver: steps, failed steps, rhs_evals (those given plus,
  /// for implicit solvers, the difference-quotient evaluations) and the linear-solver counters.
  IntegrationStats stats(long rhs_evals);
  /// @brief The linear solver's settings: as requested in options before init(), as in use after
  /// (LinearSystem::append_settings with solution_scaling(kind, method_scales)).
  void append_linear_settings(Settings& s, const IntegratorOptions& options,
                              bool method_scales) const;
};

}  // namespace ordo::sundials_detail
