// SPDX-License-Identifier: BSD-3-Clause
// Granular particles with normal contact forces (discrete elements, Cundall and Strack 1979):
// spheres with radius and mass, pair contacts on overlap, contacts with planes (ground, walls),
// gravity and linear drag, as a second-order ODE with analytic Jacobian (whose pattern follows
// the contacts), energy and dissipation by mechanism. The model in full: docs/grains.md.
//
// State: y = [x; v], x = (x_0, ..., x_{n-1}), v likewise, 3 numbers per grain (6 n in all).
// Pair contact of grains i, j: d = x_j - x_i, l = |d|, n = d / l, overlap delta = r_i + r_j - l,
// overlap rate delta' = -(v_j - v_i) . n. In contact when delta > 0; the force on j is f n, on
// i it is -f n, with (m* = m_i m_j / (m_i + m_j), R* = r_i r_j / (r_i + r_j))
//   linear: f = k delta + c delta',  c = 2 zeta sqrt(m* k), not clipped at 0: just before a
//           damped contact ends (delta -> 0, delta' < 0) f is briefly attractive; clipping would
//           end the contact early and change the exact restitution e = exp(-pi zeta /
//           sqrt(1 - zeta^2)) of the damped oscillator that the overlap then is,
//   hertz:  f = k_h delta^(3/2) + c_h delta^(1/4) delta',  k_h = (4/3) E* sqrt(R*),
//           c_h = alpha sqrt(m* k_h),  alpha = sqrt(5) |ln e| / sqrt(ln^2 e + pi^2)
//   (Tsuji, Tanaka and Ishida 1992, Powder Technol. 71:239, for the delta^(1/4) damping; the
//   alpha(e) relation is the one of the LIGGGHTS / EDEM Hertz model, -2 sqrt(5/6) beta
//   sqrt(S_n m*) with S_n = 2 E* sqrt(R* delta), rewritten with k_h).
// Plane contact of grain i with plane (p, N) (N the unit normal into the domain):
//   delta = r_i - (x_i - p) . N, delta' = -v_i . N, force f N with m* = m_i, R* = r_i.
// Acceleration: a_i = (sum of contact forces on i) / m_i + g - (c_drag / m_i) v_i.
// Jacobian blocks (pair, force on j): with P = I - n n^T, w = v_j - v_i,
//   B_x = -f_delta n n^T - (f_rate / l) n (P w)^T + (f / l) P = dF_j/dx_j = dF_i/dx_i
//       = -dF_j/dx_i = -dF_i/dx_j,
//   B_v = -f_rate n n^T (same signs for v);  plane: dF/dx = -f_delta N N^T, dF/dv = -f_rate N N^T;
//   drag adds -(c_drag / m_i) I to C; K = M^-1 dF/dx, C = M^-1 dF/dv.
// Energy: sum m |v|^2 / 2 - sum m g . x + sum over contacts of U(delta), U = k delta^2 / 2
//   (linear) or (2/5) k_h delta^(5/2) (hertz). Dissipation: contact damping
//   P = sum over contacts of c_eff delta'^2 (c_eff = c, or c_h delta^(1/4)), drag
//   P = sum c_drag |v|^2; dE/dt = -(their sum) exactly.
// Known limit: normal forces only, no tangential friction or rolling resistance.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ordo/core/ode_system.hpp"
#include "ordo/integrate/events.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/scenes/cell_list.hpp"

namespace ordo {

struct Grain {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Real radius = 1;  ///< > 0
  Real mass = 1;    ///< > 0
};

/// A half-space boundary: grains stay on the side the normal points to.
struct ContactPlane {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal{0.0, 0.0, 1.0};  ///< unit length, pointing into the domain
};

enum class ContactLaw { linear, hertz };

/// The normal contact law shared by every pair and plane contact.
struct ContactModel {
  ContactLaw law = ContactLaw::linear;
  /// linear: the spring constant k (force per length); hertz: the effective modulus E*
  /// (force per area), so that k_h = (4/3) E* sqrt(R*) per contact.
  Real stiffness = 1e4;
  Real damping_ratio = 0.3;  ///< linear only: zeta in [0, 1)
  Real restitution = 0.5;    ///< hertz only: e in (0, 1], through alpha(e) above
};

/// @brief Grains as plain data (GrainSystem turns it into an ODE).
struct GrainScene {
  std::vector<Grain> grains;
  std::vector<ContactPlane> planes;
  ContactModel contact;
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};
  Real drag = 0;  ///< linear drag coefficient c_drag (force -c_drag v), >= 0
};

/// @brief The first defect of a grain scene, one line ("" when usable), e.g.
/// "grain 3: radius must be > 0, got -1". Checked: at least one grain; finite positions and
/// velocities; radius and mass > 0, radius <= 1e150 (the squared reach stays finite); planes with
/// finite points and unit normals (|N| = 1 to 1e-9); stiffness > 0; zeta in [0, 1) (linear), e in
/// (0, 1] (hertz); finite gravity; drag >= 0.
std::string grain_scene_defect(const GrainScene& scene);

/// @brief The Tsuji / Hertz damping factor alpha(e) = sqrt(5) |ln e| / sqrt(ln^2 e + pi^2).
Real hertz_damping_factor(Real restitution);

/// @brief The ODE of a GrainScene (equations in the file comment).
///
/// Contract:
/// - rhs() and acceleration() find the contacts with a CellList of side 2 max radius, rebuilt on
///   every call in a mutable workspace: O(n) work at bounded density, no allocation after the
///   first call (CellList allocates only when n grows, and n is fixed).
/// - The Jacobian's pattern varies (jacobian_pattern_varies()): the 3x3 diagonal block of every
///   grain and the blocks (i, j), (j, i) of every pair in contact (delta > 0) at (t, y), in K and
///   C alike (plane contacts and drag fall on the diagonal blocks). jacobian_pattern_key(t, y) is
///   a 64-bit hash of the sorted list of contact pairs. jacobian_pattern(J) is the pattern at the
///   initial state. The pattern functions and the key allocate (a sort and a matrix build).
/// - jacobian() and acceleration_jacobian() refill the values of matrices with the pattern at
///   the same (t, y), and throw std::invalid_argument if an entry they need is missing.
/// - Two grain centres that coincide give non-finite values (the normal is undefined); the Hertz
///   law's f_delta has a delta^(-3/4) delta' term, unbounded as a contact begins (the model's).
///
/// Contact modes (off by default; event-driven, Filippov-style hybrid integration): with
/// set_contact_modes(y), the contacts that act are no longer those with delta > 0 at the state
/// but a set held in the system (the mode), switched only by set_pair_contact() /
/// set_plane_contact(), which the resets of grain_contact_mode_events() call as a contact's
/// overlap crosses 0. An active contact applies the linear law k delta + c delta' for every
/// delta, also delta <= 0 (a polynomial: the RHS is smooth between switches, so a step never
/// sees a jump and the crossing is located on the dense output of a smooth solution); the modes
/// are for the linear law only (Hertz's delta^(3/2), delta^(1/4) delta' are not smooth at 0).
/// With modes on, rhs(), the Jacobian, its pattern and key (a hash of the active pairs, so the
/// key names the mode; plane contacts fall on the always present diagonal blocks), energy() (the
/// active contacts' k delta^2 / 2) and dissipation depend on (t, y) and the mode, which only those
/// calls change; the cell list is not used. A Problem built with modes (make_grain_problem) gives
/// each rebuild() its own system and events, so threads never share a mode; a second run of the
/// same system must first set the mode of its start state again (set_contact_modes(y0)).
class GrainSystem final : public SecondOrderSystem {
 public:
  /// @throws std::invalid_argument with grain_scene_defect() if the scene is not usable.
  explicit GrainSystem(GrainScene scene, std::string name = "grains");

  Index dofs() const override { return 3 * grain_count(); }
  std::string_view name() const override { return name_; }
  void acceleration(Real t, ConstVectorRef x, ConstVectorRef v, VectorRef a) const override;
  /// True when contacts are damped (zeta > 0, or e < 1) or drag > 0.
  bool acceleration_depends_on_velocity() const override { return damped_ || scene_.drag > 0; }
  /// The grain masses, three entries each.
  void mass_diagonal(VectorRef m) const override;

  bool has_jacobian() const override { return true; }
  void jacobian_pattern(SparseMatrix& J) const override;
  void jacobian(Real t, ConstVectorRef y, SparseMatrix& J) const override;
  bool has_acceleration_jacobian() const override { return true; }
  void acceleration_jacobian_pattern(SparseMatrix& K, SparseMatrix& C) const override;
  void acceleration_jacobian(Real t, ConstVectorRef y, SparseMatrix& K,
                             SparseMatrix& C) const override;

  bool jacobian_pattern_varies() const override { return true; }
  std::uint64_t jacobian_pattern_key(Real t, ConstVectorRef y) const override;
  void jacobian_pattern_at(Real t, ConstVectorRef y, SparseMatrix& J) const override;
  void acceleration_jacobian_pattern_at(Real t, ConstVectorRef y, SparseMatrix& K,
                                        SparseMatrix& C) const override;

  bool has_energy() const override { return true; }
  Real energy(Real t, ConstVectorRef y) const override;
  /// "contact_damping" (when damped), "drag" (when drag > 0), in that order.
  std::vector<std::string> dissipation_mechanisms() const override;
  void dissipation_rates(Real t, ConstVectorRef y, VectorRef power) const override;

  const GrainScene& scene() const { return scene_; }
  Index grain_count() const { return static_cast<Index>(scene_.grains.size()); }
  /// y0: the scene's positions and velocities.
  Vector initial_state() const;
  /// The pairs (i < j) in contact at y (with modes: the active pairs), sorted (allocating).
  std::vector<std::pair<Index, Index>> contact_pairs(ConstVectorRef y) const;

  /// @name Contact modes (class comment)
  /// @{
  /// Turns the modes on (or resets them): the active contacts are those with delta > 0 at y.
  /// @throws std::invalid_argument for the Hertz law or a y of the wrong size
  void set_contact_modes(ConstVectorRef y);
  bool contact_modes() const { return modes_; }
  /// Activates or deactivates the contact of grains i != j (either order).
  /// @throws std::logic_error when the modes are off; std::invalid_argument for bad indices
  void set_pair_contact(Index i, Index j, bool active);
  /// Activates or deactivates the contact of grain i with scene().planes[plane].
  /// @throws std::logic_error when the modes are off; std::invalid_argument for bad indices
  void set_plane_contact(Index plane, Index i, bool active);
  /// The active (plane, grain) contacts, sorted (empty when the modes are off).
  const std::vector<std::pair<Index, Index>>& active_plane_contacts() const {
    return active_planes_;
  }
  /// @}

 private:
  /// The law at one contact: force f and its partial derivatives, the damping coefficient
  /// c_eff (f = elastic + c_eff delta') and the elastic potential.
  struct LawValue {
    Real f, f_delta, f_rate, c_eff, potential;
  };
  LawValue law(Real delta, Real rate, Real m_eff, Real r_eff) const;
  /// Calls pair(i, j, n, l, w, value) for every pair in contact and plane(i, N, value) for every
  /// plane contact, at positions x and velocities v (3 n each; null: zero velocities), in a
  /// reproducible order.
  template <class Pair, class Plane>
  void for_each_contact(const Real* x, const Real* v, const Pair& pair, const Plane& plane) const;
  /// The pairs in contact into pairs_ (sorted).
  void collect_pairs(const Real* x) const;
  /// K (and C) patterns from pairs_.
  void build_block_pattern(SparseMatrix& K) const;
  void build_full_pattern(SparseMatrix& J) const;
  /// Calls add(r, c, Kb, Cb) for every 3x3 block (grain r, grain c) of K = M^-1 dF/dx and
  /// C = M^-1 dF/dv at y (pair, plane and drag terms; a block may come several times: add up).
  template <class AddBlock>
  void accumulate_blocks(ConstVectorRef y, const AddBlock& add) const;

  GrainScene scene_;
  std::string name_;
  Real cell_ = 0;  ///< 2 max radius
  bool damped_ = false;
  Real alpha_ = 0;  ///< hertz damping factor
  mutable CellList cells_;
  mutable std::vector<std::pair<Index, Index>> pairs_;
  bool modes_ = false;
  std::vector<std::pair<Index, Index>> active_pairs_;   ///< (i < j), sorted
  std::vector<std::pair<Index, Index>> active_planes_;  ///< (plane, grain), sorted
};

/// @brief A Problem around a grain scene: system GrainSystem(scene, name), t in [0, t_end], no
/// exact solution, ErrorMeasure::particle_position; the momentum is declared an invariant when
/// there is no gravity, drag or plane; rebuild builds a new system from the same scene.
/// With contact_modes, the system's modes are on from y0 and Problem::events are
/// grain_contact_mode_events() of it (resetting events: `ordo run` answers them, the studies
/// refuse them); each rebuild has its own system and events.
/// @throws std::invalid_argument if the scene is not usable (grain_scene_defect()), or with
///         contact_modes for the Hertz law or more than max_mode_event_grains grains.
Problem make_grain_problem(const std::string& name, GrainScene scene, Real t_end = 1,
                           bool contact_modes = false);

/// The largest scene grain_contact_mode_events() takes: it watches every pair, O(n^2) per call.
constexpr Index max_mode_event_grains = 100;

/// @brief The events that switch the contact modes of `system` (which must have them on): for
/// every pair i < j, g = |x_j - x_i| - r_i - r_j, "contact i j begin" falling through 0 (reset:
/// set_pair_contact(i, j, true)) and "contact i j end" rising (reset: inactive); for every plane
/// p and grain i, g = (x_i - p) . N - r_i, "plane p grain i begin" / "... end" likewise. The
/// resets leave the state as it is (run_to restarts the integrator there, on the new mode) and
/// set, rather than toggle, the mode, so that a missed crossing (two roots in one step) cannot
/// leave a contact inverted. The events hold `system`; values() costs O(n^2 + n planes).
/// @throws std::invalid_argument when the modes are off or the scene has more than
///         max_mode_event_grains grains
Events grain_contact_mode_events(const std::shared_ptr<GrainSystem>& system);

/// @brief Events for the contact of grains i and j: g = |x_j - x_i| - r_i - r_j, falling
/// through 0 as the contact begins ("contact i j begin") and rising as it ends ("... end"),
/// each resetting with the identity, so that run_to restarts the integrator (a fixed-step grid)
/// at the crossings. Not on the built-in problems (the studies refuse resetting events).
Events grain_contact_events(const GrainScene& scene, Index i, Index j);

/// @brief The head-on collision of two equal grains along x (problem `grain-collision`), with
/// its exact solution for the linear law: free flight, the damped oscillator of the overlap,
/// free flight at restitution e times the approach speed.
///
/// Grains of radius 1/2 and mass 1 start with a gap 0.1 between their surfaces, at x = -/+
/// (r + gap/2), velocities +/- v/2. With m* = 1/2, omega = sqrt(k/m*), omega_d = omega
/// sqrt(1 - zeta^2), the contact is t in [t_begin, t_begin + pi/omega_d], t_begin = gap / v,
/// where the overlap is delta = (v/omega_d) exp(-zeta omega tau) sin(omega_d tau).
class GrainCollision final : public ExactSolution {
 public:
  static constexpr Real radius = 0.5;
  static constexpr Real mass = 1;
  static constexpr Real gap = 0.1;

  /// @param[in] law linear (exact solution) or hertz (stiffness is E*, damping from e)
  GrainCollision(ContactLaw law, Real stiffness, Real zeta, Real speed, Real restitution = 0.5);
  GrainScene scene() const;
  /// Exact for the linear law only.
  void exact(Real t, VectorRef y) const override;
  /// e = exp(-pi zeta / sqrt(1 - zeta^2)), the exact restitution of the linear law.
  static Real restitution(Real zeta);
  Real contact_begin() const { return gap / speed_; }
  /// pi / omega_d (linear law).
  Real contact_duration() const;
  /// t_begin + contact duration + t_begin (hertz: 5 times Hertz's estimate of the duration).
  Real t_end() const;

 private:
  ContactLaw law_;
  Real k_, zeta_, speed_, e_;
};

/// A settling pile: N grains (radii 0.9 to 1.1 times r, deterministic) dropped from a lattice
/// into a box (ground and four walls). Parameters in docs/scenes.md.
struct GrainPileParams {
  Index n = 200;
  Real stiffness = 1e4;  ///< linear k (N/m; grains of radius 1 cm, density 2500 kg/m^3)
  Real zeta = 0.5;
  Real drag = 0;
};
GrainScene make_grain_pile(const GrainPileParams& params);

/// A column collapse in the x-z plane: hexagonal rows of `columns` grains, height about
/// `aspect` times the width, against a wall behind (x = 0) on the ground, open at +x.
struct GrainColumnParams {
  Index columns = 8;
  Real aspect = 2;
  Real stiffness = 1e4;
  Real zeta = 0.5;
};
GrainScene make_grain_column(const GrainColumnParams& params);

}  // namespace ordo
