// SPDX-License-Identifier: BSD-3-Clause
// The fixed-step driver: a Stepper on the grid t0 + i h, landing exactly on each requested time.
#pragma once

#include <memory>

#include "ordo/integrate/detail/hermite_interpolant.hpp"
#include "ordo/integrate/integrator.hpp"
#include "ordo/steppers/stepper.hpp"

namespace ordo {

/// @brief Runs a one-step method with constant step h.
///
/// Times are t0 + i h (never accumulated with t += h). The step passed to the stepper is h,
/// except for a last step shortened to land on t_stop; a would-be final step shorter than
/// 1e-9 h is merged into the one before it (which is then at most h (1 + 1e-9) long). After a
/// shortened step the grid restarts at t_stop.
/// stats() adds the stepper's Jacobian and linear-solver counters (Stepper::linear_stats) to its
/// steps and RHS evaluations. A step the stepper cannot take (an implicit method's Newton
/// iteration failing) throws its SolverError; time() and state() stay at the last step taken.
/// At most max_steps steps are taken after init() (SolverError "step budget of N steps
/// exhausted"); check_step_budget() says so before the first step when the count is known.
class FixedStepIntegrator final : public Integrator {
 public:
  /// @param[in] stepper the method; @param[in] h the step, > 0; @param[in] max_steps the step
  /// budget, > 0 (IntegratorOptions::max_steps).
  FixedStepIntegrator(std::unique_ptr<Stepper> stepper, Real h,
                      std::int64_t max_steps = IntegratorOptions{}.max_steps);

  std::string_view name() const override { return stepper_->name(); }
  void init(const OdeSystem& sys, Real t0, ConstVectorRef y0) override;
  Real time() const override { return t_; }
  const Vector& state() const override { return y_; }
  IntegrationStats stats() const override;
  /// Throws SolverError "<method>: reaching t = T from t = T0 with h = H takes N steps, more than
  /// the step budget of B (max_steps)" when N exceeds what is left of the budget.
  void check_step_budget(Real t_end) const override;
  /// {"method", name()}, {"h", the step}, {"max_steps", the budget}.
  std::vector<std::pair<std::string, std::string>> settings() const override;
  const Stepper& stepper() const { return *stepper_; }

  /// Cubic Hermite interpolation within the last step: order min(p, 3).
  int dense_output_order() const override;
  Real step_start() const override { return t_start_; }
  void interpolate(Real t, VectorRef y) override;
  /// Continues from (t, y); the grid restarts at t (steps t + i h).
  void restart(Real t, ConstVectorRef y) override;

 protected:
  Real do_step(Real t_stop) override;

 private:
  std::unique_ptr<Stepper> stepper_;
  Real h_;
  std::int64_t max_steps_;
  const OdeSystem* sys_ = nullptr;
  Real grid_t0_ = 0, t_ = 0, t_start_ = 0;
  std::int64_t grid_i_ = 0, steps_ = 0;
  Vector y_, y_next_;  // after a step, y_next_ holds the state at t_start_
  detail::HermiteInterpolant dense_;
};

}  // namespace ordo
