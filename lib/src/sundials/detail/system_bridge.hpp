// SPDX-License-Identifier: BSD-3-Clause
// The C side of the adapters: static trampolines with SUNDIALS' callback signatures that cast
// user_data to the adapter's SystemBridge, map the vectors with Eigen::Map and call the
// OdeSystem. Exceptions are caught here (Diagnostics::guard) and never cross into C; every
// callback first checks for an interruption (guard) and for a time that is not finite.
#pragma once

#include <cmath>
#include <string>

#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"
#include "ordo/core/ode_system.hpp"
#include "ordo/integrate/events.hpp"
#include "sundials/detail/check.hpp"
#include "sundials/detail/linear_system.hpp"
#include "sundials/detail/nvector_eigen.hpp"

namespace ordo::sundials_detail {

/// @brief Throws SolverError when a solver calls back at a time that is not finite: its step size
/// has become NaN or infinite (a scale of the problem overflows double precision, e.g. k = 1e300).
/// CVODE 6.4.1 would otherwise retry the Newton iteration forever: with gamma = NaN its test
/// "gamma changed by less than 20 %" is false, so a recoverable failure never asks for a fresh
/// Jacobian and its setup loop (SUNNonlinSolSolve_Newton) never ends.
inline void check_callback_time(sunrealtype t) {
  if (std::isfinite(t)) return;
  throw SolverError("called at t = " + (std::isnan(t) ? std::string("nan") : format_number(t, 6)) +
                    ": the step size is not finite (a scale of the problem overflows double "
                    "precision)");
}

/// @brief What a solver's user_data points to: the system, its linear system and the diagnostics.
struct SystemBridge {
  const OdeSystem* sys = nullptr;
  const Events* events = nullptr;  // the root functions, when attached
  Diagnostics diag;
  LinearSystem linear;

  /// CVRhsFn / ARKRhsFn: ydot = f(t, y).
  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) noexcept {
    auto* self = static_cast<SystemBridge*>(user_data);
    return self->diag.guard("rhs()", [&] {
      check_callback_time(t);
      self->sys->rhs(t, as_const_eigen(y), as_eigen(ydot));
    });
  }
  /// CVRootFn / ARKRootFn: gout = g(t, y) of the attached events.
  static int roots(sunrealtype t, N_Vector y, sunrealtype* gout, void* user_data) noexcept {
    auto* self = static_cast<SystemBridge*>(user_data);
    return self->diag.guard("event functions", [&] {
      check_callback_time(t);
      const auto n = static_cast<Index>(self->events->size());
      self->events->values(t, as_const_eigen(y), Eigen::Map<Vector>(gout, n));
      for (Index i = 0; i < n; ++i) {
        if (std::isfinite(gout[i])) continue;
        throw SolverError("event '" + self->events->specs[static_cast<std::size_t>(i)].name +
                          "' is not finite at t = " + format_number(t, 6) +
                          " (event functions must be finite)");
      }
    });
  }
  /// ARKRhsFn for the explicit part f_E of an IMEX split.
  static int rhs_explicit(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) noexcept {
    auto* self = static_cast<SystemBridge*>(user_data);
    return self->diag.guard("rhs_explicit()", [&] {
      check_callback_time(t);
      self->sys->rhs_explicit(t, as_const_eigen(y), as_eigen(ydot));
    });
  }
  /// ARKRhsFn for the implicit part f_I of an IMEX split.
  static int rhs_implicit(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) noexcept {
    auto* self = static_cast<SystemBridge*>(user_data);
    return self->diag.guard("rhs_implicit()", [&] {
      check_callback_time(t);
      self->sys->rhs_implicit(t, as_const_eigen(y), as_eigen(ydot));
    });
  }
  /// CVLsJacFn / ARKLsJacFn (same signature): A = J(t, y) of f or of f_I.
  static int jacobian(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix A, void* user_data,
                      N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/) noexcept {
    auto* self = static_cast<SystemBridge*>(user_data);
    return self->diag.guard("jacobian()", [&] {
      check_callback_time(t);
      self->linear.fill(t, y, A);
    });
  }
  /// CVLsPrecSetupFn / ARKLsPrecSetupFn (same signature) of the reduced solvers: the Newton
  /// matrix for gamma, reusing the Jacobian when SUNDIALS allows (jok).
  static int reduced_setup(sunrealtype t, N_Vector y, N_Vector /*fy*/, sunbooleantype jok,
                           sunbooleantype* jcur, sunrealtype gamma, void* user_data) noexcept {
    auto* self = static_cast<SystemBridge*>(user_data);
    int result = 0;
    const int thrown = self->diag.guard("reduced linear solver setup", [&] {
      check_callback_time(t);
      check_callback_time(gamma);
      bool evaluated = false;
      result = self->linear.reduced_setup(t, y, jok != SUNFALSE, evaluated, gamma);
      *jcur = evaluated ? SUNTRUE : SUNFALSE;
    });
    return thrown != 0 ? thrown : result;
  }
  /// CVLsPrecSolveFn / ARKLsPrecSolveFn of the reduced solvers: z = (I - gamma J)^{-1} r.
  static int reduced_solve(sunrealtype /*t*/, N_Vector /*y*/, N_Vector /*fy*/, N_Vector r,
                           N_Vector z, sunrealtype gamma, sunrealtype delta, int /*lr*/,
                           void* user_data) noexcept {
    auto* self = static_cast<SystemBridge*>(user_data);
    int result = 0;
    const int thrown = self->diag.guard("reduced linear solver solve", [&] {
      result = self->linear.reduced_solve(r, z, gamma, delta);
    });
    return thrown != 0 ? thrown : result;
  }
  /// CVLsPrecSetupFn / ARKLsPrecSetupFn of GMRES's preconditioner (the system's, block-Jacobi).
  static int preconditioner_setup(sunrealtype t, N_Vector y, N_Vector /*fy*/, sunbooleantype jok,
                                  sunbooleantype* jcur, sunrealtype gamma,
                                  void* user_data) noexcept {
    auto* self = static_cast<SystemBridge*>(user_data);
    int result = 0;
    const int thrown = self->diag.guard("preconditioner setup", [&] {
      bool evaluated = false;
      result = self->linear.preconditioner_setup(t, y, jok != SUNFALSE, evaluated, gamma);
      *jcur = evaluated ? SUNTRUE : SUNFALSE;
    });
    return thrown != 0 ? thrown : result;
  }
  /// CVLsPrecSolveFn / ARKLsPrecSolveFn: z = P^{-1} r (left preconditioning, lr = 1).
  static int preconditioner_solve(sunrealtype t, N_Vector y, N_Vector /*fy*/, N_Vector r,
                                  N_Vector z, sunrealtype gamma, sunrealtype /*delta*/, int /*lr*/,
                                  void* user_data) noexcept {
    auto* self = static_cast<SystemBridge*>(user_data);
    return self->diag.guard("preconditioner solve",
                            [&] { self->linear.preconditioner_solve(t, y, r, z, gamma); });
  }
};

}  // namespace ordo::sundials_detail
