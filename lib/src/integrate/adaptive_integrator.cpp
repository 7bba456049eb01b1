// SPDX-License-Identifier: BSD-3-Clause
// The PI-controlled driver of the methods with their own error estimate.
#include "ordo/integrate/adaptive_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/weighted_norm.hpp"
#include "integrate/step_size_control.hpp"
#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"
#include "ordo/core/interrupt.hpp"

namespace ordo {

AdaptiveIntegrator::AdaptiveIntegrator(std::unique_ptr<Stepper> stepper,
                                       const IntegratorOptions& options)
    : stepper_(std::move(stepper)), options_(options) {
  if (!stepper_) throw std::invalid_argument("AdaptiveIntegrator: no stepper");
  if (stepper_->error_order() < 1)
    throw std::invalid_argument("AdaptiveIntegrator: method '" + std::string(stepper_->name()) +
                                "' has no error estimate");
  options.validate();
}

void AdaptiveIntegrator::init(const OdeSystem& sys, Real t0, ConstVectorRef y0) {
  if (y0.size() != sys.size())
    throw std::invalid_argument("initial state has the wrong size for system '" +
                                std::string(sys.name()) + "'");
  const Index n = y0.size();
  atol_ = options_.atol_vector(n);  // throws OptionError on "atol" for a wrong size
  sys_ = &sys;
  stepper_->init(sys);
  t_ = t_start_ = t0;
  y_ = y0;
  y_previous_ = y0;
  for (Vector* v : {&y_new_, &f0_, &f_new_, &error_, &scratch_}) v->resize(n);
  dense_.resize(n);
  dense_.reset_count();
  h_ = options_.h_init;  // 0: estimated on the first step
  err_previous_ = 1e-4;
  last_rejected_ = f0_valid_ = false;
  steps_ = failed_ = extra_evals_ = 0;
  wall_s_ = 0;
}

Real AdaptiveIntegrator::controller_k() const {
  const int q = stepper_->error_order();
  return stepper_->error_per_unit_step() ? q : q + 1;
}

Real AdaptiveIntegrator::do_step(Real t_stop) {
  detail::check_attainable_accuracy(name(), t_, y_, options_.rtol, options_.atol);
  if (!f0_valid_) {
    sys_->rhs(t_, y_, f0_);
    ++extra_evals_;
    f0_valid_ = true;
  }
  if (h_ <= 0)
    h_ = detail::starting_step(*sys_, t_, y_, f0_, t_stop, stepper_->order(), options_.rtol, atol_,
                               y_new_, f_new_, extra_evals_);
  if (options_.h_max > 0) h_ = std::min(h_, options_.h_max);
  const Real k = controller_k();
  for (;;) {
    throw_if_interrupted();
    if (steps_ + failed_ >= options_.max_steps) {
      throw SolverError(std::string(name()) + ": step budget of " +
                        std::to_string(options_.max_steps) +
                        " steps exhausted at t = " + format_number(t_, 6));
    }
    const Real remaining = t_stop - t_;
    const bool clamped = h_ >= remaining * (1 - 1e-12);
    const Real h = clamped ? remaining : h_;
    if (!attempt(h)) {
      // an implicit method's Newton iteration failed: retry with half the step (HW II IV.8)
      ++failed_;
      last_rejected_ = true;
      h_ = h * newton_failure_shrink;
      detail::check_step_size(name(), t_, h_, h, std::numeric_limits<Real>::infinity(),
                              options_.atol);
      continue;
    }
    Real err = detail::weighted_rms(error_, y_.cwiseAbs().cwiseMax(y_new_.cwiseAbs()),
                                    options_.rtol, atol_);
    if (!std::isfinite(err) || !y_new_.allFinite()) err = std::numeric_limits<Real>::infinity();
    if (on_attempt_) on_attempt_(t_, h, err, err <= 1);
    if (err <= 1) {
      accept(clamped ? t_stop : t_ + h, h, err, clamped);
      return t_;
    }
    ++failed_;
    last_rejected_ = true;
    h_ = h * std::clamp(safety * std::pow(err, -1 / k), shrink_min, Real(1));
    detail::check_step_size(name(), t_, h_, h, err, options_.atol);
  }
}

bool AdaptiveIntegrator::attempt(Real h) {
  try {
    stepper_->step_with_error(*sys_, t_, h, y_, f0_, y_new_, f_new_, error_);
  } catch (const SolverError&) {
    if (!stepper_->is_implicit()) throw;
    return false;
  }
  return true;
}

void AdaptiveIntegrator::accept(Real t_end, Real h, Real err, bool clamped) {
  const Real k = controller_k();
  t_start_ = t_;
  t_ = t_end;
  y_previous_.swap(y_);
  y_.swap(y_new_);
  if (stepper_->fsal()) {
    f0_.swap(f_new_);  // f(t_end, y_end), evaluated by the method's last stage
  } else {
    f0_valid_ = false;
  }
  dense_.step_taken();
  ++steps_;
  const Real factor =
      err == 0 ? growth_max
               : safety * std::pow(err, -pi_beta1 / k) * std::pow(err_previous_, pi_beta2 / k);
  Real h_new = h * std::clamp(factor, shrink_min, last_rejected_ ? Real(1) : growth_max);
  if (clamped) h_new = std::max(h_new, h_);  // a step cut to land on t_stop says little
  h_ = options_.h_max > 0 ? std::min(h_new, options_.h_max) : h_new;
  err_previous_ = std::max(err, Real(1e-4));
  last_rejected_ = false;
}

int AdaptiveIntegrator::dense_output_order() const { return detail::dense_order_of(*stepper_); }

void AdaptiveIntegrator::interpolate(Real t, VectorRef y) {
  detail::interpolate_step(name(), *stepper_, dense_, *sys_, t_start_, y_previous_, t_, y_, t, y);
}

void AdaptiveIntegrator::restart(Real t, ConstVectorRef y) {
  if (!sys_) throw SolverError(std::string(name()) + ": restart() before init()");
  detail::check_in_step(name(), t, t_start_, t_);
  y_ = y;
  t_ = t_start_ = t;
  h_ = options_.h_init;
  err_previous_ = 1e-4;
  last_rejected_ = f0_valid_ = false;
  dense_.invalidate();
}

IntegrationStats AdaptiveIntegrator::stats() const {
  return detail::adaptive_stats(*stepper_, steps_, failed_, extra_evals_, dense_.evaluations(),
                                wall_s_);
}

std::vector<std::pair<std::string, std::string>> AdaptiveIntegrator::settings() const {
  const Real k = controller_k();
  std::vector<std::pair<std::string, std::string>> s = {
      {"method", std::string(name())},
      {"order", std::to_string(stepper_->order())},
      {"error_order", std::to_string(stepper_->error_order())},
      {"error_per", stepper_->error_per_unit_step() ? "unit_step" : "step"},
      {"rtol", setting_text(options_.rtol)},
      {"atol", options_.atol_text()},
      {"h_init", setting_text(options_.h_init)},
      {"h_max", setting_text(options_.h_max)},
      {"max_steps", std::to_string(options_.max_steps)},
      {"error_norm", "wrms"},
      {"controller", "pi"},
      {"safety", setting_text(safety)},
      {"growth_max", setting_text(growth_max)},
      {"shrink_min", setting_text(shrink_min)},
      {"pi_beta1", setting_text(pi_beta1 / k)},
      {"pi_beta2", setting_text(pi_beta2 / k)}};
  for (auto& entry : stepper_->settings()) s.push_back(std::move(entry));
  return s;
}

}  // namespace ordo
