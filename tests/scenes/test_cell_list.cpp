// SPDX-License-Identifier: BSD-3-Clause
// ordo::CellList against brute force: every pair closer than the cell side is a candidate, each
// candidate pair comes once with i < j, on clustered, spread-out (bucket-sharing), negative and
// planar point sets; a NaN or huge coordinate neither throws nor hides the other pairs.
#define BOOST_TEST_MODULE cell_list
#include "ordo/scenes/cell_list.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <utility>
#include <vector>

using ordo::Index;
using ordo::Real;

namespace {

using Pairs = std::set<std::pair<Index, Index>>;

/// The candidates of a CellList, checked for order and uniqueness on the way.
Pairs candidates(const std::vector<Real>& x, Real cell) {
  ordo::CellList list;
  list.build(x.data(), static_cast<Index>(x.size() / 3), cell);
  Pairs found;
  bool ordered = true, unique = true;
  list.for_each_pair([&](Index i, Index j) {
    ordered = ordered && i < j;
    unique = found.insert({i, j}).second && unique;
  });
  BOOST_TEST(ordered);
  BOOST_TEST(unique);
  return found;
}

/// Pairs closer than r, by brute force (NaN distances are not close).
Pairs close_pairs(const std::vector<Real>& x, Real r) {
  Pairs close;
  const auto n = static_cast<Index>(x.size() / 3);
  for (Index i = 0; i < n; ++i)
    for (Index j = i + 1; j < n; ++j) {
      Real d2 = 0;
      for (Index k = 0; k < 3; ++k) d2 += std::pow(x[3 * i + k] - x[3 * j + k], 2);
      if (d2 < r * r) close.insert({i, j});
    }
  return close;
}

void require_superset(const Pairs& found, const Pairs& close) {
  for (const auto& p : close)
    BOOST_TEST(found.count(p) == 1u, "pair " << p.first << "," << p.second << " missed");
}

std::vector<Real> random_points(std::size_t n, Real lo, Real hi, bool planar, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<Real> u(lo, hi);
  std::vector<Real> x(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < 3; ++k) x[3 * i + k] = planar && k == 1 ? 0 : u(rng);
  return x;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(cell_list)

BOOST_AUTO_TEST_CASE(finds_every_close_pair_once) {
  // dense (many points per cell), sparse (most buckets shared by far-apart cells: the table has
  // 2n buckets for a box of 1e6 cells), negative coordinates, and a plane (y = 0, SPH in 2-D)
  struct Case {
    std::size_t n;
    Real lo, hi, cell;
    bool planar;
  };
  for (const Case& c : {Case{400, 0, 1, 0.2, false}, Case{400, -50, 50, 1, false},
                        Case{300, -3, -1, 0.25, true}, Case{1000, 0, 10, 0.3, false}}) {
    const auto x = random_points(c.n, c.lo, c.hi, c.planar, static_cast<unsigned>(c.n));
    const Pairs found = candidates(x, c.cell);
    require_superset(found, close_pairs(x, c.cell));
  }
}

BOOST_AUTO_TEST_CASE(a_nan_or_huge_coordinate_does_not_throw_or_hide_pairs) {
  auto x = random_points(200, 0, 1, false, 7);
  const Pairs expected = close_pairs(x, 0.2);
  x.push_back(std::numeric_limits<Real>::quiet_NaN());  // point 200: a diverged grain
  x.push_back(0.5);
  x.push_back(0.5);
  x.push_back(1e300);  // point 201: far beyond any cell index
  x.push_back(-1e300);
  x.push_back(std::numeric_limits<Real>::infinity());
  const Pairs found = candidates(x, 0.2);
  require_superset(found, expected);
}

BOOST_AUTO_TEST_CASE(a_bad_cell_side_is_refused) {
  ordo::CellList list;
  const std::vector<Real> x{0, 0, 0};
  for (const Real cell : {0.0, -1.0, std::numeric_limits<Real>::quiet_NaN()})
    BOOST_CHECK_THROW(list.build(x.data(), 1, cell), std::invalid_argument);
}

BOOST_AUTO_TEST_SUITE_END()
