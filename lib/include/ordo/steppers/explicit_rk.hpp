// SPDX-License-Identifier: BSD-3-Clause
// A generic explicit Runge-Kutta stepper driven by a Butcher tableau: the stepper of the methods
// that are a tableau and a table entry (ralston, ssprk3), and the reference the hand-written
// methods must agree with on their tableaux to round-off (tests/unit/test_steppers.cpp).
#pragma once

#include <string>

#include "ordo/steppers/butcher_tableau.hpp"
#include "ordo/steppers/stepper.hpp"

namespace ordo {

/// @brief Explicit RK from a tableau: k_i = f(t + c_i h, y + h sum_{j<i} a_ij k_j),
/// y_{n+1} = y_n + h sum_i b_i k_i. Order and stages are the tableau's; not FSAL, no embedded
/// method; R(z) from the tableau (butcher_stability_increment()). The workspace is s + 1 vectors.
/// Reference: Hairer, Norsett, Wanner, Solving ODEs I, sec. II.1.
class ExplicitRk final : public Stepper {
 public:
  /// @param[in] tableau an explicit tableau (std::invalid_argument for a diagonally implicit one)
  /// @param[in] name the registry id the stepper reports (name()); empty: the tableau's name
  explicit ExplicitRk(ButcherTableau tableau, std::string name = {});
  std::string_view name() const override { return name_; }
  int order() const override { return tableau_.order; }
  int stages() const override { return tableau_.stages(); }
  void init(const OdeSystem& sys) override;
  void step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) override;
  StabilityModel stability_model() const override { return StabilityModel::dahlquist; }
  /// R(z) - 1 = z b^T (I - z A)^{-1} 1 (butcher_stability_increment()).
  std::complex<Real> stability_increment(std::complex<Real> z) const override;
  const ButcherTableau& tableau() const { return tableau_; }

 private:
  ButcherTableau tableau_;
  std::string name_;
  Eigen::MatrixXd k_;  // n x s, column i = k_i
  Vector y_stage_;
};

}  // namespace ordo
