// SPDX-License-Identifier: BSD-3-Clause
// Weakly compressible SPH (WCSPH) fluids as a second-order ODE on the fluid particles
// (docs/fluids.md): summation density, the Tait equation of state, the symmetric pressure
// gradient, Monaghan's artificial viscosity and gravity; fixed boundary particles.
//
// State: y = [x; v] with x = (x_0, ..., x_{n-1}), v likewise, the 3-D positions and velocities
// of the n fluid particles (6 n numbers; in 2-D the fluid moves in the x-z plane, y = 0). The
// fixed boundary particles (walls) are not in the state. Every particle, fluid or wall, has the
// same mass m (by default rho0 dx^d, d the dimension, dx the spacing). With W the kernel of
// smoothing length h (support 2 h), r_ab = x_a - x_b, grad_a W_ab = W'(|r_ab|) r_ab / |r_ab|:
//   rho_a = sum_b m W_ab                     (all particles b, a itself included; walls too),
//   p_a = B ((rho_a/rho0)^gamma - 1), B = c0^2 rho0 / gamma, clamped to p_a >= 0 by default,
//   dv_i/dt = -sum_b m (p_i/rho_i^2 + p_b/rho_b^2 + Pi_ib) grad_i W_ib + g,
//   Pi_ib = -alpha c0 mu_ib / rho_ib  when v_ib . r_ib < 0 (else 0),
//   mu_ib = h v_ib . r_ib / (|r_ib|^2 + 0.01 h^2), rho_ib = (rho_i + rho_b)/2, v_wall = 0
// (Monaghan 1992, "Smoothed particle hydrodynamics", ARA&A 30; Monaghan 2005, Rep. Prog. Phys.
// 68, eqs. for the summation density and the symmetric pressure term).
// Walls: dummy particles with their own summation density and the same equation of state, the
// "fixed boundary particles" of Dalrymple & Knio (2001) and Crespo et al. (2007) but with the
// density summed rather than integrated, so the pressure force is the exact gradient of the
// internal energy below and a wall does no work.
// Energy: E = sum_i m |v_i|^2/2 - sum_i m g . x_i + sum_a m e(rho_a) over fluid and wall
// particles, e(rho) = int_rho0^rho p(s)/s^2 ds (exact for summation density: de/drho = p/rho^2,
// drho_a/dt = sum_b m v_ab . grad_a W_ab). The artificial viscosity is its only sink:
// dE/dt = -P_visc, P_visc = sum_{pairs a<b} m^2 Pi_ab v_ab . grad_a W_ab >= 0.
// No Jacobian: WCSPH is run with explicit methods at a CFL-limited step (docs/fluids.md), and
// the implicit methods refuse the system (it has no analytic Jacobian).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "ordo/core/ode_system.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/scenes/cell_list.hpp"
#include "ordo/scenes/scene.hpp"

namespace ordo {

/// The smoothing kernel of an SPH scene; both have support 2 h.
enum class SphKernel {
  /// Wendland C2: W = alpha_d (1 - q/2)^4 (2 q + 1), q = r/h < 2, alpha_2 = 7/(4 pi h^2),
  /// alpha_3 = 21/(16 pi h^3) (Wendland 1995; Dehnen & Aly 2012). No pairing instability.
  wendland_c2,
  /// Monaghan's cubic B-spline M4: sigma (1 - 3/2 q^2 + 3/4 q^3) for q < 1, sigma/4 (2 - q)^3
  /// for 1 <= q < 2, sigma_2 = 10/(7 pi h^2), sigma_3 = 1/(pi h^3) (Monaghan & Lattanzio 1985).
  cubic_spline
};

/// @brief A kernel W(r) with its derivative, for a dimension (2 or 3) and smoothing length h.
class SphKernelFunction {
 public:
  /// @throws std::invalid_argument if dimension is not 2 or 3 or h is not finite and > 0
  SphKernelFunction(SphKernel kind, int dimension, Real h);
  /// W(r), r >= 0 (0 for r >= 2 h).
  Real value(Real r) const;
  /// dW/dr at r >= 0 (<= 0; 0 for r >= 2 h).
  Real derivative(Real r) const;
  /// The support radius 2 h.
  Real support() const { return 2 * h_; }
  Real h() const { return h_; }

 private:
  SphKernel kind_;
  Real h_;
  Real norm_;  ///< alpha_d or sigma_d
};

/// @brief A WCSPH scene: plain data, checked by sph_scene_defect().
struct SphScene {
  int dimension = 2;              ///< 2 (x-z plane, every y and v_y zero) or 3
  std::vector<Vector3> position;  ///< fluid particles
  std::vector<Vector3> velocity;  ///< fluid particles (same size as position)
  std::vector<Vector3> boundary;  ///< fixed wall particles (several layers thick, see fluids.md)
  Real spacing = 0.02;            ///< particle spacing dx (initial lattice, cell lists)
  /// Every particle's mass m (fluid and wall); 0 means rho0 dx^d. The built-in scenes use
  /// sph_lattice_mass(), which makes the summation density of their lattice exactly rho0.
  Real mass = 0;
  Real rho0 = 1000;  ///< rest density
  Real c0 = 20;      ///< numerical sound speed (>= 10 |v|max for density errors <~1%)
  Real gamma = 7;    ///< Tait exponent
  SphKernel kernel = SphKernel::wendland_c2;
  Real h = 0.026;                       ///< smoothing length (e.g. 1.3 dx)
  Real alpha = 0.02;                    ///< Monaghan's artificial viscosity coefficient (>= 0)
  Vector3 gravity{0, 0, -9.81};         ///< in 2-D its y component must be zero
  bool clamp_negative_pressure = true;  ///< p = max(p, 0): no tension at free surfaces

  /// m: mass, or rho0 dx^d when mass is 0.
  Real particle_mass() const;
  /// B = c0^2 rho0 / gamma.
  Real tait_b() const { return c0 * c0 * rho0 / gamma; }
};

/// @brief The mass m = rho0 / sum_b W(|x_b|) over a square (2-D) or cubic (3-D) lattice of
/// spacing dx, so that the summation density of an interior particle of that lattice is rho0
/// (with m = rho0 dx^d it is 1.0105 rho0 for Wendland C2 at h = 1.3 dx in 2-D, a pressure of
/// B (1.0105^7 - 1) = 0.076 B that would drive the fluid at rest).
Real sph_lattice_mass(SphKernel kernel, int dimension, Real h, Real dx, Real rho0);

/// @brief The first defect of an SPH scene, "" when usable: dimension not 2 or 3, no fluid
/// particle, position and velocity sizes differ, a value not finite, spacing, rho0, c0, h or
/// gamma not > 0 (gamma > 1), mass or alpha < 0, a y coordinate, y velocity or y gravity not zero
/// in 2-D, two particles at the same place.
std::string sph_scene_defect(const SphScene& scene);

/// @brief The ODE of an SphScene on its fluid particles (the equations at the top of this file).
///
/// Contract:
/// - Neighbours by one CellList over fluid and wall particles (cell side 2 h), rebuilt at each
///   evaluation; pairs are visited in the cell list's order, so the sums are reproducible.
/// - rhs(), acceleration(), energy() and dissipation_rates() allocate nothing after the first
///   call (the workspace is mutable, sized by the constructor and the cell list's first build).
/// - No analytic Jacobian: implicit methods refuse the system.
class SphSystem final : public SecondOrderSystem {
 public:
  /// @throws std::invalid_argument with sph_scene_defect() if the scene is not usable.
  explicit SphSystem(SphScene scene, std::string name = "sph");

  Index dofs() const override { return 3 * fluid_count(); }
  std::string_view name() const override { return name_; }
  void acceleration(Real t, ConstVectorRef x, ConstVectorRef v, VectorRef a) const override;
  /// True when alpha > 0 (the artificial viscosity depends on v).
  bool acceleration_depends_on_velocity() const override { return scene_.alpha > 0; }

  bool has_energy() const override { return true; }
  /// Kinetic + gravitational + internal energy (see the top of this file).
  Real energy(Real t, ConstVectorRef y) const override;
  /// {"viscosity"}: the artificial viscosity.
  std::vector<std::string> dissipation_mechanisms() const override { return {"viscosity"}; }
  /// power[0] = P_visc(y) >= 0.
  void dissipation_rates(Real t, ConstVectorRef y, VectorRef power) const override;

  const SphScene& scene() const { return scene_; }
  const SphKernelFunction& kernel() const { return kernel_; }
  Index fluid_count() const { return static_cast<Index>(scene_.position.size()); }
  Index wall_count() const { return static_cast<Index>(scene_.boundary.size()); }
  /// y0 from the scene.
  Vector initial_state() const;
  /// @brief The densities and pressures of every particle at positions x (fluid 0..n-1, then
  /// the walls), into the workspace; references valid until the next call of any member.
  void evaluate_density(ConstVectorRef x) const;
  const Vector& density() const { return rho_; }
  const Vector& pressure() const { return p_; }
  /// Position of particle a (fluid or wall) after the last evaluate_density().
  Vector3 particle_position(Index a) const { return pos_.segment<3>(3 * a); }
  /// The internal energy per unit mass e(rho), with de/drho = p(rho)/rho^2, e(rho0) = 0.
  Real internal_energy(Real rho) const;
  /// The pressure of the equation of state at density rho.
  Real tait_pressure(Real rho) const;

 private:
  /// Calls visit(a, b, r_ab, |r_ab|) for each pair within the support with a fluid particle a
  /// or b (wall-wall pairs are constant and skipped), in the cell list's order.
  template <class Visit>
  void for_each_interacting_pair(const Visit& visit) const;
  /// Monaghan's Pi_ab at the current densities (0 when the pair separates).
  Real viscosity_term(Index a, Index b, const Vector3& r, const Vector3& v_ab) const;
  Vector3 velocity_of(ConstVectorRef v, Index a) const;

  SphScene scene_;
  std::string name_;
  SphKernelFunction kernel_;
  Real mass_ = 0;
  Vector wall_self_density_;  ///< per wall particle: m W(0) + the wall-wall sums (constant)
  mutable CellList cells_;
  mutable Vector pos_;  ///< 3 per particle, fluid then walls
  mutable Vector rho_, p_;
};

/// @brief A Problem around an SPH scene: SphSystem(scene, name), y0 from the scene, t in
/// [0, t_end], ErrorMeasure::particle_position, rebuild from the same (shared) scene; momentum
/// is declared an invariant when the scene has no walls and no gravity.
/// @throws std::invalid_argument if the scene is not usable (sph_scene_defect()).
Problem make_sph_problem(const std::string& name, SphScene scene, Real t_end);

/// @brief The pressure at a point by Shepard-normalised SPH interpolation over the fluid and
/// wall particles, p(x) = sum_b (m/rho_b) p_b W(x - x_b) / sum_b (m/rho_b) W(x - x_b), at state y.
/// O(particles) per call (a probe, not a field evaluation).
/// @throws std::invalid_argument if no particle is within the support of point.
Real sph_pressure_at(const SphSystem& sys, ConstVectorRef y, const Vector3& point);

/// @name Built-in scenes (docs/fluids.md). Tanks have their floor at z = 0 and their left wall
/// at x = 0; walls are ceil(2 h / dx) layers of particles at dx/2, 3 dx/2, ... outside the
/// fluid, on its lattice; h = 1.3 dx, Wendland C2, m = sph_lattice_mass(), g = 9.81 down.
///@{
struct SphColumnParams {
  Real width = 1;          ///< W
  Real height = 1;         ///< H (fluid height)
  Index n = 30;            ///< particles across H
  Real alpha = 0.1;        ///< strong viscosity: damps the column's acoustic ringing
  Real sound_factor = 10;  ///< c0 = sound_factor sqrt(g H)
};
/// @brief A fluid column of width W and height H at rest in a tank of its width, its rows
/// compressed to the hydrostatic density (sph_scenes.cpp) so that it starts near equilibrium.
SphScene make_sph_column(const SphColumnParams& p);

struct DamBreakParams {
  Real a = 0.05715;  ///< column width (Martin & Moyce's 2.25 in); height 2 a
  Index n = 25;      ///< particles across a
  Real tank = 5;     ///< tank length in units of a
  Real alpha = 0.02;
  Real sound_factor = 20;  ///< c0 = sound_factor sqrt(2 g a): 10 times Ritter's front speed
};
/// A column of width a and height 2 a against the left wall of a tank, released at t = 0.
SphScene make_dam_break(const DamBreakParams& p);
/// @brief The surge front: the largest x of a fluid particle within 3 dx of the floor, plus dx/2
/// (the edge of its cell; the column's edge at t = 0), at state y.
Real dam_break_front(const SphScene& scene, ConstVectorRef y);
///@}

}  // namespace ordo
