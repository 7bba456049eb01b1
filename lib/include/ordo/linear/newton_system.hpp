// SPDX-License-Identifier: BSD-3-Clause
// The linear systems of Newton iterations, (I - gamma J) dy = r, solved with what ordo knows of
// the system: for a second-order system y = [x; v] the 3n x 3n reduced system instead of the
// 6n x 6n one. Used by the hand-written implicit steppers and, as a SUNDIALS linear solver, by
// cvode-bdf, arkode-dirk and arkode-imex (--linsol reduced-klu | reduced-cg).
#pragma once

#include <complex>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "ordo/core/ode_system.hpp"
#include "ordo/integrate/options.hpp"

namespace ordo {

using Complex = std::complex<Real>;
using ComplexVector = Eigen::VectorXcd;

/// @brief The linear solvers a NewtonSystem has: LinearSolver::dense (partial-pivoting LU of the
/// full n x n matrix I - gamma J, Eigen), klu (sparse LU of the same matrix; any system with a
/// sparse or dense Jacobian: a dense one is taken on the full pattern), reduced_klu (second-order
/// systems: LU of the reduced matrix A = I - gamma C - gamma^2 K) and reduced_cg (second-order
/// systems: conjugate gradients on M A, symmetric for forces from a potential and a dissipation
/// function, block-Jacobi (3x3) preconditioned; a direct solve of A where CG does not converge,
/// counted in NewtonStats::cg_fallbacks).
bool is_newton_linear_solver(LinearSolver solver);

/// Which Jacobian the Newton matrix is built from.
enum class JacobianPart {
  full,          ///< J = df/dy
  implicit_part  ///< the Jacobian of the implicit part f_I of an IMEX split
};

/// @brief Work and size counters of a NewtonSystem since construction.
struct NewtonStats {
  std::int64_t setups = 0;           ///< setup() calls
  std::int64_t jac_evals = 0;        ///< Jacobian evaluations (setups that did not reuse it)
  std::int64_t factorizations = 0;   ///< numeric LU factorisations (first and refactorisations)
  std::int64_t solves = 0;           ///< solve() calls
  std::int64_t cg_iterations = 0;    ///< CG iterations, all solves
  std::int64_t cg_fallbacks = 0;     ///< solves where CG did not converge and LU solved instead
  std::int64_t matrix_nonzeros = 0;  ///< stored nonzeros of the matrix solved with
  std::int64_t factor_nonzeros =
      0;  ///< nonzeros of KLU's L + U, real and complex factors (0: none yet)
  std::int64_t complex_setups = 0;  ///< setup_complex() calls (also counted in setups)
  std::int64_t complex_solves = 0;  ///< solve_complex() calls (also counted in solves)
  /// Jacobian pattern changes (a system whose pattern follows the state): each rebuilt the
  /// patterns (and, for KLU, redid the symbolic analysis); the first evaluation's pattern is not
  /// counted
  std::int64_t pattern_changes = 0;
};

/// @brief (I - gamma J) dy = r for one system, with the Jacobian J = df/dy at a point.
///
/// For a second-order system (sys.is_second_order()), J = [[0, I], [K, C]] with K = da/dx and
/// C = da/dv; with r = [r1; r2] the system is equivalent to
///   A dv = r2 + gamma K r1,  A = I - gamma C - gamma^2 K,  then dx = r1 + gamma dv,
/// so the reduced solvers work on 3n x 3n (n/2 x n/2) matrices and never store the full J.
/// K and C come from sys.acceleration_jacobian() when the system has it, otherwise they are cut
/// out of sys.jacobian() (small built-in problems).
///
/// Contract:
/// - The constructor builds the patterns (allocating). setup() and solve() then do not allocate,
///   except the first setup (KLU's symbolic analysis, once per pattern; the first numeric
///   factorisation) and the first CG fallback.
/// - setup(t, y, gamma, reuse_jacobian) evaluates the Jacobian at (t, y) unless reuse_jacobian
///   (and a Jacobian was evaluated before), then forms and factors the matrix for gamma (KLU:
///   refactorisation on the fixed pattern; CG: the block-Jacobi preconditioner).
/// - solve(r, dy, gamma, tol, weights): direct solvers solve with the matrix of the last setup
///   (gamma of setup_gamma(); the gamma argument is ignored); CG iterates on the matrix for the
///   gamma given until the residual of the full system, in the weighted 2-norm
///   ||diag(weights) res||_2, is <= tol (weights nullptr: the plain 2-norm; tol <= 0: 1e-12 ||r||).
///   The residual of the first block (x) is zero by construction.
/// - r and dy may not alias. A singular matrix makes setup() return false (and a CG fallback's
///   solve() throw SolverError); the caller reduces the step.
///
/// Complex systems (the transformed stage systems of the collocation methods, Hairer & Wanner II
/// sec. IV.8): setup_complex() and solve_complex() solve (I - gamma J) dy = r for a complex gamma
/// and complex r with the same J (one Jacobian evaluation serves the real and the complex matrix:
/// pass reuse_jacobian after a setup() at the same point). dense: Eigen's complex partial-pivoting
/// LU; klu: KLU's complex routines (klu_zl_*) on the pattern of the real matrix, analysed once;
/// reduced_klu and reduced_cg: the reduced matrix A = I - gamma C - gamma^2 K, complex, by
/// complex KLU (CG is for the real system only), with dv from b = r2 + gamma K r1 and
/// dx = r1 + gamma dv. The complex matrix and its factors are kept apart from the real ones:
/// setup() and setup_complex() do not disturb each other's factorisation.
class NewtonSystem {
 public:
  /// @throws OptionError on "linsol" for a solver that is not is_newton_linear_solver() or that
  ///         the system cannot use (resolve_linear_solver()); InputError for a
  ///         JacobianPart::implicit_part on a system without a split.
  NewtonSystem(const OdeSystem& sys, LinearSolver kind, JacobianPart part = JacobianPart::full,
               KluOrdering ordering = KluOrdering::amd);
  ~NewtonSystem();
  NewtonSystem(const NewtonSystem&) = delete;
  NewtonSystem& operator=(const NewtonSystem&) = delete;
  NewtonSystem(NewtonSystem&&) noexcept;
  NewtonSystem& operator=(NewtonSystem&&) noexcept;

  LinearSolver kind() const;
  KluOrdering ordering() const;
  /// Size n of the full system.
  Index size() const;

  /// @return false when the matrix is singular to working precision (nothing to solve with).
  bool setup(Real t, ConstVectorRef y, Real gamma, bool reuse_jacobian = false);
  /// @return true when solved to tol (always for direct solvers).
  bool solve(ConstVectorRef r, VectorRef dy, Real gamma, Real tol = 0,
             const Vector* weights = nullptr);

  /// @brief Forms and factors I - gamma J for a complex gamma (Jacobian as in setup()).
  /// @return false when the matrix is singular to working precision.
  bool setup_complex(Real t, ConstVectorRef y, Complex gamma, bool reuse_jacobian = false);
  /// @brief dy = (I - gamma J)^{-1} r with the matrix of the last setup_complex(); r and dy of
  /// size n, not aliased.
  void solve_complex(const ComplexVector& r, ComplexVector& dy);

  /// gamma of the last setup (0 before the first).
  Real setup_gamma() const;
  const NewtonStats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ordo
