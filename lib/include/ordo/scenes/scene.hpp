// SPDX-License-Identifier: BSD-3-Clause
// A particle scene as plain data: particles (mass, position, velocity, pinned), springs (ends,
// stiffness, rest length, damping), gravity and linear drag. MassSpringSystem turns it into an
// ODE; the builders (builders.hpp) and scene files (scene_file.hpp) produce it.
//
// Forces (docs/problems.md): a spring between a and b exerts on a
//   F_a = [k (|d| - r) + c (v_b - v_a) . u] u,  d = x_b - x_a,  u = d / |d|,  F_b = -F_a;
// gravity m g on every free particle; drag -c_drag v on every free particle. A pinned particle
// keeps its position and zero velocity.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ordo/core/types.hpp"

namespace ordo {

using Vector3 = Eigen::Vector3d;

struct Particle {
  Vector3 position = Vector3::Zero();
  Vector3 velocity = Vector3::Zero();  ///< ignored (taken as zero) for a pinned particle
  Real mass = 1;
  bool pinned = false;
};

struct Spring {
  Index a = 0;       ///< particle index
  Index b = 0;       ///< particle index, != a
  Real k = 0;        ///< stiffness, >= 0
  Real rest = 0;     ///< rest length r, >= 0
  Real damping = 0;  ///< damping coefficient c, >= 0
};

/// @brief A horizontal ground plane z = height: each free particle that falls through it is an
/// event ("ground <particle index>"): it bounces (its z velocity becomes -restitution times
/// itself and z the plane's height) or it stops the run (a terminal event).
struct GroundPlane {
  enum class Contact { bounce, stop };
  Real height = 0;
  Contact contact = Contact::bounce;
  Real restitution = 1;  ///< bounce only: in (0, 1]
};

struct Scene {
  std::vector<Particle> particles;
  std::vector<Spring> springs;
  Vector3 gravity{0.0, 0.0, -9.81};
  Real drag = 0;                      ///< linear drag coefficient c_drag, >= 0
  std::optional<GroundPlane> ground;  ///< none by default

  Index pinned_count() const;
  Index free_count() const;
};

/// @brief Checks that a scene is usable.
/// @return an empty string if it is, otherwise the first defect, e.g.
///         "spring 3: particle index 12 out of range (12 particles)"
/// Checked: finite values everywhere; mass > 0; spring ends in range and distinct; k, rest,
/// damping >= 0; the ends of every spring apart in the initial positions (else the direction u
/// is undefined); drag >= 0; at least one free particle; with a ground plane, a finite height,
/// a restitution in (0, 1] and every free particle starting above the plane.
std::string scene_defect(const Scene& scene);

}  // namespace ordo
