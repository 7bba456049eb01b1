// SPDX-License-Identifier: BSD-3-Clause
// The explicit midpoint rule (Runge 1895), a two-stage second-order Runge-Kutta method.
#pragma once

#include "ordo/steppers/stepper.hpp"

namespace ordo {

/// @brief Explicit midpoint: k1 = f(t, y), k2 = f(t + h/2, y + h/2 k1), y_{n+1} = y_n + h k2.
///
/// Order 2, 2 stages, not FSAL, no embedded method. R(z) = 1 + z + z^2/2: real stability
/// interval [-2, 0]; unstable on the imaginary axis for every h > 0 (|R(iy)|^2 = 1 + y^4/4).
/// Reference: Hairer, Norsett, Wanner, Solving ODEs I, sec. II.1.
class ExplicitMidpoint final : public Stepper {
 public:
  std::string_view name() const override { return "midpoint"; }
  int order() const override { return 2; }
  int stages() const override { return 2; }
  void init(const OdeSystem& sys) override;
  void step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) override;
  StabilityModel stability_model() const override { return StabilityModel::dahlquist; }
  /// R(z) - 1 = z + z^2/2.
  std::complex<Real> stability_increment(std::complex<Real> z) const override;

 private:
  Vector k_, y_stage_;
};

}  // namespace ordo
