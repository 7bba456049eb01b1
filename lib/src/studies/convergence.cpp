// SPDX-License-Identifier: BSD-3-Clause
// Convergence-order studies: the checks and the plan of runs, the sweep (on worker threads), the
// error measures against the reference, Richardson self-convergence, and the verdict on the fit
// over the asymptotic range (the fit itself: order_fit.cpp; the setup shared with the
// work-precision study: study_setup.cpp).
#include "ordo/studies/convergence.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>
#include <sstream>

#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"
#include "ordo/integrate/adaptive_integrator.hpp"
#include "ordo/integrate/run.hpp"
#include "ordo/integrate/step_doubling_integrator.hpp"
#include "ordo/methods/registry.hpp"
#include "studies/drift_tracker.hpp"
#include "studies/order_fit.hpp"
#include "studies/study_setup.hpp"
#include "studies/worker_pool.hpp"

namespace ordo {

std::string_view to_string(Verdict verdict) {
  switch (verdict) {
    case Verdict::pass:
      return "pass";
    case Verdict::fail:
      return "fail";
    case Verdict::exact:
      return "exact";
    case Verdict::pre_asymptotic:
      return "pre-asymptotic";
    case Verdict::no_fit:
      return "no-fit";
    case Verdict::ill_conditioned:
      return "ill-conditioned";
    case Verdict::informative:
      return "informative";
  }
  return "unknown";
}

bool confirms(Verdict verdict) { return verdict == Verdict::pass || verdict == Verdict::exact; }

std::string_view to_string(Exclusion kind) {
  switch (kind) {
    case Exclusion::none:
      return "none";
    case Exclusion::diverged:
      return "diverged";
    case Exclusion::solver_failed:
      return "solver-failed";
    case Exclusion::no_finite_error:
      return "no-finite-error";
    case Exclusion::round_off:
      return "round-off";
    case Exclusion::reference_accuracy:
      return "reference-accuracy";
    case Exclusion::no_correct_digit:
      return "no-correct-digit";
    case Exclusion::approaching_floor:
      return "approaching-floor";
    case Exclusion::pre_asymptotic:
      return "pre-asymptotic";
    case Exclusion::ill_conditioned:
      return "ill-conditioned";
  }
  return "unknown";
}

bool untrusted_error(Exclusion kind) {
  switch (kind) {
    case Exclusion::none:
    case Exclusion::no_correct_digit:
    case Exclusion::pre_asymptotic:
      return false;
    case Exclusion::diverged:
    case Exclusion::solver_failed:
    case Exclusion::no_finite_error:
    case Exclusion::round_off:
    case Exclusion::reference_accuracy:
    case Exclusion::approaching_floor:
    case Exclusion::ill_conditioned:
      break;
  }
  return true;
}

namespace {

constexpr Real nan = std::numeric_limits<Real>::quiet_NaN();
constexpr Real eps = std::numeric_limits<Real>::epsilon();
/// Errors up to this many ulps of the solution's size are round-off (global errors).
constexpr Real floor_ulps_global = 1e3;
/// The same for one step (local errors), whose round-off does not accumulate.
constexpr Real floor_ulps_local = 1e2;
/// Points within this factor of the reference's estimated error are not fitted (a sundials
/// estimate is the error of the run at 10x the tolerance, so about 10x the reference's own) ...
constexpr Real reference_floor_factor = 1;
/// ... and within this one where the estimate is about the reference's own error (precise: the
/// difference to the run at 2h, at round-off; file: the difference to a precise reference):
/// an error there is the reference's as much as the method's.
constexpr Real estimated_floor_factor = 10;
/// The reference should be this much more accurate than every error measured (else a warning).
constexpr Real reference_margin = 100;
/// Reference disagreement beyond amplification * (10 rtol) * scale marks ill-conditioning.
constexpr Real ill_conditioning_amplification = 1e4;
/// Tolerance proportionality passes when |slope of log error over log rtol - 1| <= this (the
/// band's reasons: ToleranceProportionality in convergence.hpp).
constexpr Real tolerance_slope_band = 0.6;
/// An adaptive method misses its tolerance by a wide margin beyond this error / tolerance (the
/// default tolerance_margin at which `ordo bench` omits a point).
constexpr Real tolerance_miss_margin = 1e3;

std::string num(Real x, int digits = 3) { return format_measured(x, digits); }

}  // namespace

std::string_view to_string(ErrorKind kind) { return kind == ErrorKind::local ? "local" : "global"; }

std::string_view to_string(OutputAt at) { return at == OutputAt::stop ? "stop" : "interpolate"; }

std::string_view to_string(OutputSource source) {
  switch (source) {
    case OutputSource::none:
      return "none";
    case OutputSource::step_ends:
      return "step-ends";
    case OutputSource::interpolation:
      return "interpolation";
    case OutputSource::stopping:
      return "stopping";
  }
  return "unknown";
}

void ConvergenceOptions::validate() const {
  detail::validate_sweep_fields(detail::sweep_fields(*this));
  if (!(std::isfinite(order_tol) && order_tol > 0)) throw OptionError("order_tol", "must be > 0");
  if (output_times < 1) throw OptionError("output_times", "must be >= 1");
  if (jobs < 1) throw OptionError("jobs", "must be >= 1");
  if (reference.kind == ReferenceKind::richardson && norm == ErrorNorm::max_times)
    throw OptionError("norm",
                      "max-times is not possible with a richardson reference (it extrapolates "
                      "t_end only)");
}

bool ConvergenceOptions::is_valid(std::string* why) const {
  return detail::valid_by_validate(*this, why);
}

std::vector<std::string> fixed_step_method_names() {
  std::vector<std::string> names;
  for (const auto& m : methods())
    if (m.provider == Provider::ordo && !m.adaptive) names.push_back(m.name);
  return names;
}

Verdict MethodConvergence::decisive_verdict() const {
  return tolerance ? tolerance->verdict : verdict;
}

std::string MethodConvergence::brief_report() const {
  std::ostringstream s;
  s << method << ": expected " << expected_order << ", observed " << num(observed_order) << " ("
    << fitted_points << " of " << points.size() << " points), " << to_string(verdict);
  if (tolerance)
    s << "; tolerance slope " << num(tolerance->slope) << ", " << to_string(tolerance->verdict);
  return s.str();
}

std::vector<const MethodConvergence*> ConvergenceResult::unconfirmed() const {
  std::vector<const MethodConvergence*> out;
  for (const auto& m : methods)
    if (!confirms(m.decisive_verdict())) out.push_back(&m);
  return out;
}

std::string ConvergenceResult::brief_report() const {
  std::string s;
  for (const auto& m : methods) s += m.brief_report() + "\n";
  for (const auto& w : warnings) s += "warning: " + w + "\n";
  return s;
}

// --------------------------------------------------------------- tolerance proportionality

namespace {

/// The median of a non-empty list.
Real median_of(std::vector<Real> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : (values[n / 2 - 1] + values[n / 2]) / 2;
}

/// What the tolerance measure reads from an adaptive method's points.
struct ToleranceSamples {
  std::vector<Real> log_rtol, log_error;                  ///< of the trusted points
  std::vector<Real> missing_log_rtol, missing_log_error;  ///< of those with error/tol > 1
  std::vector<Real> trusted_ratios, measured_ratios;
  const ConvergencePoint* failed = nullptr;  ///< the first run that did not finish
};

ToleranceSamples tolerance_samples(const std::vector<ConvergencePoint>& points) {
  ToleranceSamples s;
  for (const auto& p : points) {
    const Exclusion kind = p.excluded.kind;
    if (p.diverged || kind == Exclusion::diverged || kind == Exclusion::solver_failed) {
      if (!s.failed) s.failed = &p;
      continue;
    }
    if (!(std::isfinite(p.tolerance_ratio) && std::isfinite(p.error) && p.error >= 0)) continue;
    s.measured_ratios.push_back(p.tolerance_ratio);
    if (untrusted_error(kind) || !(p.error > 0 && p.tolerance > 0)) continue;
    s.trusted_ratios.push_back(p.tolerance_ratio);
    s.log_rtol.push_back(std::log(p.tolerance));
    s.log_error.push_back(std::log(p.error));
    if (p.tolerance_ratio <= 1) continue;
    s.missing_log_rtol.push_back(s.log_rtol.back());
    s.missing_log_error.push_back(s.log_error.back());
  }
  return s;
}

}  // namespace

ToleranceProportionality judge_tolerance(const std::vector<ConvergencePoint>& points) {
  ToleranceProportionality t;
  const ToleranceSamples s = tolerance_samples(points);
  t.points = static_cast<int>(s.trusted_ratios.size());
  t.slope = detail::least_squares(s.log_rtol, s.log_error).slope;  // NaN below 2 distinct rtol
  const auto& ratios = s.trusted_ratios.empty() ? s.measured_ratios : s.trusted_ratios;
  if (!ratios.empty()) {
    t.error_over_tol_max = *std::max_element(ratios.begin(), ratios.end());
    t.error_over_tol_median = median_of(ratios);
  }
  const Real measured_max = s.measured_ratios.empty() ? nan
                                                      : *std::max_element(s.measured_ratios.begin(),
                                                                          s.measured_ratios.end());
  const std::string slope_text = "slope of log error over log rtol " + num(t.slope);
  const bool proportional = std::abs(t.slope - 1) <= tolerance_slope_band;
  // The points within their tolerance (e.g. stability-limited steps at loose rtol) may flatten
  // the slope; those that miss it must follow it.
  const Real missing_slope = detail::least_squares(s.missing_log_rtol, s.missing_log_error).slope;
  const bool missing_proportional = std::abs(missing_slope - 1) <= tolerance_slope_band;
  if (s.failed) {
    t.verdict = Verdict::fail;
    t.note = "the run at rtol " + num(s.failed->tolerance) + " did not finish (" +
             s.failed->excluded.detail + ")";
  } else if (s.measured_ratios.empty()) {
    t.verdict = Verdict::no_fit;
    t.note = "no run gave a finite error";
  } else if (measured_max <= 1) {
    t.verdict = Verdict::pass;
    t.note = "accurate to its tolerance: error <= " + num(measured_max) +
             " (rtol scale + atol) at every rtol; " + slope_text +
             (std::isnan(t.slope) || proportional ? "" : " (not proportional, but within it)");
  } else if (std::isnan(t.slope)) {
    t.verdict = Verdict::no_fit;
    t.note = "fewer than two points above the error floors (" + std::to_string(t.points) + " of " +
             std::to_string(points.size()) + "): start the sweep at a looser --rtol0";
  } else if (t.error_over_tol_max > tolerance_miss_margin) {
    t.verdict = Verdict::fail;
    t.note = "misses its tolerance by a wide margin: error up to " + num(t.error_over_tol_max) +
             " (rtol scale + atol), over " + num(tolerance_miss_margin) + "; " + slope_text;
  } else if (!proportional && !missing_proportional) {
    t.verdict = Verdict::fail;
    t.note = "the error does not follow the tolerance: " + slope_text + ", outside 1 +- " +
             num(tolerance_slope_band);
    if (std::isfinite(missing_slope))
      t.note += ", and " + num(missing_slope) + " over the points that miss their tolerance";
  } else if (!proportional) {
    t.verdict = Verdict::pass;
    t.note = "proportional to its tolerance where it misses it: slope " + num(missing_slope) +
             " over the " + std::to_string(s.missing_log_rtol.size()) +
             " points with error / tolerance > 1 (within 1 +- " + num(tolerance_slope_band) +
             "); the others are within their tolerance (" + slope_text +
             "); error / tolerance "
             "max " +
             num(t.error_over_tol_max) + " (a calibration, not judged)";
  } else {
    t.verdict = Verdict::pass;
    t.note = "proportional to its tolerance: " + slope_text + " (within 1 +- " +
             num(tolerance_slope_band) + "); error / tolerance median " +
             num(t.error_over_tol_median) + ", max " + num(t.error_over_tol_max) +
             " (a calibration, not judged)";
  }
  return t;
}

// ---------------------------------------------------------------------------------- the study

namespace {

struct Run {
  std::size_t method = 0, level = 0;
  bool adaptive = false;
  Real requested_h = nan, h = nan, rtol = nan;
  std::int64_t n = 0;  ///< fixed-step runs: number of steps
  bool traced = false;
};

struct RunOutput {
  ConvergencePoint point;
  Vector y_end;  ///< final state (global) or one-step state (local)
  std::vector<TraceRecord> trace;
};

/// Step indices of the output times of a fixed-step run of n steps (n included).
std::vector<std::int64_t> output_steps(std::int64_t n, int k) {
  std::vector<std::int64_t> idx;
  for (int j = 1; j <= k; ++j) {
    const auto i = static_cast<std::int64_t>(std::llround(static_cast<double>(j) * n / k));
    if (i >= 1 && (idx.empty() || i > idx.back())) idx.push_back(i);
  }
  if (idx.empty() || idx.back() != n) idx.push_back(n);
  return idx;
}

/// The output times of an adaptive run: k equally spaced, the last exactly t_end.
std::vector<Real> adaptive_output_times(Real t0, Real t_end, int k) {
  std::vector<Real> times;
  for (int j = 1; j <= k; ++j) times.push_back(j == k ? t_end : t0 + (t_end - t0) * j / k);
  return times;
}

/// Records errors, energy and invariant drifts at output times, and the trace of a traced run.
/// The states at the output times come from the run loop (record() at step ends or stops) or,
/// for record_times, from the dense output of the step that covers each: the observer sees
/// every step (the trace needs them), so it interpolates itself rather than through
/// RunOptions::output_times, with the same Integrator::interpolate() and the same steps.
class StudyObserver final : public Observer {
 public:
  StudyObserver(const Problem& problem, const ReferenceSolution* reference, Integrator& integrator,
                std::vector<TraceRecord>* trace)
      : problem_(problem),
        reference_(reference),
        integrator_(integrator),
        trace_(trace),
        y_ref_(problem.system->size()),
        y_out_(problem.system->size()),
        drifts_(problem) {}
  std::vector<std::int64_t> record_steps;  ///< fixed step: record after these step counts
  std::vector<Real> record_times;          ///< adaptive, interpolating: record at these times
  Real max_error = nan;

  bool observe(std::int64_t step, Real t, const Vector& y) override {
    if (trace_ && step > 0) {
      const std::int64_t failed = integrator_.stats().failed_steps;
      trace_->push_back({t_prev_, t - t_prev_, nan, true, failed - failed_prev_});
      failed_prev_ = failed;
    }
    t_prev_ = t;
    if (next_step_ < record_steps.size() && step == record_steps[next_step_]) {
      ++next_step_;
      record(t, y);
    }
    while (next_time_ < record_times.size() && record_times[next_time_] <= t) {
      const Real t_j = record_times[next_time_++];
      if (t_j == t) {
        record(t, y);
      } else {
        integrator_.interpolate(t_j, y_out_);
        record(t_j, y_out_);
      }
    }
    return true;
  }
  void record(Real t, const Vector& y) {
    if (reference_ && reference_->state(t, y_ref_)) {
      const Real e = measure_error(problem_, y, y_ref_);
      max_error = std::isnan(max_error) ? e : std::max(max_error, e);
    }
    drifts_.update(t, y);
  }
  /// The largest energy and invariant drifts over the recorded times.
  const detail::DriftTracker& drifts() const { return drifts_; }
  void reset_time(Real t) { t_prev_ = t; }

 private:
  const Problem& problem_;
  const ReferenceSolution* reference_;
  Integrator& integrator_;
  std::vector<TraceRecord>* trace_;
  Vector y_ref_, y_out_;
  detail::DriftTracker drifts_;
  std::size_t next_step_ = 0, next_time_ = 0;
  Real t_prev_ = 0;
  std::int64_t failed_prev_ = 0;
};

/// What one worker thread uses: its own instance of the problem and, for an exact reference, a
/// reference on that instance's exact solution (stored states are shared, read only).
struct Worker {
  Problem problem;
  ReferenceSolution exact_reference;
  const ReferenceSolution* shared_reference = nullptr;
  const ReferenceSolution& reference() const {
    return shared_reference ? *shared_reference : exact_reference;
  }
};

class Study {
 public:
  Study(const Problem& problem, const ConvergenceOptions& options,
        const ReferenceSolution* file_reference)
      : problem_(problem), options_(options), file_reference_(file_reference) {}

  ConvergenceResult run();

 private:
  void check_inputs();
  void check_sweep() const;
  void plan_runs();
  std::vector<Real> reference_times() const;
  void make_reference();
  void make_workers();
  RunOutput execute(const Run& run, const Worker& w) const;
  RunOutput execute_global(const Run& run, const Worker& w) const;
  RunOutput execute_local(const Run& run, const Worker& w) const;
  Vector local_start_state(const Run& run, const Worker& w) const;
  void run_all();
  void richardson(MethodConvergence& m, const std::vector<std::size_t>& runs);
  void describe_result();
  MethodConvergence collect(std::size_t method);
  void check_reference_trust();
  OrderFit fit_points(MethodConvergence& m, bool detect_pre_asymptotic) const;
  void assess(MethodConvergence& m) const;
  ReferenceSolution compared_reference() const;

  Problem problem_;
  const ConvergenceOptions& options_;
  const ReferenceSolution* file_reference_;
  ErrorNorm norm_ = ErrorNorm::max;
  std::vector<const MethodInfo*> infos_;
  std::vector<Real> steps_, tolerances_;
  Real local_start_ = 0;
  std::vector<Run> runs_;
  std::vector<RunOutput> outputs_;
  ReferenceSolution reference_;
  std::vector<Worker> workers_;  ///< one per thread (worker 0 on the calling thread)
  Real scale_ = 1, machine_floor_ = 0, reference_floor_ = 0;
  Vector floors_;  // of the wrms and scd measures: the atol ratios (error_floors())
  ConvergenceResult result_;
};

void Study::check_inputs() {
  options_.validate();
  detail::StudySetup setup =
      detail::setup_study(problem_, detail::sweep_fields(options_), file_reference_, true);
  problem_ = std::move(setup.problem);
  norm_ = setup.norm;
  floors_ = error_floors(options_.atol_ratio, options_.atol_ratios, problem_.y0.size());
  infos_ = std::move(setup.methods);
  for (const MethodInfo* info : infos_) {
    if (info->adaptive && options_.error == ErrorKind::local)
      throw OptionError("error", "local errors are measured for fixed-step methods; " + info->name +
                                     " is adaptive");
    if (info->adaptive && options_.reference.kind == ReferenceKind::richardson)
      throw OptionError("reference", "richardson (self-convergence) needs fixed-step methods; " +
                                         info->name + " is adaptive");
  }
  steps_ = options_.steps;
  std::sort(steps_.begin(), steps_.end(), std::greater<>());
  tolerances_ = options_.tolerances;
  std::sort(tolerances_.begin(), tolerances_.end(), std::greater<>());
  local_start_ = options_.local_start.value_or(problem_.t0 + (problem_.t_end - problem_.t0) / 3);
  check_sweep();
  detail::require_rebuild(problem_, options_.jobs);
  if (!options_.trace_method.empty()) {
    bool found = false;
    for (const auto& name : options_.methods) found = found || name == options_.trace_method;
    if (!found)
      throw OptionError("trace_method",
                        "'" + options_.trace_method + "' is not one of the study's methods");
  }
}

/// The steps and tolerances against the methods and the interval.
void Study::check_sweep() const {
  bool any_fixed = false, any_adaptive = false;
  for (const MethodInfo* info : infos_) (info->adaptive ? any_adaptive : any_fixed) = true;
  if (any_fixed && steps_.size() < 2)
    throw OptionError("steps", "a fixed-step sweep needs at least 2 steps");
  if (any_adaptive && tolerances_.size() < 2)
    throw OptionError("tolerances", "a tolerance sweep needs at least 2 tolerances");
  if (options_.reference.kind == ReferenceKind::richardson && steps_.size() < 3)
    throw OptionError("reference", "richardson needs at least 3 steps (h, h/r, h/r^2)");
  const Real span = problem_.t_end - problem_.t0;
  for (Real h : steps_)
    if (h > span)
      throw OptionError("steps", "the step " + num(h) + " exceeds the time span " + num(span));
  if (options_.error == ErrorKind::local &&
      !(local_start_ >= problem_.t0 && local_start_ + steps_.front() <= problem_.t_end))
    throw OptionError("local_start", "the local steps must lie within [t0, t_end]");
}

void Study::plan_runs() {
  for (std::size_t m = 0; m < infos_.size(); ++m) {
    const MethodInfo& info = *infos_[m];
    const std::size_t levels = info.adaptive ? tolerances_.size() : steps_.size();
    const bool traced_method = options_.trace_method == info.name;
    const std::size_t traced_level =
        options_.trace_level < 0 ? levels - 1 : static_cast<std::size_t>(options_.trace_level);
    if (traced_method && traced_level >= levels)
      throw OptionError("trace_level", "must be < " + std::to_string(levels) + " for " + info.name);
    for (std::size_t k = 0; k < levels; ++k) {
      Run r;
      r.method = m;
      r.level = k;
      r.adaptive = info.adaptive;
      r.traced = traced_method && k == traced_level;
      if (info.adaptive) {
        r.rtol = tolerances_[k];
      } else if (options_.error == ErrorKind::local) {
        r.requested_h = r.h = steps_[k];
        r.n = 1;
      } else {
        const Real span = problem_.t_end - problem_.t0;
        r.requested_h = steps_[k];
        r.n = std::max<std::int64_t>(1, std::llround(span / steps_[k]));
        r.h = span / static_cast<Real>(r.n);
      }
      runs_.push_back(r);
    }
  }
}

std::vector<Real> Study::reference_times() const {
  std::vector<Real> times;
  const Real t0 = problem_.t0;
  if (options_.error == ErrorKind::local) {
    times.push_back(local_start_);
    for (const Run& r : runs_) times.push_back(local_start_ + r.h);
    return times;
  }
  bool any_adaptive = false;
  for (const Run& r : runs_) {
    if (r.adaptive) {
      any_adaptive = true;
      continue;
    }
    for (std::int64_t i : output_steps(r.n, options_.output_times))
      times.push_back(i == r.n ? problem_.t_end : t0 + static_cast<Real>(i) * r.h);
  }
  if (any_adaptive)
    for (Real t : adaptive_output_times(t0, problem_.t_end, options_.output_times))
      times.push_back(t);
  times.push_back(problem_.t_end);
  return times;
}

void Study::make_reference() {
  ReferenceOptions reference = options_.reference;
  reference.error_floors = floors_;
  reference_ = detail::make_reference(problem_, reference, file_reference_, reference_times(),
                                      options_.jobs > 1);
  if (options_.reference.kind == ReferenceKind::file && options_.error == ErrorKind::local)
    for (Real t : reference_times())
      if (!reference_.has(t))
        throw OptionError("reference", "the file has no state at t = " + num(t, 17) +
                                           ", which the local errors need (use sundials)");
  // The solution's size, for the floors.
  Vector y_end = problem_.y0;
  if (options_.reference.kind != ReferenceKind::richardson) reference_.state(problem_.t_end, y_end);
  scale_ = detail::solution_scale(problem_, norm_, y_end);
  machine_floor_ =
      (options_.error == ErrorKind::local ? floor_ulps_local : floor_ulps_global) * eps * scale_;
  const Real acc = reference_.accuracy().get(norm_);
  const Real factor = options_.reference.kind == ReferenceKind::sundials ? reference_floor_factor
                                                                         : estimated_floor_factor;
  reference_floor_ = options_.error == ErrorKind::global && std::isfinite(acc) ? factor * acc : 0;
}

Vector Study::local_start_state(const Run& run, const Worker& w) const {
  Vector y(w.problem.system->size());
  if (options_.reference.kind != ReferenceKind::richardson) {
    w.reference().state(local_start_, y);
    return y;
  }
  // No reference: the method's own solution with the finest step (any smooth state will do for
  // a one-step error).
  if (local_start_ == w.problem.t0) return w.problem.y0;
  IntegratorOptions o = options_for(*infos_[run.method], options_.method_options);
  o.h = steps_.back();
  const auto integrator = make_integrator(infos_[run.method]->name, o);
  integrator->init(*w.problem.system, w.problem.t0, w.problem.y0);
  integrator->advance_to(local_start_);
  return integrator->state();
}

RunOutput Study::execute_local(const Run& run, const Worker& w) const {
  RunOutput out;
  ConvergencePoint& p = out.point;
  const std::string& name = infos_[run.method]->name;
  const Vector y_s = local_start_state(run, w);
  const Real t1 = local_start_ + run.h;
  IntegratorOptions o = options_for(*infos_[run.method], options_.method_options);
  o.h = run.h;
  const auto integrator = make_integrator(name, o);
  integrator->init(*w.problem.system, local_start_, y_s);
  integrator->step(t1);
  out.y_end = integrator->state();
  const IntegrationStats s = integrator->stats();
  p.h = t1 - local_start_;
  p.requested_h = run.requested_h;
  p.steps = s.steps;
  p.rhs_evals = s.rhs_evals;
  p.wall_s = s.wall_s;
  if (!out.y_end.allFinite()) {
    p.diverged = true;
    p.excluded = {Exclusion::diverged, "diverged: the step gave a non-finite state"};
    return out;
  }
  Vector y_ref(w.problem.system->size());
  if (options_.reference.kind == ReferenceKind::richardson) {
    o.h = run.h / 2;  // two half steps from the same state: the step-doubling estimate
    const auto half = make_integrator(name, o);
    half->init(*w.problem.system, local_start_, y_s);
    half->advance_to(t1);
    y_ref = half->state();
  } else {
    w.reference().state(t1, y_ref);
  }
  p.errors = final_errors(w.problem, out.y_end, y_ref, floors_);
  if (w.problem.system->has_energy())
    p.energy_drift = w.problem.system->energy(t1, out.y_end) - w.problem.system->energy(t1, y_ref);
  p.invariant_drift_max.assign(w.problem.invariants.size(), nan);
  return out;
}

/// @brief Has the hand-written adaptive drivers (step doubling, AdaptiveIntegrator) report every
/// attempt into trace; false for the other integrators, which are traced step by step.
bool trace_attempts(Integrator& integrator, std::vector<TraceRecord>& trace) {
  const auto record = [&trace](Real t, Real h, Real err, bool accepted) {
    trace.push_back({t, h, err, accepted, 0});
  };
  if (auto* d = dynamic_cast<StepDoublingIntegrator*>(&integrator)) {
    d->set_attempt_callback(record);
    return true;
  }
  if (auto* a = dynamic_cast<AdaptiveIntegrator*>(&integrator)) {
    a->set_attempt_callback(record);
    return true;
  }
  return false;
}

RunOutput Study::execute_global(const Run& run, const Worker& w) const {
  RunOutput out;
  ConvergencePoint& p = out.point;
  const MethodInfo& info = *infos_[run.method];
  IntegratorOptions o = options_for(info, options_.method_options);
  if (run.adaptive) {
    o.rtol = run.rtol;
    o.atol = options_.atol_ratio * run.rtol;
    if (options_.atol_ratios.size() > 0) o.atol_components = run.rtol * floors_;
    p.tolerance = run.rtol;
  } else {
    o.h = run.h;
    p.requested_h = run.requested_h;
  }
  const auto integrator = make_integrator(info.name, o);
  const bool has_ref = options_.reference.kind != ReferenceKind::richardson;
  std::vector<TraceRecord>* trace = run.traced ? &out.trace : nullptr;
  const bool attempts_traced = trace && trace_attempts(*integrator, *trace);
  StudyObserver obs(w.problem, has_ref ? &w.reference() : nullptr, *integrator,
                    attempts_traced ? nullptr : trace);
  integrator->init(*w.problem.system, w.problem.t0, w.problem.y0);
  obs.reset_time(w.problem.t0);
  RunResult rr;
  p.invariant_drift_max.assign(w.problem.invariants.size(), nan);
  try {
    const std::vector<Real> times =
        adaptive_output_times(w.problem.t0, w.problem.t_end, options_.output_times);
    if (run.adaptive && options_.output_at == OutputAt::interpolate) {
      obs.record_times = times;  // the last, t_end, is a step end
      rr = run_to(*integrator, w.problem.t_end, &obs);
    } else if (run.adaptive) {
      for (std::size_t j = 0; j < times.size() && !rr.diverged; ++j) {
        rr = run_to(*integrator, times[j], &obs);
        if (!rr.diverged) obs.record(integrator->time(), integrator->state());
      }
    } else {
      obs.record_steps = output_steps(run.n, options_.output_times);
      obs.record_steps.pop_back();  // the final state is recorded below
      rr = run_to(*integrator, w.problem.t_end, &obs);
      if (!rr.diverged) obs.record(integrator->time(), integrator->state());
    }
  } catch (const SolverError& e) {
    p.excluded = {Exclusion::solver_failed, std::string("the solver failed: ") + e.what()};
    p.diverged = true;
  }
  const IntegrationStats s = integrator->stats();
  p.steps = s.steps;
  p.failed_steps = s.failed_steps;
  p.rhs_evals = s.rhs_evals;
  p.wall_s = s.wall_s;
  p.h = run.adaptive ? (w.problem.t_end - w.problem.t0) /
                           static_cast<Real>(std::max<std::int64_t>(s.steps, 1))
                     : run.h;
  if (rr.diverged) {
    p.diverged = true;
    p.excluded = {Exclusion::diverged, "unstable: " + rr.message};
  }
  if (p.diverged) return out;
  out.y_end = integrator->state();
  if (has_ref) {
    Vector y_ref(w.problem.system->size());
    w.reference().state(w.problem.t_end, y_ref);
    p.errors = final_errors(w.problem, out.y_end, y_ref, floors_);
    p.errors.max_times = obs.max_error;
  }
  if (w.problem.system->has_energy()) {
    p.energy_drift = w.problem.system->energy(w.problem.t_end, out.y_end) - obs.drifts().e0();
    p.energy_drift_max = obs.drifts().energy_max();
  }
  p.invariant_drift_max = obs.drifts().invariant_max();
  return out;
}

RunOutput Study::execute(const Run& run, const Worker& w) const {
  return options_.error == ErrorKind::local ? execute_local(run, w) : execute_global(run, w);
}

/// The workers' problem instances (Problem::rebuild), before the reference.
void Study::make_workers() {
  const std::size_t count = detail::worker_count(options_.jobs, runs_.size());
  for (Problem& instance : detail::worker_instances(problem_, count))
    workers_.push_back({std::move(instance), {}, nullptr});
}

/// Every run on the workers, each output in its run's slot.
void Study::run_all() {
  for (Worker& w : workers_) {
    if (reference_.is_exact())
      w.exact_reference = ReferenceSolution::analytic(w.problem);
    else
      w.shared_reference = &reference_;
  }
  outputs_.resize(runs_.size());
  std::mutex progress_mutex;
  std::size_t done = 0;
  detail::for_each_task(runs_.size(), workers_.size(), [&](std::size_t i, std::size_t worker) {
    outputs_[i] = execute(runs_[i], workers_[worker]);
    if (!options_.progress) return;
    const std::lock_guard<std::mutex> lock(progress_mutex);
    options_.progress(++done, runs_.size());
  });
}

void Study::richardson(MethodConvergence& m, const std::vector<std::size_t>& runs) {
  std::vector<std::size_t> ok;
  for (std::size_t i : runs)
    if (!outputs_[i].point.diverged) ok.push_back(i);
  if (ok.size() < 3 || ok.back() != runs.back()) {
    m.note = "richardson needs the three finest levels to be finite";
    return;
  }
  const std::size_t a = ok[ok.size() - 3], b = ok[ok.size() - 2], c = ok.back();
  const auto& ya = outputs_[a].y_end;
  const auto& yb = outputs_[b].y_end;
  const auto& yc = outputs_[c].y_end;
  const Real ha = outputs_[a].point.h, hb = outputs_[b].point.h, hc = outputs_[c].point.h;
  const Real p_hat = richardson_order(ha, hb, hc, measure_error(problem_, ya, yb),
                                      measure_error(problem_, yb, yc));
  m.self_convergence_order = options_.error == ErrorKind::local ? nan : p_hat;
  if (options_.error == ErrorKind::local) return;  // errors are the step-doubling estimates
  const Real p = std::isfinite(p_hat) ? p_hat : static_cast<Real>(m.expected_order);
  if (!std::isfinite(p_hat))
    m.note = "the self-convergence order is undefined; extrapolated with the expected order";
  m.extrapolated = richardson_extrapolate(yb, yc, hb, hc, p);
  for (std::size_t i : ok)
    outputs_[i].point.errors = final_errors(problem_, outputs_[i].y_end, m.extrapolated, floors_);
}

// ------------------------------------------------------------------------------ the verdict

/// The verdict without an order: observed order and constant NaN.
void no_order(MethodConvergence& m, Verdict verdict, std::string note) {
  m.verdict = verdict;
  m.note = std::move(note);
  m.observed_order = nan;
  m.constant = nan;
}

void judge_ill_conditioned(MethodConvergence& m) {
  for (auto& p : m.points)
    if (!p.excluded)
      p.excluded = {Exclusion::ill_conditioned,
                    "ill-conditioned problem: the reference is not trusted"};
  m.fitted_points = 0;
  m.verdict = Verdict::ill_conditioned;
  m.note =
      "the problem amplifies perturbations at this setting (the two references disagree); "
      "no order is fitted";
  if (m.adaptive) {
    m.tolerance = judge_tolerance(m.points);
    m.tolerance->verdict = Verdict::ill_conditioned;
    m.tolerance->note = "the reference is not trusted (ill-conditioned problem): not judged";
  }
}

/// Fewer than two points in the asymptotic range: why the others were left out.
void judge_no_fit(MethodConvergence& m) {
  std::size_t unstable = 0, pre_asym = 0, floor = 0;
  for (const auto& p : m.points) {
    switch (p.excluded.kind) {
      case Exclusion::diverged:
      case Exclusion::solver_failed:
      case Exclusion::no_finite_error:
      case Exclusion::no_correct_digit:
        ++unstable;
        break;
      case Exclusion::pre_asymptotic:
        ++pre_asym;
        break;
      case Exclusion::round_off:
      case Exclusion::reference_accuracy:
      case Exclusion::approaching_floor:
        ++floor;
        break;
      case Exclusion::none:
      case Exclusion::ill_conditioned:
        break;
    }
  }
  std::ostringstream s;
  s << "fewer than two points in the asymptotic range (" << unstable << " unstable or "
    << "unresolved, " << pre_asym << " pre-asymptotic, " << floor
    << " at the error floor): refine the sweep";
  no_order(m, Verdict::no_fit, s.str());
}

/// Two points give one slope, which cannot show that it is steady: if the coarser points were
/// unstable or pre-asymptotic, the finest pair may be too.
bool unsteady_finest_pair(const MethodConvergence& m, const OrderFit& fit) {
  if (fit.used != 2) return false;
  bool coarse_cut = fit.pre_asymptotic;
  for (const auto& p : m.points) {
    if (!p.excluded) break;
    coarse_cut = true;
  }
  return coarse_cut;
}

/// The observed order against the expected one.
void judge_order(MethodConvergence& m, const OrderFit& fit, Real order_tol) {
  const Real diff = std::abs(fit.order - m.expected_order);
  m.verdict = diff <= order_tol ? Verdict::pass : Verdict::fail;
  std::ostringstream s;
  s << "observed " << num(fit.order) << " over " << fit.used << " points, expected "
    << m.expected_order << " (|difference| " << num(diff, 2)
    << (m.verdict == Verdict::pass ? " <= " : " > ") << num(order_tol, 2) << ")";
  if (fit.used == 2) s << "; from 2 points only";
  if (std::isfinite(m.self_convergence_order))
    s << "; self-convergence order from the finest three " << num(m.self_convergence_order);
  if (!m.note.empty()) s << "; " << m.note;
  m.note = s.str();
}

/// Adaptive methods: the order over the mean step is reported, not judged (the tolerance
/// verdict judges them).
void judge_adaptive_order(MethodConvergence& m, const OrderFit& fit) {
  if (fit.all_at_floor)
    return no_order(m, Verdict::exact, "exact to round-off: every error is at the round-off floor");
  if (fit.used < 2 || !std::isfinite(fit.order)) return judge_no_fit(m);
  m.verdict = Verdict::informative;
  m.note = "observed " + num(fit.order) + " over the mean step (" + std::to_string(fit.used) +
           " points), registry order " + std::to_string(m.expected_order) +
           ": informative, not judged (variable steps, and orders in SUNDIALS: the tolerance "
           "verdict judges the method)";
}

/// The fit of a method's points, its exclusions and local slopes written into them.
OrderFit Study::fit_points(MethodConvergence& m, bool detect_pre_asymptotic) const {
  std::vector<Real> h, e;
  std::vector<ExclusionReason> pre;
  for (const auto& p : m.points) {
    h.push_back(p.h);
    e.push_back(p.error);
    pre.push_back(p.excluded);
  }
  const OrderFit fit =
      fit_order(h, e, pre, machine_floor_, reference_floor_, scale_, detect_pre_asymptotic);
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    m.points[i].excluded = fit.excluded[i];
    m.points[i].local_slope = fit.local_slopes[i];
  }
  m.fitted_points = fit.used;
  return fit;
}

void Study::assess(MethodConvergence& m) const {
  // SUNDIALS' own controllers vary the order: no steady slope to cut a pre-asymptotic range at.
  const bool sundials_adaptive = m.adaptive && method_info(m.method).provider != Provider::ordo;
  const OrderFit fit = fit_points(m, !sundials_adaptive);
  if (result_.ill_conditioned) return judge_ill_conditioned(m);
  m.observed_order = fit.order;
  m.constant = fit.constant;
  if (m.adaptive) {
    m.tolerance = judge_tolerance(m.points);
    return judge_adaptive_order(m, fit);
  }
  if (fit.all_at_floor)
    return no_order(m, Verdict::exact,
                    "exact to round-off: every error is at the round-off floor (the method "
                    "integrates this problem exactly)");
  if (fit.used < 2 || !std::isfinite(fit.order)) return judge_no_fit(m);
  if (unsteady_finest_pair(m, fit))
    return no_order(m, Verdict::pre_asymptotic,
                    "only the finest pair is usable and its slope " + num(fit.order) +
                        " cannot be shown to be steady (the coarser points are unstable or "
                        "pre-asymptotic): no order yet; refine the sweep (smaller --dt0 or more "
                        "--levels)");
  judge_order(m, fit, options_.order_tol);
}

// ---------------------------------------------------------------------------------- the run

void Study::describe_result() {
  result_.problem = problem_.name;
  result_.reference = options_.reference.kind;
  result_.reference_description =
      options_.reference.kind == ReferenceKind::richardson
          ? (options_.error == ErrorKind::local
                 ? "none: one step of h against two of h/2 (step-doubling estimate)"
                 : "none: self-convergence, extrapolated from the two finest levels")
          : reference_.description();
  result_.norm = norm_;
  result_.error = options_.error;
  result_.t0 = problem_.t0;
  result_.t_end = problem_.t_end;
  result_.error_floor = machine_floor_;
  result_.reference_accuracy = reference_.accuracy();
  for (const Invariant& inv : problem_.invariants) result_.invariants.push_back(inv.name);
}

/// The points of one method, coarse to fine, with their fitted measure.
MethodConvergence Study::collect(std::size_t mi) {
  MethodConvergence m;
  m.method = infos_[mi]->name;
  m.adaptive = infos_[mi]->adaptive;
  m.expected_order = method_order(*infos_[mi], options_for(*infos_[mi], options_.method_options)) +
                     (options_.error == ErrorKind::local ? 1 : 0);
  if (options_.error == ErrorKind::global)
    m.output_source = !m.adaptive                            ? OutputSource::step_ends
                      : options_.output_at == OutputAt::stop ? OutputSource::stopping
                                                             : OutputSource::interpolation;
  std::vector<std::size_t> runs;
  for (std::size_t i = 0; i < runs_.size(); ++i)
    if (runs_[i].method == mi) runs.push_back(i);
  if (options_.reference.kind == ReferenceKind::richardson) richardson(m, runs);
  if (m.adaptive)  // coarse to fine by the achieved mean step
    std::stable_sort(runs.begin(), runs.end(), [&](std::size_t a, std::size_t b) {
      return outputs_[a].point.h > outputs_[b].point.h;
    });
  for (std::size_t i : runs) {
    ConvergencePoint p = outputs_[i].point;
    p.error = p.errors.get(norm_);
    if (m.adaptive && std::isfinite(p.error) && std::isfinite(p.tolerance))
      p.tolerance_ratio = p.error / (p.tolerance * scale_ + floors_.maxCoeff() * p.tolerance);
    m.points.push_back(std::move(p));
    if (runs_[i].traced) result_.trace = outputs_[i].trace;
  }
  return m;
}

/// Trust in the reference: compare its two runs with the smallest error measured.
void Study::check_reference_trust() {
  if (options_.reference.kind != ReferenceKind::sundials &&
      options_.reference.kind != ReferenceKind::precise &&
      options_.reference.kind != ReferenceKind::file)
    return;
  const Real acc = reference_.accuracy().get(norm_);
  Real e_min = std::numeric_limits<Real>::infinity();
  std::string where;
  for (const auto& m : result_.methods)
    for (const auto& p : m.points)
      if (std::isfinite(p.error) && p.error > machine_floor_ && p.error < e_min) {
        e_min = p.error;
        where = m.method + " at h = " + num(p.h);
      }
  if (!(std::isfinite(acc) && std::isfinite(e_min) && acc * reference_margin > e_min)) return;
  result_.warnings.push_back("the reference's estimated error " + num(acc) +
                             " is not 100x below the smallest error " + num(e_min) + " (" + where +
                             "); points at or below it are not fitted");
  const Real tol_scale = 10 * options_.reference.rtol * scale_;
  if (options_.reference.kind == ReferenceKind::sundials &&
      acc > ill_conditioning_amplification * tol_scale) {
    result_.ill_conditioned = true;
    result_.warnings.push_back(
        "ill-conditioned: the references at rtol " + num(options_.reference.rtol) +
        " and 10x that disagree by " + num(acc) + ", " + num(acc / tol_scale, 2) +
        " times their tolerance; the problem amplifies round-off at this setting, so no "
        "method can be measured against any reference (see docs/problems.md); shorten "
        "--t-end or choose a smaller or better conditioned problem");
  }
}

/// What was compared with, for --save-reference.
ReferenceSolution Study::compared_reference() const {
  if (options_.reference.kind == ReferenceKind::richardson) {
    for (const auto& m : result_.methods)
      if (m.extrapolated.size())
        return ReferenceSolution::from_states(ReferenceKind::richardson,
                                              "richardson extrapolation of " + m.method,
                                              {problem_.t_end}, {m.extrapolated});
    return {};
  }
  std::vector<Real> times = reference_times();
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return reference_.is_exact() ? reference_.materialized(times, problem_.system->size())
                               : reference_;
}

ConvergenceResult Study::run() {
  check_inputs();
  plan_runs();
  make_workers();
  make_reference();
  run_all();
  describe_result();
  for (std::size_t mi = 0; mi < infos_.size(); ++mi) result_.methods.push_back(collect(mi));
  check_reference_trust();
  for (auto& m : result_.methods) assess(m);
  result_.reference_solution = compared_reference();
  return std::move(result_);
}

}  // namespace

ConvergenceResult run_convergence_study(const Problem& problem, const ConvergenceOptions& options,
                                        const ReferenceSolution* file_reference) {
  Study study(problem, options, file_reference);
  return study.run();
}

}  // namespace ordo
