// SPDX-License-Identifier: BSD-3-Clause
// The registry of every method ordo offers, hand-written and SUNDIALS: the one list that the
// tool, the tests and the studies enumerate.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "ordo/integrate/integrator.hpp"

namespace ordo {

enum class MethodKind { explicit_method, implicit_method, imex_method };

/// @brief What the registry knows of a method.
struct MethodInfo {
  std::string name;      ///< registry id, e.g. "rk4", "cvode-bdf"
  std::string provider;  ///< "ordo" (hand-written) or "sundials"
  MethodKind kind = MethodKind::explicit_method;
  bool adaptive = false;  ///< false: fixed step (needs IntegratorOptions::h)
  int order = 0;          ///< theoretical global order (the maximum order for variable-order)
  bool needs_second_order = false;   ///< needs y = [x; v] structure (symplectic methods)
  bool needs_split = false;          ///< needs f = f_E + f_I (IMEX)
  std::vector<std::string> linsols;  ///< linear solvers it accepts (--linsol; implicit methods)
  std::string description;
};

/// "explicit", "implicit" or "imex".
std::string_view to_string(MethodKind kind);

/// @return true for the variable-order methods whose largest order IntegratorOptions::max_order
/// (--max-order) may lower, from info.order: cvode-bdf and cvode-adams.
bool takes_max_order(const MethodInfo& info);

/// Every registered method, in a stable order.
const std::vector<MethodInfo>& methods();

/// @brief The entry of a method.
/// @throws InputError naming the unknown method and listing the known ones.
const MethodInfo& method_info(std::string_view name);

/// @brief Creates an integrator for a registered method.
/// @throws InputError for an unknown method or options the method cannot use (missing --dt for
///         a fixed-step method, a linear solver it does not accept, a KLU ordering for a method
///         or linear solver without KLU).
/// The hand-written implicit methods (implicit-euler, implicit-euler-1, implicit-midpoint) take
/// options.linsol, options.ordering and options.newton_tol (NewtonOptions).
std::unique_ptr<Integrator> make_integrator(std::string_view name,
                                            const IntegratorOptions& options);

}  // namespace ordo
