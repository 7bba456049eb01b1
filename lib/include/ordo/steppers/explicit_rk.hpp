// SPDX-License-Identifier: BSD-3-Clause
// A generic explicit Runge-Kutta stepper driven by a Butcher tableau. The hand-written methods
// must agree with it on their tableaux to round-off (tests/unit/test_steppers.cpp).
#pragma once

#include <string>

#include "ordo/steppers/butcher_tableau.hpp"
#include "ordo/steppers/stepper.hpp"

namespace ordo {

/// @brief Explicit RK from a tableau: k_i = f(t + c_i h, y + h sum_{j<i} a_ij k_j),
/// y_{n+1} = y_n + h sum_i b_i k_i. Order and stages are the tableau's.
class ExplicitRk final : public Stepper {
 public:
  explicit ExplicitRk(ButcherTableau tableau);
  std::string_view name() const override { return tableau_.name; }
  int order() const override { return tableau_.order; }
  int stages() const override { return tableau_.stages(); }
  void init(const OdeSystem& sys) override;
  void step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) override;
  StabilityModel stability_model() const override { return StabilityModel::dahlquist; }
  /// R(z) - 1 = z b^T (I - z A)^{-1} 1 (butcher_stability_increment()).
  std::complex<Real> stability_increment(std::complex<Real> z) const override;

 private:
  ButcherTableau tableau_;
  Eigen::MatrixXd k_;  // n x s, column i = k_i
  Vector y_stage_;
};

}  // namespace ordo
