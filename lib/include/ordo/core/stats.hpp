// SPDX-License-Identifier: BSD-3-Clause
// Counters kept uniformly by every integrator, hand-written or SUNDIALS.
#pragma once

#include <cstdint>
#include <string>

namespace ordo {

/// @brief Work counters of one integration. Hand-written steppers count every evaluation of f
/// (or of the acceleration, for second-order steppers) as one RHS evaluation; SUNDIALS counters
/// are read from the solver (RHS evaluations include those of difference-quotient Jacobians).
struct IntegrationStats {
  std::int64_t steps = 0;         ///< accepted steps
  std::int64_t failed_steps = 0;  ///< rejected steps (error test and convergence failures)
  std::int64_t rhs_evals = 0;     ///< evaluations of f (f_E + f_I counted once per stage pair)
  std::int64_t jac_evals = 0;     ///< Jacobian evaluations (analytic or difference quotient)
  std::int64_t lin_setups = 0;    ///< linear-solver setups (factorisations for direct solvers)
  std::int64_t lin_solves = 0;    ///< linear solves (Newton iterations)
  double wall_s = 0.0;            ///< wall time spent inside the integrator, seconds

  /// One line, e.g. "steps 100, failed 0, rhs 400, jac 0, setups 0, solves 0, 1.2e-03 s".
  std::string brief_report() const;
};

}  // namespace ordo
