// SPDX-License-Identifier: BSD-3-Clause
// Steppers for second-order systems on y = [x; v]: symplectic Euler, constant acceleration and
// velocity Verlet.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "ordo/steppers/constant_acceleration.hpp"
#include "ordo/steppers/symplectic_euler.hpp"
#include "ordo/steppers/velocity_verlet.hpp"
#include "steppers/require_second_order.hpp"

namespace ordo {
using detail::require_second_order;

// Amplification on x'' = -w^2 x - 2 zeta w x' in the variables (X, V) = (x, v/w), s = h w.
// With h a / w = -s X - 2 zeta s V the updates below follow from each method's formula
// (derivations in docs/stability.md); each returns E = M - I.

Eigen::Matrix2d SymplecticEuler::oscillator_increment(Real s, Real zeta) const {
  // V1 = V - s X - 2 zeta s V;  X1 = X + s V1.
  Eigen::Matrix2d e;
  e << -s * s, s * (1 - 2 * zeta * s),  //
      -s, -2 * zeta * s;
  return e;
}

Eigen::Matrix2d ConstantAcceleration::oscillator_increment(Real s, Real zeta) const {
  // X1 = X + s V + (s/2)(-s X - 2 zeta s V);  V1 = V - s X - 2 zeta s V.
  Eigen::Matrix2d e;
  e << -s * s / 2, s * (1 - zeta * s),  //
      -s, -2 * zeta * s;
  return e;
}

Eigen::Matrix2d VelocityVerlet::oscillator_increment(Real s, Real zeta) const {
  // X1 = X + s V + (s/2)(-s X - 2 zeta s V);  V* = V - s X - 2 zeta s V;
  // V1 = V + (1/2)[(-s X - 2 zeta s V) + (-s X1 - 2 zeta s V*)].
  Eigen::Matrix2d e;
  e << -s * s / 2, s * (1 - zeta * s),  //
      -s + s * s * s / 4 + zeta * s * s,
      -2 * zeta * s - s * s / 2 + zeta * s * s * s / 2 + 2 * zeta * zeta * s * s;
  return e;
}

void SymplecticEuler::init(const OdeSystem& sys) {
  a_.resize(require_second_order(*this, sys));
  rhs_evals_ = 0;
}

void SymplecticEuler::step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y,
                           VectorRef y_next) {
  const Index n = a_.size();
  sys.acceleration(t, y.head(n), y.tail(n), a_);
  y_next.tail(n) = y.tail(n) + h * a_;
  y_next.head(n) = y.head(n) + h * y_next.tail(n);
  rhs_evals_ += 1;
}

void ConstantAcceleration::init(const OdeSystem& sys) {
  a_.resize(require_second_order(*this, sys));
  rhs_evals_ = 0;
}

void ConstantAcceleration::step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y,
                                VectorRef y_next) {
  const Index n = a_.size();
  sys.acceleration(t, y.head(n), y.tail(n), a_);
  y_next.head(n) = y.head(n) + h * y.tail(n) + (h * h / 2) * a_;
  y_next.tail(n) = y.tail(n) + h * a_;
  rhs_evals_ += 1;
}

void VelocityVerlet::init(const OdeSystem& sys) {
  const Index n = require_second_order(*this, sys);
  a0_.resize(n);
  a1_.resize(n);
  velocity_dependent_ = sys.acceleration_depends_on_velocity();
  if (velocity_dependent_) {
    v_pred_.resize(n);
    x_cache_.resize(0);
  } else {
    v_pred_.resize(0);
    x_cache_.resize(n);
  }
  cache_valid_ = false;
  rhs_evals_ = 0;
}

void VelocityVerlet::step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y,
                          VectorRef y_next) {
  const Index n = a0_.size();
  const auto x = y.head(n);
  const auto v = y.tail(n);
  // The driver computes t_{n+1} as t0 + (n+1) h, which may differ from the t_n + h cached here by
  // an ulp or two of t: the cached acceleration is accepted within that.
  const Real t_slack = 4 * std::numeric_limits<Real>::epsilon() * (std::abs(t) + std::abs(h));
  if (!velocity_dependent_ && cache_valid_ && std::abs(t - t_cache_) <= t_slack && x == x_cache_) {
    a0_.swap(a1_);  // a(t_n, x_n) computed at the end of the previous step
  } else {
    sys.acceleration(t, x, v, a0_);
    rhs_evals_ += 1;
  }
  y_next.head(n) = x + h * v + (h * h / 2) * a0_;
  if (velocity_dependent_) {
    v_pred_ = v + h * a0_;
    sys.acceleration(t + h, y_next.head(n), v_pred_, a1_);
  } else {
    sys.acceleration(t + h, y_next.head(n), v, a1_);  // v is not read
    x_cache_ = y_next.head(n);
    t_cache_ = t + h;
    cache_valid_ = true;
  }
  rhs_evals_ += 1;
  y_next.tail(n) = v + (h / 2) * (a0_ + a1_);
}

}  // namespace ordo
