// SPDX-License-Identifier: BSD-3-Clause
// A Runge-Kutta-Nystrom method of order 4 for second-order systems x'' = a(t, x, v).
#pragma once

#include "ordo/steppers/stepper.hpp"

namespace ordo {

/// @brief Nystrom's three-stage fourth-order Runge-Kutta-Nystrom method (c = 0, 1/2, 1):
///   k1 = a(t,       x,                          v)
///   k2 = a(t + h/2, x + h/2 v + h^2/8 k1,       v + h/2 k1)
///   k3 = a(t + h,   x + h v + h^2/2 k2,         v + h (2 k2 - k1))
///   x_{n+1} = x + h v + h^2/6 (k1 + 2 k2),   v_{n+1} = v + h/6 (k1 + 4 k2 + k3).
///
/// Order 4 for x'' = a(t, x) (Hairer, Norsett, Wanner, Solving ODEs I, sec. II.14: the RKN order
/// conditions up to order 4 hold with b = (1/6, 2/3, 1/6), bbar = b (1 - c), abar_21 = 1/8,
/// abar_32 = 1/2). 3 evaluations per step, no FSAL (the third stage is not at x_{n+1}). Not
/// symplectic: its energy error drifts on long runs, like rk4's, at 3/4 of rk4's cost.
/// Velocity-dependent forces: the stage velocities are Kutta's third-order rule (the matrix
/// 1/2; -1, 2 with the same b and c), so the damping terms are integrated to order 3
/// (tests/unit/test_composition_steppers.cpp measures it on `damped`).
/// OrdinaryDiffEq: `Nystrom4` is the four-stage RK4-derived RKN, not this one.
class Rkn4 final : public Stepper {
 public:
  std::string_view name() const override { return "rkn4"; }
  int order() const override { return 4; }
  int stages() const override { return 3; }
  bool needs_second_order() const override { return true; }
  void init(const OdeSystem& sys) override;
  void step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) override;
  StabilityModel stability_model() const override { return StabilityModel::oscillator; }
  /// The step's formula on x'' = -w^2 x - 2 zeta w x' in (x, v/w), as increments.
  Eigen::Matrix2d oscillator_increment(Real hw, Real zeta) const override;

 private:
  Vector k1_, k2_, k3_, x_stage_, v_stage_;
};

}  // namespace ordo
