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
  /// Evaluations of f made only for the dense output (the hand-written methods' Hermite
  /// interpolant, in steps where it was used), not included in rhs_evals: the method's own work
  /// does not change with output times.
  std::int64_t dense_output_evals = 0;
  std::int64_t jac_evals = 0;   ///< Jacobian evaluations (analytic or difference quotient)
  std::int64_t lin_setups = 0;  ///< linear-solver setups (factorisations for direct solvers)
  std::int64_t lin_solves = 0;  ///< linear solves (Newton iterations)
  // Linear-solver detail where the integrator knows it (0 otherwise):
  std::int64_t factorizations = 0;   ///< numeric LU factorisations (KLU, reduced-klu)
  std::int64_t lin_iters = 0;        ///< inner iterations of iterative solvers (CG, GMRES)
  std::int64_t lin_fallbacks = 0;    ///< reduced-cg solves that fell back to a direct solve
  std::int64_t matrix_nonzeros = 0;  ///< nonzeros of the matrix the linear solver works on
  std::int64_t factor_nonzeros = 0;  ///< nonzeros of the LU factors (KLU's L + U)
  /// Jacobian pattern changes seen, each a rebuilt pattern and a new symbolic analysis of the
  /// sparse solver (systems whose pattern follows the state: grains, SPH; 0 otherwise)
  std::int64_t pattern_changes = 0;
  double wall_s = 0.0;  ///< wall time spent inside the integrator, seconds

  /// One line, e.g. "steps 100, failed 0, rhs 400, jac 0, setups 0, solves 0, 1.2e-03 s".
  std::string brief_report() const;
};

}  // namespace ordo
