// SPDX-License-Identifier: BSD-3-Clause
// Adaptive step-size control of a method with its own error estimate (embedded Runge-Kutta
// pairs, Rosenbrock methods, Radau IIA): a PI controller on the estimate's weighted norm.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "ordo/integrate/detail/hermite_interpolant.hpp"
#include "ordo/integrate/integrator.hpp"
#include "ordo/steppers/stepper.hpp"

namespace ordo {

/// @brief Runs a stepper with error_order() q > 0 (Stepper::step_with_error) under a PI
/// step-size controller.
///
/// Each attempt of size h from (t_n, y_n) gives y_{n+1} and the estimate e; its size is
/// err = || e ||_WRMS with weights 1 / (atol_i + rtol max(|y_n,i|, |y_{n+1},i|)) (SUNDIALS'
/// norm, as step doubling). The step is accepted when err <= 1 and the method's own solution
/// y_{n+1} is kept (local extrapolation for the embedded pairs). The next step is
///   h_new = h * clamp(safety * err_n^(-beta1) * err_{n-1}^(beta2), shrink_min, growth_max),
/// beta1 = 0.7 / k, beta2 = 0.4 / k, k = q + 1 for an estimate per step (q for one per unit
/// step): the PI controller of Gustafsson (1991) with Hairer and Wanner's parameters (Solving
/// ODEs II, sec. IV.2, eq. (2.43c)); err_{n-1} starts at, and is floored at, 1e-4 (as in
/// DOPRI5). After a rejection the step is retried with h * clamp(safety err^(-1/k), shrink_min,
/// 1) and the next accepted step may not grow.
///
/// f(t_n, y_n) is evaluated once per step by the driver and handed to the stepper (reused from
/// the stepper's last stage when it is FSAL, and across rejected attempts); the initial step,
/// unless given, is the estimate of Hairer, Norsett, Wanner I, sec. II.4 (1 more evaluation).
/// Dense output: the stepper's own interpolant where it has one (interpolant_order() > 0), else
/// the cubic Hermite one (order min(p, 3)).
class AdaptiveIntegrator final : public Integrator {
 public:
  static constexpr Real safety = 0.9;
  static constexpr Real growth_max = 10.0;
  static constexpr Real shrink_min = 0.2;
  static constexpr Real pi_beta1 = 0.7;  ///< times 1 / k
  static constexpr Real pi_beta2 = 0.4;  ///< times 1 / k

  /// @throws std::invalid_argument for a stepper without an error estimate
  AdaptiveIntegrator(std::unique_ptr<Stepper> stepper, const IntegratorOptions& options);

  std::string_view name() const override { return stepper_->name(); }
  void init(const OdeSystem& sys, Real t0, ConstVectorRef y0) override;
  Real time() const override { return t_; }
  const Vector& state() const override { return y_; }
  IntegrationStats stats() const override;
  /// method, order, error_order, error_per (step | unit_step), rtol, atol, h_init, h_max,
  /// max_steps, error_norm (wrms), controller (pi), safety, growth_max, shrink_min, pi_beta1,
  /// pi_beta2 (the exponents, already divided by k), then the stepper's own settings.
  std::vector<std::pair<std::string, std::string>> settings() const override;
  int dense_output_order() const override;
  Real step_start() const override { return t_start_; }
  void interpolate(Real t, VectorRef y) override;
  /// Continues from (t, y) with a freshly estimated first step and a fresh controller history.
  void restart(Real t, ConstVectorRef y) override;
  const Stepper& stepper() const { return *stepper_; }
  /// The step size the controller proposes for the next step.
  Real proposed_step() const { return h_; }

  /// Called after every attempt with its start time t, size h, error estimate err and whether
  /// it was accepted (as StepDoublingIntegrator::AttemptCallback).
  using AttemptCallback = std::function<void(Real t, Real h, Real err, bool accepted)>;
  void set_attempt_callback(AttemptCallback callback) { on_attempt_ = std::move(callback); }

 protected:
  Real do_step(Real t_stop) override;

 private:
  /// k of the controller's exponents: q + 1 per step, q per unit step.
  Real controller_k() const;
  /// Accepts the attempt of size h that ends at t_end with error err: the state, f, the history.
  void accept(Real t_end, Real h, Real err, bool clamped);

  std::unique_ptr<Stepper> stepper_;
  IntegratorOptions options_;
  const OdeSystem* sys_ = nullptr;
  Real t_ = 0, h_ = 0, t_start_ = 0, err_previous_ = 1e-4;
  bool last_rejected_ = false, f0_valid_ = false;
  std::int64_t steps_ = 0, failed_ = 0, extra_evals_ = 0;
  Vector atol_;
  Vector y_, y_previous_, y_new_, f0_, f_new_, error_, scratch_;
  detail::HermiteInterpolant dense_;
  AttemptCallback on_attempt_;
};

}  // namespace ordo
