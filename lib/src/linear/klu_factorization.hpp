// SPDX-License-Identifier: BSD-3-Clause
// KLU (SuiteSparse) on a fixed CSC pattern: symbolic analysis once, the first numeric
// factorisation, refactorisations with the same pivot order after (a full factorisation again
// when the refactored matrix is ill-conditioned), and solves in place.
#pragma once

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
  /// @brief Numeric factorisation of the values (refactorisation after the first).
  /// @return false when the matrix is singular to working precision.
  bool factor(const Real* values);
  /// @brief b = A^{-1} b with the last factorisation.
  void solve(Real* b);
  /// Nonzeros of L + U + the off-diagonal blocks (0 before the first factorisation).
  std::int64_t factor_nonzeros() const;
  std::int64_t factorizations() const { return factorizations_; }

 private:
  void release() noexcept;

  struct Klu;  // klu_l_common and the symbolic/numeric objects, kept out of this header
  Klu* klu_;
  void* symbolic_ = nullptr;
  void* numeric_ = nullptr;
  Index n_ = 0;
  const std::int64_t* colptr_ = nullptr;
  const std::int64_t* rowind_ = nullptr;
  std::int64_t factorizations_ = 0;
};

}  // namespace ordo::linear_detail
