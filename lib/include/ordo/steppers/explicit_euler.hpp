// SPDX-License-Identifier: BSD-3-Clause
// Explicit (forward) Euler, the simplest one-step method.
#pragma once

#include "ordo/steppers/stepper.hpp"

namespace ordo {

/// @brief Explicit Euler: y_{n+1} = y_n + h f(t_n, y_n).
///
/// Order 1, 1 stage, not FSAL, no embedded method. Stability function R(z) = 1 + z: stable on the
/// disc |1 + z| <= 1 (real axis down to -2, unstable on the whole imaginary axis).
/// Reference: Hairer, Norsett, Wanner, Solving ODEs I, sec. I.7.
class ExplicitEuler final : public Stepper {
 public:
  std::string_view name() const override { return "euler"; }
  int order() const override { return 1; }
  int stages() const override { return 1; }
  void init(const OdeSystem& sys) override;
  void step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) override;
  StabilityModel stability_model() const override { return StabilityModel::dahlquist; }
  /// R(z) - 1 = z.
  std::complex<Real> stability_increment(std::complex<Real> z) const override;

 private:
  Vector k_;
};

}  // namespace ordo
