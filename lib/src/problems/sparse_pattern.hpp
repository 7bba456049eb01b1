// SPDX-License-Identifier: BSD-3-Clause
// Private helpers for systems with a fixed sparse Jacobian pattern: build a CSC pattern from its
// arrays, and check that a matrix handed to jacobian() still has the pattern before refilling it.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "ordo/core/types.hpp"

namespace ordo::detail {

/// @brief J = the n x n CSC matrix with the given column starts and row indices, values zero.
inline void set_pattern(SparseMatrix& J, Index n,
                        const std::vector<SparseMatrix::StorageIndex>& outer,
                        const std::vector<SparseMatrix::StorageIndex>& inner) {
  std::vector<Real> values(inner.size(), Real(0));
  J = Eigen::Map<const SparseMatrix>(n, n, static_cast<Index>(inner.size()), outer.data(),
                                     inner.data(), values.data());
}

/// @brief Throws std::invalid_argument unless J is n x n, compressed, with nnz entries.
inline void require_pattern(const SparseMatrix& J, Index n, Index nnz, std::string_view who) {
  if (J.rows() != n || J.cols() != n || !J.isCompressed() || J.nonZeros() != nnz) {
    throw std::invalid_argument(std::string(who) +
                                ": the matrix does not have the pattern of jacobian_pattern()");
  }
}

}  // namespace ordo::detail
