// SPDX-License-Identifier: BSD-3-Clause
// SparseJacobian: a system's sparse or dense analytic Jacobian on one fixed CSC pattern.
#include "linear/sparse_jacobian.hpp"

#include <string>
#include <vector>

#include "ordo/core/errors.hpp"

namespace ordo::linear_detail {

bool has_jacobian_of(const OdeSystem& sys, JacobianPart part) {
  return part == JacobianPart::full ? has_full_jacobian(sys) : sys.has_jacobian();
}

void SparseJacobian::init(const OdeSystem& sys, JacobianPart part) {
  sys_ = &sys;
  part_ = part;
  const Index n = sys.size();
  if (!has_jacobian_of(sys, part)) {
    throw InputError("system " + std::string(sys.name()) + " has no analytic Jacobian" +
                     (part == JacobianPart::full ? "" : " of its implicit part"));
  }
  dense_ = !sys.has_jacobian();
  J_ = SparseMatrix();
  if (dense_) {
    using StorageIndex = SparseMatrix::StorageIndex;
    std::vector<StorageIndex> outer(static_cast<std::size_t>(n) + 1);
    std::vector<StorageIndex> inner(static_cast<std::size_t>(n * n));
    for (Index j = 0; j <= n; ++j) outer[static_cast<std::size_t>(j)] = j * n;
    for (Index k = 0; k < n * n; ++k) inner[static_cast<std::size_t>(k)] = k % n;
    std::vector<Real> zeros(inner.size(), Real(0));
    J_ = Eigen::Map<const SparseMatrix>(n, n, n * n, outer.data(), inner.data(), zeros.data());
  } else {
    sys.jacobian_pattern(J_);
    J_.makeCompressed();  // a no-op for a pattern that follows the contract
  }
  if (J_.rows() != n || J_.cols() != n) {
    throw InputError("system " + std::string(sys.name()) + ": jacobian_pattern() is " +
                     std::to_string(J_.rows()) + " x " + std::to_string(J_.cols()) + ", expected " +
                     std::to_string(n) + " x " + std::to_string(n));
  }
  nnz_ = J_.nonZeros();
  varies_ = !dense_ && sys.jacobian_pattern_varies();
  key_known_ = false;
  ++generation_;
  rebuilds_ = 0;
}

bool SparseJacobian::follow_pattern(Real t, ConstVectorRef y) {
  if (!varies_) return false;
  const std::uint64_t key = sys_->jacobian_pattern_key(t, y);
  if (key_known_ && key == key_) return false;
  sys_->jacobian_pattern_at(t, y, J_);
  J_.makeCompressed();
  const Index n = sys_->size();
  if (J_.rows() != n || J_.cols() != n) {
    throw SolverError("system " + std::string(sys_->name()) + ": jacobian_pattern_at() is " +
                      std::to_string(J_.rows()) + " x " + std::to_string(J_.cols()) +
                      ", expected " + std::to_string(n) + " x " + std::to_string(n));
  }
  nnz_ = J_.nonZeros();
  key_ = key;
  key_known_ = true;
  ++generation_;
  ++rebuilds_;
  return true;
}

void SparseJacobian::evaluate(Real t, ConstVectorRef y) {
  if (dense_) {
    const Index n = J_.rows();
    Eigen::Map<DenseMatrix> values(J_.valuePtr(), n, n);
    sys_->dense_jacobian(t, y, values);
    return;
  }
  follow_pattern(t, y);
  if (part_ == JacobianPart::full) {
    sys_->jacobian(t, y, J_);
  } else {
    sys_->implicit_jacobian(t, y, J_);
  }
  if (!J_.isCompressed() || J_.nonZeros() != nnz_ || J_.rows() != J_.cols()) {
    throw SolverError("system " + std::string(sys_->name()) +
                      ": jacobian() changed the pattern given by jacobian_pattern()");
  }
}

}  // namespace ordo::linear_detail
