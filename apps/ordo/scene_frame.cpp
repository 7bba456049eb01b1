// SPDX-License-Identifier: BSD-3-Clause
// A scene state expanded to every particle and spring.
#include "scene_frame.hpp"

#include <limits>

#include "ordo/core/errors.hpp"
#include "ordo/problems/energy_ledger.hpp"

namespace ordo::cli {

const MassSpringSystem& mass_spring_of(const Problem& problem, const std::string& flag) {
  const auto* system = dynamic_cast<const MassSpringSystem*>(problem.system.get());
  if (dynamic_cast<const EnergyLedgerSystem*>(problem.system.get()))
    throw InputError(flag +
                     ": not with --energy-ledger (its state adds the dissipated energies "
                     "to the scene's)");
  if (!system)
    throw InputError(flag + ": problem '" + problem.name +
                     "' is not a mass-point scene (use a built-in scene such as cloth, rope, "
                     "membrane, softbody, or --scene FILE)");
  return *system;
}

void fill_scene_frame(const MassSpringSystem& system, Real t, const Vector& y, Vector& ydot,
                      SceneFrame& frame) {
  const Scene& scene = system.scene();
  const Index particles = static_cast<Index>(scene.particles.size());
  const Index free = system.free_count();
  frame.positions = system.all_positions(y);  // checks y.size()
  frame.velocities.setZero(3, particles);
  frame.forces.setZero(3, particles);
  ydot.resize(y.size());
  system.rhs(t, y, ydot);  // y = [x; v], ydot = [v; a]
  for (Index slot = 0; slot < free; ++slot) {
    const Index p = system.free_particles()[static_cast<std::size_t>(slot)];
    const Real mass = scene.particles[static_cast<std::size_t>(p)].mass;
    frame.velocities.col(p) = y.segment<3>(3 * free + 3 * slot);
    frame.forces.col(p) = mass * ydot.segment<3>(3 * free + 3 * slot);
  }
  frame.strain.resize(static_cast<Index>(scene.springs.size()));
  for (std::size_t s = 0; s < scene.springs.size(); ++s) {
    const Spring& spring = scene.springs[s];
    const Real length = (frame.positions.col(spring.b) - frame.positions.col(spring.a)).norm();
    frame.strain[static_cast<Index>(s)] = spring.rest > 0 ? (length - spring.rest) / spring.rest
                                                          : std::numeric_limits<Real>::quiet_NaN();
  }
}

}  // namespace ordo::cli
