// SPDX-License-Identifier: BSD-3-Clause
// The cost per grain of GrainSystem's right-hand side and of the neighbour search alone
// (CellList build and pair sweep) on a packed block of 1e3, 1e4 and 1e5 grains resting on the
// ground: O(n) means a flat time per grain. validation/bench/grain_ratios.py runs it with
// repetitions and prints the times per grain and the ratio max / min (docs/grains.md).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>

#include "ordo/scenes/cell_list.hpp"
#include "ordo/scenes/grains.hpp"

namespace {

using ordo::Index;
using ordo::Real;

/// A cube of about n grains (radius 1 cm, radii 0.9..1.1 r by the golden-ratio sequence) on a
/// simple cubic lattice of pitch 1.9 r, so that each grain overlaps its six lattice neighbours
/// (a packed pile: ~3 contacts per grain), on the ground plane z = 0.
ordo::GrainScene packed_block(Index n) {
  constexpr Real r = 0.01;
  const auto side = static_cast<Index>(std::lround(std::cbrt(static_cast<Real>(n))));
  ordo::GrainScene s;
  for (Index i = 0; i < side * side * side; ++i) {
    const Real frac = std::fmod(static_cast<Real>(i) * 0.6180339887498949, 1.0);
    const Real radius = r * (0.95 + 0.1 * frac);
    const Eigen::Vector3d x{1.9 * r * static_cast<Real>(i % side),
                            1.9 * r * static_cast<Real>((i / side) % side),
                            r + 1.9 * r * static_cast<Real>(i / (side * side))};
    s.grains.push_back({x, Eigen::Vector3d::Zero(), radius, 0.01});
  }
  s.planes = {{{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}}};
  s.contact.stiffness = 1e4;
  s.contact.damping_ratio = 0.5;
  return s;
}

void set_per_grain(benchmark::State& state, Index grains, std::int64_t contacts) {
  state.counters["grains"] = static_cast<double>(grains);
  state.counters["contacts"] = static_cast<double>(contacts);
  // Seconds per grain and evaluation (kIsRate | kInvert: time / (iterations * grains)).
  state.counters["per_grain"] = benchmark::Counter(
      static_cast<double>(grains),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void grains_rhs(benchmark::State& state) {
  const ordo::GrainSystem sys(packed_block(state.range(0)));
  ordo::Vector y = sys.initial_state();
  ordo::Vector ydot(sys.size());
  sys.rhs(0, y, ydot);  // first call sizes the cell list
  for (auto _ : state) {
    sys.rhs(0, y, ydot);
    benchmark::DoNotOptimize(ydot.data());
    benchmark::ClobberMemory();
  }
  set_per_grain(state, sys.grain_count(), static_cast<std::int64_t>(sys.contact_pairs(y).size()));
}

void neighbour_search(benchmark::State& state) {
  const ordo::GrainScene scene = packed_block(state.range(0));
  const ordo::GrainSystem sys(scene);
  const ordo::Vector y = sys.initial_state();
  ordo::CellList cells;
  const Index n = sys.grain_count();
  std::int64_t candidates = 0;
  for (auto _ : state) {
    cells.build(y.data(), n, 2 * 0.0105);  // 2 max radius, as GrainSystem
    candidates = 0;
    cells.for_each_pair([&candidates](Index, Index) { ++candidates; });
    benchmark::DoNotOptimize(candidates);
  }
  set_per_grain(state, n, candidates);
}

}  // namespace

BENCHMARK(grains_rhs)->Arg(1000)->Arg(10'000)->Arg(100'000)->Unit(benchmark::kMicrosecond);
BENCHMARK(neighbour_search)->Arg(1000)->Arg(10'000)->Arg(100'000)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
