// SPDX-License-Identifier: BSD-3-Clause
// A Problem around a mass-spring scene, rebuildable: the scene is kept (immutable, shared), and
// Problem::rebuild builds a new MassSpringSystem from it. A free scene (no pin, no gravity, no
// drag) declares its momentum and angular momentum as invariants.
#include <memory>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "ordo/scenes/mass_spring.hpp"
#include "scenes/particle_problem.hpp"

namespace ordo {
namespace {

/// @brief The ground plane's events: for each free particle j (state y = [x; v], 3 numbers per
/// particle in each half), z_j - height falling through 0; a bounce reflects v_z by the
/// restitution and puts the particle on the plane, a stop ends the run.
std::shared_ptr<const Events> ground_events(const Scene& scene) {
  const GroundPlane g = *scene.ground;
  const bool bounce = g.contact == GroundPlane::Contact::bounce;
  auto ev = std::make_shared<Events>();
  for (std::size_t i = 0; i < scene.particles.size(); ++i) {
    if (!scene.particles[i].pinned)
      ev->specs.push_back({"ground " + std::to_string(i), -1, !bounce, bounce});
  }
  const auto free = static_cast<Index>(ev->specs.size());
  ev->values = [free, height = g.height](Real, ConstVectorRef y, VectorRef out) {
    for (Index j = 0; j < free; ++j) out[j] = y[3 * j + 2] - height;
  };
  if (bounce) {
    ev->reset = [free, g](std::size_t j, Real, VectorRef y) {
      const auto k = static_cast<Index>(j);
      y[3 * k + 2] = g.height;
      y[3 * free + 3 * k + 2] *= -g.restitution;
    };
  }
  return ev;
}

/// True when nothing but the springs acts: no pinned particle, no gravity, no drag, no ground.
bool is_free_scene(const Scene& scene) {
  return scene.pinned_count() == 0 && scene.gravity.isZero(0) && scene.drag == 0 && !scene.ground;
}

/// @brief momentum = sum_i m_i v_i and angular_momentum = sum_i x_i x m_i v_i (about the
/// origin) on y = [x; v] of n particles, all free. Springs conserve both: their forces are
/// equal and opposite along the line of the two ends, the damping included (docs/problems.md).
std::vector<Invariant> momentum_invariants(const Scene& scene) {
  auto mass = std::make_shared<std::vector<Real>>();
  for (const Particle& p : scene.particles) mass->push_back(p.mass);
  const auto n = static_cast<Index>(mass->size());
  auto momentum = [mass, n](Real, ConstVectorRef y, VectorRef value) {
    Vector3 sum = Vector3::Zero();
    for (Index i = 0; i < n; ++i)
      sum += (*mass)[static_cast<std::size_t>(i)] * y.segment<3>(3 * (n + i));
    value = sum;
  };
  auto angular = [mass, n](Real, ConstVectorRef y, VectorRef value) {
    Vector3 sum = Vector3::Zero();
    for (Index i = 0; i < n; ++i) {
      const Vector3 x = y.segment<3>(3 * i);
      const Vector3 v = y.segment<3>(3 * (n + i));
      sum += (*mass)[static_cast<std::size_t>(i)] * x.cross(v);
    }
    value = sum;
  };
  return {{"momentum", 3, std::move(momentum)}, {"angular_momentum", 3, std::move(angular)}};
}

Problem scene_problem(const std::string& name, const std::shared_ptr<const Scene>& scene,
                      Real t_end) {
  Problem p =
      detail::particle_problem(name, std::make_shared<MassSpringSystem>(*scene, name), t_end);
  if (scene->ground) p.events = ground_events(*scene);
  if (is_free_scene(*scene)) p.invariants = momentum_invariants(*scene);
  p.rebuild = [name, scene, t_end] { return scene_problem(name, scene, t_end); };
  return p;
}

}  // namespace

Problem make_scene_problem(const std::string& name, Scene scene, Real t_end) {
  return scene_problem(name, std::make_shared<const Scene>(std::move(scene)), t_end);
}

}  // namespace ordo
