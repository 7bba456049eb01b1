// SPDX-License-Identifier: BSD-3-Clause
// Microbenchmarks of the spring RHS against this machine's memory bandwidth: a STREAM-like triad,
// the membrane RHS at N = 16..256 (damped or not, with or without drag, stencil or general path)
// with the bytes one evaluation must move, the Jacobian refill, and one step of each hand-written
// method. validation/bench/rhs_report.py runs it with repetitions and prints the fractions of the
// bandwidth floor and the damped/undamped and drag/no-drag ratios.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "ordo/methods/registry.hpp"
#include "ordo/scenes/builders.hpp"
#include "ordo/scenes/mass_spring.hpp"

namespace {

using ordo::Index;
using ordo::Real;
using ordo::Vector;

// ---------------------------------------------------------------- STREAM-like triad

/// a = b + s c over arrays of `elements` doubles; 24 bytes per element (STREAM's count: two
/// reads and one write, write-allocate traffic not counted; the RHS bytes are counted alike).
void triad(benchmark::State& state) {
  const auto elements = static_cast<std::size_t>(state.range(0));
  std::vector<Real> a(elements, 0.0), b(elements, 1.0), c(elements, 2.0);
  const Real s = 3.0;
  for (auto _ : state) {
    Real* __restrict pa = a.data();
    const Real* __restrict pb = b.data();
    const Real* __restrict pc = c.data();
    for (std::size_t i = 0; i < elements; ++i) pa[i] = pb[i] + s * pc[i];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(24 * elements));
  state.counters["bytes"] = static_cast<double>(24 * elements);
}

// ---------------------------------------------------------------- the membrane RHS

struct Variant {
  bool damped;
  bool drag;
  bool general;  ///< ForcePath::general instead of the stencil runs
};

Variant variant(std::int64_t code) { return {(code & 1) != 0, (code & 2) != 0, (code & 4) != 0}; }

ordo::MassSpringSystem membrane_system(Index n, const Variant& v) {
  ordo::MembraneParams p;
  p.n = n;
  p.c = v.damped ? 0.01 : 0.0;
  p.drag = v.drag ? 0.5 : 0.0;
  return ordo::MassSpringSystem(ordo::make_membrane(p), "membrane",
                                v.general ? ordo::ForcePath::general : ordo::ForcePath::automatic);
}

/// @brief The bytes one rhs() evaluation must move between memory and core, counted per item:
/// the state y read (6 numbers per free particle), ydot written (6 per particle), and the data
/// the force loops read besides the state: 40 bytes per spring of the general loop (two indices,
/// k, rest, damping), 56 per spring to a pinned particle (index, anchor, k, rest, damping), 48
/// per stencil run (its descriptor; its springs read nothing), 8 per particle for the inverse
/// masses unless they are uniform (the sheets). The force array lives in ydot and is counted
/// once; re-reads from cache are not counted, so this is a floor.
struct RhsBytes {
  double state, springs, total;
  Index springs_total, springs_stencil;
};

RhsBytes rhs_bytes(const ordo::MassSpringSystem& sys) {
  Index ff = 0, fp = 0;
  for (const ordo::Spring& s : sys.scene().springs) {
    const bool fa = sys.slot(s.a) >= 0, fb = sys.slot(s.b) >= 0;
    ff += (fa && fb) ? 1 : 0;
    fp += (fa != fb) ? 1 : 0;
  }
  const auto nf = static_cast<double>(sys.free_count());
  const double state_bytes = 2 * 6 * 8 * nf;
  const double spring_bytes = 40.0 * static_cast<double>(ff - sys.stencil_springs()) +
                              56.0 * static_cast<double>(fp) +
                              48.0 * static_cast<double>(sys.stencil_runs());
  bool uniform = true;
  for (const Index p : sys.free_particles()) {
    uniform =
        uniform &&
        sys.scene().particles[static_cast<std::size_t>(p)].mass ==
            sys.scene().particles[static_cast<std::size_t>(sys.free_particles().front())].mass;
  }
  const double mass_bytes = uniform ? 0.0 : 8 * nf;
  return {state_bytes, spring_bytes + mass_bytes, state_bytes + spring_bytes + mass_bytes, ff + fp,
          sys.stencil_springs()};
}

/// Args: N, variant code (1: damped, 2: drag, 4: general path).
void rhs(benchmark::State& state) {
  const Index n = state.range(0);
  const Variant v = variant(state.range(1));
  const ordo::MassSpringSystem sys = membrane_system(n, v);
  Vector y = sys.initial_state();
  // a sagged, moving state (every spring stretched, every velocity non-zero)
  for (Index i = 0; i < sys.dofs(); ++i) {
    y[i] += 1e-3 * std::sin(0.37 * static_cast<Real>(i));
    y[sys.dofs() + i] = 0.1 * std::cos(0.21 * static_cast<Real>(i));
  }
  Vector ydot(sys.size());
  for (auto _ : state) {
    sys.rhs(0.0, y, ydot);
    benchmark::DoNotOptimize(ydot.data());
    benchmark::ClobberMemory();
  }
  const RhsBytes bytes = rhs_bytes(sys);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(bytes.total));
  state.counters["bytes"] = bytes.total;
  state.counters["springs"] = static_cast<double>(bytes.springs_total);
  state.counters["stencil_springs"] = static_cast<double>(bytes.springs_stencil);
  state.counters["unknowns"] = static_cast<double>(sys.size());
  state.counters["ns_per_spring"] = benchmark::Counter(
      static_cast<double>(bytes.springs_total) * 1e-9,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// ---------------------------------------------------------------- Jacobian refill

/// Args: N, variant code (1: damped, 2: drag).
void jacobian_fill(benchmark::State& state) {
  const ordo::MassSpringSystem sys = membrane_system(state.range(0), variant(state.range(1)));
  const Vector y = sys.initial_state();
  ordo::SparseMatrix J;
  sys.jacobian_pattern(J);
  for (auto _ : state) {
    sys.jacobian(0.0, y, J);
    benchmark::DoNotOptimize(J.valuePtr());
    benchmark::ClobberMemory();
  }
  state.counters["nnz"] = static_cast<double>(J.nonZeros());
  state.counters["unknowns"] = static_cast<double>(sys.size());
}

/// The blocks K = da/dx, C = da/dv of the reduced Newton solvers (N, variant code as above).
void acceleration_jacobian_fill(benchmark::State& state) {
  const ordo::MassSpringSystem sys = membrane_system(state.range(0), variant(state.range(1)));
  const Vector y = sys.initial_state();
  ordo::SparseMatrix K, C;
  sys.acceleration_jacobian_pattern(K, C);
  for (auto _ : state) {
    sys.acceleration_jacobian(0.0, y, K, C);
    benchmark::DoNotOptimize(K.valuePtr());
    benchmark::DoNotOptimize(C.valuePtr());
    benchmark::ClobberMemory();
  }
  state.counters["nnz"] = static_cast<double>(K.nonZeros() + C.nonZeros());
  state.counters["unknowns"] = static_cast<double>(sys.size());
}

// ---------------------------------------------------------------- one step per method

/// One step of a hand-written method on the damped membrane (N = range(0)).
void one_step(benchmark::State& state, const std::string& method) {
  const ordo::MassSpringSystem sys = membrane_system(state.range(0), {true, false, false});
  auto stepper = ordo::make_stepper(method);
  stepper->init(sys);
  Vector y = sys.initial_state();
  Vector y_next(sys.size());
  const Real h = 1e-5;
  for (auto _ : state) {
    stepper->step(sys, 0.0, h, y, y_next);
    benchmark::DoNotOptimize(y_next.data());
    benchmark::ClobberMemory();
  }
  state.counters["stages"] = stepper->stages();
}

void register_all() {
  // 2^25 doubles per array: 768 MiB in all, far beyond the caches; the small ones are for
  // comparison with the RHS's working set (cache bandwidth).
  benchmark::RegisterBenchmark("triad", triad)
      ->Arg(1 << 25)
      ->Arg(1 << 18)
      ->Arg(1 << 20)
      ->Unit(benchmark::kMillisecond);
  for (const Index n : {16, 32, 64, 128, 256}) {
    for (const int code : {0, 1, 2, 3, 5}) {  // undamped, damped, drag, damped+drag, general
      benchmark::RegisterBenchmark("rhs", rhs)->Args({n, code})->Unit(benchmark::kMicrosecond);
    }
  }
  for (const Index n : {16, 32, 64, 128}) {
    benchmark::RegisterBenchmark("jacobian_fill", jacobian_fill)
        ->Args({n, 1})
        ->Unit(benchmark::kMicrosecond);
  }
  for (const Index n : {16, 32, 64, 128}) {
    benchmark::RegisterBenchmark("acceleration_jacobian_fill", acceleration_jacobian_fill)
        ->Args({n, 1})
        ->Unit(benchmark::kMicrosecond);
  }
  std::vector<std::string> methods = ordo::stepper_names();
  for (const std::string& name : ordo::implicit_stepper_names()) methods.push_back(name);
  for (const std::string& name : methods) {  // implicit ones with their default reduced-klu
    benchmark::RegisterBenchmark(("step/" + name).c_str(),
                                 [name](benchmark::State& s) { one_step(s, name); })
        ->Arg(64)
        ->Unit(benchmark::kMicrosecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
