// SPDX-License-Identifier: BSD-3-Clause
// The SPH problems around a scene, the built-in tanks (a column at rest, Martin & Moyce's dam
// break) and the measurements on them: the pressure at a point and the surge front.
#include <cmath>
#include <memory>
#include <stdexcept>
#include <utility>

#include "ordo/scenes/sph.hpp"
#include "scenes/particle_problem.hpp"

namespace ordo {
namespace {

constexpr Real standard_gravity = 9.81;

/// @brief A scene with the kernel at h = 1.3 dx (Wendland C2) and walls enough for its support.
SphScene tank_scene(Real dx, Real c0, Real alpha) {
  SphScene s;
  s.dimension = 2;
  s.spacing = dx;
  s.h = 1.3 * dx;
  s.c0 = c0;
  s.alpha = alpha;
  s.gravity = Vector3(0, 0, -standard_gravity);
  s.mass = sph_lattice_mass(s.kernel, s.dimension, s.h, dx, s.rho0);
  return s;
}

/// Number of wall layers that fill the kernel's support 2 h of a fluid particle at dx/2.
Index wall_layers(const SphScene& s) { return static_cast<Index>(std::ceil(2 * s.h / s.spacing)); }

/// @brief A tank of nx cells (floor from x = 0 to nx dx), its side walls nz cells high, each
/// wall `layers` particles thick, the particles on the lattice (i + 1/2) dx outside the fluid.
void add_tank_walls(SphScene& s, Index nx, Index nz_left, Index nz_right) {
  const Real dx = s.spacing;
  const Index layers = wall_layers(s);
  for (Index l = 0; l < layers; ++l) {
    const Real inset = (static_cast<Real>(l) + 0.5) * dx;
    for (Index i = -layers; i < nx + layers; ++i)
      s.boundary.emplace_back((static_cast<Real>(i) + 0.5) * dx, 0, -inset);
    for (Index k = 0; k < nz_left; ++k)
      s.boundary.emplace_back(-inset, 0, (static_cast<Real>(k) + 0.5) * dx);
    for (Index k = 0; k < nz_right; ++k)
      s.boundary.emplace_back(static_cast<Real>(nx) * dx + inset, 0,
                              (static_cast<Real>(k) + 0.5) * dx);
  }
}

/// Fluid particles at rest on the lattice ((i + 1/2) dx, 0, (k + 1/2) dx), i < nx, k < nz.
void add_fluid_block(SphScene& s, Index nx, Index nz) {
  const Real dx = s.spacing;
  for (Index k = 0; k < nz; ++k) {
    for (Index i = 0; i < nx; ++i) {
      s.position.emplace_back((static_cast<Real>(i) + 0.5) * dx, 0,
                              (static_cast<Real>(k) + 0.5) * dx);
      s.velocity.emplace_back(Vector3::Zero());
    }
  }
}

/// @brief Puts the fluid block of add_fluid_block() (nx x nz, row by row) near its hydrostatic
/// state, as a column held at rest is: row k carries the weight of nz - k - 1/2 rows, so its
/// pressure is p_k = rho0 g dx (nz - k - 1/2), its density rho_k = rho0 (1 + p_k/B)^(1/gamma)
/// and its thickness dx rho0/rho_k. Without it the fluid starts at p = 0, falls onto itself and
/// rings (a suddenly applied load: the pressure overshoots to twice the hydrostatic one).
void compress_hydrostatically(SphScene& s, Index nx, Index nz) {
  const Real dx = s.spacing;
  Real z = 0;
  for (Index k = 0; k < nz; ++k) {
    const Real pk = s.rho0 * standard_gravity * dx * (static_cast<Real>(nz - k) - 0.5);
    const Real dz = dx / std::pow(1 + pk / s.tait_b(), 1 / s.gamma);
    for (Index i = 0; i < nx; ++i)
      s.position[static_cast<std::size_t>(k * nx + i)].z() = z + dz / 2;
    z += dz;
  }
}

Index cells(Real length, Real dx) { return std::max<Index>(1, std::lround(length / dx)); }

Problem sph_problem(const std::string& name, const std::shared_ptr<const SphScene>& scene,
                    Real t_end) {
  Problem p = detail::particle_problem(name, std::make_shared<SphSystem>(*scene, name), t_end);
  if (scene->boundary.empty() && scene->gravity.isZero(0)) {
    // Pair forces are equal and opposite: sum_i m v_i is conserved (all masses equal).
    const Index n = static_cast<Index>(scene->position.size());
    const Real m = scene->particle_mass();
    p.invariants = {{"momentum", 3, [n, m](Real, ConstVectorRef y, VectorRef value) {
                       Vector3 sum = Vector3::Zero();
                       for (Index i = 0; i < n; ++i) sum += m * y.segment<3>(3 * (n + i));
                       value = sum;
                     }}};
  }
  p.rebuild = [name, scene, t_end] { return sph_problem(name, scene, t_end); };
  return p;
}

}  // namespace

Problem make_sph_problem(const std::string& name, SphScene scene, Real t_end) {
  return sph_problem(name, std::make_shared<const SphScene>(std::move(scene)), t_end);
}

SphScene make_sph_column(const SphColumnParams& p) {
  const Real dx = p.height / static_cast<Real>(p.n);
  SphScene s = tank_scene(dx, p.sound_factor * std::sqrt(standard_gravity * p.height), p.alpha);
  const Index nx = cells(p.width, dx), nz = p.n;
  add_fluid_block(s, nx, nz);
  compress_hydrostatically(s, nx, nz);
  const Index wall_height = nz + wall_layers(s);
  add_tank_walls(s, nx, wall_height, wall_height);
  return s;
}

SphScene make_dam_break(const DamBreakParams& p) {
  const Real dx = p.a / static_cast<Real>(p.n);
  const Real c0 = p.sound_factor * std::sqrt(2 * standard_gravity * p.a);
  SphScene s = tank_scene(dx, c0, p.alpha);
  add_fluid_block(s, p.n, 2 * p.n);
  compress_hydrostatically(s, p.n, 2 * p.n);
  const Index nx = cells(p.tank * p.a, dx);
  add_tank_walls(s, nx, 2 * p.n + wall_layers(s), p.n);
  return s;
}

Real dam_break_front(const SphScene& scene, ConstVectorRef y) {
  const auto n = static_cast<Index>(scene.position.size());
  if (y.size() != 6 * n) throw std::invalid_argument("dam_break_front: y has the wrong size");
  const Real dx = scene.spacing;
  Real front = 0;
  for (Index i = 0; i < n; ++i) {
    if (y[3 * i + 2] < 3 * dx) front = std::max(front, y[3 * i] + dx / 2);
  }
  return front;
}

Real sph_pressure_at(const SphSystem& sys, ConstVectorRef y, const Vector3& point) {
  const Index n = sys.fluid_count();
  if (y.size() != 2 * sys.dofs()) throw std::invalid_argument("sph_pressure_at: wrong state size");
  sys.evaluate_density(y.head(3 * n));
  const Real m = sys.scene().particle_mass();
  Real weighted = 0, weight = 0;
  for (Index b = 0; b < sys.density().size(); ++b) {
    const Real w =
        m / sys.density()[b] * sys.kernel().value((sys.particle_position(b) - point).norm());
    weighted += w * sys.pressure()[b];
    weight += w;
  }
  if (!(weight > 0)) throw std::invalid_argument("sph_pressure_at: no particle near the point");
  return weighted / weight;
}

}  // namespace ordo
