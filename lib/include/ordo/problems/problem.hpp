// SPDX-License-Identifier: BSD-3-Clause
// A problem: a system with its initial state, interval, exact solution (if known) and error
// measure. Built-in problems are those of docs/problems.md (the project's standard problems);
// scene files give problems too.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ordo/core/ode_system.hpp"
#include "ordo/integrate/events.hpp"

namespace ordo {

/// How the error of a final state against a reference is measured.
enum class ErrorMeasure {
  max_norm,          ///< max_i |y_i - y_ref_i| over the whole state
  particle_position  ///< largest Euclidean distance of a free particle's position (scenes)
};

/// Parameters as given by the user: key -> value text ("N" -> "32").
using ParamMap = std::map<std::string, std::string>;

struct Problem {
  std::string name;
  std::shared_ptr<const OdeSystem> system;
  Vector y0;
  Real t0 = 0;
  Real t_end = 1;
  std::shared_ptr<const ExactSolution> exact;  ///< null when no exact solution is known
  ErrorMeasure measure = ErrorMeasure::max_norm;
  std::map<std::string, Real> params;  ///< every parameter with its resolved value
  /// @brief Builds a fresh, independent instance of this problem: the same parameters, new
  /// system and exact-solution objects. Studies call it once per worker thread, so that no system
  /// object is ever shared between threads. Null when the problem cannot be rebuilt; a study then
  /// refuses jobs > 1 (OptionError on "jobs").
  std::function<Problem()> rebuild;
  /// Per-component absolute tolerances the problem recommends (state size; empty: none). Front
  /// ends use them when the user gives no absolute tolerance.
  Vector default_atol;
  /// Names of the state's components (state size; empty: none), used as CSV columns.
  std::vector<std::string> component_names;
  /// @brief The system's events (null: none): `ordo run` locates and reports them, terminal ones
  /// stop it, resetting ones (a bounce) restart it (RunOptions::events). Built by the factory
  /// with the system, so a rebuild has its own.
  std::shared_ptr<const Events> events;
};

/// @brief The error of y against y_ref under the problem's measure.
Real measure_error(const Problem& problem, ConstVectorRef y, ConstVectorRef y_ref);

/// @brief Builds a built-in problem.
/// @param[in] name one of problem_names()
/// @param[in] params overrides of the defaults
/// @throws OptionError on field "problem" for an unknown name, "params.<key>" for an unknown key
///         or a bad value
Problem make_problem(const std::string& name, const ParamMap& params = {});

/// Names of the built-in problems, in a stable order.
std::vector<std::string> problem_names();

}  // namespace ordo
