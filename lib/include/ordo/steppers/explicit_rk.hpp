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
/// y_{n+1} = y_n + h sum_i b_i k_i. Order and stages are the tableau's; R(z) from the tableau
/// (butcher_stability_increment()). The workspace is s + 1 vectors.
///
/// A tableau with an embedding (b_embedded, embedded_order q) gives the error estimate of
/// step_with_error(): e = h sum_i (b_i - bhat_i) k_i, per step, O(h^{q+1}); the step keeps the
/// order-p solution (local extrapolation). With an FSAL tableau (first_same_as_last()) the last
/// stage k_s = f(t + h, y_{n+1}) is handed back as the next step's f0, so an adaptive step costs
/// s - 1 evaluations; step() (fixed step) reuses it too when a step starts where the last one
/// ended (same t within a few ulps, same y). A tableau with a continuous extension (dense,
/// dense_order: dopri5, tsit5) interpolates the last step with it (interpolate()).
/// Reference: Hairer, Norsett, Wanner, Solving ODEs I, sec. II.1 and II.4.
class ExplicitRk final : public TableauStepper<Stepper> {
 public:
  /// @param[in] tableau an explicit tableau (std::invalid_argument for a diagonally implicit one)
  /// @param[in] name the registry id the stepper reports (name()); empty: the tableau's name
  explicit ExplicitRk(ButcherTableau tableau, std::string name = {});
  void init(const OdeSystem& sys) override;
  void step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) override;
  bool fsal() const override { return tableau_.first_same_as_last(); }
  /// The embedding's order; 0 without one.
  int error_order() const override {
    return tableau_.has_embedding() ? tableau_.embedded_order : 0;
  }
  void step_with_error(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, ConstVectorRef f0,
                       VectorRef y_next, VectorRef f_next, VectorRef error) override;
  /// The order of the tableau's continuous extension (dense_order; 0: none, the drivers then
  /// use the cubic Hermite interpolant).
  int interpolant_order() const override { return tableau_.dense_order; }
  /// y(t + theta h) = y + h sum_i b_i(theta) k_i of the last step, from its stages (no
  /// evaluation of f, no allocation).
  void interpolate(Real theta, VectorRef y) const override;

 private:
  /// k_i for i >= first (k_0 .. k_{first-1} set).
  void stages_from(const OdeSystem& sys, int first, Real t, Real h, ConstVectorRef y);
  /// Remembers the start of a step for interpolate().
  void keep_step_start(Real h, ConstVectorRef y);
  Vector y_stage_;
  Vector y_start_;  // the last step's y (only with a continuous extension)
  Real h_last_ = 0;
  Vector y_cache_;  // FSAL: the solution of the last step(), whose last stage is f there
  Real t_cache_ = 0;
  bool cache_valid_ = false;
};

}  // namespace ordo
