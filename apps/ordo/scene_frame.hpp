// SPDX-License-Identifier: BSD-3-Clause
// What the scene outputs of `ordo run` (--vtk, --snapshot) need from a state y of a mass-point
// scene: every particle's position, velocity and net force, and every spring's strain, in the
// scene's particle and spring order (pinned particles included).
#pragma once

#include <string>

#include <Eigen/Core>

#include "ordo/core/types.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/scenes/mass_spring.hpp"

namespace ordo::cli {

/// @brief The mass-spring system of a problem built from a scene (a built-in scene such as cloth,
/// rope, membrane, softbody, or a --scene file).
/// @throws InputError "<flag>: problem '<name>' is not a mass-point scene (...)" otherwise.
const MassSpringSystem& mass_spring_of(const Problem& problem, const std::string& flag);

/// @brief One state of a scene, expanded to all particles (3 x particles) and springs.
struct SceneFrame {
  Eigen::Matrix3Xd positions;   ///< pinned particles at their scene positions
  Eigen::Matrix3Xd velocities;  ///< zero for pinned particles
  Eigen::Matrix3Xd forces;      ///< m a from the system's rhs; zero for pinned particles
  Vector strain;                ///< per spring (|d| - r) / r; NaN when r = 0
};

/// @brief Fills frame from the state (t, y) of system. Sizes the members on the first call and
/// reuses them after; evaluates the rhs once into ydot (resized to y.size() when needed).
/// @throws std::invalid_argument if y.size() != system.size().
void fill_scene_frame(const MassSpringSystem& system, Real t, const Vector& y, Vector& ydot,
                      SceneFrame& frame);

}  // namespace ordo::cli
