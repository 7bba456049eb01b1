// SPDX-License-Identifier: BSD-3-Clause
// The linear systems of SUNDIALS' Newton iterations, shared by CVODE and ARKODE: choice of the
// linear solver (dense, band, klu, gmres), the SUNMatrix and SUNLinearSolver, and the copy of
// ordo's sparse Eigen Jacobian into the SUNMatrix (dense, band or CSC).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include "ordo/core/ode_system.hpp"
#include "sundials/detail/nvector_eigen.hpp"

namespace ordo::sundials_detail {

enum class Linsol { dense, band, klu, gmres };

/// "dense", "band", "klu", "gmres".
std::string_view to_string(Linsol kind);
/// Every linear solver name, in the order of the enum.
std::vector<std::string> linsol_names();
/// @throws InputError unless name is "" or one of linsol_names().
void validate_linsol_name(std::string_view name, std::string_view method);
/// @brief The linear solver to use: name, or the default for sys when name is "" (klu when the
/// system has a Jacobian, otherwise dense).
/// @throws InputError for klu on a system without an analytic Jacobian.
Linsol resolve_linsol(std::string_view name, const OdeSystem& sys, std::string_view method);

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
  /// @brief Creates the matrix (none for gmres) and the linear solver.
  /// @param[in] y a template vector of the system's size
  void create(Linsol kind, const OdeSystem& sys, JacobianOf which, N_Vector y, SUNContext ctx,
              std::string_view method);
  /// Releases matrix and solver (the solver memory using them must be freed first).
  void reset() noexcept;

  Linsol kind() const { return kind_; }
  SUNMatrix matrix() const { return matrix_.get(); }
  SUNLinearSolver solver() const { return solver_.get(); }
  /// True when a Jacobian callback should be attached (analytic Jacobian and a matrix).
  bool analytic() const { return analytic_; }

  /// @brief Evaluates the analytic Jacobian at (t, y) and writes it into A, a matrix of the kind
  /// of matrix(). Called from the solver's Jacobian callback; does not allocate.
  void fill(Real t, N_Vector y, SUNMatrix A);

 private:
  void build_klu_pattern();

  Linsol kind_ = Linsol::dense;
  bool analytic_ = false;
  const OdeSystem* sys_ = nullptr;
  JacobianOf which_ = JacobianOf::f;
  SparseMatrix jac_;                  ///< the system's Jacobian, pattern from jacobian_pattern()
  Index nnz_ = 0;                     ///< nonzeros of jac_ (checked after each refill)
  std::vector<sunindextype> colptr_;  ///< klu: column pointers of the SUNMatrix pattern
  std::vector<sunindextype> rowind_;  ///< klu: row indices of the SUNMatrix pattern
  std::vector<sunindextype> slot_;    ///< klu: SUNMatrix position of each jac_ nonzero (if any
                                      ///< diagonal was added; empty when the patterns agree)
  MatrixPtr matrix_;
  LinearSolverPtr solver_;
};

}  // namespace ordo::sundials_detail
