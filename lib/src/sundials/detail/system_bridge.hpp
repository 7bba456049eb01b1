// SPDX-License-Identifier: BSD-3-Clause
// The C side of the adapters: static trampolines with SUNDIALS' callback signatures that cast
// user_data to the adapter's SystemBridge, map the vectors with Eigen::Map and call the
// OdeSystem. Exceptions are caught here (Diagnostics::guard) and never cross into C.
#pragma once

#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include "ordo/core/ode_system.hpp"
#include "sundials/detail/check.hpp"
#include "sundials/detail/linear_system.hpp"
#include "sundials/detail/nvector_eigen.hpp"

namespace ordo::sundials_detail {

/// @brief What a solver's user_data points to: the system, its linear system and the diagnostics.
struct SystemBridge {
  const OdeSystem* sys = nullptr;
  Diagnostics diag;
  LinearSystem linear;

  /// CVRhsFn / ARKRhsFn: ydot = f(t, y).
  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) noexcept {
    auto* self = static_cast<SystemBridge*>(user_data);
    return self->diag.guard("rhs()", [&] { self->sys->rhs(t, as_const_eigen(y), as_eigen(ydot)); });
  }
  /// ARKRhsFn for the explicit part f_E of an IMEX split.
  static int rhs_explicit(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) noexcept {
    auto* self = static_cast<SystemBridge*>(user_data);
    return self->diag.guard("rhs_explicit()",
                            [&] { self->sys->rhs_explicit(t, as_const_eigen(y), as_eigen(ydot)); });
  }
  /// ARKRhsFn for the implicit part f_I of an IMEX split.
  static int rhs_implicit(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) noexcept {
    auto* self = static_cast<SystemBridge*>(user_data);
    return self->diag.guard("rhs_implicit()",
                            [&] { self->sys->rhs_implicit(t, as_const_eigen(y), as_eigen(ydot)); });
  }
  /// CVLsJacFn / ARKLsJacFn (same signature): A = J(t, y) of f or of f_I.
  static int jacobian(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix A, void* user_data,
                      N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/) noexcept {
    auto* self = static_cast<SystemBridge*>(user_data);
    return self->diag.guard("jacobian()", [&] { self->linear.fill(t, y, A); });
  }
};

}  // namespace ordo::sundials_detail
