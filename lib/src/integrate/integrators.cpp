// SPDX-License-Identifier: BSD-3-Clause
// The Integrator base (timing), the fixed-step driver and step doubling.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/weighted_norm.hpp"
#include "integrate/step_size_control.hpp"
#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"
#include "ordo/core/interrupt.hpp"
#include "ordo/integrate/fixed_step_integrator.hpp"
#include "ordo/integrate/step_doubling_integrator.hpp"

namespace ordo {
namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}
}  // namespace

Real Integrator::step(Real t_stop) {
  const auto start = Clock::now();
  const Real t = do_step(t_stop);
  wall_s_ += seconds_since(start);
  return t;
}

void Integrator::attach_events(const Events& events) {
  (void)events;
  throw std::logic_error(std::string(name()) +
                         " has no root finding of its own (run_to locates "
                         "its events on the dense output)");
}

using detail::check_in_step;

void Integrator::advance_to(Real t_out) {
  check_step_budget(t_out);
  const auto start = Clock::now();
  while (time() < t_out) do_step(t_out);
  wall_s_ += seconds_since(start);
}

// ---------------------------------------------------------------- fixed step

FixedStepIntegrator::FixedStepIntegrator(std::unique_ptr<Stepper> stepper, Real h,
                                         std::int64_t max_steps)
    : stepper_(std::move(stepper)), h_(h), max_steps_(max_steps) {
  if (!stepper_) throw std::invalid_argument("FixedStepIntegrator: no stepper");
  if (!(h > 0) || !std::isfinite(h))
    throw OptionError("h", "the fixed-step method '" + std::string(stepper_->name()) +
                               "' needs a step size h > 0");
  if (max_steps < 1) throw OptionError("max_steps", "must be > 0");
}

void FixedStepIntegrator::check_step_budget(Real t_end) const {
  if (!(t_end > t_)) return;
  // The steps do_step() takes: those of the grid, the last one merged when it is < 1e-9 h.
  const Real needed = std::max<Real>(1, std::ceil((t_end - t_) / h_ - 1e-9));
  const auto left = static_cast<Real>(max_steps_ - steps_);
  if (needed <= left) return;
  const std::string count = std::isfinite(needed) ? format_number(needed, 6) : "more than 1e308";
  throw SolverError(std::string(name()) + ": reaching t = " + format_number(t_end, 6) +
                    " from t = " + format_number(t_, 6) + " with h = " + format_number(h_, 6) +
                    " takes " + count + " steps, more than the step budget of " +
                    std::to_string(max_steps_) + " (max_steps)" +
                    (steps_ > 0 ? " less the " + std::to_string(steps_) + " steps taken" : ""));
}

void FixedStepIntegrator::init(const OdeSystem& sys, Real t0, ConstVectorRef y0) {
  if (y0.size() != sys.size())
    throw std::invalid_argument("initial state has the wrong size for system '" +
                                std::string(sys.name()) + "'");
  sys_ = &sys;
  stepper_->init(sys);
  grid_t0_ = t_ = t_start_ = t0;
  grid_i_ = steps_ = 0;
  y_ = y0;
  y_next_.resize(y0.size());
  dense_.resize(y0.size());
  dense_.reset_count();
  wall_s_ = 0;
}

int FixedStepIntegrator::dense_output_order() const { return detail::dense_order_of(*stepper_); }

void FixedStepIntegrator::interpolate(Real t, VectorRef y) {
  detail::interpolate_step(name(), *stepper_, dense_, *sys_, t_start_, y_next_, t_, y_, t, y);
}

void FixedStepIntegrator::restart(Real t, ConstVectorRef y) {
  if (!sys_) throw SolverError(std::string(name()) + ": restart() before init()");
  check_in_step(name(), t, t_start_, t_);
  y_ = y;
  grid_t0_ = t_ = t_start_ = t;
  grid_i_ = 0;
  dense_.invalidate();
}

Real FixedStepIntegrator::do_step(Real t_stop) {
  throw_if_interrupted();
  if (steps_ >= max_steps_) {
    throw SolverError(std::string(name()) + ": step budget of " + std::to_string(max_steps_) +
                      " steps exhausted at t = " + format_number(t_, 6));
  }
  Real t_next = grid_t0_ + static_cast<Real>(grid_i_ + 1) * h_;
  Real h = h_;
  bool lands_on_stop = false;
  if (t_next >= t_stop - 1e-9 * h_) {  // the last step: land exactly on t_stop
    t_next = t_stop;
    h = t_stop - t_;
    lands_on_stop = std::abs(h - h_) > 0;
  }
  stepper_->step(*sys_, t_, h, y_, y_next_);
  y_.swap(y_next_);
  dense_.step_taken();
  t_start_ = t_;
  ++steps_;
  if (lands_on_stop) {
    grid_t0_ = t_stop;
    grid_i_ = 0;
  } else {
    ++grid_i_;
  }
  t_ = t_next;
  return t_;
}

IntegrationStats FixedStepIntegrator::stats() const {
  IntegrationStats s;
  s.steps = steps_;
  s.rhs_evals = stepper_->rhs_evals();
  s.dense_output_evals = dense_.evaluations();
  stepper_->linear_stats(s);  // Jacobians and linear solves of implicit methods
  s.wall_s = wall_s_;
  return s;
}

// ---------------------------------------------------------------- step doubling

StepDoublingIntegrator::StepDoublingIntegrator(std::unique_ptr<Stepper> stepper,
                                               const IntegratorOptions& options)
    : stepper_(std::move(stepper)), options_(options) {
  if (!stepper_) throw std::invalid_argument("StepDoublingIntegrator: no stepper");
  options.validate();
  name_ = std::string(stepper_->name()) + "-adaptive";
}

void StepDoublingIntegrator::init(const OdeSystem& sys, Real t0, ConstVectorRef y0) {
  if (y0.size() != sys.size())
    throw std::invalid_argument("initial state has the wrong size for system '" +
                                std::string(sys.name()) + "'");
  const Index n = y0.size();
  atol_ = options_.atol_vector(n);  // throws OptionError on "atol" for a wrong size
  sys_ = &sys;
  stepper_->init(sys);
  t_ = t_start_ = t0;
  y_ = y0;
  y_full_.resize(n);
  y_half_.resize(n);
  y_two_halves_.resize(n);
  dense_.resize(n);
  dense_.reset_count();
  h_ = options_.h_init;  // 0: estimated on the first step
  last_rejected_ = false;
  steps_ = failed_ = extra_evals_ = 0;
  wall_s_ = 0;
}

Real StepDoublingIntegrator::wrms_difference(const Vector& a, const Vector& b) const {
  return detail::weighted_rms(a - b, y_.cwiseAbs().cwiseMax(b.cwiseAbs()), options_.rtol, atol_);
}

Real StepDoublingIntegrator::initial_step(Real t_stop) {
  Vector f0(y_.size()), f1(y_.size());
  sys_->rhs(t_, y_, f0);
  ++extra_evals_;
  return detail::starting_step(*sys_, t_, y_, f0, t_stop, stepper_->order(), options_.rtol, atol_,
                               y_half_, f1, extra_evals_);
}

Real StepDoublingIntegrator::do_step(Real t_stop) {
  detail::check_attainable_accuracy(name_, t_, y_, options_.rtol, options_.atol);
  if (h_ <= 0) h_ = initial_step(t_stop);
  if (options_.h_max > 0) h_ = std::min(h_, options_.h_max);
  const int p = stepper_->order();
  for (;;) {
    throw_if_interrupted();
    if (steps_ + failed_ >= options_.max_steps) {
      throw SolverError(name_ + ": step budget of " + std::to_string(options_.max_steps) +
                        " steps exhausted at t = " + format_number(t_, 6));
    }
    const Real remaining = t_stop - t_;
    const bool clamped = h_ >= remaining * (1 - 1e-12);
    const Real h = clamped ? remaining : h_;
    stepper_->step(*sys_, t_, h, y_, y_full_);
    stepper_->step(*sys_, t_, h / 2, y_, y_half_);
    stepper_->step(*sys_, t_ + h / 2, h / 2, y_half_, y_two_halves_);
    Real err = wrms_difference(y_full_, y_two_halves_);
    if (!std::isfinite(err)) err = std::numeric_limits<Real>::infinity();
    const Real factor = err == 0 ? growth_max : safety * std::pow(err, -1.0 / (p + 1));
    if (on_attempt_) on_attempt_(t_, h, err, err <= 1);
    if (err <= 1) {
      t_start_ = t_;
      t_ = clamped ? t_stop : t_ + h;
      y_.swap(y_two_halves_);
      dense_.step_taken();
      ++steps_;
      Real h_new = h * std::clamp(factor, shrink_min, last_rejected_ ? 1.0 : growth_max);
      if (clamped) h_new = std::max(h_new, h_);  // a step cut to land on t_stop says little
      h_ = options_.h_max > 0 ? std::min(h_new, options_.h_max) : h_new;
      last_rejected_ = false;
      return t_;
    }
    ++failed_;
    last_rejected_ = true;
    h_ = h * std::clamp(factor, shrink_min, 1.0);
    detail::check_step_size(name_, t_, h_, h, err, options_.atol);
  }
}

int StepDoublingIntegrator::dense_output_order() const { return std::min(stepper_->order(), 3); }

void StepDoublingIntegrator::interpolate(Real t, VectorRef y) {
  check_in_step(name_, t, t_start_, t_);
  if (t_start_ == t_) {
    y = y_;
    return;
  }
  dense_.evaluate(*sys_, t_start_, y_two_halves_, t_, y_, t, y);
}

void StepDoublingIntegrator::restart(Real t, ConstVectorRef y) {
  if (!sys_) throw SolverError(name_ + ": restart() before init()");
  check_in_step(name_, t, t_start_, t_);
  y_ = y;
  t_ = t_start_ = t;
  h_ = options_.h_init;  // 0: estimated afresh, as after init()
  last_rejected_ = false;
  dense_.invalidate();
}

IntegrationStats StepDoublingIntegrator::stats() const {
  return detail::adaptive_stats(*stepper_, steps_, failed_, extra_evals_, dense_.evaluations(),
                                wall_s_);
}

// ---------------------------------------------------------------- settings

std::vector<std::pair<std::string, std::string>> FixedStepIntegrator::settings() const {
  std::vector<std::pair<std::string, std::string>> s = {{"method", std::string(name())},
                                                        {"h", setting_text(h_)},
                                                        {"max_steps", std::to_string(max_steps_)}};
  for (auto& entry : stepper_->settings()) s.push_back(std::move(entry));
  return s;
}

std::vector<std::pair<std::string, std::string>> StepDoublingIntegrator::settings() const {
  return {{"method", name_},
          {"order", std::to_string(stepper_->order())},
          {"rtol", setting_text(options_.rtol)},
          {"atol", options_.atol_text()},
          {"h_init", setting_text(options_.h_init)},
          {"h_max", setting_text(options_.h_max)},
          {"max_steps", std::to_string(options_.max_steps)},
          {"error_norm", "wrms"},
          {"safety", setting_text(safety)},
          {"growth_max", setting_text(growth_max)},
          {"shrink_min", setting_text(shrink_min)}};
}

}  // namespace ordo
