// SPDX-License-Identifier: BSD-3-Clause
// The method table: every method ordo offers, hand-written and SUNDIALS, one entry each
// (lib/src/methods/method_table.cpp). The tool, the tests and the studies all enumerate it;
// docs/adding_a_method.md says how to add one.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ordo/integrate/integrator.hpp"
#include "ordo/steppers/stepper.hpp"

namespace ordo {

/// Who implements a method.
enum class Provider {
  ordo,     ///< hand-written (a Stepper, fixed step or step doubling)
  sundials  ///< a SUNDIALS adapter (CVODE, ARKODE)
};
/// "ordo" or "sundials".
std::string_view to_string(Provider provider);

enum class MethodKind { explicit_method, implicit_method, imex_method };
/// "explicit", "implicit" or "imex".
std::string_view to_string(MethodKind kind);

/// @brief What the table knows of a method. For hand-written methods order, stages, FSAL, kind
/// and the second-order need are read off the stepper itself, so they cannot disagree with it.
struct MethodInfo {
  std::string name;  ///< registry id, e.g. "rk4", "cvode-bdf"
  Provider provider = Provider::ordo;
  MethodKind kind = MethodKind::explicit_method;
  bool adaptive = false;  ///< false: fixed step (needs IntegratorOptions::h)
  /// Adaptive on the method's own error estimate (AdaptiveIntegrator; hand-written embedded
  /// pairs, Rosenbrock, Radau) rather than by step doubling or SUNDIALS.
  bool own_error_estimate = false;
  int order = 0;      ///< global order (the largest order for variable-order methods)
  int stages = 0;     ///< hand-written: f evaluations per step (explicit) or stages; else 0
  bool fsal = false;  ///< hand-written: first same as last
  /// The order of its dense output with default options (Integrator::dense_output_order()):
  /// min(p, 3) for the hand-written methods' Hermite interpolant, CVODE's largest order,
  /// ARKODE's interpolant degree for its default table.
  int dense_output_order = 0;
  bool needs_second_order = false;  ///< needs y = [x; v] structure (symplectic methods)
  bool needs_split = false;         ///< needs f = f_E + f_I (IMEX)
  bool needs_jacobian = false;      ///< needs an analytic Jacobian (hand-written implicit)
  /// needs the system's springs as distance constraints (xpbd: a mass-spring scene)
  bool needs_distance_constraints = false;
  std::vector<LinearSolver> linsols;  ///< linear solvers it accepts (implicit methods)
  bool takes_newton = false;          ///< reads IntegratorOptions::newton
  bool takes_table = false;           ///< reads IntegratorOptions::table (Butcher tables)
  bool takes_max_order = false;       ///< reads IntegratorOptions::max_order (1..order)
  bool takes_substeps = false;        ///< reads IntegratorOptions::substeps (xpbd)
  /// The fields of IntegratorOptions::sundials it reads, as SundialsOptions::set_fields() names
  /// them ("h_min", ..., "preconditioner" (with linsol gmres), "settings": the pass-through).
  std::vector<std::string> sundials_options;
  std::string description;

  /// True when the method accepts solver.
  bool accepts(LinearSolver solver) const;
};

/// Every method, in the table's order.
const std::vector<MethodInfo>& methods();

/// @brief The entry of a method.
/// @throws OptionError on field "method" naming the unknown method and listing the known ones.
const MethodInfo& method_info(std::string_view name);

/// @brief The order of a method run with options: for a method that takes a table (erk, dirk,
/// arkode-erk, ...) the order of options.table, otherwise (and without a table) info.order,
/// which for those methods is their default table's.
/// @throws OptionError on "table" for an unknown table of a hand-written method
int method_order(const MethodInfo& info, const IntegratorOptions& options);

/// @brief Can the method run on sys? False with the reason in *why when the method needs
/// second-order structure, a split, an analytic Jacobian or distance constraints (springs) that
/// sys lacks, e.g. "xpbd needs a mass-spring scene (springs as constraints); kepler has none".
bool applies_to(const MethodInfo& info, const OdeSystem& sys, std::string* why = nullptr);

/// @brief Checks options against the method: the values themselves (IntegratorOptions::validate)
/// and that every field set away from its default is one the method takes.
/// (A fixed-step method's step h is checked when its integrator is made: OptionError on "h".)
/// @throws OptionError naming the field: "linsol" (a solver the method does not accept), "ordering"
/// (no KLU in use), "newton.*", "table",
///         "max_order" (a method without the option, or an order out of 1..info.order).
void check_options(const MethodInfo& info, const IntegratorOptions& options);

/// @brief The options one method of a study takes from options shared by several methods:
/// the method-specific fields the method does not take (linsol, ordering, newton, table,
/// max_order) are reset to their defaults; tolerances, steps and budgets are kept.
IntegratorOptions options_for(const MethodInfo& info, const IntegratorOptions& options);

/// @brief The methods of a study on one system, with the method options they share.
/// - Each method gets options_for(info, shared), checked by check_options().
/// - A method-specific field of shared (linsol, ordering, newton, table, max_order) set away
///   from its default must be taken by at least one of the methods.
/// @throws OptionError on "methods" for an unknown method or one that does not apply to sys
///         (applies_to()); on the field for options no method takes or a method rejects.
std::vector<const MethodInfo*> study_methods(const std::vector<std::string>& names,
                                             const OdeSystem& sys, const IntegratorOptions& shared);

/// @brief Every setting one method of a study runs with on a system, as its integrator reports
/// them (Integrator::settings()) once made from options_for(info, shared) and initialised at
/// (t0, y0): the linear solver and KLU ordering as resolved for the system, never "automatic".
/// The quantities a study sets per run (h, rtol, atol) are left out; a fixed-step method is made
/// with shared.h, or h = 1 when that is unset, only to be initialised.
/// @throws OptionError as make_integrator(); SolverError when the method cannot start on sys
std::vector<std::pair<std::string, std::string>> method_settings(const MethodInfo& info,
                                                                 const IntegratorOptions& shared,
                                                                 const OdeSystem& sys, Real t0,
                                                                 ConstVectorRef y0);

/// @brief Creates an integrator for a method of the table.
/// @throws OptionError for an unknown method or options it cannot use (check_options()).
std::unique_ptr<Integrator> make_integrator(std::string_view name,
                                            const IntegratorOptions& options);

/// @brief A new stepper of a hand-written method: a fixed-step entry of the table, or one
/// adaptive on its own error estimate (MethodInfo::own_error_estimate; its stepper also steps
/// at a fixed step).
/// @throws OptionError on "method" for a name that is not one; OptionError from the implicit
///         methods' constructors for bad options (they read linsol, ordering and newton).
std::unique_ptr<Stepper> make_stepper(std::string_view name, const IntegratorOptions& options = {});

/// @brief Names of the hand-written fixed-step explicit methods, in the table's order, but for
/// the position-based ones (xpbd: needs_distance_constraints), which run on scenes only: every
/// name here runs on any system with the structure it needs (first or second order).
std::vector<std::string> stepper_names();
/// Names of the hand-written fixed-step implicit methods (NewtonStepper), in the table's order.
std::vector<std::string> implicit_stepper_names();

}  // namespace ordo
