// SPDX-License-Identifier: BSD-3-Clause
// Speed of the hand-written embedded pairs against rk4 and ARKODE's ERKStep (issue 17, "Speed"):
//  - rhs/<scene>: one evaluation of f, the cost every method pays per evaluation;
//  - per_rhs/<method>/<scene> (method with '_' for '-'): a short run (rk4 at a fixed step, dopri5
//  and arkode-erk at
//    rtol 1e-6) whose time divided by its f evaluations (counter "rhs") minus rhs/<scene> is
//    the method's own cost per evaluation: ARKODE's internals for arkode-erk, ordo's vector
//    updates for rk4 and dopri5;
//  - to_error/<method>: cloth N=64 over [0, 0.1] at the loosest rtol of 1e-3, 10^-3.5, ... whose
//    error (the scene's position measure, against vern8 at rtol 1e-9) is at most 1e-6, picked
//    before timing; counters "rtol", "error", "rhs".
// validation/bench/embedded_ratios.py runs this with repetitions and prints medians and ratios.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "ordo/integrate/fixed_step_integrator.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"

namespace {

using ordo::Real;
using ordo::Vector;

const ordo::Problem& scene(const std::string& name) {
  static std::map<std::string, ordo::Problem> scenes;
  auto it = scenes.find(name);
  if (it == scenes.end()) it = scenes.emplace(name, ordo::make_problem(name, {{"N", "64"}})).first;
  return it->second;
}

void rhs(benchmark::State& state, const std::string& name) {
  const ordo::Problem& p = scene(name);
  Vector ydot(p.y0.size());
  for (auto _ : state) {
    p.system->rhs(p.t0, p.y0, ydot);
    benchmark::DoNotOptimize(ydot.data());
  }
}

/// The method's integrator: fixed step h (rk4) or rtol (adaptive), atol 1e-3 rtol.
std::unique_ptr<ordo::Integrator> integrator_for(const std::string& method, Real h_or_rtol) {
  ordo::IntegratorOptions o;
  if (ordo::method_info(method).adaptive) {
    o.rtol = h_or_rtol;
    o.atol = 1e-3 * h_or_rtol;
  } else {
    o.h = h_or_rtol;
  }
  return ordo::make_integrator(method, o);
}

/// Runs the method over [t0, t0 + span] once per iteration; counter "rhs": f evaluations.
void run(benchmark::State& state, const ordo::Problem& p, const std::string& method, Real h_or_rtol,
         Real span) {
  const auto integrator = integrator_for(method, h_or_rtol);
  for (auto _ : state) {
    integrator->init(*p.system, p.t0, p.y0);
    integrator->advance_to(p.t0 + span);
    benchmark::DoNotOptimize(integrator->state().data());
  }
  state.counters["rhs"] = static_cast<double>(integrator->stats().rhs_evals);
  state.counters["steps"] = static_cast<double>(integrator->stats().steps);
}

// The fixed-step methods at h = 1e-4 (below their stability limits on both scenes at N = 64);
// the adaptive ones at rtol 1e-6; over 0.02 (200 fixed steps; 50-100 adaptive steps, so that
// the start-up, the first-step selection, is a small part).
void per_rhs(benchmark::State& state, const std::string& method, const std::string& name) {
  run(state, scene(name), method, ordo::method_info(method).adaptive ? 1e-6 : 1e-4, 0.02);
}

constexpr Real error_target = 1e-6, error_span = 0.1;

/// The state at t0 + 0.1 of vern8 at rtol 1e-9 (atol 1e-12) on cloth N=64, computed once: a
/// tolerance a thousand times below the 1e-6 measured against it.
const Vector& cloth_reference() {
  static const Vector y = [] {
    const ordo::Problem& p = scene("cloth");
    const auto integrator = integrator_for("vern8", 1e-9);
    integrator->init(*p.system, p.t0, p.y0);
    integrator->advance_to(p.t0 + error_span);
    return integrator->state();
  }();
  return y;
}

Real cloth_error(const std::string& method, Real rtol) {
  const ordo::Problem& p = scene("cloth");
  const auto integrator = integrator_for(method, rtol);
  integrator->init(*p.system, p.t0, p.y0);
  integrator->advance_to(p.t0 + error_span);
  return ordo::measure_error(p, integrator->state(), cloth_reference());
}

void to_error(benchmark::State& state, const std::string& method) {
  Real rtol = 1e-3, error = cloth_error(method, rtol);
  while (error > error_target && rtol > 1e-10) {
    rtol /= std::sqrt(10.0);
    error = cloth_error(method, rtol);
  }
  if (error > error_target) state.SkipWithError("no rtol down to 1e-10 reaches error 1e-6");
  run(state, scene("cloth"), method, rtol, error_span);
  state.counters["rtol"] = rtol;
  state.counters["error"] = error;
}

}  // namespace

BENCHMARK_CAPTURE(rhs, cloth, std::string("cloth"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(rhs, membrane, std::string("membrane"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(per_rhs, rk4 / cloth, std::string("rk4"), std::string("cloth"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(per_rhs, dopri5 / cloth, std::string("dopri5"), std::string("cloth"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(per_rhs, arkode_erk / cloth, std::string("arkode-erk"), std::string("cloth"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(per_rhs, rk4 / membrane, std::string("rk4"), std::string("membrane"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(per_rhs, dopri5 / membrane, std::string("dopri5"), std::string("membrane"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(per_rhs, dopri5_fixed / membrane, std::string("dopri5-fixed"),
                  std::string("membrane"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(to_error, dopri5, std::string("dopri5"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(to_error, arkode_erk, std::string("arkode-erk"))->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
