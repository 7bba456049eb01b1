// SPDX-License-Identifier: BSD-3-Clause
// GrainSystem's analytic Jacobian: J = [[0, I], [K, C]] and the blocks K, C, with the pattern of
// the contacts at the state (the 3x3 block formulas are in ordo/scenes/grains.hpp).
#include <algorithm>
#include <stdexcept>

#include "ordo/scenes/grains.hpp"
#include "scenes/grain_contacts.hpp"

namespace ordo {
namespace {

using Matrix3 = Eigen::Matrix3d;
using Triplet = Eigen::Triplet<Real, std::int64_t>;

/// The stored value of M(row, col), which must be a structural entry of compressed M.
Real& entry(SparseMatrix& M, Index row, Index col) {
  const std::int64_t* inner = M.innerIndexPtr();
  const std::int64_t* begin = inner + M.outerIndexPtr()[col];
  const std::int64_t* end = inner + M.outerIndexPtr()[col + 1];
  const std::int64_t* it = std::lower_bound(begin, end, static_cast<std::int64_t>(row));
  if (it == end || *it != row) {
    throw std::invalid_argument("GrainSystem: the Jacobian matrix lacks entry (" +
                                std::to_string(row) + ", " + std::to_string(col) +
                                "): it does not have the pattern at this state");
  }
  return M.valuePtr()[it - inner];
}

void add_block(SparseMatrix& M, Index row0, Index col0, const Matrix3& block) {
  for (int b = 0; b < 3; ++b)
    for (int a = 0; a < 3; ++a) entry(M, row0 + a, col0 + b) += block(a, b);
}

/// The 3x3 blocks (i, i) and, for each pair, (i, j) and (j, i), at offsets (row0, col0).
void push_blocks(std::vector<Triplet>& t, const std::vector<std::pair<Index, Index>>& pairs,
                 Index n, Index row0, Index col0) {
  auto block = [&](Index r, Index c) {
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) t.emplace_back(row0 + 3 * r + a, col0 + 3 * c + b, 0.0);
  };
  for (Index i = 0; i < n; ++i) block(i, i);
  for (const auto& [i, j] : pairs) {
    block(i, j);
    block(j, i);
  }
}

void check_matrix(const SparseMatrix& M, Index rows) {
  if (M.rows() != rows || M.cols() != rows || !M.isCompressed())
    throw std::invalid_argument(
        "GrainSystem: the Jacobian matrix has the wrong size or is not compressed");
}

}  // namespace

void GrainSystem::build_block_pattern(SparseMatrix& K) const {
  const Index n = grain_count();
  std::vector<Triplet> t;
  t.reserve(9 * static_cast<std::size_t>(n) + 18 * pairs_.size());
  push_blocks(t, pairs_, n, 0, 0);
  K.resize(3 * n, 3 * n);
  K.setFromTriplets(t.begin(), t.end());
  K.makeCompressed();
}

void GrainSystem::build_full_pattern(SparseMatrix& J) const {
  const Index n = grain_count();
  const Index half = 3 * n;
  std::vector<Triplet> t;
  t.reserve(static_cast<std::size_t>(half) +
            2 * (9 * static_cast<std::size_t>(n) + 18 * pairs_.size()));
  for (Index r = 0; r < half; ++r) t.emplace_back(r, half + r, 0.0);
  push_blocks(t, pairs_, n, half, 0);     // K
  push_blocks(t, pairs_, n, half, half);  // C
  J.resize(2 * half, 2 * half);
  J.setFromTriplets(t.begin(), t.end());
  J.makeCompressed();
}

void GrainSystem::jacobian_pattern_at(Real, ConstVectorRef y, SparseMatrix& J) const {
  if (y.size() != size()) throw std::invalid_argument("GrainSystem: wrong state size");
  collect_pairs(y.data());
  build_full_pattern(J);
}

void GrainSystem::acceleration_jacobian_pattern_at(Real, ConstVectorRef y, SparseMatrix& K,
                                                   SparseMatrix& C) const {
  if (y.size() != size()) throw std::invalid_argument("GrainSystem: wrong state size");
  collect_pairs(y.data());
  build_block_pattern(K);
  C = K;
}

void GrainSystem::jacobian_pattern(SparseMatrix& J) const {
  jacobian_pattern_at(0, initial_state(), J);
}

void GrainSystem::acceleration_jacobian_pattern(SparseMatrix& K, SparseMatrix& C) const {
  acceleration_jacobian_pattern_at(0, initial_state(), K, C);
}

template <class AddBlock>
void GrainSystem::accumulate_blocks(ConstVectorRef y, const AddBlock& add) const {
  const Index n = grain_count();
  const auto inv_mass = [this](Index i) {
    return 1 / scene_.grains[static_cast<std::size_t>(i)].mass;
  };
  for_each_contact(
      y.data(), y.data() + 3 * n,
      [&](Index i, Index j, const Eigen::Vector3d& normal, Real l, const Eigen::Vector3d& w,
          const LawValue& value) {
        const Matrix3 nn = normal * normal.transpose();
        const Matrix3 P = Matrix3::Identity() - nn;
        const Matrix3 bx = -value.f_delta * nn - (value.f_rate / l) * normal * (P * w).transpose() +
                           (value.f / l) * P;
        const Matrix3 bv = -value.f_rate * nn;
        add(i, i, inv_mass(i) * bx, inv_mass(i) * bv);
        add(j, j, inv_mass(j) * bx, inv_mass(j) * bv);
        add(i, j, -inv_mass(i) * bx, -inv_mass(i) * bv);
        add(j, i, -inv_mass(j) * bx, -inv_mass(j) * bv);
      },
      [&](Index i, const Eigen::Vector3d& normal, const LawValue& value) {
        const Matrix3 nn = normal * normal.transpose();
        add(i, i, -inv_mass(i) * value.f_delta * nn, -inv_mass(i) * value.f_rate * nn);
      });
  if (scene_.drag > 0) {
    for (Index i = 0; i < n; ++i)
      add(i, i, Matrix3::Zero(), -scene_.drag * inv_mass(i) * Matrix3::Identity());
  }
}

void GrainSystem::jacobian(Real, ConstVectorRef y, SparseMatrix& J) const {
  const Index half = dofs();
  if (y.size() != size()) throw std::invalid_argument("GrainSystem: wrong state size");
  check_matrix(J, 2 * half);
  J.coeffs().setZero();
  for (Index r = 0; r < half; ++r) entry(J, r, half + r) = 1;
  accumulate_blocks(y, [&J, half](Index r, Index c, const Matrix3& bx, const Matrix3& bv) {
    add_block(J, half + 3 * r, 3 * c, bx);
    add_block(J, half + 3 * r, half + 3 * c, bv);
  });
}

void GrainSystem::acceleration_jacobian(Real, ConstVectorRef y, SparseMatrix& K,
                                        SparseMatrix& C) const {
  if (y.size() != size()) throw std::invalid_argument("GrainSystem: wrong state size");
  check_matrix(K, dofs());
  check_matrix(C, dofs());
  K.coeffs().setZero();
  C.coeffs().setZero();
  accumulate_blocks(y, [&K, &C](Index r, Index c, const Matrix3& bx, const Matrix3& bv) {
    add_block(K, 3 * r, 3 * c, bx);
    add_block(C, 3 * r, 3 * c, bv);
  });
}

}  // namespace ordo
