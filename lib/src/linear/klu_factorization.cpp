// SPDX-License-Identifier: BSD-3-Clause
// KluFactorization: KLU's long-index interface (klu_l_*), the index type of ordo::SparseMatrix.
#include "linear/klu_factorization.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include <klu.h>

#include "ordo/core/errors.hpp"

namespace ordo::linear_detail {

static_assert(std::is_same_v<SuiteSparse_long, std::int64_t>,
              "KLU's SuiteSparse_long must be ordo::SparseMatrix's index type");

namespace {
/// Below this reciprocal condition estimate a refactorisation (old pivots) is redone from
/// scratch: the threshold SUNDIALS' KLU solver uses, unit round-off^(2/3).
const double rcond_threshold = std::pow(std::numeric_limits<double>::epsilon(), 2.0 / 3.0);

SuiteSparse_long* mutable_index(const std::int64_t* p) {
  return const_cast<SuiteSparse_long*>(p);  // KLU does not write the pattern; its API lacks const
}

/// KLU's out-of-memory status as ordo::OutOfMemory (issue 12: every allocation failure is one).
void throw_if_out_of_memory(int status, const char* what, std::int64_t n) {
  if (status == KLU_OUT_OF_MEMORY) {
    throw OutOfMemory(std::string(what) + " of a " + std::to_string(n) + " x " + std::to_string(n) +
                      " matrix");
  }
}
}  // namespace

struct KluFactorization::Klu {
  klu_l_common common;
};

KluFactorization::KluFactorization() : klu_(new Klu) { klu_l_defaults(&klu_->common); }

KluFactorization::~KluFactorization() {
  release();
  delete klu_;
}

void KluFactorization::release_numeric() noexcept {
  if (numeric_ == nullptr) return;
  auto* numeric = static_cast<klu_l_numeric*>(numeric_);
  if (numeric_complex_) {
    klu_zl_free_numeric(&numeric, &klu_->common);
  } else {
    klu_l_free_numeric(&numeric, &klu_->common);
  }
  numeric_ = nullptr;
}

void KluFactorization::release() noexcept {
  release_numeric();
  if (symbolic_ != nullptr) {
    auto* symbolic = static_cast<klu_l_symbolic*>(symbolic_);
    klu_l_free_symbolic(&symbolic, &klu_->common);
    symbolic_ = nullptr;
  }
}

void KluFactorization::analyze(Index n, const std::int64_t* colptr, const std::int64_t* rowind,
                               KluOrdering ordering) {
  release();
  klu_->common.ordering = ordering == KluOrdering::amd ? 0 : 1;
  n_ = n;
  colptr_ = colptr;
  rowind_ = rowind;
  symbolic_ = klu_l_analyze(n, mutable_index(colptr), mutable_index(rowind), &klu_->common);
  if (symbolic_ == nullptr) {
    throw_if_out_of_memory(klu_->common.status, "KLU symbolic analysis", n);
    throw SolverError("KLU symbolic analysis failed (status " +
                      std::to_string(klu_->common.status) + ")");
  }
}

bool KluFactorization::factor(const Real* values) {
  return factor_values(const_cast<double*>(values), false);  // read only, as the pattern
}

bool KluFactorization::factor(const std::complex<Real>* values) {
  // std::complex<double> is laid out as double[2] (its array-oriented access guarantee): KLU's
  // interleaved complex format.
  return factor_values(reinterpret_cast<double*>(const_cast<std::complex<Real>*>(values)), true);
}

bool KluFactorization::factor_values(double* x, bool complex_values) {
  if (symbolic_ == nullptr) throw SolverError("KLU: factor() before analyze()");
  auto* symbolic = static_cast<klu_l_symbolic*>(symbolic_);
  auto* colptr = mutable_index(colptr_);
  auto* rowind = mutable_index(rowind_);
  klu_l_common* common = &klu_->common;
  if (numeric_ != nullptr && numeric_complex_ != complex_values) release_numeric();
  if (numeric_ != nullptr) {
    auto* numeric = static_cast<klu_l_numeric*>(numeric_);
    const bool refactored = complex_values
                                ? klu_zl_refactor(colptr, rowind, x, symbolic, numeric, common) != 0
                                : klu_l_refactor(colptr, rowind, x, symbolic, numeric, common) != 0;
    const bool conditioned = refactored &&
                             (complex_values ? klu_zl_rcond(symbolic, numeric, common)
                                             : klu_l_rcond(symbolic, numeric, common)) != 0 &&
                             common->rcond >= rcond_threshold;
    if (conditioned) {
      ++factorizations_;
      return true;
    }
    release_numeric();  // pivots gone stale: factor afresh
  }
  numeric_ = complex_values ? klu_zl_factor(colptr, rowind, x, symbolic, common)
                            : klu_l_factor(colptr, rowind, x, symbolic, common);
  numeric_complex_ = complex_values;
  ++factorizations_;
  if (numeric_ == nullptr) {
    if (common->status == KLU_SINGULAR) return false;
    throw_if_out_of_memory(common->status, "KLU numeric factorisation", n_);
    throw SolverError("KLU numeric factorisation failed (status " + std::to_string(common->status) +
                      ")");
  }
  return true;
}

void KluFactorization::solve(Real* b) { solve_values(b, false); }

void KluFactorization::solve(std::complex<Real>* b) {
  solve_values(reinterpret_cast<double*>(b), true);
}

void KluFactorization::solve_values(double* b, bool complex_values) {
  if (numeric_ == nullptr || numeric_complex_ != complex_values)
    throw SolverError("KLU: solve() without a factorisation");
  auto* symbolic = static_cast<klu_l_symbolic*>(symbolic_);
  auto* numeric = static_cast<klu_l_numeric*>(numeric_);
  const auto solved = complex_values ? klu_zl_solve(symbolic, numeric, n_, 1, b, &klu_->common)
                                     : klu_l_solve(symbolic, numeric, n_, 1, b, &klu_->common);
  if (solved == 0)
    throw SolverError("KLU solve failed (status " + std::to_string(klu_->common.status) + ")");
}

std::int64_t KluFactorization::factor_nonzeros() const {
  if (numeric_ == nullptr) return 0;
  const auto* numeric = static_cast<const klu_l_numeric*>(numeric_);
  return numeric->lnz + numeric->unz + numeric->nzoff;
}

}  // namespace ordo::linear_detail
