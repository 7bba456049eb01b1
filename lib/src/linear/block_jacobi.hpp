// SPDX-License-Identifier: BSD-3-Clause
// Block-Jacobi preconditioner P = blockdiag(I - gamma J) from a system's analytic Jacobian: for a
// second-order system of 3D particles (y = [x; v], dofs a multiple of 3) one 6x6 block per
// particle (its x and v), otherwise the diagonal. The blocks are LU-factored at setup; a solve
// applies P^{-1} block by block. SUNDIALS' GMRES uses it as its left preconditioner.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/LU>

#include "linear/sparse_jacobian.hpp"
#include "ordo/core/ode_system.hpp"

namespace ordo::linear_detail {

/// @brief blockdiag(I - gamma J) of one system, factored.
///
/// Contract: the constructor sizes everything (allocating) and throws InputError without an
/// analytic Jacobian of the part; setup() and solve() allocate nothing (the blocks are at most
/// 6x6, held in fixed-capacity matrices).
class BlockJacobi {
 public:
  BlockJacobi(const OdeSystem& sys, JacobianPart part);

  /// @brief Factors the blocks for gamma, with J evaluated at (t, y) unless reuse_jacobian (and
  /// a J was evaluated before).
  /// @param[out] evaluated true when J was evaluated
  /// @return false when a block is singular to working precision
  bool setup(Real t, ConstVectorRef y, Real gamma, bool reuse_jacobian, bool& evaluated);
  /// z = P^{-1} r (r and z may not alias).
  void solve(ConstVectorRef r, VectorRef z) const;

  Index block_size() const { return block_; }
  std::int64_t jacobian_evaluations() const { return evaluations_; }
  /// Jacobian pattern changes (a system whose pattern follows the state).
  std::int64_t pattern_changes() const { return jac_.changes(); }
  std::int64_t factorizations() const { return factorizations_; }

 private:
  using Block = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  using BlockVector = Eigen::Matrix<Real, Eigen::Dynamic, 1, 0, 6, 1>;

  SparseJacobian jac_;
  Index block_ = 1;
  std::vector<Index> unknown_;   ///< block b's unknowns: unknown_[b * block_ + i]
  std::vector<Index> block_of_;  ///< per unknown: its block
  std::vector<Index> slot_of_;   ///< per unknown: its place in the block
  std::vector<Block> blocks_;
  std::vector<Eigen::PartialPivLU<Block>> lu_;
  bool jacobian_valid_ = false;
  std::int64_t evaluations_ = 0;
  std::int64_t factorizations_ = 0;
};

}  // namespace ordo::linear_detail
