// SPDX-License-Identifier: BSD-3-Clause
// CellList: binning by a counting sort over hashed cells; neighbour buckets deduplicated so that
// no pair is visited twice when two neighbouring cells share a bucket.
#include "ordo/scenes/cell_list.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ordo {

std::uint32_t CellList::bucket_of(std::int64_t cx, std::int64_t cy, std::int64_t cz) const {
  // The three large primes of Teschner et al. (2003), on unsigned arithmetic (wraps, no UB).
  const auto h = (static_cast<std::uint64_t>(cx) * 73856093u) ^
                 (static_cast<std::uint64_t>(cy) * 19349663u) ^
                 (static_cast<std::uint64_t>(cz) * 83492791u);
  return static_cast<std::uint32_t>((h ^ (h >> 29)) & mask_);
}

void CellList::build(const Real* x, Index n, Real cell) {
  if (!(std::isfinite(cell) && cell > 0))
    throw std::invalid_argument("CellList: the cell side must be finite and > 0");  // a bug
  n_ = n;
  const auto un = static_cast<std::size_t>(n);
  std::size_t table = 16;
  while (table < 2 * un) table *= 2;
  mask_ = static_cast<std::uint32_t>(table - 1);
  cell_.resize(3 * un);
  bucket_.resize(un);
  items_.resize(un);
  start_.assign(table + 1, 0);
  const Real inv = 1 / cell;
  for (std::size_t i = 0; i < un; ++i) {
    for (std::size_t d = 0; d < 3; ++d) {
      Real c = std::floor(x[3 * i + d] * inv);
      // |c| <= 2^61 keeps the neighbour offsets (c +- 1) and the hash free of overflow. A
      // coordinate beyond (or NaN: a diverging run) goes to an edge cell: its pairs are still
      // candidates, their distance tests fail or give NaN forces, and the run loop reports the
      // divergence instead of an exception from the neighbour search.
      if (!(std::abs(c) <= 0x1p61)) c = std::isnan(c) ? 0 : std::copysign(0x1p61, c);
      cell_[3 * i + d] = static_cast<std::int64_t>(c);
    }
    bucket_[i] = bucket_of(cell_[3 * i], cell_[3 * i + 1], cell_[3 * i + 2]);
    ++start_[bucket_[i] + 1];
  }
  for (std::size_t b = 0; b < table; ++b) start_[b + 1] += start_[b];
  // Stable counting sort: within a bucket the points stay in increasing order.
  std::vector<std::uint32_t>& next = bucket_;  // reused: bucket_[i] becomes i's slot
  for (std::size_t i = 0; i < un; ++i) {
    const std::uint32_t b = next[i];
    next[i] = start_[b]++;
  }
  for (std::size_t b = table; b > 0; --b) start_[b] = start_[b - 1];
  start_[0] = 0;
  for (std::size_t i = 0; i < un; ++i) items_[next[i]] = static_cast<std::uint32_t>(i);
}

int CellList::neighbour_buckets(Index i) const {
  const std::int64_t* c = &cell_[3 * static_cast<std::size_t>(i)];
  int count = 0;
  for (std::int64_t dx = -1; dx <= 1; ++dx)
    for (std::int64_t dy = -1; dy <= 1; ++dy)
      for (std::int64_t dz = -1; dz <= 1; ++dz)
        around_[count++] = bucket_of(c[0] + dx, c[1] + dy, c[2] + dz);
  std::sort(around_, around_ + count);
  return static_cast<int>(std::unique(around_, around_ + count) - around_);
}

}  // namespace ordo
