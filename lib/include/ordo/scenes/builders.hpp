// SPDX-License-Identifier: BSD-3-Clause
// The built-in scenes of docs/problems.md (rope, cloth, membrane) and softbody (defined in
// docs/scenes.md), as Scene data. Gravity g = (0, 0, -9.81) for all; drag 0 unless set.
//
// cloth     N x N particles (i, j) at (i L, j L, 0), L = 1/(N-1), index j N + i, mass 1/N^2;
//           structural springs (i,j)-(i+1,j), (i,j)-(i,j+1), rest L; shear (i,j)-(i+1,j+1) and
//           (i+1,j)-(i,j+1), rest L sqrt 2; with bend, (i,j)-(i+2,j), (i,j)-(i,j+2), rest 2 L.
//           All springs stiffness k, damping c. Pinned: (0, N-1) and (N-1, N-1).
//           Springs: 2 N (N-1) + 2 (N-1)^2 [+ 2 N (N-2)].
// membrane  the cloth sheet without bend springs, every rest length times tension, all
//           4 (N-1) boundary particles pinned.
// rope      N particles (i L, 0, 0), L = 1/(N-1), index i, mass 1/N, springs (i, i+1) rest L,
//           particle 0 pinned.
// softbody  N x N x N particles (i, j, l) at (i L, j L, l L), L = 1/(N-1), index (l N + j) N + i,
//           mass 1/N^3; structural springs along the axes (rest L, 3 N^2 (N-1)), both diagonals of
//           every lattice square in the three planes (rest L sqrt 2, 6 N (N-1)^2), the four body
//           diagonals of every cell (rest L sqrt 3, 4 (N-1)^3); the top layer z = 1 (l = N-1,
//           N^2 particles) pinned.
// Initial state: rest positions, zero velocities; interval t in [0, 1].
#pragma once

#include "ordo/scenes/scene.hpp"

namespace ordo {

struct RopeParams {
  Index n = 20;  ///< particles, >= 2
  Real k = 1e3;
  Real c = 0.01;
  Real drag = 0;
};

struct ClothParams {
  Index n = 32;  ///< particles per side, >= 2
  Real k = 1e3;
  Real c = 0.01;
  bool bend = false;
  Real drag = 0;
};

struct MembraneParams {
  Index n = 32;  ///< particles per side, >= 3 (at least one free particle)
  Real k = 1e3;
  Real c = 0.01;
  Real tension = 1;  ///< rest lengths are multiplied by this (< 1: pre-stretched)
  Real drag = 0;
};

struct SoftbodyParams {
  Index n = 6;  ///< particles per edge, >= 2
  Real k = 1e3;
  Real c = 0.01;
  Real drag = 0;
};

/// @name Builders. Each throws std::invalid_argument for parameters out of range
/// (n too small, k <= 0, c < 0, tension <= 0, drag < 0).
///@{
Scene make_rope(const RopeParams& params = {});
Scene make_cloth(const ClothParams& params = {});
Scene make_membrane(const MembraneParams& params = {});
Scene make_softbody(const SoftbodyParams& params = {});
///@}

}  // namespace ordo
