// SPDX-License-Identifier: BSD-3-Clause
// Velocity Verlet (Stormer-Verlet) for second-order systems x'' = a(t, x, v).
#pragma once

#include "ordo/steppers/stepper.hpp"

namespace ordo {

/// @brief Velocity Verlet: x_{n+1} = x_n + h v_n + h^2/2 a_n,
/// v_{n+1} = v_n + h/2 (a_n + a(t_{n+1}, x_{n+1}, v*)), with v* = v_n + h a_n.
///
/// Order 2. For velocity-independent forces it is the classical symplectic, time-reversible
/// Stormer-Verlet scheme (stable for h w < 2 on x'' = -w^2 x) and costs one evaluation per step:
/// the acceleration at the end of a step is reused at the start of the next when the next step
/// starts from that state. When a depends on v (damping, drag) the end acceleration uses the
/// predicted velocity v* (a second-order predictor), costing two evaluations per step.
/// Reference: Hairer, Lubich, Wanner, Geometric Numerical Integration, sec. I.1.4.
class VelocityVerlet final : public Stepper {
 public:
  std::string_view name() const override { return "verlet"; }
  int order() const override { return 2; }
  int stages() const override { return 2; }
  bool needs_second_order() const override { return true; }
  /// True: with velocity-independent forces the end acceleration is the next step's first (each
  /// step after the first costs one evaluation); with velocity-dependent ones every step costs 2.
  bool fsal() const override { return true; }
  void init(const OdeSystem& sys) override;
  void step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) override;
  StabilityModel stability_model() const override { return StabilityModel::oscillator; }
  /// With s = h w (the predictor form, which equals the classical one when zeta = 0):
  /// E = [[-s^2/2, s (1 - zeta s)],
  ///      [-s + s^3/4 + zeta s^2, -2 zeta s - s^2/2 + zeta s^3/2 + 2 zeta^2 s^2]]; undamped: h w
  ///      <= 2.
  Eigen::Matrix2d oscillator_increment(Real hw, Real zeta) const override;

 private:
  Vector a0_, a1_, v_pred_;
  // FSAL cache: a1_ holds a(t_cache_, x) for x = x_cache_ when cache_valid_.
  Vector x_cache_;
  Real t_cache_ = 0;
  bool cache_valid_ = false;
  bool velocity_dependent_ = true;
};

}  // namespace ordo
