// SPDX-License-Identifier: BSD-3-Clause
// Linear solvers of the SUNDIALS adapters: dense, band and KLU on a SUNMatrix filled from ordo's
// sparse Jacobian (or by SUNDIALS' difference quotients), matrix-free GMRES, and the reduced
// solvers (ordo::NewtonSystem behind a shell SUNLinearSolver).
#include "sundials/detail/linear_system.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "linear/sparse_jacobian.hpp"
#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"
#include "sundials/detail/check.hpp"
#include "sundials/detail/reduced_linear_solver.hpp"

namespace ordo::sundials_detail {
namespace {

/// SUNLinSol_KLUSetOrdering's codes: 0 AMD, 1 COLAMD (SUNDIALS' default). AMD gives about half
/// the fill and 3x faster factorisations on ordo's cloth Jacobians (docs/performance.md).
int klu_ordering_code(KluOrdering ordering) { return ordering == KluOrdering::amd ? 0 : 1; }

/// SPGMR's Krylov dimension: SUNDIALS 6.4's default, set explicitly.
constexpr int gmres_krylov_dimension = 5;

sunindextype sunindex(Index n) { return static_cast<sunindextype>(n); }

}  // namespace

bool is_iterative(LinearSolver kind) { return kind == LinearSolver::gmres || is_reduced(kind); }

void append_requested_linear_solver_settings(Settings& s, LinearSolver linsol,
                                             KluOrdering ordering) {
  s.emplace_back("linsol", std::string(to_string(linsol)));
  if (linsol == LinearSolver::automatic || linsol == LinearSolver::klu ||
      linsol == LinearSolver::reduced_klu)
    s.emplace_back("klu_ordering", std::string(to_string(ordering)));
}

void LinearSystem::append_settings(Settings& s, bool solution_scaling) const {
  const auto add = [&s](std::string key, std::string value) {
    s.emplace_back(std::move(key), std::move(value));
  };
  add("linsol", std::string(to_string(kind_)));
  if (kind_ == LinearSolver::klu || kind_ == LinearSolver::reduced_klu)
    add("klu_ordering", std::string(to_string(ordering_)));
  if (kind_ == LinearSolver::gmres) {
    add("jacobian", block_jacobi_ ? "difference-quotient jacobian-vector products; analytic "
                                    "in the preconditioner"
                                  : "difference-quotient jacobian-vector products");
    add("gmres_max_krylov_dim", std::to_string(gmres_krylov_dimension));
    add("gmres_gram_schmidt", "modified");
    add("gmres_max_restarts", "0");
    add("preconditioner", std::string(to_string(preconditioner_)));
  } else if (reduced()) {
    add("jacobian", "analytic, reduced (ordo NewtonSystem)");
  } else {
    add("jacobian", analytic_ ? "analytic" : "difference-quotient");
  }
  if (is_iterative(kind_)) {
    // sqrt(N), as SUNDIALS computes it
    add("ls_norm_factor", setting_text(std::sqrt(static_cast<Real>(sys_->size()))));
  }
  add("linear_solution_scaling", solution_scaling ? "true" : "false");
}

void LinearSystem::reset() noexcept {
  solver_.reset();
  matrix_.reset();
  newton_.reset();
  block_jacobi_.reset();
}

void LinearSystem::create(LinearSolver kind, const OdeSystem& sys, JacobianOf which, N_Vector y,
                          SUNContext ctx, std::string_view method, KluOrdering ordering,
                          bool scale_for_gamma, Preconditioner preconditioner) {
  reset();
  kind_ = kind;
  sys_ = &sys;
  which_ = which;
  ordering_ = ordering;
  if (preconditioner != Preconditioner::none && kind != LinearSolver::gmres) {
    throw OptionError(
        "sundials.preconditioner",
        "a preconditioner needs linear solver gmres, not " + std::string(to_string(kind)));
  }
  create_preconditioner(preconditioner);
  if (is_reduced(kind)) {
    create_reduced(ctx, scale_for_gamma);
    return;
  }
  analytic_ = linear_detail::has_jacobian_of(sys, jacobian_part()) && kind != LinearSolver::gmres;
  if (kind == LinearSolver::klu && !analytic_) {
    throw OptionError("linsol", "klu needs an analytic Jacobian of the implicit part; system " +
                                    std::string(sys.name()) + " has none");
  }
  read_pattern();
  if (kind == LinearSolver::band && jac_.varies()) {
    throw OptionError("linsol", "band: the Jacobian pattern of system " + std::string(sys.name()) +
                                    " follows its state, so no bandwidth holds (use dense, klu, "
                                    "gmres, reduced-klu or reduced-cg)");
  }
  switch (kind) {
    case LinearSolver::dense:
      matrix_.reset(SUNDenseMatrix(sunindex(sys.size()), sunindex(sys.size()), ctx));
      check_created(matrix_.get(), "SUNDenseMatrix", method);
      solver_.reset(SUNLinSol_Dense(y, matrix_.get(), ctx));
      check_created(solver_.get(), "SUNLinSol_Dense", method);
      break;
    case LinearSolver::band:
      create_band(y, ctx, method);
      break;
    case LinearSolver::klu:
      create_klu(y, ctx, method);
      break;
    case LinearSolver::gmres:
      create_gmres(y, ctx, method);
      break;
    case LinearSolver::automatic:  // resolved before create()
    case LinearSolver::reduced_klu:
    case LinearSolver::reduced_cg:
      break;  // built above
  }
}

void LinearSystem::create_reduced(SUNContext ctx, bool scale_for_gamma) {
  analytic_ = false;  // ordo evaluates K and C itself, in reduced_setup()
  nnz_ = 0;
  newton_ = std::make_unique<NewtonSystem>(*sys_, kind_, jacobian_part(), ordering_);
  scale_for_gamma_ = scale_for_gamma && kind_ == LinearSolver::reduced_klu;
  last_iterations_ = 0;
  weights_.resize(sys_->size());
  solver_ = make_shell_linear_solver(ctx, &last_iterations_);
}

void LinearSystem::read_pattern() {
  nnz_ = 0;
  colptr_.clear();
  rowind_.clear();
  slot_.clear();
  if (!analytic_) return;
  jac_.init(*sys_, jacobian_part());
  nnz_ = jac_.matrix().nonZeros();
}

void LinearSystem::create_band(N_Vector y, SUNContext ctx, std::string_view method) {
  const sunindextype n = sunindex(sys_->size());
  sunindextype mu = n > 0 ? n - 1 : 0;  // full bandwidth without a Jacobian
  sunindextype ml = mu;
  if (analytic_) {  // bandwidths of the pattern
    mu = 0;
    ml = 0;
    const auto* outer = jac_.matrix().outerIndexPtr();
    const auto* inner = jac_.matrix().innerIndexPtr();
    for (sunindextype j = 0; j < n; ++j) {
      for (auto k = outer[j]; k < outer[j + 1]; ++k) {
        mu = std::max(mu, j - inner[k]);
        ml = std::max(ml, inner[k] - j);
      }
    }
  }
  matrix_.reset(SUNBandMatrix(n, mu, ml, ctx));
  check_created(matrix_.get(), "SUNBandMatrix", method);
  solver_.reset(SUNLinSol_Band(y, matrix_.get(), ctx));
  check_created(solver_.get(), "SUNLinSol_Band", method);
}

void LinearSystem::create_klu(N_Vector y, SUNContext ctx, std::string_view method) {
  const sunindextype n = sunindex(sys_->size());
  build_klu_pattern();
  matrix_.reset(SUNSparseMatrix(n, n, std::max<sunindextype>(colptr_.back(), 1), CSC_MAT, ctx));
  check_created(matrix_.get(), "SUNSparseMatrix", method);
  solver_.reset(SUNLinSol_KLU(y, matrix_.get(), ctx));
  check_created(solver_.get(), "SUNLinSol_KLU", method);
  Diagnostics no_messages;  // SUNLinSol functions report through their flag only
  check(SUNLinSol_KLUSetOrdering(solver_.get(), klu_ordering_code(ordering_)),
        "SUNLinSol_KLUSetOrdering", method, plain_flag_name, no_messages);
}

void LinearSystem::create_preconditioner(Preconditioner preconditioner) {
  preconditioner_ = preconditioner;
  const std::string system(sys_->name());
  if (preconditioner == Preconditioner::system && !sys_->has_preconditioner())
    throw OptionError("sundials.preconditioner", "system " + system + " has no preconditioner");
  if (preconditioner != Preconditioner::block_jacobi) return;
  if (!linear_detail::has_jacobian_of(*sys_, jacobian_part()))
    throw OptionError("sundials.preconditioner",
                      "block-jacobi needs an analytic Jacobian; system " + system + " has none");
  block_jacobi_ = std::make_unique<linear_detail::BlockJacobi>(*sys_, jacobian_part());
}

int LinearSystem::preconditioner_setup(Real t, N_Vector y, bool jok, bool& jcur, Real gamma) {
  if (block_jacobi_) return block_jacobi_->setup(t, as_const_eigen(y), gamma, jok, jcur) ? 0 : 1;
  jcur = true;  // the system's own: whatever it evaluates is current
  return sys_->preconditioner_setup(t, as_const_eigen(y), gamma) ? 0 : 1;
}

void LinearSystem::preconditioner_solve(Real t, N_Vector y, N_Vector r, N_Vector z, Real gamma) {
  if (block_jacobi_) {
    block_jacobi_->solve(as_const_eigen(r), as_eigen(z));
    return;
  }
  sys_->preconditioner_solve(t, as_const_eigen(y), as_const_eigen(r), as_eigen(z), gamma);
}

void LinearSystem::create_gmres(N_Vector y, SUNContext ctx, std::string_view method) {
  // SUNDIALS 6.4's defaults, set explicitly: Krylov dimension 5, modified Gram-Schmidt, no
  // restarts; left preconditioning when a preconditioner is given.
  const int side = preconditioner_ == Preconditioner::none ? SUN_PREC_NONE : SUN_PREC_LEFT;
  solver_.reset(SUNLinSol_SPGMR(y, side, gmres_krylov_dimension, ctx));
  check_created(solver_.get(), "SUNLinSol_SPGMR", method);
  Diagnostics no_messages;  // SUNLinSol functions report through their flag only
  check(SUNLinSol_SPGMRSetGSType(solver_.get(), SUN_MODIFIED_GS), "SUNLinSol_SPGMRSetGSType",
        method, plain_flag_name, no_messages);
  check(SUNLinSol_SPGMRSetMaxRestarts(solver_.get(), 0), "SUNLinSol_SPGMRSetMaxRestarts", method,
        plain_flag_name, no_messages);
}

int LinearSystem::reduced_setup(Real t, N_Vector y, bool jok, bool& jcur, Real gamma) {
  const std::int64_t evaluations = newton_->stats().jac_evals;
  const bool ok = newton_->setup(t, as_const_eigen(y), gamma, jok);
  jcur = newton_->stats().jac_evals != evaluations;
  return ok ? 0 : 1;
}

int LinearSystem::reduced_solve(N_Vector r, N_Vector z, Real gamma, Real tol) {
  const std::int64_t iterations = newton_->stats().cg_iterations;
  const N_Vector scaling = shell_scaling_vector(solver_.get());
  const Vector* weights = nullptr;
  if (scaling != nullptr) {
    weights_ = as_const_eigen(scaling);
    weights = &weights_;
  }
  auto z_map = as_eigen(z);
  // tol 0 would mean "CG's default" to NewtonSystem; SUNDIALS' tolerance is always > 0 here.
  const bool solved = newton_->solve(as_const_eigen(r), z_map, gamma,
                                     tol > 0 ? tol : std::numeric_limits<Real>::min(), weights);
  last_iterations_ = static_cast<int>(newton_->stats().cg_iterations - iterations);
  const Real gamma_setup = newton_->setup_gamma();
  if (scale_for_gamma_ && gamma != gamma_setup && gamma_setup != 0) {
    z_map *= 2 / (1 + gamma / gamma_setup);
  }
  return solved ? 0 : 1;
}

void LinearSystem::add_stats(IntegrationStats& s, long setups) const {
  switch (kind_) {
    case LinearSolver::dense:
      s.factorizations = setups;
      s.pattern_changes = jac_.changes();
      if (matrix_) s.matrix_nonzeros = SM_ROWS_D(matrix_.get()) * SM_COLUMNS_D(matrix_.get());
      break;
    case LinearSolver::band:
      s.factorizations = setups;
      if (matrix_) {
        s.matrix_nonzeros = SM_COLUMNS_B(matrix_.get()) *
                            (SM_UBAND_B(matrix_.get()) + SM_LBAND_B(matrix_.get()) + 1);
      }
      break;
    case LinearSolver::klu: {
      s.factorizations = setups;
      s.pattern_changes = jac_.changes();
      s.matrix_nonzeros = colptr_.empty() ? 0 : colptr_.back();
      const auto* numeric = solver_ ? SUNLinSol_KLUGetNumeric(solver_.get()) : nullptr;
      if (numeric != nullptr) s.factor_nonzeros = numeric->lnz + numeric->unz + numeric->nzoff;
      break;
    }
    case LinearSolver::gmres:
      if (block_jacobi_) {  // the preconditioner's Jacobians and block factorisations
        s.jac_evals = block_jacobi_->jacobian_evaluations();
        s.factorizations = block_jacobi_->factorizations();
        s.pattern_changes = block_jacobi_->pattern_changes();
      }
      break;
    case LinearSolver::automatic:
      break;
    case LinearSolver::reduced_klu:
    case LinearSolver::reduced_cg: {
      const NewtonStats& ns = newton_->stats();
      s.jac_evals = ns.jac_evals;
      s.factorizations = ns.factorizations;
      s.lin_fallbacks = ns.cg_fallbacks;
      s.matrix_nonzeros = ns.matrix_nonzeros;
      s.factor_nonzeros = ns.factor_nonzeros;
      s.pattern_changes = ns.pattern_changes;
      break;
    }
  }
}

void LinearSystem::build_klu_pattern() {
  const Index n = jac_.matrix().cols();
  const auto* outer = jac_.matrix().outerIndexPtr();
  const auto* inner = jac_.matrix().innerIndexPtr();
  bool all_diagonals = true;
  for (Index j = 0; j < n && all_diagonals; ++j) {
    all_diagonals = std::find(inner + outer[j], inner + outer[j + 1], j) != inner + outer[j + 1];
  }
  if (all_diagonals) {
    colptr_.assign(outer, outer + n + 1);
    rowind_.assign(inner, inner + nnz_);
    return;
  }
  // Insert the missing diagonal entries (in row order when the column is sorted).
  colptr_.assign(1, 0);
  rowind_.clear();
  slot_.resize(static_cast<std::size_t>(nnz_));
  for (Index j = 0; j < n; ++j) {
    const bool has_diag =
        std::find(inner + outer[j], inner + outer[j + 1], j) != inner + outer[j + 1];
    bool inserted = has_diag;
    for (auto k = outer[j]; k < outer[j + 1]; ++k) {
      if (!inserted && inner[k] > j) {
        rowind_.push_back(j);
        inserted = true;
      }
      slot_[static_cast<std::size_t>(k)] = static_cast<sunindextype>(rowind_.size());
      rowind_.push_back(inner[k]);
    }
    if (!inserted) rowind_.push_back(j);
    colptr_.push_back(static_cast<sunindextype>(rowind_.size()));
  }
}

void LinearSystem::follow_new_pattern(SUNMatrix A) {
  nnz_ = jac_.matrix().nonZeros();
  if (kind_ != LinearSolver::klu) return;  // dense: the values are scattered by the pattern
  build_klu_pattern();
  // A new pattern needs a new symbolic analysis: KLU's refactorisation keeps the old one.
  const sunindextype nnz = std::max<sunindextype>(colptr_.back(), 1);
  const int reinit = SM_NNZ_S(A) < nnz ? SUNKLU_REINIT_FULL : SUNKLU_REINIT_PARTIAL;
  if (SUNLinSol_KLUReInit(solver_.get(), A, nnz, reinit) != SUNLS_SUCCESS)
    throw SolverError("SUNLinSol_KLUReInit failed for a new Jacobian pattern");
}

void LinearSystem::fill(Real t, N_Vector y, SUNMatrix A) {
  const auto y_map = as_const_eigen(y);
  const Index n = sys_->size();
  if (kind_ == LinearSolver::dense && jac_.dense_source()) {  // straight into the SUNMatrix
    Eigen::Map<DenseMatrix> J(SM_DATA_D(A), n, n);
    sys_->dense_jacobian(t, y_map, J);
    return;
  }
  const std::int64_t generation = jac_.generation();
  jac_.evaluate(t, y_map);
  if (jac_.generation() != generation) follow_new_pattern(A);
  const auto* outer = jac_.matrix().outerIndexPtr();
  const auto* inner = jac_.matrix().innerIndexPtr();
  const Real* values = jac_.matrix().valuePtr();
  switch (kind_) {
    case LinearSolver::dense:
      SUNMatZero(A);
      for (Index j = 0; j < n; ++j) {
        Real* column = SM_COLUMN_D(A, j);
        for (auto k = outer[j]; k < outer[j + 1]; ++k) column[inner[k]] = values[k];
      }
      break;
    case LinearSolver::band:
      SUNMatZero(A);
      for (Index j = 0; j < n; ++j) {
        Real* column = SM_COLUMN_B(A, j);  // points at the diagonal entry of column j
        for (auto k = outer[j]; k < outer[j + 1]; ++k) column[inner[k] - j] = values[k];
      }
      break;
    case LinearSolver::klu: {
      const sunindextype nnz = colptr_.back();
      if (SM_NNZ_S(A) < nnz && SUNSparseMatrix_Reallocate(A, nnz) != 0) {
        throw SolverError("SUNSparseMatrix_Reallocate failed");
      }
      std::copy(colptr_.begin(), colptr_.end(), SM_INDEXPTRS_S(A));
      std::copy(rowind_.begin(), rowind_.end(), SM_INDEXVALS_S(A));
      Real* data = SM_DATA_S(A);
      if (slot_.empty()) {
        std::copy(values, values + nnz_, data);
      } else {
        std::fill(data, data + nnz, Real(0));
        for (Index k = 0; k < nnz_; ++k) data[slot_[static_cast<std::size_t>(k)]] = values[k];
      }
      break;
    }
    case LinearSolver::automatic:
    case LinearSolver::gmres:
    case LinearSolver::reduced_klu:
    case LinearSolver::reduced_cg:
      break;  // no SUNMatrix: never called
  }
}

}  // namespace ordo::sundials_detail
