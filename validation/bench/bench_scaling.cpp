// SPDX-License-Identifier: BSD-3-Clause
// Scaling of the time per step with the membrane size N = 16..256: rk4 (fixed step, expected
// linear in the particles) and cvode-bdf with klu, reduced-klu and reduced-cg (adaptive; the
// target was no worse than N^2 log N; the time per step includes the amortised Jacobian refills
// and factorisations). init() is
// outside the timed region. validation/bench/scaling_table.py prints the table.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "ordo/integrate/fixed_step_integrator.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"

namespace {

using ordo::Real;

ordo::Problem membrane(std::int64_t n) {
  return ordo::make_problem("membrane", {{"N", std::to_string(n)}});
}

void set_counters(benchmark::State& state, std::int64_t n, const ordo::Problem& p,
                  std::int64_t steps) {
  state.counters["N"] = static_cast<double>(n);
  state.counters["particles"] = static_cast<double>(p.system->size() / 6);
  state.counters["unknowns"] = static_cast<double>(p.system->size());
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["s_per_step"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
}

constexpr Real rk4_h = 1e-5;  // stable up to N = 256 (omega_max ~ 90 N)
constexpr int rk4_steps = 10;

void rk4(benchmark::State& state) {
  const std::int64_t n = state.range(0);
  const ordo::Problem p = membrane(n);
  ordo::FixedStepIntegrator integrator(ordo::make_stepper("rk4"), rk4_h);
  for (auto _ : state) {
    state.PauseTiming();
    integrator.init(*p.system, 0.0, p.y0);
    state.ResumeTiming();
    integrator.advance_to(rk4_steps * rk4_h);
    benchmark::DoNotOptimize(integrator.state().data());
  }
  set_counters(state, n, p, integrator.stats().steps);
}

constexpr Real cvode_t_end = 0.002;  // 20-40 steps: N = 256 (390k unknowns) stays affordable

void cvode(benchmark::State& state, const char* linsol) {
  const std::int64_t n = state.range(0);
  const ordo::Problem p = membrane(n);
  ordo::IntegratorOptions options;
  options.rtol = 1e-6;
  options.atol = 1e-9;
  options.linsol = ordo::parse_linear_solver(linsol);
  auto integrator = ordo::make_integrator("cvode-bdf", options);
  for (auto _ : state) {
    state.PauseTiming();
    integrator->init(*p.system, 0.0, p.y0);
    state.ResumeTiming();
    integrator->advance_to(cvode_t_end);
    benchmark::DoNotOptimize(integrator->state().data());
  }
  const auto stats = integrator->stats();
  set_counters(state, n, p, stats.steps);
  state.counters["jac"] = static_cast<double>(stats.jac_evals);
  state.counters["setups"] = static_cast<double>(stats.lin_setups);
}

}  // namespace

BENCHMARK(rk4)->RangeMultiplier(2)->Range(16, 256)->Unit(benchmark::kMillisecond);
// The full 6n x 6n Jacobian with KLU, and the reduced 3n x 3n Newton system by KLU and by CG.
BENCHMARK_CAPTURE(cvode, klu, "klu")
    ->RangeMultiplier(2)
    ->Range(16, 256)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cvode, reduced_klu, "reduced-klu")
    ->RangeMultiplier(2)
    ->Range(16, 256)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cvode, reduced_cg, "reduced-cg")
    ->RangeMultiplier(2)
    ->Range(16, 256)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
