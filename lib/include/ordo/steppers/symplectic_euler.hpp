// SPDX-License-Identifier: BSD-3-Clause
// Symplectic (semi-implicit) Euler for second-order systems x'' = a(t, x, v).
#pragma once

#include "ordo/steppers/stepper.hpp"

namespace ordo {

/// @brief Symplectic Euler: v_{n+1} = v_n + h a(t_n, x_n, v_n), x_{n+1} = x_n + h v_{n+1}.
///
/// Order 1, 1 acceleration evaluation per step, explicit. Symplectic for velocity-independent
/// forces (energy error bounded over long times). On x'' = -w^2 x stable for h w < 2.
/// Reference: Hairer, Lubich, Wanner, Geometric Numerical Integration, sec. VI.3.
class SymplecticEuler final : public Stepper {
 public:
  std::string_view name() const override { return "symplectic-euler"; }
  int order() const override { return 1; }
  int stages() const override { return 1; }
  bool needs_second_order() const override { return true; }
  void init(const OdeSystem& sys) override;
  void step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) override;
  StabilityModel stability_model() const override { return StabilityModel::oscillator; }
  /// With s = h w: E = [[-s^2, s (1 - 2 zeta s)], [-s, -2 zeta s]]; undamped: h w <= 2.
  Eigen::Matrix2d oscillator_increment(Real hw, Real zeta) const override;

 private:
  Vector a_;
};

}  // namespace ordo
