// SPDX-License-Identifier: BSD-3-Clause
// The small built-in problems: right-hand sides, analytic Jacobians, energies and exact
// solutions (equations in ordo/problems/builtin.hpp).
#include "ordo/problems/builtin.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "problems/sparse_pattern.hpp"

namespace ordo {
namespace {

using StorageIndex = SparseMatrix::StorageIndex;
constexpr Real eps = std::numeric_limits<Real>::epsilon();

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}

bool finite(Real x) { return std::isfinite(x); }

}  // namespace

// ---------------------------------------------------------------------------------------------
Real solve_kepler(Real e, Real mean_anomaly) {
  require(e >= 0 && e < 1, "solve_kepler: the eccentricity must be in [0, 1)");
  require(finite(mean_anomaly), "solve_kepler: the mean anomaly must be finite");
  constexpr Real two_pi = 2 * std::numbers::pi;
  const Real turns = std::round(mean_anomaly / two_pi);
  const Real m = mean_anomaly - turns * two_pi;  // in [-pi, pi]
  // f(E) = E - e sin E - m is increasing (f' >= 1 - e > 0) and |E - m| <= e: keep a bracket and
  // fall back to bisection if a Newton step leaves it. Danby's start E0 = m + 0.85 e sign(m).
  Real lo = m - e;
  Real hi = m + e;
  Real E = m + 0.85 * e * (m >= 0 ? 1 : -1);
  E = std::clamp(E, lo, hi);
  for (int it = 0; it < 100; ++it) {
    const Real f = E - e * std::sin(E) - m;
    if (f == 0) break;
    if (f > 0) {
      hi = E;
    } else {
      lo = E;
    }
    const Real dE = f / (1 - e * std::cos(E));
    Real next = E - dE;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const Real step = std::abs(next - E);
    E = next;
    if (step <= 4 * eps * std::max(Real(1), std::abs(E))) break;
  }
  return E + turns * two_pi;
}

// ---------------------------------------------------------------------------------------------
HarmonicOscillator::HarmonicOscillator(Real m, Real k) : m_(m), k_(k), w_(0) {
  require(m > 0 && k > 0 && finite(m) && finite(k), "HarmonicOscillator: need m > 0, k > 0");
  w_ = std::sqrt(k / m);
}

void HarmonicOscillator::acceleration(Real, ConstVectorRef x, ConstVectorRef, VectorRef a) const {
  a[0] = -(k_ / m_) * x[0];
}

void HarmonicOscillator::jacobian_pattern(SparseMatrix& J) const {
  detail::set_pattern(J, 2, {0, 1, 2}, {1, 0});
}

void HarmonicOscillator::jacobian(Real, ConstVectorRef, SparseMatrix& J) const {
  detail::require_pattern(J, 2, 2, "harmonic");
  Real* val = J.valuePtr();
  val[0] = -k_ / m_;  // (1, 0)
  val[1] = 1;         // (0, 1)
}

Real HarmonicOscillator::energy(Real, ConstVectorRef y) const {
  return 0.5 * m_ * y[1] * y[1] + 0.5 * k_ * y[0] * y[0];
}

void HarmonicOscillator::exact(Real t, VectorRef y) const {
  y[0] = std::cos(w_ * t);
  y[1] = -w_ * std::sin(w_ * t);
}

Vector HarmonicOscillator::initial_state() const { return Vector{{1.0, 0.0}}; }

// ---------------------------------------------------------------------------------------------
DampedOscillator::DampedOscillator(Real m, Real k, Real c) : m_(m), k_(k), c_(c) {
  require(m > 0 && k > 0 && c >= 0 && finite(m) && finite(k) && finite(c),
          "DampedOscillator: need m > 0, k > 0, c >= 0");
  gamma_ = c / (2 * m);
  w0sq_ = k / m;
  const Real w0 = std::sqrt(w0sq_);
  mu_ = (w0 - gamma_) * (w0 + gamma_);  // factored: no cancellation near critical damping
}

void DampedOscillator::acceleration(Real, ConstVectorRef x, ConstVectorRef v, VectorRef a) const {
  a[0] = -(k_ * x[0] + c_ * v[0]) / m_;
}

void DampedOscillator::jacobian_pattern(SparseMatrix& J) const {
  detail::set_pattern(J, 2, {0, 1, 3}, {1, 0, 1});
}

void DampedOscillator::jacobian(Real, ConstVectorRef, SparseMatrix& J) const {
  detail::require_pattern(J, 2, 3, "damped");
  Real* val = J.valuePtr();
  val[0] = -k_ / m_;  // (1, 0)
  val[1] = 1;         // (0, 1)
  val[2] = -c_ / m_;  // (1, 1)
}

std::vector<std::string> DampedOscillator::dissipation_mechanisms() const {
  return c_ > 0 ? std::vector<std::string>{"damping"} : std::vector<std::string>{};
}
void DampedOscillator::dissipation_rates(Real, ConstVectorRef y, VectorRef power) const {
  power[0] = c_ * y[1] * y[1];
}

Real DampedOscillator::energy(Real, ConstVectorRef y) const {
  return 0.5 * m_ * y[1] * y[1] + 0.5 * k_ * y[0] * y[0];
}

DampedOscillator::Regime DampedOscillator::regime() const {
  if (mu_ > 0) return Regime::under;
  if (mu_ == 0) return Regime::critical;
  return Regime::over;
}

void DampedOscillator::exact(Real t, VectorRef y) const {
  const Real g = gamma_;
  if (mu_ >= 0) {
    // Under-damped (mu > 0) and critical (mu = 0, C = 1, S = t): S = sin(w t)/w keeps full
    // relative accuracy as w -> 0, so the formula passes continuously into the critical one.
    Real C = 1;
    Real S = t;
    if (mu_ > 0) {
      const Real w = std::sqrt(mu_);
      C = std::cos(w * t);
      S = std::sin(w * t) / w;
    }
    const Real decay = std::exp(-g * t);
    y[0] = decay * (C + g * S);
    y[1] = -w0sq_ * decay * S;
    return;
  }
  const Real b = std::sqrt(-mu_);
  if (b * t <= 1) {
    // Near critical (small b t): cosh and sinh(b t)/b are accurate and cannot overflow.
    const Real decay = std::exp(-g * t);
    const Real C = std::cosh(b * t);
    const Real S = std::sinh(b * t) / b;
    y[0] = decay * (C + g * S);
    y[1] = -w0sq_ * decay * S;
    return;
  }
  // b t > 1: the two exponentials e^{r1 t}, e^{r2 t} with r1 = b - gamma = -w0^2/(gamma + b)
  // (written without cancellation) and r2 = -(gamma + b); no overflow of cosh for large b t.
  const Real e1 = std::exp(-w0sq_ / (g + b) * t);
  const Real e2 = std::exp(-(g + b) * t);
  y[0] = 0.5 * ((1 + g / b) * e1 + (1 - g / b) * e2);
  y[1] = -w0sq_ / (2 * b) * (e1 - e2);
}

Vector DampedOscillator::initial_state() const { return Vector{{1.0, 0.0}}; }

// ---------------------------------------------------------------------------------------------
Projectile::Projectile(Real g_z) : g_z_(g_z) {
  require(finite(g_z), "Projectile: g must be finite");
}

void Projectile::acceleration(Real, ConstVectorRef, ConstVectorRef, VectorRef a) const {
  a[0] = 0;
  a[1] = 0;
  a[2] = g_z_;
}

void Projectile::jacobian_pattern(SparseMatrix& J) const {
  detail::set_pattern(J, 6, {0, 0, 0, 0, 1, 2, 3}, {0, 1, 2});
}

void Projectile::jacobian(Real, ConstVectorRef, SparseMatrix& J) const {
  detail::require_pattern(J, 6, 3, "projectile");
  std::fill(J.valuePtr(), J.valuePtr() + 3, Real(1));
}

Real Projectile::energy(Real, ConstVectorRef y) const {
  return 0.5 * y.tail<3>().squaredNorm() - g_z_ * y[2];
}

void Projectile::exact(Real t, VectorRef y) const {
  const Real v0[3] = {1, 0, 10};
  const Real g[3] = {0, 0, g_z_};
  for (int i = 0; i < 3; ++i) {
    y[i] = v0[i] * t + 0.5 * g[i] * t * t;
    y[3 + i] = v0[i] + g[i] * t;
  }
}

Vector Projectile::initial_state() const { return Vector{{0.0, 0.0, 0.0, 1.0, 0.0, 10.0}}; }

// ---------------------------------------------------------------------------------------------
BouncingBall::BouncingBall(Real g, Real e, Real h0) : g_(g), e_(e), h0_(h0) {
  require(finite(g) && g > 0, "BouncingBall: g must be finite and > 0");
  require(e > 0 && e <= 1, "BouncingBall: the restitution e must be in (0, 1]");
  require(finite(h0) && h0 > 0, "BouncingBall: the height h0 must be finite and > 0");
}

void BouncingBall::acceleration(Real, ConstVectorRef, ConstVectorRef, VectorRef a) const {
  a[0] = -g_;
}

void BouncingBall::jacobian_pattern(SparseMatrix& J) const {
  detail::set_pattern(J, 2, {0, 0, 1}, {0});
}

void BouncingBall::jacobian(Real, ConstVectorRef, SparseMatrix& J) const {
  detail::require_pattern(J, 2, 1, "bouncing-ball");
  J.valuePtr()[0] = 1;
}

Real BouncingBall::energy(Real, ConstVectorRef y) const { return 0.5 * y[1] * y[1] + g_ * y[0]; }

Real BouncingBall::bounce_time(int k) const {
  require(k >= 1, "BouncingBall::bounce_time: k must be >= 1");
  const Real v1 = std::sqrt(2 * g_ * h0_);
  Real t = std::sqrt(2 * h0_ / g_);
  Real v = v1;
  for (int j = 1; j < k; ++j) {
    v *= e_;
    t += 2 * v / g_;
  }
  return t;
}

void BouncingBall::exact(Real t, VectorRef y) const {
  Real t_k = std::sqrt(2 * h0_ / g_);
  if (t < t_k) {
    y[0] = h0_ - 0.5 * g_ * t * t;
    y[1] = -g_ * t;
    return;
  }
  Real v = e_ * std::sqrt(2 * g_ * h0_);  // leaving the first impact
  // Past the accumulation point t_1 (1 + e) / (1 - e) the ball rests (the flights vanish).
  while (v > 0 && t >= t_k + 2 * v / g_) {
    t_k += 2 * v / g_;
    v *= e_;
    if (v < 1e-300) v = 0;
  }
  const Real s = t - t_k;
  y[0] = v > 0 ? v * s - 0.5 * g_ * s * s : 0;
  y[1] = v > 0 ? v - g_ * s : 0;
}

Events BouncingBall::events() const {
  Events ev;
  ev.specs = {{"bounce", -1, false, true}};
  ev.values = [](Real, ConstVectorRef y, VectorRef g) { g[0] = y[0]; };
  const Real e = e_;
  ev.reset = [e](std::size_t, Real, VectorRef y) {
    y[0] = 0;  // on the floor (the located root is within round-off of it)
    y[1] = -e * y[1];
  };
  return ev;
}

Vector BouncingBall::initial_state() const { return Vector{{h0_, 0.0}}; }

// ---------------------------------------------------------------------------------------------
KeplerProblem::KeplerProblem(Real e) : e_(e) {
  require(e >= 0 && e < 1, "KeplerProblem: the eccentricity must be in [0, 1)");
}

void KeplerProblem::acceleration(Real, ConstVectorRef x, ConstVectorRef, VectorRef a) const {
  const Real r2 = x[0] * x[0] + x[1] * x[1];
  const Real inv_r3 = 1 / (r2 * std::sqrt(r2));
  a[0] = -x[0] * inv_r3;
  a[1] = -x[1] * inv_r3;
}

void KeplerProblem::jacobian_pattern(SparseMatrix& J) const {
  // Columns q1, q2: rows p1', p2' (2, 3); columns p1, p2: rows q1', q2' (0, 1).
  detail::set_pattern(J, 4, {0, 2, 4, 5, 6}, {2, 3, 2, 3, 0, 1});
}

void KeplerProblem::jacobian(Real, ConstVectorRef y, SparseMatrix& J) const {
  detail::require_pattern(J, 4, 6, "kepler");
  // d(-q_i/r^3)/dq_j = -delta_ij/r^3 + 3 q_i q_j / r^5.
  const Real q1 = y[0];
  const Real q2 = y[1];
  const Real r2 = q1 * q1 + q2 * q2;
  const Real inv_r3 = 1 / (r2 * std::sqrt(r2));
  const Real inv_r5 = inv_r3 / r2;
  Real* val = J.valuePtr();
  val[0] = -inv_r3 + 3 * q1 * q1 * inv_r5;  // (2, 0)
  val[1] = 3 * q1 * q2 * inv_r5;            // (3, 0)
  val[2] = 3 * q1 * q2 * inv_r5;            // (2, 1)
  val[3] = -inv_r3 + 3 * q2 * q2 * inv_r5;  // (3, 1)
  val[4] = 1;                               // (0, 2)
  val[5] = 1;                               // (1, 3)
}

Real KeplerProblem::energy(Real, ConstVectorRef y) const {
  return 0.5 * (y[2] * y[2] + y[3] * y[3]) - 1 / std::hypot(y[0], y[1]);
}

Real KeplerProblem::angular_momentum(ConstVectorRef y) { return y[0] * y[3] - y[1] * y[2]; }

void KeplerProblem::exact(Real t, VectorRef y) const {
  const Real E = solve_kepler(e_, t);
  const Real s = std::sqrt((1 - e_) * (1 + e_));
  const Real cos_e = std::cos(E);
  const Real sin_e = std::sin(E);
  const Real denom = 1 - e_ * cos_e;
  y[0] = cos_e - e_;
  y[1] = s * sin_e;
  y[2] = -sin_e / denom;
  y[3] = s * cos_e / denom;
}

Vector KeplerProblem::initial_state() const {
  return Vector{{1 - e_, 0.0, 0.0, std::sqrt((1 + e_) / (1 - e_))}};
}

// ---------------------------------------------------------------------------------------------
StiffDecay::StiffDecay(Real lambda) : lambda_(lambda) {
  require(finite(lambda), "StiffDecay: lambda must be finite");
}

void StiffDecay::rhs(Real t, ConstVectorRef y, VectorRef ydot) const {
  ydot[0] = lambda_ * (y[0] - std::cos(t)) - std::sin(t);
}

void StiffDecay::jacobian_pattern(SparseMatrix& J) const { detail::set_pattern(J, 1, {0, 1}, {0}); }

void StiffDecay::jacobian(Real, ConstVectorRef, SparseMatrix& J) const {
  detail::require_pattern(J, 1, 1, "stiff-decay");
  J.valuePtr()[0] = lambda_;
}

void StiffDecay::rhs_explicit(Real t, ConstVectorRef, VectorRef f_explicit) const {
  f_explicit[0] = -lambda_ * std::cos(t) - std::sin(t);
}

void StiffDecay::rhs_implicit(Real, ConstVectorRef y, VectorRef f_implicit) const {
  f_implicit[0] = lambda_ * y[0];
}

void StiffDecay::implicit_jacobian(Real t, ConstVectorRef y, SparseMatrix& J) const {
  jacobian(t, y, J);  // f_E does not depend on y
}

void StiffDecay::exact(Real t, VectorRef y) const { y[0] = std::cos(t); }

Vector StiffDecay::initial_state() const { return Vector::Ones(1); }

// ---------------------------------------------------------------------------------------------
void Robertson::rhs(Real, ConstVectorRef y, VectorRef ydot) const {
  const Real slow = 0.04 * y[0];
  const Real middle = 1e4 * y[1] * y[2];
  const Real fast = 3e7 * y[1] * y[1];
  ydot[0] = -slow + middle;
  ydot[1] = slow - middle - fast;
  ydot[2] = fast;
}

void Robertson::jacobian_pattern(SparseMatrix& J) const {
  // Column 0: rows 0, 1; column 1: rows 0, 1, 2; column 2: rows 0, 1.
  detail::set_pattern(J, 3, {0, 2, 5, 7}, {0, 1, 0, 1, 2, 0, 1});
}

void Robertson::jacobian(Real, ConstVectorRef y, SparseMatrix& J) const {
  detail::require_pattern(J, 3, 7, "robertson");
  Real* val = J.valuePtr();
  val[0] = -0.04;                     // (0, 0)
  val[1] = 0.04;                      // (1, 0)
  val[2] = 1e4 * y[2];                // (0, 1)
  val[3] = -1e4 * y[2] - 6e7 * y[1];  // (1, 1)
  val[4] = 6e7 * y[1];                // (2, 1)
  val[5] = 1e4 * y[1];                // (0, 2)
  val[6] = -1e4 * y[1];               // (1, 2)
}

Vector Robertson::initial_state() const { return Vector{{1.0, 0.0, 0.0}}; }

}  // namespace ordo
