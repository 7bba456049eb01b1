// SPDX-License-Identifier: BSD-3-Clause
// The dam-break study shared by its validation test and the program that writes the plot's data:
// the built-in `dam-break` problem run at a CFL-limited fixed step, its surge front Z = x/a
// sampled in T = t sqrt(2 g/a), and Martin & Moyce's measurements read from the committed CSV.
#pragma once

#include <cmath>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/scenes/sph.hpp"

namespace ordo::validation {

struct FrontSample {
  Real T = 0;  ///< t sqrt(2 g / a)
  Real Z = 0;  ///< x_front / a
};

struct DamBreakRun {
  std::vector<FrontSample> front;
  std::int64_t steps = 0, rhs_evals = 0;
  Real h = 0;           ///< the step (0 for an adaptive method)
  Index particles = 0;  ///< fluid particles
};

/// The problem's parameters that the studies vary.
struct DamBreakSetup {
  Index n = 25;       ///< particles across a
  Real alpha = 0.02;  ///< artificial viscosity
  Real c = 20;        ///< c0 / sqrt(2 g a)
};

/// @brief Runs `dam-break` (a = 0.05715 m, the setup) with `method` to T_end, sampling the front
/// every dT. Fixed-step methods use h = cfl h_kernel / (c0 + v_max) with v_max = 2 sqrt(g 2a),
/// Ritter's front speed, the fastest the flow gets; adaptive ones rtol.
inline DamBreakRun run_dam_break(const std::string& method, const DamBreakSetup& setup, Real cfl,
                                 Real T_end, Real dT, Real rtol = 1e-4) {
  const Real a = 0.05715, g = 9.81, t_unit = std::sqrt(a / (2 * g));
  const Problem p = make_problem("dam-break", {{"n", std::to_string(setup.n)},
                                               {"alpha", std::to_string(setup.alpha)},
                                               {"c", std::to_string(setup.c)},
                                               {"T_end", std::to_string(T_end)}});
  const auto& sys = dynamic_cast<const SphSystem&>(*p.system);
  IntegratorOptions o;
  if (method_info(method).adaptive) {
    o.rtol = rtol;
    o.atol = rtol * 1e-2;
  } else {
    o.h = cfl * sys.scene().h / (sys.scene().c0 + 2 * std::sqrt(2 * g * a));
  }
  auto integrator = make_integrator(method, o);
  integrator->init(sys, p.t0, p.y0);
  DamBreakRun run;
  run.h = o.h;
  run.particles = sys.fluid_count();
  const auto samples = static_cast<int>(std::lround(T_end / dT));
  for (int k = 0; k <= samples; ++k) {
    const Real T = k * dT;
    if (k > 0) integrator->advance_to(T * t_unit);
    run.front.push_back({T, dam_break_front(sys.scene(), integrator->state()) / a});
  }
  run.steps = integrator->stats().steps;
  run.rhs_evals = integrator->stats().rhs_evals;
  return run;
}

/// Z at T by linear interpolation of the samples (T within their range).
inline Real front_at(const std::vector<FrontSample>& front, Real T) {
  for (std::size_t k = 1; k < front.size(); ++k) {
    if (T <= front[k].T) {
      const Real w = (T - front[k - 1].T) / (front[k].T - front[k - 1].T);
      return (1 - w) * front[k - 1].Z + w * front[k].Z;
    }
  }
  throw std::out_of_range("front_at: T past the samples");
}

/// The measurements of validation/fluids/martin_moyce_1952.csv (comment lines start with #).
inline std::vector<FrontSample> martin_moyce(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  std::vector<FrontSample> points;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {  // a_in,T,Z
      header = false;
      continue;
    }
    const auto c1 = line.find(','), c2 = line.find(',', c1 + 1);
    points.push_back({std::stod(line.substr(c1 + 1, c2 - c1 - 1)), std::stod(line.substr(c2 + 1))});
  }
  return points;
}

}  // namespace ordo::validation
