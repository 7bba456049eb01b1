// SPDX-License-Identifier: BSD-3-Clause
// Linear solvers of the SUNDIALS adapters: dense, band and KLU on a SUNMatrix filled from ordo's
// sparse Jacobian (or by SUNDIALS' difference quotients), and matrix-free GMRES.
#include "sundials/detail/linear_system.hpp"

#include <algorithm>
#include <array>
#include <string>

#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "ordo/core/errors.hpp"
#include "sundials/detail/check.hpp"

namespace ordo::sundials_detail {
namespace {

constexpr std::array<std::string_view, 4> linsol_ids = {"dense", "band", "klu", "gmres"};

/// KLU fill-reducing ordering: 0 = AMD (SUNDIALS' default is 1 = COLAMD; AMD gives about half
/// the fill and 3x faster factorisations on ordo's cloth Jacobians).
constexpr int klu_ordering_amd = 0;

std::string joined_linsol_names() {
  std::string s;
  for (auto id : linsol_ids) {
    if (!s.empty()) s += ", ";
    s += id;
  }
  return s;
}

}  // namespace

std::string_view to_string(Linsol kind) { return linsol_ids[static_cast<std::size_t>(kind)]; }

std::vector<std::string> linsol_names() { return {linsol_ids.begin(), linsol_ids.end()}; }

void validate_linsol_name(std::string_view name, std::string_view method) {
  if (name.empty()) return;
  if (std::find(linsol_ids.begin(), linsol_ids.end(), name) == linsol_ids.end()) {
    throw InputError("--linsol " + std::string(name) + ": unknown linear solver for " +
                     std::string(method) + " (valid: " + joined_linsol_names() + ")");
  }
}

Linsol resolve_linsol(std::string_view name, const OdeSystem& sys, std::string_view method) {
  validate_linsol_name(name, method);
  if (name.empty()) return sys.has_jacobian() ? Linsol::klu : Linsol::dense;
  const auto kind = static_cast<Linsol>(std::find(linsol_ids.begin(), linsol_ids.end(), name) -
                                        linsol_ids.begin());
  if (kind == Linsol::klu && !sys.has_jacobian()) {
    throw InputError("--linsol klu needs an analytic Jacobian; system " + std::string(sys.name()) +
                     " has none");
  }
  return kind;
}

void LinearSystem::reset() noexcept {
  solver_.reset();
  matrix_.reset();
}

void LinearSystem::create(Linsol kind, const OdeSystem& sys, JacobianOf which, N_Vector y,
                          SUNContext ctx, std::string_view method) {
  reset();
  kind_ = kind;
  sys_ = &sys;
  which_ = which;
  const auto n = static_cast<sunindextype>(sys.size());
  const bool has_jac = sys.has_jacobian();
  analytic_ = has_jac && kind != Linsol::gmres;

  jac_ = SparseMatrix();
  nnz_ = 0;
  colptr_.clear();
  rowind_.clear();
  slot_.clear();
  if (has_jac && kind != Linsol::gmres) {
    sys.jacobian_pattern(jac_);
    jac_.makeCompressed();  // a no-op for a pattern that follows the contract
    if (jac_.rows() != sys.size() || jac_.cols() != sys.size()) {
      throw InputError("system " + std::string(sys.name()) + ": jacobian_pattern() is " +
                       std::to_string(jac_.rows()) + " x " + std::to_string(jac_.cols()) +
                       ", expected " + std::to_string(n) + " x " + std::to_string(n));
    }
    nnz_ = jac_.nonZeros();
  }

  switch (kind) {
    case Linsol::dense:
      matrix_.reset(SUNDenseMatrix(n, n, ctx));
      check_created(matrix_.get(), "SUNDenseMatrix", method);
      solver_.reset(SUNLinSol_Dense(y, matrix_.get(), ctx));
      check_created(solver_.get(), "SUNLinSol_Dense", method);
      break;
    case Linsol::band: {
      sunindextype mu = n > 0 ? n - 1 : 0;
      sunindextype ml = mu;
      if (has_jac) {  // bandwidths of the pattern
        mu = 0;
        ml = 0;
        const auto* outer = jac_.outerIndexPtr();
        const auto* inner = jac_.innerIndexPtr();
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
      break;
    }
    case Linsol::klu: {
      build_klu_pattern();
      matrix_.reset(SUNSparseMatrix(n, n, std::max<sunindextype>(colptr_.back(), 1), CSC_MAT, ctx));
      check_created(matrix_.get(), "SUNSparseMatrix", method);
      solver_.reset(SUNLinSol_KLU(y, matrix_.get(), ctx));
      check_created(solver_.get(), "SUNLinSol_KLU", method);
      Diagnostics no_messages;  // SUNLinSol functions report through their flag only
      check(SUNLinSol_KLUSetOrdering(solver_.get(), klu_ordering_amd), "SUNLinSol_KLUSetOrdering",
            method, plain_flag_name, no_messages);
      break;
    }
    case Linsol::gmres:
      solver_.reset(SUNLinSol_SPGMR(y, SUN_PREC_NONE, 0, ctx));  // maxl 0: SUNDIALS' default, 5
      check_created(solver_.get(), "SUNLinSol_SPGMR", method);
      break;
  }
}

void LinearSystem::build_klu_pattern() {
  const Index n = jac_.cols();
  const auto* outer = jac_.outerIndexPtr();
  const auto* inner = jac_.innerIndexPtr();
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

void LinearSystem::fill(Real t, N_Vector y, SUNMatrix A) {
  const auto y_map = as_const_eigen(y);
  if (which_ == JacobianOf::f) {
    sys_->jacobian(t, y_map, jac_);
  } else {
    sys_->implicit_jacobian(t, y_map, jac_);
  }
  if (!jac_.isCompressed() || jac_.nonZeros() != nnz_) {
    throw SolverError("system " + std::string(sys_->name()) +
                      ": jacobian() changed the pattern given by jacobian_pattern()");
  }
  const Index n = jac_.cols();
  const auto* outer = jac_.outerIndexPtr();
  const auto* inner = jac_.innerIndexPtr();
  const Real* values = jac_.valuePtr();
  switch (kind_) {
    case Linsol::dense:
      SUNMatZero(A);
      for (Index j = 0; j < n; ++j) {
        Real* column = SM_COLUMN_D(A, j);
        for (auto k = outer[j]; k < outer[j + 1]; ++k) column[inner[k]] = values[k];
      }
      break;
    case Linsol::band:
      SUNMatZero(A);
      for (Index j = 0; j < n; ++j) {
        Real* column = SM_COLUMN_B(A, j);  // points at the diagonal entry of column j
        for (auto k = outer[j]; k < outer[j + 1]; ++k) column[inner[k] - j] = values[k];
      }
      break;
    case Linsol::klu: {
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
    case Linsol::gmres:
      break;  // matrix-free: never called
  }
}

}  // namespace ordo::sundials_detail
