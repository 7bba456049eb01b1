// SPDX-License-Identifier: BSD-3-Clause
// The Integrator base (timing), the fixed-step driver and step doubling.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/weighted_norm.hpp"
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

namespace {
/// Throws std::invalid_argument unless t lies in [t0, t1].
void check_in_step(std::string_view method, Real t, Real t0, Real t1) {
  if (t >= t0 && t <= t1) return;
  throw std::invalid_argument(std::string(method) + ": interpolate(" + format_number(t, 17) +
                              ") outside the last step [" + format_number(t0, 17) + ", " +
                              format_number(t1, 17) + "]");
}
}  // namespace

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

int FixedStepIntegrator::dense_output_order() const { return std::min(stepper_->order(), 3); }

void FixedStepIntegrator::interpolate(Real t, VectorRef y) {
  check_in_step(name(), t, t_start_, t_);
  if (t_start_ == t_) {
    y = y_;
    return;
  }
  dense_.evaluate(*sys_, t_start_, y_next_, t_, y_, t, y);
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
  // Hairer, Norsett, Wanner I, sec. II.4: h0 from ||y0|| / ||f0||, refined by one Euler step.
  const Index n = y_.size();
  const int p = stepper_->order();
  Vector f0(n), f1(n);
  sys_->rhs(t_, y_, f0);
  auto norm = [&](const Vector& v) {
    return detail::weighted_rms(v, y_.cwiseAbs(), options_.rtol, atol_);
  };
  const Real d0 = norm(y_), d1 = norm(f0);
  Real h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
  // Norms that overflow (rtol = atol = 1e-300 makes every weight 1e300) give inf / inf: fall
  // back to the estimate for tiny norms, and let the error control shrink it from there.
  if (!(h0 > 0) || !std::isfinite(h0)) h0 = 1e-6;
  h0 = std::min(h0, t_stop - t_);
  y_half_ = y_ + h0 * f0;
  sys_->rhs(t_ + h0, y_half_, f1);
  extra_evals_ += 2;
  const Real d2 = norm(f1 - f0) / h0;
  const Real dmax = std::max(d1, d2);
  const Real h1 = dmax <= 1e-15 ? std::max(1e-6, h0 * 1e-3) : std::pow(0.01 / dmax, 1.0 / (p + 1));
  const Real h = std::min(100 * h0, h1);
  return h > 0 && std::isfinite(h) ? h : h0;
}

Real StepDoublingIntegrator::do_step(Real t_stop) {
  check_attainable_accuracy();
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
    check_step_size(h, err);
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

void StepDoublingIntegrator::check_attainable_accuracy() const {
  // CVODE's test (tolsf, CV_TOO_MUCH_ACC), in the max norm (its RMS would square ratios of
  // up to 1e284): roundoff in y alone, eps |y|, must be within the tolerance, else steps shrink
  // until their differences round to 0 and the budget runs out.
  Real tolsf = 0;
  for (Index i = 0; i < y_.size(); ++i) {
    const Real size = std::abs(y_[i]);
    tolsf = std::max(tolsf, std::numeric_limits<Real>::epsilon() * size /
                                (options_.atol + options_.rtol * size));
  }
  if (!(tolsf > 1)) return;
  throw SolverError(name_ + ": the tolerances (rtol " + format_number(options_.rtol, 3) +
                    ", atol " + format_number(options_.atol, 3) +
                    ") are below the rounding error of the state at t = " + format_number(t_, 6) +
                    ": scale them up by at least " + format_number(tolsf, 3));
}

void StepDoublingIntegrator::check_step_size(Real h_tried, Real err) const {
  // h_ is NaN only when the error was: factor = safety * err^(-1/(p+1)) with err = inf gives 0,
  // and 0 * clamp(...) is 0, so a NaN or a zero both mean the step size cannot go on shrinking.
  const Real floor = 1e-14 * std::max(std::abs(t_), Real(1));
  if (h_ > floor) return;
  const std::string estimate =
      std::isfinite(err) ? "error estimate " + format_number(err, 3) : "no finite error estimate";
  throw SolverError(
      name_ + ": step size underflow at t = " + format_number(t_, 6) +
      ": the step h = " + format_number(h_tried, 6) + " was rejected (" + estimate +
      ") and the next would be below " + format_number(floor, 3) +
      (options_.atol == 0 ? " (atol = 0: a component near 0 needs ever smaller steps)" : ""));
}

IntegrationStats StepDoublingIntegrator::stats() const {
  IntegrationStats s;
  s.steps = steps_;
  s.failed_steps = failed_;
  s.rhs_evals = stepper_->rhs_evals() + extra_evals_;
  s.dense_output_evals = dense_.evaluations();
  stepper_->linear_stats(s);
  s.wall_s = wall_s_;
  return s;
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
