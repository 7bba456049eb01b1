// SPDX-License-Identifier: BSD-3-Clause
// The constant-acceleration step for second-order systems x'' = a(t, x, v).
#pragma once

#include "ordo/steppers/stepper.hpp"

namespace ordo {

/// @brief Constant acceleration over the step: a_n = a(t_n, x_n, v_n),
/// x_{n+1} = x_n + h v_n + h^2/2 a_n, v_{n+1} = v_n + h a_n.
///
/// Order 1 (the velocity update is explicit Euler), 1 acceleration evaluation per step, not
/// symplectic. On x'' = -w^2 x unstable for every h > 0 (like explicit Euler).
/// Reference: the kinematics update of many game/cloth engines; see docs/methods.md.
class ConstantAcceleration final : public Stepper {
 public:
  std::string_view name() const override { return "const-accel"; }
  int order() const override { return 1; }
  int stages() const override { return 1; }
  bool needs_second_order() const override { return true; }
  void init(const OdeSystem& sys) override;
  void step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) override;
  StabilityModel stability_model() const override { return StabilityModel::oscillator; }
  /// With s = h w: E = [[-s^2/2, s (1 - zeta s)], [-s, -2 zeta s]]; det M = 1 + s^2/2 - 2 zeta s.
  Eigen::Matrix2d oscillator_increment(Real hw, Real zeta) const override;

 private:
  Vector a_;
};

}  // namespace ordo
