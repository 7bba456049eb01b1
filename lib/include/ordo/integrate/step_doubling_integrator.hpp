// SPDX-License-Identifier: BSD-3-Clause
// Adaptive step-size control by step doubling around any one-step method.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "ordo/integrate/detail/hermite_interpolant.hpp"
#include "ordo/integrate/integrator.hpp"
#include "ordo/steppers/stepper.hpp"

namespace ordo {

/// @brief Step doubling (Hairer, Norsett, Wanner, Solving ODEs I, sec. II.4): each attempt
/// takes one step of size h (y_a) and two of size h/2 (y_b) from y_n, and measures
/// err = || y_a - y_b ||_WRMS with weights 1 / (atol_i + rtol max(|y_n,i|, |y_b,i|)), the
/// weighted root-mean-square norm of SUNDIALS (atol_i: IntegratorOptions::atol_vector()). The step
/// is accepted when err <= 1 and y_b is kept (no local extrapolation, so the method keeps its order
/// p). The next step is h * clamp(safety * err^(-1/(p+1)), shrink_min, growth_max), with growth
/// capped at 1 right after a rejection; rejected attempts are retried with the smaller h.
///
/// Cost: 3 steps of the method per attempt. The initial step, unless given, comes from the
/// estimate of Hairer, Norsett, Wanner (sec. II.4, "starting step size", 2 extra evaluations).
class StepDoublingIntegrator final : public Integrator {
 public:
  static constexpr Real safety = 0.9;
  static constexpr Real growth_max = 5.0;
  static constexpr Real shrink_min = 0.2;

  StepDoublingIntegrator(std::unique_ptr<Stepper> stepper, const IntegratorOptions& options);

  std::string_view name() const override { return name_; }
  void init(const OdeSystem& sys, Real t0, ConstVectorRef y0) override;
  Real time() const override { return t_; }
  const Vector& state() const override { return y_; }
  IntegrationStats stats() const override;
  /// method, the stepper's order, rtol, atol, h_init, h_max, max_steps, error_norm (wrms),
  /// safety, growth_max, shrink_min.
  std::vector<std::pair<std::string, std::string>> settings() const override;
  /// Cubic Hermite interpolation within the last step: order min(p, 3).
  int dense_output_order() const override;
  Real step_start() const override { return t_start_; }
  void interpolate(Real t, VectorRef y) override;
  /// Continues from (t, y) with a freshly estimated first step.
  void restart(Real t, ConstVectorRef y) override;
  /// The step size the controller proposes for the next step.
  Real proposed_step() const { return h_; }

  /// Called after every attempt with its start time t, size h, error estimate err (the WRMS
  /// difference above; accepted when err <= 1) and whether it was accepted.
  using AttemptCallback = std::function<void(Real t, Real h, Real err, bool accepted)>;
  /// Installs (or, with an empty function, removes) the per-attempt callback; none by default.
  void set_attempt_callback(AttemptCallback callback) { on_attempt_ = std::move(callback); }

 protected:
  Real do_step(Real t_stop) override;

 private:
  Real wrms_difference(const Vector& a, const Vector& b) const;
  Real initial_step(Real t_stop);

  std::unique_ptr<Stepper> stepper_;
  IntegratorOptions options_;
  std::string name_;
  const OdeSystem* sys_ = nullptr;
  Real t_ = 0, h_ = 0, t_start_ = 0;
  bool last_rejected_ = false;
  std::int64_t steps_ = 0, failed_ = 0, extra_evals_ = 0;
  Vector atol_;  // the absolute tolerance of each component, set by init()
  Vector y_, y_full_, y_half_, y_two_halves_;  // after a step, y_two_halves_ holds y(t_start_)
  detail::HermiteInterpolant dense_;
  AttemptCallback on_attempt_;
};

}  // namespace ordo
