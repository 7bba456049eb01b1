// SPDX-License-Identifier: BSD-3-Clause
// Private: the Problem around a particle system (mass-spring scenes, SPH fluids): the parts that
// every particle problem shares, before each adds its events, invariants and rebuild.
#pragma once

#include <memory>
#include <string>
#include <utility>

#include "ordo/problems/problem.hpp"

namespace ordo::detail {

/// name, system sys, y0 = sys->initial_state(), t in [0, t_end], particle-position errors.
template <class System>
Problem particle_problem(const std::string& name, std::shared_ptr<System> sys, Real t_end) {
  Problem p;
  p.name = name;
  p.y0 = sys->initial_state();
  p.t0 = 0;
  p.t_end = t_end;
  p.measure = ErrorMeasure::particle_position;
  p.system = std::move(sys);
  return p;
}

}  // namespace ordo::detail
