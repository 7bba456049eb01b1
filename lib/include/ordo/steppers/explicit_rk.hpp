// SPDX-License-Identifier: BSD-3-Clause
// A generic explicit Runge-Kutta stepper driven by a Butcher tableau: the stepper of the methods
// that are a tableau and a table entry (ralston, ssprk3), and the reference the hand-written
// methods must agree with on their tableaux to round-off (tests/unit/test_steppers.cpp).
#pragma once

#include <string>

#include "ordo/steppers/butcher_tableau.hpp"
#include "ordo/steppers/tableau_stepper.hpp"

namespace ordo {

/// @brief Explicit RK from a tableau: k_i = f(t + c_i h, y + h sum_{j<i} a_ij k_j),
/// y_{n+1} = y_n + h sum_i b_i k_i. Order and stages are the tableau's; not FSAL, no embedded
/// method; R(z) from the tableau (butcher_stability_increment()). The workspace is s + 1 vectors.
/// Reference: Hairer, Norsett, Wanner, Solving ODEs I, sec. II.1.
class ExplicitRk final : public TableauStepper<Stepper> {
 public:
  /// @param[in] tableau an explicit tableau (std::invalid_argument for a diagonally implicit one)
  /// @param[in] name the registry id the stepper reports (name()); empty: the tableau's name
  explicit ExplicitRk(ButcherTableau tableau, std::string name = {});
  void init(const OdeSystem& sys) override;
  void step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) override;

 private:
  Vector y_stage_;
};

}  // namespace ordo
