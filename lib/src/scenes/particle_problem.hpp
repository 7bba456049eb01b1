// SPDX-License-Identifier: BSD-3-Clause
// Private: the Problem fields that every particle system (mass-spring scenes, grains, SPH fluids)
// fills the same way.
#pragma once

#include <memory>
#include <string>
#include <utility>

#include "ordo/problems/problem.hpp"

namespace ordo::detail {

/// A Problem around sys on [0, t_end] from sys->initial_state(), measured by particle position.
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
