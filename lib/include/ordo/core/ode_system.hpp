// SPDX-License-Identifier: BSD-3-Clause
// The one right-hand-side interface of ordo, y' = f(t, y), and the optional capabilities a system
// may offer (analytic sparse Jacobian, explicit/implicit split, second-order structure, energy).
// An integrator asks for a capability only when it needs it.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "ordo/core/types.hpp"

namespace ordo {

/// @brief A spring seen as a distance constraint C = |x_a - x_b| - rest by a position-based
/// method (xpbd): compliance 1/k, damping coefficient c. The ends are 3-D points in the position
/// half x of y = [x; v]: end a is free, end b free or fixed at `anchor`.
struct DistanceConstraint {
  Index a = 0;   ///< offset in x of the free end a (its 3 coordinates are x[a], x[a+1], x[a+2])
  Index b = -1;  ///< offset in x of end b, or -1 when b is fixed at anchor
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  ///< position of a fixed end b (b == -1)
  Real k = 0;                                        ///< stiffness, >= 0 (0: no elastic force)
  Real rest = 0;                                     ///< rest length, >= 0
  Real damping = 0;  ///< damping coefficient c of the force c (relative velocity . u) u, >= 0
};

/// @brief A first-order ODE system y' = f(t, y) of fixed size n.
///
/// Contract:
/// - rhs() writes f(t, y) into ydot; it must not allocate and must not keep references to y.
/// - rhs() may be called with y and ydot referring to any memory of size n (Eigen maps over
///   SUNDIALS vectors, blocks of a workspace); they never alias each other.
/// - The optional capabilities below default to "absent"; calling an absent capability throws
///   std::logic_error.
/// - Concurrency: one instance is used by one thread at a time, so its const members may use a
///   `mutable` workspace (no allocation in rhs(), no locks needed). Distinct instances may run
///   concurrently (the studies give each worker thread its own, Problem::rebuild), so they must
///   share no mutable state (no non-const globals or statics, no shared caches). The results of
///   a call must not depend on earlier calls (a workspace is scratch, not memory).
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;

  /// Number of unknowns n.
  virtual Index size() const = 0;
  /// ydot = f(t, y).
  virtual void rhs(Real t, ConstVectorRef y, VectorRef ydot) const = 0;
  /// Short identifier, used in reports.
  virtual std::string_view name() const = 0;

  /// @name Analytic Jacobian J = df/dy, sparse with a fixed pattern.
  /// The pattern is built once by jacobian_pattern(); jacobian() then refills the values of a
  /// matrix with exactly that pattern, in place (no allocation, no change of structure).
  ///@{
  virtual bool has_jacobian() const { return false; }
  /// @param[out] J resized to n x n, compressed, with every structural nonzero present.
  virtual void jacobian_pattern(SparseMatrix& J) const;
  /// @param[in,out] J a matrix from jacobian_pattern(); its values are overwritten.
  virtual void jacobian(Real t, ConstVectorRef y, SparseMatrix& J) const;
  ///@}

  /// @name A Jacobian whose pattern follows the state (contacts, neighbour lists).
  /// A system whose nonzeros come and go with y (grains in contact, SPH neighbours) says so with
  /// jacobian_pattern_varies() and gives the pattern at a state through the (t, y) forms below.
  /// jacobian(t, y, J), implicit_jacobian() and the acceleration_jacobian() forms then expect a
  /// matrix with the pattern at that same (t, y); jacobian_pattern(J) without a state is the
  /// pattern at the system's initial state. jacobian_pattern_key(t, y) names the pattern: equal
  /// keys mean equal patterns. A consumer compares keys at every Jacobian evaluation and rebuilds
  /// its pattern and re-analyses (KLU's symbolic factorisation) only when the key changed;
  /// IntegrationStats::pattern_changes counts those. For a system with a fixed pattern the forms
  /// below are the fixed ones and the key is 0.
  ///@{
  virtual bool jacobian_pattern_varies() const { return false; }
  virtual std::uint64_t jacobian_pattern_key(Real /*t*/, ConstVectorRef /*y*/) const { return 0; }
  /// The pattern of jacobian() at (t, y) (default: jacobian_pattern(J)).
  virtual void jacobian_pattern_at(Real t, ConstVectorRef y, SparseMatrix& J) const;
  /// The patterns of acceleration_jacobian() at (t, y) (default: acceleration_jacobian_pattern()).
  virtual void acceleration_jacobian_pattern_at(Real t, ConstVectorRef y, SparseMatrix& K,
                                                SparseMatrix& C) const;
  ///@}

  /// @name Analytic Jacobian J = df/dy as a dense n x n matrix (the common case for small stiff
  /// systems). A system offers it instead of, or beside, the sparse one; the dense and band
  /// solvers use it directly, sparse consumers (KLU, the reduced solvers) convert it.
  ///@{
  virtual bool has_dense_jacobian() const { return false; }
  /// @param[out] J an n x n matrix; every entry is overwritten.
  virtual void dense_jacobian(Real t, ConstVectorRef y, DenseMatrixRef J) const;
  ///@}

  /// @name Split f = f_E + f_I for IMEX methods (f_I is the stiff part, treated implicitly).
  /// A system with a split and a Jacobian provides the Jacobian of f_I alone through
  /// implicit_jacobian(), with the pattern of jacobian_pattern().
  ///@{
  virtual bool has_split() const { return false; }
  virtual void rhs_explicit(Real t, ConstVectorRef y, VectorRef f_explicit) const;
  virtual void rhs_implicit(Real t, ConstVectorRef y, VectorRef f_implicit) const;
  virtual void implicit_jacobian(Real t, ConstVectorRef y, SparseMatrix& J) const;
  ///@}

  /// @name Second-order structure: y = [x; v] with x, v of size n/2 and y' = [v; a(t, x, v)].
  ///@{
  virtual bool is_second_order() const { return false; }
  /// a = a(t, x, v); x, v, a have size size()/2.
  virtual void acceleration(Real t, ConstVectorRef x, ConstVectorRef v, VectorRef a) const;
  /// True when a depends on v (damping, drag): velocity Verlet then needs a second evaluation.
  virtual bool acceleration_depends_on_velocity() const { return true; }
  ///@}

  /// @name Jacobian blocks of a second-order system: J = [[0, I], [K, C]], K = da/dx, C = da/dv.
  /// The reduced Newton solvers (NewtonSystem, --linsol reduced-klu | reduced-cg) use them and
  /// never build J; without them they cut K and C out of jacobian(). Patterns as jacobian()'s:
  /// built once, values refilled in place.
  ///@{
  virtual bool has_acceleration_jacobian() const { return false; }
  /// @param[out] K, C resized to (n/2) x (n/2), compressed, every structural nonzero present
  /// (C may have no entries when a does not depend on v).
  virtual void acceleration_jacobian_pattern(SparseMatrix& K, SparseMatrix& C) const;
  /// K and C of f at (t, y = [x; v]).
  virtual void acceleration_jacobian(Real t, ConstVectorRef y, SparseMatrix& K,
                                     SparseMatrix& C) const;
  /// K and C of the implicit part, for a split whose f_I = [v; a_I(t, x, v)].
  virtual void implicit_acceleration_jacobian(Real t, ConstVectorRef y, SparseMatrix& K,
                                              SparseMatrix& C) const;
  /// @brief The diagonal mass matrix M of a = M^{-1} F(t, x, v) (size n/2; default all ones).
  /// For forces from a potential and a dissipation function (springs, linear drag) M K and M C
  /// are symmetric, which the reduced CG solver relies on.
  virtual void mass_diagonal(VectorRef m) const { m.setOnes(); }
  ///@}

  /// @name Springs as distance constraints, for position-based methods (xpbd).
  /// A second-order system with them has a split (has_split()) whose explicit part
  /// f_E = [0; a_E(t, x, v)] is the acceleration of every force that is not one of the
  /// constraints (a mass-spring scene: gravity and drag), so that
  /// a = a_E + M^{-1} (the constraints' spring forces), M from mass_diagonal().
  ///@{
  virtual bool has_distance_constraints() const { return false; }
  /// The constraints, one per spring with a free end, built on each call (allocating: a method
  /// takes them once, in init()).
  virtual std::vector<DistanceConstraint> distance_constraints() const;
  ///@}

  /// @name A conserved or dissipated energy, for drift reports.
  ///@{
  virtual bool has_energy() const { return false; }
  virtual Real energy(Real t, ConstVectorRef y) const;
  ///@}

  /// @name Dissipation by mechanism, for the energy ledger (docs/energy_ledger.md).
  /// A system with an energy that dissipative forces lower gives the power each mechanism takes
  /// out, P_m(t, y) >= 0 with dE/dt = -sum_m P_m along the exact flow (E = energy()). The ledger
  /// (make_energy_ledger()) integrates them beside the state, so that E + sum_m W_m is conserved
  /// and its drift is numerical error only.
  ///@{
  /// Names of the mechanisms ("contact_damping", "drag", "viscosity"; empty: none).
  virtual std::vector<std::string> dissipation_mechanisms() const { return {}; }
  /// power[m] = P_m(t, y) for the mechanisms in that order (power has their number of entries).
  virtual void dissipation_rates(Real t, ConstVectorRef y, VectorRef power) const;
  ///@}

  /// @name A preconditioner P ~ I - gamma J for the Krylov solver (--linsol gmres
  /// --preconditioner system): SPGMR solves P^{-1} (I - gamma J) x = P^{-1} r (left
  /// preconditioning). setup() is called when SUNDIALS sets up its linear solver, solve() once per
  /// Krylov iteration. Both are const like rhs(): a system that keeps factors keeps them in
  /// mutable members (each thread uses its own system instance, Problem::rebuild).
  ///@{
  virtual bool has_preconditioner() const { return false; }
  /// @brief Prepares P for gamma at (t, y), e.g. factors blocks of I - gamma J.
  /// @return false for a recoverable failure (SUNDIALS then retries with a smaller step)
  virtual bool preconditioner_setup(Real t, ConstVectorRef y, Real gamma) const;
  /// z = P^{-1} r with P from the last setup (gamma: the current value, which may differ).
  virtual void preconditioner_solve(Real t, ConstVectorRef y, ConstVectorRef r, VectorRef z,
                                    Real gamma) const;
  ///@}
};

/// True when sys gives J = df/dy itself, sparse (jacobian()) or dense (dense_jacobian()).
inline bool has_full_jacobian(const OdeSystem& sys) {
  return sys.has_jacobian() || sys.has_dense_jacobian();
}
/// @brief True when sys has any analytic Jacobian: J itself, or for a second-order system the
/// blocks K, C. Every implicit method of ordo (hand-written or SUNDIALS) takes such a system.
inline bool has_analytic_jacobian(const OdeSystem& sys) {
  return has_full_jacobian(sys) || sys.has_acceleration_jacobian();
}

/// @brief Base for systems given as x'' = a(t, x, v): implements rhs() on y = [x; v].
class SecondOrderSystem : public OdeSystem {
 public:
  /// Number of position coordinates (half the state size).
  virtual Index dofs() const = 0;

  Index size() const final { return 2 * dofs(); }
  void rhs(Real t, ConstVectorRef y, VectorRef ydot) const override;
  bool is_second_order() const final { return true; }
};

/// @brief A problem's exact solution y(t), for error measurement.
class ExactSolution {
 public:
  virtual ~ExactSolution() = default;
  virtual void exact(Real t, VectorRef y) const = 0;
};

}  // namespace ordo
