// SPDX-License-Identifier: BSD-3-Clause
// The classical fourth-order Runge-Kutta method (Kutta 1901).
#pragma once

#include "ordo/steppers/stepper.hpp"

namespace ordo {

/// @brief Classical RK4: k1 = f(t, y), k2 = f(t + h/2, y + h/2 k1), k3 = f(t + h/2, y + h/2 k2),
/// k4 = f(t + h, y + h k3), y_{n+1} = y_n + h (k1 + 2 k2 + 2 k3 + k4) / 6.
///
/// Order 4, 4 stages, not FSAL, no embedded method. R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24: real
/// stability interval [-2.7852935634, 0], imaginary interval [-2 sqrt 2, 2 sqrt 2].
/// The update accumulates into y_next stage by stage, so the workspace is two vectors.
/// Reference: Hairer, Norsett, Wanner, Solving ODEs I, sec. II.1, table 1.2.
class Rk4 final : public Stepper {
 public:
  std::string_view name() const override { return "rk4"; }
  int order() const override { return 4; }
  int stages() const override { return 4; }
  void init(const OdeSystem& sys) override;
  void step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) override;
  StabilityModel stability_model() const override { return StabilityModel::dahlquist; }
  /// R(z) - 1 = z + z^2/2 + z^3/6 + z^4/24 (Horner form).
  std::complex<Real> stability_increment(std::complex<Real> z) const override;

 private:
  Vector k_, y_stage_;
};

}  // namespace ordo
