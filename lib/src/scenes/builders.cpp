// SPDX-License-Identifier: BSD-3-Clause
// The built-in scenes: rope, cloth, membrane, softbody (geometry in ordo/scenes/builders.hpp).
#include "ordo/scenes/builders.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ordo {
namespace {

void check_common(const char* who, Index n, Index n_min, Real k, Real c, Real drag) {
  const auto fail = [&](const std::string& what) {
    throw std::invalid_argument(std::string(who) + ": " + what);
  };
  if (n < n_min) fail("N must be >= " + std::to_string(n_min));
  if (!(std::isfinite(k) && k > 0)) fail("k must be > 0");
  if (!(std::isfinite(c) && c >= 0)) fail("c must be >= 0");
  if (!(std::isfinite(drag) && drag >= 0)) fail("drag must be >= 0");
}

void add_spring(Scene& scene, Index a, Index b, Real k, Real rest, Real c) {
  scene.springs.push_back(Spring{a, b, k, rest, c});
}

/// The N x N sheet shared by cloth and membrane: particles, structural, shear and (optionally)
/// bend springs, rest lengths times `scale`. Nothing pinned.
Scene make_sheet(Index n, Real k, Real c, bool bend, Real scale, Real drag) {
  Scene scene;
  scene.drag = drag;
  const Real L = 1.0 / static_cast<Real>(n - 1);
  const Real mass = 1.0 / static_cast<Real>(n * n);
  const auto id = [n](Index i, Index j) { return j * n + i; };
  scene.particles.reserve(static_cast<std::size_t>(n * n));
  for (Index j = 0; j < n; ++j) {
    for (Index i = 0; i < n; ++i) {
      Particle p;
      p.position = Vector3(static_cast<Real>(i) * L, static_cast<Real>(j) * L, 0.0);
      p.mass = mass;
      scene.particles.push_back(p);
    }
  }
  const Real r1 = scale * L;
  const Real r2 = scale * L * std::sqrt(2.0);
  for (Index j = 0; j < n; ++j) {
    for (Index i = 0; i < n; ++i) {
      if (i + 1 < n) add_spring(scene, id(i, j), id(i + 1, j), k, r1, c);
      if (j + 1 < n) add_spring(scene, id(i, j), id(i, j + 1), k, r1, c);
    }
  }
  for (Index j = 0; j + 1 < n; ++j) {
    for (Index i = 0; i + 1 < n; ++i) {
      add_spring(scene, id(i, j), id(i + 1, j + 1), k, r2, c);
      add_spring(scene, id(i + 1, j), id(i, j + 1), k, r2, c);
    }
  }
  if (bend) {
    const Real r3 = scale * 2 * L;
    for (Index j = 0; j < n; ++j) {
      for (Index i = 0; i < n; ++i) {
        if (i + 2 < n) add_spring(scene, id(i, j), id(i + 2, j), k, r3, c);
        if (j + 2 < n) add_spring(scene, id(i, j), id(i, j + 2), k, r3, c);
      }
    }
  }
  return scene;
}

}  // namespace

Scene make_rope(const RopeParams& params) {
  check_common("make_rope", params.n, 2, params.k, params.c, params.drag);
  const Index n = params.n;
  Scene scene;
  scene.drag = params.drag;
  const Real L = 1.0 / static_cast<Real>(n - 1);
  scene.particles.resize(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) {
    Particle& p = scene.particles[static_cast<std::size_t>(i)];
    p.position = Vector3(static_cast<Real>(i) * L, 0.0, 0.0);
    p.mass = 1.0 / static_cast<Real>(n);
  }
  scene.particles[0].pinned = true;
  for (Index i = 0; i + 1 < n; ++i) add_spring(scene, i, i + 1, params.k, L, params.c);
  return scene;
}

Scene make_cloth(const ClothParams& params) {
  check_common("make_cloth", params.n, 2, params.k, params.c, params.drag);
  const Index n = params.n;
  Scene scene = make_sheet(n, params.k, params.c, params.bend, 1.0, params.drag);
  scene.particles[static_cast<std::size_t>((n - 1) * n)].pinned = true;          // (0, N-1)
  scene.particles[static_cast<std::size_t>((n - 1) * n + n - 1)].pinned = true;  // (N-1, N-1)
  return scene;
}

Scene make_membrane(const MembraneParams& params) {
  check_common("make_membrane", params.n, 3, params.k, params.c, params.drag);
  if (!(std::isfinite(params.tension) && params.tension > 0)) {
    throw std::invalid_argument("make_membrane: tension must be > 0");
  }
  const Index n = params.n;
  Scene scene = make_sheet(n, params.k, params.c, false, params.tension, params.drag);
  for (Index j = 0; j < n; ++j) {
    for (Index i = 0; i < n; ++i) {
      if (i == 0 || j == 0 || i == n - 1 || j == n - 1) {
        scene.particles[static_cast<std::size_t>(j * n + i)].pinned = true;
      }
    }
  }
  return scene;
}

Scene make_softbody(const SoftbodyParams& params) {
  check_common("make_softbody", params.n, 2, params.k, params.c, params.drag);
  const Index n = params.n;
  const Real k = params.k;
  const Real c = params.c;
  Scene scene;
  scene.drag = params.drag;
  const Real L = 1.0 / static_cast<Real>(n - 1);
  const Real mass = 1.0 / static_cast<Real>(n * n * n);
  const auto id = [n](Index i, Index j, Index l) { return (l * n + j) * n + i; };
  scene.particles.reserve(static_cast<std::size_t>(n * n * n));
  for (Index l = 0; l < n; ++l) {
    for (Index j = 0; j < n; ++j) {
      for (Index i = 0; i < n; ++i) {
        Particle p;
        p.position =
            Vector3(static_cast<Real>(i) * L, static_cast<Real>(j) * L, static_cast<Real>(l) * L);
        p.mass = mass;
        p.pinned = l == n - 1;
        scene.particles.push_back(p);
      }
    }
  }
  const Real r1 = L;
  const Real r2 = L * std::sqrt(2.0);
  const Real r3 = L * std::sqrt(3.0);
  // Structural springs along x, y, z.
  for (Index l = 0; l < n; ++l) {
    for (Index j = 0; j < n; ++j) {
      for (Index i = 0; i < n; ++i) {
        if (i + 1 < n) add_spring(scene, id(i, j, l), id(i + 1, j, l), k, r1, c);
        if (j + 1 < n) add_spring(scene, id(i, j, l), id(i, j + 1, l), k, r1, c);
        if (l + 1 < n) add_spring(scene, id(i, j, l), id(i, j, l + 1), k, r1, c);
      }
    }
  }
  // Both diagonals of every lattice square, in the x-y, x-z and y-z planes.
  for (Index l = 0; l < n; ++l) {
    for (Index j = 0; j < n; ++j) {
      for (Index i = 0; i < n; ++i) {
        if (i + 1 < n && j + 1 < n) {
          add_spring(scene, id(i, j, l), id(i + 1, j + 1, l), k, r2, c);
          add_spring(scene, id(i + 1, j, l), id(i, j + 1, l), k, r2, c);
        }
        if (i + 1 < n && l + 1 < n) {
          add_spring(scene, id(i, j, l), id(i + 1, j, l + 1), k, r2, c);
          add_spring(scene, id(i + 1, j, l), id(i, j, l + 1), k, r2, c);
        }
        if (j + 1 < n && l + 1 < n) {
          add_spring(scene, id(i, j, l), id(i, j + 1, l + 1), k, r2, c);
          add_spring(scene, id(i, j + 1, l), id(i, j, l + 1), k, r2, c);
        }
      }
    }
  }
  // The four body diagonals of every cell.
  for (Index l = 0; l + 1 < n; ++l) {
    for (Index j = 0; j + 1 < n; ++j) {
      for (Index i = 0; i + 1 < n; ++i) {
        add_spring(scene, id(i, j, l), id(i + 1, j + 1, l + 1), k, r3, c);
        add_spring(scene, id(i + 1, j, l), id(i, j + 1, l + 1), k, r3, c);
        add_spring(scene, id(i, j + 1, l), id(i + 1, j, l + 1), k, r3, c);
        add_spring(scene, id(i + 1, j + 1, l), id(i, j, l + 1), k, r3, c);
      }
    }
  }
  return scene;
}

}  // namespace ordo
