// SPDX-License-Identifier: BSD-3-Clause
// Neighbour search for particle systems whose interactions have a short range (grain contacts,
// SPH kernels): a cell list over a hashed grid, so that finding every close pair costs O(n) for
// n points at bounded density, with no bounding box to size (a stray particle far away costs one
// cell, not a grid up to it).
#pragma once

#include <cstdint>
#include <vector>

#include "ordo/core/types.hpp"

namespace ordo {

/// @brief Candidate pairs of n 3-D points: the points are binned into cubic cells of side `cell`
/// (at least the interaction range), and two points are candidates when their cells touch (the
/// same cell or one of the 26 around it). Every pair closer than `cell` is a candidate; the
/// caller tests the distance.
///
/// Cells are hashed into a table of at least 2 n buckets (Teschner et al. 2003); two cells that
/// share a bucket only add candidates, never lose one. The order of the pairs is a function of
/// the points alone (by i, then bucket, then j), so a force sum over it is reproducible.
///
/// Contract: build() allocates only when n grows past every earlier n; for_each_pair() does not
/// allocate. Not thread-safe (one instance per system, and a system is used by one thread).
class CellList {
 public:
  /// @brief Bins the points x[3 i], x[3 i + 1], x[3 i + 2], i < n. A coordinate that is NaN or
  /// beyond 2^61 cells goes to an edge cell (a diverging run stays a run that diverges).
  /// @throws std::invalid_argument if cell is not finite and > 0
  void build(const Real* x, Index n, Real cell);

  /// Calls visit(i, j) once for every candidate pair, i < j.
  template <class Visit>
  void for_each_pair(Visit&& visit) const {
    for (Index i = 0; i < n_; ++i) {
      const int buckets = neighbour_buckets(i);
      for (int b = 0; b < buckets; ++b) {
        const std::uint32_t bucket = around_[static_cast<std::size_t>(b)];
        for (std::uint32_t k = start_[bucket]; k < start_[bucket + 1]; ++k) {
          const Index j = items_[k];
          if (j > i) visit(i, j);
        }
      }
    }
  }

  Index size() const { return n_; }
  /// Number of buckets of the hash table (a power of two >= 2 n).
  std::size_t buckets() const { return start_.empty() ? 0 : start_.size() - 1; }

 private:
  /// Fills around_ with the distinct buckets of point i's cell and its 26 neighbours, sorted;
  /// returns how many.
  int neighbour_buckets(Index i) const;
  std::uint32_t bucket_of(std::int64_t cx, std::int64_t cy, std::int64_t cz) const;

  Index n_ = 0;
  std::uint32_t mask_ = 0;
  std::vector<std::int64_t> cell_;     ///< 3 integer cell coordinates per point
  std::vector<std::uint32_t> start_;   ///< bucket b holds items_[start_[b], start_[b + 1])
  std::vector<std::uint32_t> items_;   ///< point indices, by bucket, increasing within one
  std::vector<std::uint32_t> bucket_;  ///< bucket of each point (scratch of build())
  mutable std::uint32_t around_[27] = {};
};

}  // namespace ordo
