// SPDX-License-Identifier: BSD-3-Clause
// Nystrom's fourth-order Runge-Kutta-Nystrom method.
#include "ordo/steppers/rkn.hpp"

#include "steppers/require_second_order.hpp"

namespace ordo {

void Rkn4::init(const OdeSystem& sys) {
  const Index n = detail::require_second_order(*this, sys);
  for (Vector* w : {&k1_, &k2_, &k3_, &x_stage_, &v_stage_}) w->resize(n);
  rhs_evals_ = 0;
}

void Rkn4::step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) {
  const Index n = k1_.size();
  const auto x = y.head(n);
  const auto v = y.tail(n);
  sys.acceleration(t, x, v, k1_);
  x_stage_ = x + (h / 2) * v + (h * h / 8) * k1_;
  v_stage_ = v + (h / 2) * k1_;
  sys.acceleration(t + h / 2, x_stage_, v_stage_, k2_);
  x_stage_ = x + h * v + (h * h / 2) * k2_;
  v_stage_ = v + h * (2 * k2_ - k1_);
  sys.acceleration(t + h, x_stage_, v_stage_, k3_);
  rhs_evals_ += 3;
  y_next.head(n) = x + h * v + (h * h / 6) * (k1_ + 2 * k2_);
  y_next.tail(n) = v + (h / 6) * (k1_ + 4 * k2_ + k3_);
}

Eigen::Matrix2d Rkn4::oscillator_increment(Real s, Real zeta) const {
  // (X, V) = (x, v/w), K = h k / w = -s X - 2 zeta s V; h^2 k / 8 in x is (s / 8) K in X.
  Eigen::Matrix2d e;
  for (int col = 0; col < 2; ++col) {
    const Real x = col == 0, v = col == 1;
    const Real k1 = -s * x - 2 * zeta * s * v;
    const Real k2 = -s * (x + s / 2 * v + s / 8 * k1) - 2 * zeta * s * (v + k1 / 2);
    const Real k3 = -s * (x + s * v + s / 2 * k2) - 2 * zeta * s * (v + 2 * k2 - k1);
    e(0, col) = s * v + s / 6 * (k1 + 2 * k2);
    e(1, col) = (k1 + 4 * k2 + k3) / 6;
  }
  return e;
}

}  // namespace ordo
