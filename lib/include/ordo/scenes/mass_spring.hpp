// SPDX-License-Identifier: BSD-3-Clause
// A mass-spring scene as a second-order ODE on its free particles, with analytic Jacobian,
// IMEX split and energy.
//
// State: y = [x; v], x = (x_0, ..., x_{n-1}) and v = (v_0, ..., v_{n-1}) the 3-D positions and
// velocities of the n free particles in increasing scene order (6 n numbers; pinned particles
// are not in the state). Equations, for free particle i with mass m_i:
//   x_i' = v_i,
//   v_i' = a_i = (1/m_i) sum_{springs s at i} F_s,i + g - (c_drag/m_i) v_i,
//   F_s,i = [k (|d| - r) + c (v_o - v_i) . u] u,  d = x_o - x_i,  u = d/|d|  (o the other end).
// Jacobian of y' = [v; a]: J = [[0, I], [K, C]], K = da/dx, C = da/dv, built from 3x3 blocks
// per spring: with l = |d|, P = I - u u^T, w = v_o - v_i,
//   dF_s,i/dx_o = k [u u^T + (1 - r/l) P] + (c/l) [u (P w)^T + (u.w) P] = -dF_s,i/dx_i,
//   dF_s,i/dv_o = c u u^T = -dF_s,i/dv_i;  drag adds -(c_drag/m_i) I to C.
// IMEX split: f_I = [v; spring forces/m] (stiff), f_E = [0; g - c_drag v/m].
// Energy: sum over free particles of m |v|^2/2 + sum over all springs of k (|d| - r)^2/2
//   - sum over all particles (pinned ones included, a constant) of m g.x.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "ordo/core/ode_system.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/scenes/scene.hpp"

namespace ordo {

/// How MassSpringSystem evaluates the spring forces.
enum class ForcePath {
  /// Springs that form stencil runs (see MassSpringSystem) by the run loops, the rest by the
  /// general spring-list loop: the sheets' grids (cloth, membrane), ropes and soft bodies run
  /// almost entirely as stencils, any scene file works.
  automatic,
  /// Every spring by the general spring-list loop (one gather per spring end), for comparisons.
  general
};

/// @brief The ODE of a Scene on its free particles.
///
/// Force loops. The free-free springs are grouped into stencil runs: maximal sequences of
/// springs with the same stiffness, rest length and damping whose first ends are consecutive
/// free particles p, p+1, ... and whose second ends are at a fixed slot offset (p + o, p+1 + o,
/// ...), found from the scene data alone (in any spring order, with either end first). On a
/// regular sheet each spring family (structural along x and y, both shears, bends) of each grid
/// row is such a run. A run is evaluated without index arrays: contiguous, stride-3 loads of x
/// and v, forces into a small buffer, then two contiguous updates of the force array; no
/// per-spring data is read. Runs shorter than a few springs, and springs to pinned particles,
/// stay in the general structure-of-arrays loop. Both paths compute each spring's force with the
/// same arithmetic; only the order in which forces are summed at a particle differs (round-off).
///
/// Contract:
/// - rhs(), acceleration(), rhs_explicit(), rhs_implicit() evaluate only the terms the scene has
///   (no damping terms if no spring is damped, no drag loop if drag == 0) and never allocate.
/// - jacobian_pattern() builds the pattern once (allocating); jacobian() and
///   implicit_jacobian() refill its values in place and throw std::invalid_argument if the matrix
///   does not have that pattern. The constructor allocates nothing for the Jacobian.
/// - A spring whose ends meet (|d| = 0) during a run yields non-finite values (the direction is
///   undefined); the run loop reports that as divergence.
class MassSpringSystem final : public SecondOrderSystem {
 public:
  /// @throws std::invalid_argument with scene_defect() if the scene is not usable.
  explicit MassSpringSystem(Scene scene, std::string name = "mass-spring",
                            ForcePath path = ForcePath::automatic);

  Index dofs() const override { return 3 * free_count(); }
  std::string_view name() const override { return name_; }
  void rhs(Real t, ConstVectorRef y, VectorRef ydot) const override;
  void acceleration(Real t, ConstVectorRef x, ConstVectorRef v, VectorRef a) const override;
  /// True only if some spring (with a free end) is damped or drag > 0.
  bool acceleration_depends_on_velocity() const override { return damped_ || drag_ > 0; }

  bool has_jacobian() const override { return true; }
  /// Pattern: the identity block of dx'/dv; for every free particle the 3x3 K blocks of itself
  /// and of each free particle it shares a spring with; C blocks with the same particle pattern
  /// when some spring is damped, else only C's diagonal when drag > 0, else no C entries.
  void jacobian_pattern(SparseMatrix& J) const override;
  void jacobian(Real t, ConstVectorRef y, SparseMatrix& J) const override;

  bool has_acceleration_jacobian() const override { return true; }
  /// K: the 3x3 blocks of each free particle with itself and its spring neighbours; C: the same
  /// pattern when some spring is damped, else the diagonal when drag > 0, else no entries.
  void acceleration_jacobian_pattern(SparseMatrix& K, SparseMatrix& C) const override;
  void acceleration_jacobian(Real t, ConstVectorRef y, SparseMatrix& K,
                             SparseMatrix& C) const override;
  /// K and C of f_I (C without the drag term).
  void implicit_acceleration_jacobian(Real t, ConstVectorRef y, SparseMatrix& K,
                                      SparseMatrix& C) const override;
  /// The particle masses, three entries each.
  void mass_diagonal(VectorRef m) const override;

  bool has_split() const override { return true; }
  void rhs_explicit(Real t, ConstVectorRef y, VectorRef f_explicit) const override;
  void rhs_implicit(Real t, ConstVectorRef y, VectorRef f_implicit) const override;
  /// The Jacobian of f_I (J without the drag term), with the pattern of jacobian_pattern().
  void implicit_jacobian(Real t, ConstVectorRef y, SparseMatrix& J) const override;

  /// True: the springs with a free end, in scene order (the free end as end a); rhs_explicit()
  /// is gravity and drag, the forces that are not springs.
  bool has_distance_constraints() const override { return true; }
  /// Every spring with a free end, in scene order, built on each call.
  std::vector<DistanceConstraint> distance_constraints() const override;

  bool has_energy() const override { return true; }
  Real energy(Real t, ConstVectorRef y) const override;
  /// "spring_damping" when some spring with a free end is damped, "drag" when drag > 0.
  std::vector<std::string> dissipation_mechanisms() const override;
  void dissipation_rates(Real t, ConstVectorRef y, VectorRef power) const override;

  /// @name The scene behind the state.
  ///@{
  const Scene& scene() const { return scene_; }
  /// Number of free particles n (the state has 6 n entries).
  Index free_count() const { return static_cast<Index>(free_.size()); }
  /// Scene index of the free particle in state slot i, for i < free_count().
  const std::vector<Index>& free_particles() const { return free_; }
  /// State slot of a scene particle, or -1 if it is pinned.
  Index slot(Index particle) const { return slot_[static_cast<std::size_t>(particle)]; }
  /// Springs whose forces the stencil runs evaluate (0 with ForcePath::general).
  Index stencil_springs() const { return stencil_springs_; }
  /// Number of stencil runs (after splitting long runs into cache-sized pieces).
  Index stencil_runs() const { return static_cast<Index>(runs_.size()); }
  /// y0: the scene's positions and velocities of the free particles.
  Vector initial_state() const;
  /// Positions of the free particles in y, as the columns of a 3 x n matrix.
  /// @throws std::invalid_argument if y.size() != size() (also all_positions()).
  Eigen::Matrix3Xd free_positions(ConstVectorRef y) const;
  /// Positions of all scene particles in y (pinned ones from the scene), 3 x particles.
  Eigen::Matrix3Xd all_positions(ConstVectorRef y) const;
  ///@}

 private:
  /// Springs s < count joining state offsets a0 + 3 s and a0 + 3 s + offset (offset > 0).
  struct SpringRun {
    Index a0 = 0;
    Index offset = 0;
    Index count = 0;
    Real k = 0;
    Real rest = 0;
    Real c = 0;
  };
  void build_runs(ForcePath path);
  /// f += the forces of the runs (compiled for several instruction sets, chosen at load time).
  static void add_run_forces(const SpringRun* runs, std::size_t n_runs, bool damped, const Real* x,
                             const Real* v, Real* f);
  template <bool Damped>
  void add_spring_forces(const Real* x, const Real* v, Real* f) const;
  /// f = the spring forces on the free particles (3 per particle); finish(i0, i1) is called on
  /// consecutive ranges covering [0, 3 n) as soon as f[i0, i1) is final (still in cache).
  template <class Finish>
  void spring_forces(const Real* x, const Real* v, Real* f, const Finish& finish) const;
  /// a[i0, i1) = the full accelerations (springs, gravity, drag) from the spring forces in it.
  void finish_accelerations(Index i0, Index i1, const Real* v, Real* a) const;
  /// For each free particle, the sorted free particles it shares a spring with (itself included).
  std::vector<std::vector<Index>> coupled_particles() const;
  /// Calls add(row, col, Kd, Cd, s) for every 3x3 block dF_row/dx_col = s Kd (and s Cd for v) of
  /// the springs, and add_drag(row, c_drag/m) for every particle when with_drag.
  template <class AddBlocks, class AddDrag>
  void accumulate_jacobian(ConstVectorRef y, bool with_drag, const AddBlocks& add,
                           const AddDrag& add_drag) const;
  void fill_jacobian(ConstVectorRef y, SparseMatrix& J, bool with_drag) const;
  void fill_blocks(ConstVectorRef y, SparseMatrix& K, SparseMatrix& C, bool with_drag) const;

  Scene scene_;
  std::string name_;
  std::vector<Index> free_;  ///< scene index per state slot
  std::vector<Index> slot_;  ///< state slot per scene particle (-1: pinned)
  std::vector<Real> mass_;   ///< per free particle
  std::vector<Real> inv_mass_;
  Vector3 gravity_;
  Real drag_ = 0;
  bool damped_ = false;  ///< some spring with a free end has damping > 0

  Real uniform_inv_mass_ = 0;  ///< 1/m when every free particle has mass m, else 0

  // Springs between two free particles, structure of arrays: a_, b_ are state offsets 3 * slot.
  // All of them (Jacobian, pattern); the force loops use runs_ and the gen_ lists.
  std::vector<Index> ff_a_, ff_b_;
  std::vector<Real> ff_k_, ff_rest_, ff_c_;
  std::vector<SpringRun> runs_;  ///< stencil runs, in increasing a0 (a sweep through memory)
  Index stencil_springs_ = 0;
  // Free-free springs not in a run, for the general loop.
  std::vector<Index> gen_a_, gen_b_;
  std::vector<Real> gen_k_, gen_rest_, gen_c_;
  // Springs from a free particle (offset fp_a_) to a pinned one at fp_anchor_ (3 per spring).
  std::vector<Index> fp_a_;
  std::vector<Real> fp_anchor_, fp_k_, fp_rest_, fp_c_;
};

/// @brief A Problem around a scene: system MassSpringSystem(scene, name), y0 its initial state,
/// t in [0, t_end], no exact solution, ErrorMeasure::particle_position, params empty; rebuild
/// builds a new MassSpringSystem from the same scene (kept immutable and shared).
/// @throws std::invalid_argument if the scene is not usable (see scene_defect()).
Problem make_scene_problem(const std::string& name, Scene scene, Real t_end = 1);

}  // namespace ordo
