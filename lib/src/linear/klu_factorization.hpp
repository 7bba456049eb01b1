// SPDX-License-Identifier: BSD-3-Clause
// KLU (SuiteSparse) on a fixed CSC pattern: symbolic analysis once, the first numeric
// factorisation, refactorisations with the same pivot order after (a full factorisation again
// when the refactored matrix is ill-conditioned), and solves in place; real values (klu_l_*) or
// complex ones (klu_zl_*, the complex systems of the collocation methods) on the same pattern.
#pragma once

#include <complex>
#include <cstdint>

#include "ordo/core/types.hpp"
#include "ordo/linear/newton_system.hpp"

namespace ordo::linear_detail {

/// @brief Sparse LU of an n x n matrix with the pattern given to analyze().
///
/// The pattern arrays (column starts, row indices, values) belong to the caller and must stay in
/// place; factor() reads the values at the time of the call.
class KluFactorization {
 public:
  KluFactorization();
  ~KluFactorization();
  KluFactorization(const KluFactorization&) = delete;
  KluFactorization& operator=(const KluFactorization&) = delete;

  /// @brief Symbolic analysis of the pattern (once per pattern; drops any earlier one).
  /// @throws SolverError if KLU fails (out of memory, invalid pattern).
  void analyze(Index n, const std::int64_t* colptr, const std::int64_t* rowind,
               KluOrdering ordering);
  bool analyzed() const { return symbolic_ != nullptr; }
  /// Drops the analysis and the factors (a new pattern is coming: analyze() it).
  void reset() noexcept { release(); }
  /// @brief Numeric factorisation of the values (refactorisation after the first).
  /// @return false when the matrix is singular to working precision.
  bool factor(const Real* values);
  /// @brief The same for complex values (KLU's klu_zl_* routines); one object factors either
  /// real or complex values: switching drops the other's numeric factorisation.
  bool factor(const std::complex<Real>* values);
  /// @brief b = A^{-1} b with the last factorisation (real values).
  void solve(Real* b);
  /// @brief b = A^{-1} b with the last factorisation (complex values).
  void solve(std::complex<Real>* b);
  /// Nonzeros of L + U + the off-diagonal blocks (0 before the first factorisation).
  std::int64_t factor_nonzeros() const;
  std::int64_t factorizations() const { return factorizations_; }

 private:
  void release() noexcept;
  void release_numeric() noexcept;
  /// x: n real values, or n complex ones as 2n interleaved doubles (complex_values).
  bool factor_values(double* x, bool complex_values);
  void solve_values(double* b, bool complex_values);

  struct Klu;  // klu_l_common and the symbolic/numeric objects, kept out of this header
  Klu* klu_;
  void* symbolic_ = nullptr;
  void* numeric_ = nullptr;
  Index n_ = 0;
  const std::int64_t* colptr_ = nullptr;
  const std::int64_t* rowind_ = nullptr;
  std::int64_t factorizations_ = 0;
  bool numeric_complex_ = false;  // numeric_ holds complex factors
};

}  // namespace ordo::linear_detail
