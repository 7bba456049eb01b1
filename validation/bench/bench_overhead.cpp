// SPDX-License-Identifier: BSD-3-Clause
// Overhead of ordo's drivers on membrane N=64 (23 064 unknowns):
//  - rk4: ordo's FixedStepIntegrator + Rk4 against a bare loop of four RHS calls and vector
//    updates on the same RHS (target: within 1.10x);
//  - cvode-bdf + klu: ordo's CvodeIntegrator against CVODE called through its C API with the
//    same RHS, Jacobian, linear solver and settings (target: within 1.05x, same step counts);
//    the like-for-like raw version uses ordo's KLU settings (AMD ordering, diagonal in the
//    pattern); raw versions without them are listed for information.
// Ratios: validation/bench/overhead_ratios.py runs this with repetitions and prints medians.
#include <benchmark/benchmark.h>

#include "ordo/integrate/fixed_step_integrator.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"
#include "raw_cvode.hpp"

namespace {

using ordo::Real;
using ordo::Vector;

const ordo::Problem& membrane() {
  static const ordo::Problem p = ordo::make_problem("membrane", {{"N", "64"}});
  return p;
}

constexpr int rk4_steps = 20;
constexpr Real rk4_h = 1e-4;  // below rk4's limit 2.8 / omega_max ~ 3.5e-4 for k N^2 = 4e6

void rk4_ordo(benchmark::State& state) {
  const auto& p = membrane();
  ordo::FixedStepIntegrator integrator(ordo::make_stepper("rk4"), rk4_h);
  for (auto _ : state) {
    integrator.init(*p.system, 0.0, p.y0);
    integrator.advance_to(rk4_steps * rk4_h);
    benchmark::DoNotOptimize(integrator.state().data());
  }
  state.counters["steps"] = static_cast<double>(integrator.stats().steps);
}

void rk4_bare_loop(benchmark::State& state) {
  const auto& p = membrane();
  const auto& sys = *p.system;
  const ordo::Index n = sys.size();
  Vector y(n), k1(n), k2(n), k3(n), k4(n), tmp(n);
  for (auto _ : state) {
    y = p.y0;
    for (int i = 0; i < rk4_steps; ++i) {
      const Real t = i * rk4_h, h = rk4_h;
      sys.rhs(t, y, k1);
      tmp = y + (h / 2) * k1;
      sys.rhs(t + h / 2, tmp, k2);
      tmp = y + (h / 2) * k2;
      sys.rhs(t + h / 2, tmp, k3);
      tmp = y + h * k3;
      sys.rhs(t + h, tmp, k4);
      y += (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    benchmark::DoNotOptimize(y.data());
  }
  state.counters["steps"] = rk4_steps;
}

// ---------------------------------------------------------------- CVODE

constexpr Real cvode_t_end = 0.002;
constexpr Real cvode_rtol = 1e-6, cvode_atol = 1e-9;

void cvode_ordo(benchmark::State& state) {
  const auto& p = membrane();
  ordo::IntegratorOptions options;
  options.rtol = cvode_rtol;
  options.atol = cvode_atol;
  options.linsol = ordo::parse_linear_solver("klu");
  auto integrator = ordo::make_integrator("cvode-bdf", options);
  for (auto _ : state) {
    integrator->init(*p.system, 0.0, p.y0);
    integrator->advance_to(cvode_t_end);
    benchmark::DoNotOptimize(integrator->state().data());
  }
  const auto stats = integrator->stats();
  state.counters["steps"] = static_cast<double>(stats.steps);
  state.counters["rhs"] = static_cast<double>(stats.rhs_evals);
  state.counters["jac"] = static_cast<double>(stats.jac_evals);
}

// The raw C-API version (raw_cvode.hpp): the same OdeSystem callbacks, the same Jacobian copy
// into CSC; built once, each iteration restarts it (CVodeReInit) and runs to the stop time.
void cvode_raw_c_api(benchmark::State& state, int klu_ordering, bool with_diagonal) {
  const auto& p = membrane();
  ordo::bench::RawCvodeSettings settings;
  settings.rtol = cvode_rtol;
  settings.atol = cvode_atol;
  settings.klu_ordering = klu_ordering;
  settings.with_diagonal = with_diagonal;
  settings.stop_time = true;
  settings.max_steps = 1000000;
  ordo::bench::RawCvode raw(*p.system, 0.0, p.y0, settings);
  for (auto _ : state) {
    raw.run(cvode_t_end);
    benchmark::DoNotOptimize(raw.state().data());
  }
  const ordo::bench::RawCvodeStats stats = raw.stats();
  state.counters["steps"] = static_cast<double>(stats.steps);
  state.counters["rhs"] = static_cast<double>(stats.rhs_evals);
  state.counters["jac"] = static_cast<double>(stats.jac_evals);
}

}  // namespace

BENCHMARK(rk4_ordo)->Unit(benchmark::kMillisecond);
BENCHMARK(rk4_bare_loop)->Unit(benchmark::kMillisecond);
BENCHMARK(cvode_ordo)->Unit(benchmark::kMillisecond);
// ordo sets KLU's ordering to AMD (0; SUNDIALS' default is COLAMD, 1) and gives KLU a pattern
// that includes the diagonal. Like for like is amd_diagonal; the others show what each costs.
BENCHMARK_CAPTURE(cvode_raw_c_api, amd_diagonal, 0, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cvode_raw_c_api, amd, 0, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cvode_raw_c_api, colamd_default, 1, false)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
