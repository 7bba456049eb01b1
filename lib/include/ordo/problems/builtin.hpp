// SPDX-License-Identifier: BSD-3-Clause
// The small built-in problems of docs/problems.md (harmonic, damped, projectile, kepler,
// stiff-decay) as concrete classes: each is both the system and its exact solution, with an
// analytic sparse Jacobian. make_problem() (problem.hpp) wraps them with their parameters.
//
// harmonic     x'' = -(k/m) x;  x(0) = 1, v(0) = 0, t in [0, 10];  x = cos(w t), w = sqrt(k/m).
//              Energy E = m v^2/2 + k x^2/2 (conserved).
// damped       m x'' = -k x - c x';  x(0) = 1, v(0) = 0, t in [0, 10].  With w0 = sqrt(k/m),
//              gamma = c/(2m), mu = w0^2 - gamma^2 (> 0 under-, = 0 critically, < 0 over-damped):
//                x = e^{-gamma t} (C(t) + gamma S(t)),  v = -w0^2 e^{-gamma t} S(t),
//              where C = cos(sqrt(mu) t), S = sin(sqrt(mu) t)/sqrt(mu) (mu > 0); C = 1, S = t
//              (mu = 0); C = cosh(beta t), S = sinh(beta t)/beta, beta = sqrt(-mu) (mu < 0).
//              These are continuous in mu, so the closed form is robust near critical damping.
//              Energy E = m v^2/2 + k x^2/2 (dissipated: E' = -c v^2).
// projectile   x'' = g, 3-D, g = (0, 0, g_z);  x(0) = 0, v(0) = (1, 0, 10), t in [0, 2];
//              x = x0 + v0 t + g t^2/2.  Energy E = v^2/2 - g.x (m = 1, conserved).
// kepler       q'' = -q/|q|^3, 2-D, mu = 1;  y = [q; p], p = q';  q(0) = (1-e, 0),
//              p(0) = (0, sqrt((1+e)/(1-e))), t in [0, 2.5].  Exact: solve Kepler's equation
//              E - e sin E = t for E, q = (cos E - e, sqrt(1-e^2) sin E),
//              p = (-sin E, sqrt(1-e^2) cos E)/(1 - e cos E); period 2 pi.
//              Invariants: H = |p|^2/2 - 1/|q| = -1/2, L = q1 p2 - q2 p1 = sqrt(1-e^2).
// stiff-decay  y' = lambda (y - cos t) - sin t;  y(0) = 1, t in [0, 1];  y = cos t.
//              IMEX split f_I = lambda y, f_E = -lambda cos t - sin t.
// robertson    y1' = -0.04 y1 + 1e4 y2 y3,  y2' = 0.04 y1 - 1e4 y2 y3 - 3e7 y2^2,  y3' = 3e7 y2^2;
//              y(0) = (1, 0, 0), t in [0, t_end = 1e5].  No closed form; y1 + y2 + y3 = 1 is
//              conserved (the rates sum to zero).  Stiff: eigenvalues down to about -1e4 once y2
//              reaches its quasi-steady ~3.6e-5 (t ~ 1e-2).  Robertson (1966); Hairer, Wanner,
//              Solving ODEs II, sec. IV.1 and IV.10.
// Source: docs/problems.md (the project's standard problems); the damped forms are the textbook
// solutions of the linear oscillator, e.g. Hairer, Norsett & Wanner, Solving ODEs I, sec. I.13.
#pragma once

#include <string_view>

#include "ordo/core/ode_system.hpp"
#include "ordo/integrate/events.hpp"

namespace ordo {

/// @brief Solves Kepler's equation E - e sin E = M for the eccentric anomaly E by Newton's
/// method, to round-off.
/// @param[in] e eccentricity, 0 <= e < 1
/// @param[in] mean_anomaly M, any real (reduced to [-pi, pi] internally, so E - M is 2 pi
///            periodic)
/// @return E with |E - e sin E - M| at round-off level
Real solve_kepler(Real e, Real mean_anomaly);

/// harmonic: x'' = -(k/m) x on y = [x; v].
class HarmonicOscillator final : public SecondOrderSystem, public ExactSolution {
 public:
  HarmonicOscillator(Real m, Real k);
  Index dofs() const override { return 1; }
  std::string_view name() const override { return "harmonic"; }
  void acceleration(Real t, ConstVectorRef x, ConstVectorRef v, VectorRef a) const override;
  bool acceleration_depends_on_velocity() const override { return false; }
  bool has_jacobian() const override { return true; }
  void jacobian_pattern(SparseMatrix& J) const override;
  void jacobian(Real t, ConstVectorRef y, SparseMatrix& J) const override;
  bool has_energy() const override { return true; }
  Real energy(Real t, ConstVectorRef y) const override;
  void exact(Real t, VectorRef y) const override;
  Vector initial_state() const;

 private:
  Real m_, k_, w_;
};

/// damped: m x'' = -k x - c x' on y = [x; v], all three damping regimes.
class DampedOscillator final : public SecondOrderSystem, public ExactSolution {
 public:
  enum class Regime { under, critical, over };
  DampedOscillator(Real m, Real k, Real c);
  Index dofs() const override { return 1; }
  std::string_view name() const override { return "damped"; }
  void acceleration(Real t, ConstVectorRef x, ConstVectorRef v, VectorRef a) const override;
  bool acceleration_depends_on_velocity() const override { return true; }
  bool has_jacobian() const override { return true; }
  /// Pattern (0,1), (1,0), (1,1); the (1,1) entry is -c/m, present even when c = 0.
  void jacobian_pattern(SparseMatrix& J) const override;
  void jacobian(Real t, ConstVectorRef y, SparseMatrix& J) const override;
  bool has_energy() const override { return true; }
  Real energy(Real t, ConstVectorRef y) const override;
  /// "damping" when c > 0: power c v^2 (dE/dt = -c v^2).
  std::vector<std::string> dissipation_mechanisms() const override;
  void dissipation_rates(Real t, ConstVectorRef y, VectorRef power) const override;
  void exact(Real t, VectorRef y) const override;
  Vector initial_state() const;
  /// The regime by the sign of mu = w0^2 - gamma^2 as computed (critical only when mu == 0).
  Regime regime() const;

 private:
  Real m_, k_, c_;
  Real gamma_;  ///< c / (2 m)
  Real w0sq_;   ///< k / m
  Real mu_;     ///< w0^2 - gamma^2, computed as (w0 - gamma)(w0 + gamma)
};

/// projectile: x'' = (0, 0, g_z) on y = [x; v] in 3-D.
class Projectile final : public SecondOrderSystem, public ExactSolution {
 public:
  explicit Projectile(Real g_z);
  Index dofs() const override { return 3; }
  std::string_view name() const override { return "projectile"; }
  void acceleration(Real t, ConstVectorRef x, ConstVectorRef v, VectorRef a) const override;
  bool acceleration_depends_on_velocity() const override { return false; }
  bool has_jacobian() const override { return true; }
  /// Pattern: the identity block dx'/dv only (dv'/dx = 0).
  void jacobian_pattern(SparseMatrix& J) const override;
  void jacobian(Real t, ConstVectorRef y, SparseMatrix& J) const override;
  bool has_energy() const override { return true; }
  Real energy(Real t, ConstVectorRef y) const override;
  void exact(Real t, VectorRef y) const override;
  Vector initial_state() const;

 private:
  Real g_z_;
};

/// @brief bouncing-ball: z'' = -g above a floor at z = 0, dropped from height h0 at rest; at
/// each impact the velocity becomes -e times itself (the event "bounce", Problem::events).
///
/// Exact: the first impact at t_1 = sqrt(2 h0 / g) with speed v_1 = sqrt(2 g h0); the k-th
/// rebound leaves at e^k v_1, so t_{k+1} = t_k + 2 e^k v_1 / g (bounce_time()). Between impacts
/// the flight is a parabola, which every method of order >= 2 integrates exactly.
class BouncingBall final : public SecondOrderSystem, public ExactSolution {
 public:
  BouncingBall(Real g, Real e, Real h0);
  Index dofs() const override { return 1; }
  std::string_view name() const override { return "bouncing-ball"; }
  void acceleration(Real t, ConstVectorRef x, ConstVectorRef v, VectorRef a) const override;
  bool acceleration_depends_on_velocity() const override { return false; }
  bool has_jacobian() const override { return true; }
  void jacobian_pattern(SparseMatrix& J) const override;
  void jacobian(Real t, ConstVectorRef y, SparseMatrix& J) const override;
  bool has_energy() const override { return true; }
  Real energy(Real t, ConstVectorRef y) const override;
  /// The piecewise parabola through the exact impacts (the state just after an impact at one).
  void exact(Real t, VectorRef y) const override;
  /// t_k, the time of the k-th impact (k >= 1).
  Real bounce_time(int k) const;
  /// The events: "bounce", z falling through 0, resets v to -e v (and z to 0).
  Events events() const;
  Vector initial_state() const;

 private:
  Real g_, e_, h0_;
};

/// kepler: q'' = -q/|q|^3 on y = [q; p] in 2-D.
class KeplerProblem final : public SecondOrderSystem, public ExactSolution {
 public:
  explicit KeplerProblem(Real e);
  Index dofs() const override { return 2; }
  std::string_view name() const override { return "kepler"; }
  void acceleration(Real t, ConstVectorRef x, ConstVectorRef v, VectorRef a) const override;
  bool acceleration_depends_on_velocity() const override { return false; }
  bool has_jacobian() const override { return true; }
  void jacobian_pattern(SparseMatrix& J) const override;
  void jacobian(Real t, ConstVectorRef y, SparseMatrix& J) const override;
  bool has_energy() const override { return true; }
  /// H = |p|^2/2 - 1/|q|.
  Real energy(Real t, ConstVectorRef y) const override;
  void exact(Real t, VectorRef y) const override;
  Vector initial_state() const;
  /// L = q1 p2 - q2 p1 (conserved, sqrt(1 - e^2) on the exact orbit).
  static Real angular_momentum(ConstVectorRef y);

 private:
  Real e_;
};

/// stiff-decay: y' = lambda (y - cos t) - sin t, scalar, with the IMEX split f_I = lambda y.
class StiffDecay final : public OdeSystem, public ExactSolution {
 public:
  explicit StiffDecay(Real lambda);
  Index size() const override { return 1; }
  std::string_view name() const override { return "stiff-decay"; }
  void rhs(Real t, ConstVectorRef y, VectorRef ydot) const override;
  bool has_jacobian() const override { return true; }
  void jacobian_pattern(SparseMatrix& J) const override;
  void jacobian(Real t, ConstVectorRef y, SparseMatrix& J) const override;
  bool has_split() const override { return true; }
  /// f_E = -lambda cos t - sin t.
  void rhs_explicit(Real t, ConstVectorRef y, VectorRef f_explicit) const override;
  /// f_I = lambda y.
  void rhs_implicit(Real t, ConstVectorRef y, VectorRef f_implicit) const override;
  void implicit_jacobian(Real t, ConstVectorRef y, SparseMatrix& J) const override;
  void exact(Real t, VectorRef y) const override;
  Vector initial_state() const;

 private:
  Real lambda_;
};

/// @brief robertson: the three-species chemical kinetics of Robertson (stiff, autonomous).
///
/// Jacobian (sparse, 7 stored entries, J(2, 2) = 0 is not stored):
///   [ -0.04   1e4 y3              1e4 y2  ]
///   [  0.04  -1e4 y3 - 6e7 y2    -1e4 y2  ]
///   [  0      6e7 y2              0       ]
class Robertson final : public OdeSystem {
 public:
  Index size() const override { return 3; }
  std::string_view name() const override { return "robertson"; }
  void rhs(Real t, ConstVectorRef y, VectorRef ydot) const override;
  bool has_jacobian() const override { return true; }
  void jacobian_pattern(SparseMatrix& J) const override;
  void jacobian(Real t, ConstVectorRef y, SparseMatrix& J) const override;
  /// y1 + y2 + y3 (1 on the exact solution).
  static Real total_mass(ConstVectorRef y) { return y[0] + y[1] + y[2]; }
  Vector initial_state() const;
};

}  // namespace ordo
