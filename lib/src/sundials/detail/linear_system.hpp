// SPDX-License-Identifier: BSD-3-Clause
// The linear systems of SUNDIALS' Newton iterations, shared by CVODE and ARKODE: choice of the
// linear solver (dense, band, klu, gmres, reduced-klu, reduced-cg), the SUNMatrix and
// SUNLinearSolver, the copy of ordo's sparse Eigen Jacobian into the SUNMatrix (dense, band or
// CSC), and for the reduced solvers the ordo::NewtonSystem behind a shell SUNLinearSolver.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include "linear/block_jacobi.hpp"
#include "linear/sparse_jacobian.hpp"
#include "ordo/core/ode_system.hpp"
#include "ordo/core/stats.hpp"
#include "ordo/linear/newton_system.hpp"
#include "sundials/detail/nvector_eigen.hpp"
#include "sundials/detail/settings_table.hpp"

namespace ordo::sundials_detail {

/// True for the solvers SUNDIALS sees as iterative (gmres and the reduced solvers' shell).
bool is_iterative(LinearSolver kind);

/// @brief Appends the linear solver as requested, before init() resolved it: "linsol" (its
/// name, or "automatic") and "klu_ordering" where a KLU may be used.
void append_requested_linear_solver_settings(Settings& s, LinearSolver linsol,
                                             KluOrdering ordering);

/// Which Jacobian the matrix holds: of f (CVODE, DIRK) or of the implicit part f_I (IMEX).
enum class JacobianOf { f, f_implicit };

/// @brief Matrix, linear solver and Jacobian copy for one system.
///
/// The Eigen Jacobian is built once from jacobian_pattern() in create() and refilled in place by
/// fill(); its CSC arrays are then copied into the SUNMatrix. For klu the SUNMatrix pattern is the
/// Jacobian's plus any missing diagonal entries, so that SUNDIALS' I - gamma J never reallocates
/// the matrix; the pattern arrays are copied on every fill because SUNMatZero clears them.
class LinearSystem {
 public:
  /// @brief Creates the matrix (none for gmres and the reduced solvers) and the linear solver.
  /// @param[in] kind a resolved solver (resolve_linear_solver(), never automatic)
  /// @param[in] y a template vector of the system's size
  /// @param[in] ordering KLU's ordering (klu, reduced-klu)
  /// @param[in] scale_for_gamma reduced-klu: scale each solution by 2 / (1 + gamma / gamma_setup)
  ///            when gamma changed since the setup, as SUNDIALS does for its direct solvers with
  ///            BDF and ARKODE (CVODE's Adams methods do not)
  /// @param[in] preconditioner gmres: SPGMR's left preconditioner (none: unpreconditioned)
  /// @throws OptionError on "sundials.preconditioner" for system without one, block_jacobi
  ///         without an analytic Jacobian, or a preconditioner with another solver than gmres
  void create(LinearSolver kind, const OdeSystem& sys, JacobianOf which, N_Vector y, SUNContext ctx,
              std::string_view method, KluOrdering ordering, bool scale_for_gamma,
              Preconditioner preconditioner = Preconditioner::none);
  /// Releases matrix and solver (the solver memory using them must be freed first).
  void reset() noexcept;

  LinearSolver kind() const { return kind_; }
  SUNMatrix matrix() const { return matrix_.get(); }
  SUNLinearSolver solver() const { return solver_.get(); }
  /// True when a Jacobian callback should be attached (analytic Jacobian and a matrix).
  bool analytic() const { return analytic_; }
  /// True for reduced-klu and reduced-cg: attach reduced_setup / reduced_solve as the
  /// preconditioner functions.
  bool reduced() const { return newton_ != nullptr; }
  KluOrdering ordering() const { return ordering_; }
  /// GMRES's preconditioner (none for the other solvers).
  Preconditioner preconditioner() const { return preconditioner_; }

  /// @brief GMRES's preconditioner setup for gamma at (t, y): the system's, or block-Jacobi's
  /// (J reused when SUNDIALS allows, jok). @return 0, or 1 (recoverable) when it failed
  int preconditioner_setup(Real t, N_Vector y, bool jok, bool& jcur, Real gamma);
  /// z = P^{-1} r with the preconditioner of the last setup.
  void preconditioner_solve(Real t, N_Vector y, N_Vector r, N_Vector z, Real gamma);

  /// @brief The Newton matrix for gamma at (t, y) (reduced solvers; the preconditioner setup).
  /// @param[in] jok true when SUNDIALS allows reusing the last Jacobian
  /// @param[out] jcur true when the Jacobian was evaluated
  /// @return 0, or 1 (recoverable: SUNDIALS retries with a smaller step) for a singular matrix
  int reduced_setup(Real t, N_Vector y, bool jok, bool& jcur, Real gamma);
  /// @brief z = (I - gamma J)^{-1} r (reduced solvers; the preconditioner solve).
  /// @return 0, or 1 when CG did not reach tol and no fallback was possible
  int reduced_solve(N_Vector r, N_Vector z, Real gamma, Real tol);

  /// @brief Appends the settings of the solver in use: "linsol", "klu_ordering" (klu,
  /// reduced-klu), "jacobian" (its source), GMRES's options, "ls_norm_factor" (iterative
  /// solvers) and "linear_solution_scaling".
  void append_settings(Settings& s, bool solution_scaling) const;

  /// @brief Fills the linear-solver detail of s: factorisations (direct solvers: the setups
  /// given), fallbacks, matrix and factor nonzeros; for the reduced solvers also jac_evals.
  void add_stats(IntegrationStats& s, long setups) const;

  /// @brief Evaluates the analytic Jacobian at (t, y) and writes it into A, a matrix of the kind
  /// of matrix(). Called from the solver's Jacobian callback; does not allocate.
  void fill(Real t, N_Vector y, SUNMatrix A);

 private:
  JacobianPart jacobian_part() const {
    return which_ == JacobianOf::f ? JacobianPart::full : JacobianPart::implicit_part;
  }
  void create_reduced(SUNContext ctx, bool scale_for_gamma);
  /// jac_ and nnz_ from the system's jacobian_pattern() when analytic_ (empty otherwise).
  void read_pattern();
  void create_band(N_Vector y, SUNContext ctx, std::string_view method);
  void create_klu(N_Vector y, SUNContext ctx, std::string_view method);
  void create_gmres(N_Vector y, SUNContext ctx, std::string_view method);
  void create_preconditioner(Preconditioner preconditioner);
  void build_klu_pattern();
  /// After the Jacobian's pattern changed: the KLU pattern and a new symbolic analysis of A.
  void follow_new_pattern(SUNMatrix A);

  LinearSolver kind_ = LinearSolver::dense;
  bool analytic_ = false;
  const OdeSystem* sys_ = nullptr;
  JacobianOf which_ = JacobianOf::f;
  linear_detail::SparseJacobian jac_;  ///< the system's Jacobian (sparse, or dense on all entries)
  Index nnz_ = 0;                      ///< nonzeros of jac_ (checked after each refill)
  std::vector<sunindextype> colptr_;   ///< klu: column pointers of the SUNMatrix pattern
  std::vector<sunindextype> rowind_;   ///< klu: row indices of the SUNMatrix pattern
  std::vector<sunindextype> slot_;     ///< klu: SUNMatrix position of each jac_ nonzero (if any
                                       ///< diagonal was added; empty when the patterns agree)
  MatrixPtr matrix_;
  LinearSolverPtr solver_;
  KluOrdering ordering_ = KluOrdering::amd;
  // GMRES's preconditioner:
  Preconditioner preconditioner_ = Preconditioner::none;
  std::unique_ptr<linear_detail::BlockJacobi> block_jacobi_;
  // Reduced solvers:
  std::unique_ptr<NewtonSystem> newton_;
  bool scale_for_gamma_ = false;
  int last_iterations_ = 0;  ///< CG iterations of the last solve, read by the shell solver
  Vector weights_;           ///< the scaling vector SUNDIALS last gave, as a plain vector
};

}  // namespace ordo::sundials_detail
