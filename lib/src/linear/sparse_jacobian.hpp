// SPDX-License-Identifier: BSD-3-Clause
// The analytic Jacobian of a system as a sparse matrix with a fixed pattern, from whichever form
// the system gives: its sparse jacobian() (or implicit_jacobian()) on jacobian_pattern()'s
// pattern, or its dense_jacobian() on the full pattern. Used by every consumer that needs CSC:
// KLU (ordo's NewtonSystem and SUNDIALS' klu), the reduced solvers and block-Jacobi.
#pragma once

#include <cstdint>

#include "ordo/core/ode_system.hpp"
#include "ordo/linear/newton_system.hpp"

namespace ordo::linear_detail {

/// @brief J = df/dy (part full) or the Jacobian of f_I (part implicit_part) on a fixed pattern.
///
/// Contract:
/// - init() builds the pattern once (allocating): jacobian_pattern()'s when the system has the
///   sparse Jacobian, otherwise (a dense_jacobian() only) all n x n entries. Decision: the full
///   pattern rather than the structural nonzeros of a first evaluation, because an entry that
///   is zero at t0 need not stay zero, and a pattern cut at t0 would drop it silently.
/// - evaluate() refills the values in place without allocating: a dense Jacobian is written
///   straight into the value array (column-major n x n is the CSC value order of the full
///   pattern); a sparse one must keep its pattern (SolverError otherwise).
class SparseJacobian {
 public:
  /// @throws InputError for a system without the Jacobian asked for, or a pattern of wrong size.
  void init(const OdeSystem& sys, JacobianPart part);
  /// @brief Refills the values at (t, y); for a system whose pattern follows the state, first
  /// follow_pattern(t, y).
  void evaluate(Real t, ConstVectorRef y);
  /// @brief For a system whose pattern follows the state (jacobian_pattern_varies()): rebuilds
  /// the pattern as jacobian_pattern_at(t, y) when jacobian_pattern_key(t, y) differs from the
  /// key of the pattern in use, or when no key is known yet (the pattern of init() is the one
  /// at the initial state, whose key is not known). Allocates only then.
  /// @return true when the pattern was rebuilt (false always for a fixed pattern)
  bool follow_pattern(Real t, ConstVectorRef y);
  /// Patterns built so far (init() and every rebuild): a consumer that derives a structure
  /// from the pattern (a KLU analysis) compares it before and after evaluate().
  std::int64_t generation() const { return generation_; }
  /// Rebuilds after the first evaluation's: the pattern changes of a run.
  std::int64_t changes() const { return rebuilds_ > 0 ? rebuilds_ - 1 : 0; }
  bool varies() const { return varies_; }
  const SparseMatrix& matrix() const { return J_; }
  /// True when the values come from dense_jacobian().
  bool dense_source() const { return dense_; }

 private:
  const OdeSystem* sys_ = nullptr;
  JacobianPart part_ = JacobianPart::full;
  bool dense_ = false;
  SparseMatrix J_;
  Index nnz_ = 0;
  bool varies_ = false;
  bool key_known_ = false;
  std::uint64_t key_ = 0;
  std::int64_t generation_ = 0;
  std::int64_t rebuilds_ = 0;
};

/// @brief True when sys has an analytic Jacobian of the part: for full, a sparse or dense J; for
/// implicit_part, the sparse implicit_jacobian() (there is no dense Jacobian of f_I).
bool has_jacobian_of(const OdeSystem& sys, JacobianPart part);

}  // namespace ordo::linear_detail
