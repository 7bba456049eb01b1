// SPDX-License-Identifier: BSD-3-Clause
// A Problem around a mass-spring scene.
#include <memory>
#include <utility>

#include "ordo/scenes/mass_spring.hpp"

namespace ordo {

Problem make_scene_problem(const std::string& name, Scene scene, Real t_end) {
  auto sys = std::make_shared<MassSpringSystem>(std::move(scene), name);
  Problem p;
  p.name = name;
  p.y0 = sys->initial_state();
  p.t0 = 0;
  p.t_end = t_end;
  p.measure = ErrorMeasure::particle_position;
  p.system = std::move(sys);
  return p;
}

}  // namespace ordo
