// SPDX-License-Identifier: BSD-3-Clause
// Scene bookkeeping and the usability check shared by MassSpringSystem and the scene files.
#include "ordo/scenes/scene.hpp"

#include <cmath>

namespace ordo {

Index Scene::pinned_count() const {
  Index n = 0;
  for (const Particle& p : particles) n += p.pinned ? 1 : 0;
  return n;
}

Index Scene::free_count() const { return static_cast<Index>(particles.size()) - pinned_count(); }

namespace {
std::string ground_defect(const Scene& scene) {
  const GroundPlane& g = *scene.ground;
  if (!std::isfinite(g.height)) return "ground: height must be finite";
  if (g.contact == GroundPlane::Contact::bounce && !(g.restitution > 0 && g.restitution <= 1))
    return "ground: restitution must be in (0, 1]";
  for (std::size_t i = 0; i < scene.particles.size(); ++i) {
    const Particle& p = scene.particles[i];
    if (!p.pinned && !(p.position.z() > g.height)) {
      return "particle " + std::to_string(i) + " starts at z = " + std::to_string(p.position.z()) +
             ", not above the ground at z = " + std::to_string(g.height);
    }
  }
  return {};
}
}  // namespace

std::string scene_defect(const Scene& scene) {
  const auto n = static_cast<Index>(scene.particles.size());
  if (!scene.gravity.allFinite()) return "gravity is not finite";
  if (!(std::isfinite(scene.drag) && scene.drag >= 0)) return "drag must be >= 0";
  for (Index i = 0; i < n; ++i) {
    const Particle& p = scene.particles[static_cast<std::size_t>(i)];
    const std::string where = "particle " + std::to_string(i) + ": ";
    if (!p.position.allFinite()) return where + "position is not finite";
    if (!p.velocity.allFinite()) return where + "velocity is not finite";
    if (!(std::isfinite(p.mass) && p.mass > 0)) return where + "mass must be > 0";
  }
  for (std::size_t s = 0; s < scene.springs.size(); ++s) {
    const Spring& sp = scene.springs[s];
    const std::string where = "spring " + std::to_string(s) + ": ";
    for (const Index end : {sp.a, sp.b}) {
      if (end < 0 || end >= n) {
        return where + "particle index " + std::to_string(end) + " out of range (" +
               std::to_string(n) + " particles)";
      }
    }
    if (sp.a == sp.b) return where + "connects particle " + std::to_string(sp.a) + " to itself";
    if (!(std::isfinite(sp.k) && sp.k >= 0)) return where + "k must be >= 0";
    if (!(std::isfinite(sp.rest) && sp.rest >= 0)) return where + "rest length must be >= 0";
    if (!(std::isfinite(sp.damping) && sp.damping >= 0)) return where + "damping must be >= 0";
    const Vector3 d = scene.particles[static_cast<std::size_t>(sp.b)].position -
                      scene.particles[static_cast<std::size_t>(sp.a)].position;
    if (!(d.norm() > 0)) {
      return where + "its ends coincide (particles " + std::to_string(sp.a) + " and " +
             std::to_string(sp.b) + "), so its direction is undefined";
    }
  }
  if (scene.free_count() == 0) return "no free particle";
  if (scene.ground) return ground_defect(scene);
  return {};
}

}  // namespace ordo
