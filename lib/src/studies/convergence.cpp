// SPDX-License-Identifier: BSD-3-Clause
// Convergence-order studies: the sweep of runs (on worker threads), the error measures against
// the reference, Richardson self-convergence, and the fit over the asymptotic range.
#include "ordo/studies/convergence.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <numeric>
#include <sstream>
#include <thread>

#include "ordo/core/errors.hpp"
#include "ordo/integrate/run.hpp"
#include "ordo/integrate/step_doubling_integrator.hpp"
#include "ordo/methods/registry.hpp"

namespace ordo {
namespace {

constexpr Real nan = std::numeric_limits<Real>::quiet_NaN();
constexpr Real eps = std::numeric_limits<Real>::epsilon();
/// Errors up to this many ulps of the solution's size are round-off (global errors).
constexpr Real floor_ulps_global = 1e3;
/// The same for one step (local errors), whose round-off does not accumulate.
constexpr Real floor_ulps_local = 1e2;
/// Points within this factor of the reference's estimated error are not fitted (the estimate is
/// the error of the run at 10x the tolerance, so about 10x the reference's own).
constexpr Real reference_floor_factor = 1;
/// The reference should be this much more accurate than every error measured (else a warning).
constexpr Real reference_margin = 100;
/// Reference disagreement beyond amplification * (10 rtol) * scale marks ill-conditioning.
constexpr Real ill_conditioning_amplification = 1e4;
/// An adaptive SUNDIALS method meets its tolerance when error <= this * (rtol scale + atol).
constexpr Real tolerance_factor = 10;

std::string num(Real x, int digits = 3) {
  if (!std::isfinite(x)) return "n/a";
  std::ostringstream s;
  s.precision(digits);
  s << x;
  return s.str();
}

/// How far a local slope may stray from the steady one and still count as asymptotic.
constexpr Real slope_deviation = 0.2;
/// Errors below this multiple of the floor may show round-off in their local slopes.
constexpr Real near_floor_factor = 10;

Real slope(Real h0, Real e0, Real h1, Real e1) {
  if (!(e0 > 0) || !(e1 > 0) || !std::isfinite(e0) || !std::isfinite(e1) || h0 == h1) return nan;
  return std::log(e0 / e1) / std::log(h0 / h1);
}

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

std::string_view to_string(ErrorKind kind) { return kind == ErrorKind::local ? "local" : "global"; }

bool ConvergenceOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& what) {
    if (why) *why = what;
    return false;
  };
  if (methods.empty()) return fail("--methods: no method given");
  for (std::size_t i = 0; i < methods.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (methods[i] == methods[j]) return fail("--methods: '" + methods[i] + "' given twice");
  for (Real h : steps)
    if (!(std::isfinite(h) && h > 0)) return fail("--dts: every step must be > 0");
  for (Real r : tolerances)
    if (!(std::isfinite(r) && r > 0)) return fail("--rtol0: every tolerance must be > 0");
  if (!(std::isfinite(atol_ratio) && atol_ratio >= 0)) return fail("--atol-ratio: must be >= 0");
  if (!(std::isfinite(order_tol) && order_tol > 0)) return fail("--order-tol: must be > 0");
  if (output_times < 1) return fail("output_times: must be >= 1");
  if (jobs < 1) return fail("--jobs: must be >= 1");
  if (t_end && !std::isfinite(*t_end)) return fail("--t-end: must be finite");
  std::string ref_why;
  if (!reference.is_valid(&ref_why)) return fail(ref_why);
  return true;
}

std::vector<std::string> fixed_step_method_names() {
  std::vector<std::string> names;
  for (const auto& m : methods())
    if (m.provider == Provider::ordo && !m.adaptive) names.push_back(m.name);
  return names;
}

std::string MethodConvergence::brief_report() const {
  std::ostringstream s;
  s << method << ": expected " << expected_order << ", observed " << num(observed_order) << " ("
    << fitted_points << " of " << points.size() << " points), " << verdict;
  return s.str();
}

std::string ConvergenceResult::brief_report() const {
  std::string s;
  for (const auto& m : methods) s += m.brief_report() + "\n";
  for (const auto& w : warnings) s += "warning: " + w + "\n";
  return s;
}

// ------------------------------------------------------------------------------------ the fit

OrderFit fit_order(const std::vector<Real>& h, const std::vector<Real>& error,
                   std::vector<std::string> pre_excluded, Real machine_floor, Real reference_floor,
                   Real scale, bool detect_pre_asymptotic) {
  const std::size_t n = h.size();
  if (error.size() != n) throw std::invalid_argument("fit_order: h and error differ in length");
  OrderFit fit;
  fit.excluded = std::move(pre_excluded);
  fit.excluded.resize(n);
  fit.local_slopes.assign(n, nan);
  for (std::size_t i = 1; i < n; ++i)
    fit.local_slopes[i] = slope(h[i - 1], error[i - 1], h[i], error[i]);

  std::size_t measured = 0, at_floor = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!fit.excluded[i].empty()) continue;
    const Real e = error[i];
    std::string& why = fit.excluded[i];
    if (!std::isfinite(e)) {
      why = "no finite error";
      continue;
    }
    ++measured;
    if (e <= machine_floor) {
      ++at_floor;
      why = e == 0 ? "error is exactly 0: at the round-off floor"
                   : "at the round-off floor (error <= " + num(machine_floor) + ")";
    } else if (e <= reference_floor) {
      why =
          "at the reference's accuracy (error <= its estimated error " + num(reference_floor) + ")";
    } else if (e >= scale) {
      why = "no correct digit: error >= the solution's size " + num(scale) +
            " (unstable or unresolved step)";
    }
  }
  fit.all_at_floor = measured > 0 && at_floor == measured;

  std::vector<std::size_t> cand;
  for (std::size_t i = 0; i < n; ++i)
    if (fit.excluded[i].empty()) cand.push_back(i);
  auto seg = [&](std::size_t a, std::size_t b) { return slope(h[a], error[a], h[b], error[b]); };

  // The fine end: a local slope that falls while the error nears the floor is round-off.
  const Real near_floor = near_floor_factor * std::max(machine_floor, reference_floor);
  while (cand.size() >= 3) {
    const std::size_t a = cand[cand.size() - 3], b = cand[cand.size() - 2], c = cand.back();
    const Real s_prev = seg(a, b), s_last = seg(b, c);
    if (!(std::isfinite(s_prev) && std::isfinite(s_last))) break;
    if (!(s_last < s_prev - slope_deviation && error[c] <= near_floor)) break;
    fit.excluded[c] = "approaching the round-off floor: the local slope falls from " + num(s_prev) +
                      " to " + num(s_last);
    cand.pop_back();
  }

  // The coarse end: walking from the finest pair, stop where the local slope leaves the steady one.
  if (detect_pre_asymptotic && cand.size() >= 3) {
    std::vector<Real> steady;
    const Real s0 = seg(cand[cand.size() - 2], cand.back());
    if (std::isfinite(s0)) steady.push_back(s0);
    for (std::size_t j = cand.size() - 2; j-- > 0;) {
      const Real s = seg(cand[j], cand[j + 1]);
      if (!std::isfinite(s)) continue;
      if (steady.empty()) {
        steady.push_back(s);
        continue;
      }
      const Real ref =
          std::accumulate(steady.begin(), steady.end(), 0.0) / static_cast<Real>(steady.size());
      if (std::abs(s - ref) <= slope_deviation) {
        steady.push_back(s);
        continue;
      }
      for (std::size_t k = 0; k <= j; ++k)
        fit.excluded[cand[k]] =
            "pre-asymptotic: the local slope " + num(s) + " is far from the steady " + num(ref);
      fit.pre_asymptotic = true;
      cand.erase(cand.begin(), cand.begin() + static_cast<std::ptrdiff_t>(j + 1));
      break;
    }
  }

  fit.used = static_cast<int>(cand.size());
  if (cand.size() >= 2) {
    Real mx = 0, my = 0;
    for (std::size_t i : cand) {
      mx += std::log(h[i]);
      my += std::log(error[i]);
    }
    mx /= static_cast<Real>(cand.size());
    my /= static_cast<Real>(cand.size());
    Real sxx = 0, sxy = 0;
    for (std::size_t i : cand) {
      const Real dx = std::log(h[i]) - mx;
      sxx += dx * dx;
      sxy += dx * (std::log(error[i]) - my);
    }
    if (sxx > 0) {
      fit.order = sxy / sxx;
      fit.constant = std::exp(my - fit.order * mx);
    }
  }
  return fit;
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

/// Records errors and energy at output times, and the trace of a traced run.
class StudyObserver final : public Observer {
 public:
  StudyObserver(const Problem& problem, const ReferenceSolution* reference, Integrator& integrator,
                std::vector<TraceRecord>* trace)
      : problem_(problem),
        reference_(reference),
        integrator_(integrator),
        trace_(trace),
        y_ref_(problem.system->size()) {}
  std::vector<std::int64_t> record_steps;  ///< fixed step: record after these step counts
  std::size_t next = 0;
  Real e0 = nan;
  Real max_error = nan;
  Real max_drift = nan;

  bool observe(std::int64_t step, Real t, const Vector& y) override {
    if (trace_ && step > 0) {
      const std::int64_t failed = integrator_.stats().failed_steps;
      trace_->push_back({t_prev_, t - t_prev_, nan, true, failed - failed_prev_});
      failed_prev_ = failed;
    }
    t_prev_ = t;
    if (next < record_steps.size() && step == record_steps[next]) {
      ++next;
      record(t, y);
    }
    return true;
  }
  void record(Real t, const Vector& y) {
    if (reference_ && reference_->state(t, y_ref_)) {
      const Real e = measure_error(problem_, y, y_ref_);
      max_error = std::isnan(max_error) ? e : std::max(max_error, e);
    }
    if (problem_.system->has_energy()) {
      const Real d = std::abs(problem_.system->energy(t, y) - e0);
      max_drift = std::isnan(max_drift) ? d : std::max(max_drift, d);
    }
  }
  void reset_time(Real t) { t_prev_ = t; }

 private:
  const Problem& problem_;
  const ReferenceSolution* reference_;
  Integrator& integrator_;
  std::vector<TraceRecord>* trace_;
  Vector y_ref_;
  Real t_prev_ = 0;
  std::int64_t failed_prev_ = 0;
};

class Study {
 public:
  Study(const Problem& problem, const ConvergenceOptions& options,
        const ReferenceSolution* file_reference)
      : problem_(problem), options_(options), file_reference_(file_reference) {}

  ConvergenceResult run();

 private:
  void check_inputs();
  void plan_runs();
  std::vector<Real> reference_times() const;
  void make_reference();
  RunOutput execute(const Run& run) const;
  RunOutput execute_global(const Run& run) const;
  RunOutput execute_local(const Run& run) const;
  Vector local_start_state(const Run& run) const;
  void run_all();
  void richardson(MethodConvergence& m, const std::vector<std::size_t>& runs);
  void assess(MethodConvergence& m);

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
  Real scale_ = 1, machine_floor_ = 0, reference_floor_ = 0;
  ConvergenceResult result_;
};

void Study::check_inputs() {
  std::string why;
  if (!options_.is_valid(&why)) throw InputError(why);
  if (options_.t_end) {
    if (!(*options_.t_end > problem_.t0))
      throw InputError("--t-end: must be > t0 = " + num(problem_.t0, 6) + " (got " +
                       num(*options_.t_end, 6) + ")");
    problem_.t_end = *options_.t_end;
  }
  norm_ = options_.norm.value_or(default_norm(problem_));
  if (norm_ == ErrorNorm::position && problem_.measure != ErrorMeasure::particle_position)
    throw InputError("--norm position: only for particle scenes; " + problem_.name + " is not one");
  const ReferenceKind kind = options_.reference.kind;
  if (kind == ReferenceKind::analytic && !problem_.exact)
    throw InputError("--reference analytic: problem '" + problem_.name +
                     "' has no exact solution (use sundials or richardson)");
  if (kind == ReferenceKind::file && !file_reference_)
    throw InputError("--reference: no reference file given");
  if (kind == ReferenceKind::richardson && norm_ == ErrorNorm::max_times)
    throw InputError(
        "--norm max-times: not with --reference richardson (it extrapolates t_end only)");

  bool any_fixed = false, any_adaptive = false;
  for (const MethodInfo* info :
       study_methods(options_.methods, *problem_.system, options_.method_options)) {
    const std::string& name = info->name;
    (info->adaptive ? any_adaptive : any_fixed) = true;
    if (info->adaptive && options_.error == ErrorKind::local)
      throw InputError("--error local: " + name +
                       " is adaptive; local errors are measured for fixed-step methods");
    if (info->adaptive && kind == ReferenceKind::richardson)
      throw InputError("--reference richardson: " + name +
                       " is adaptive; self-convergence needs fixed-step methods");
    infos_.push_back(info);
  }
  steps_ = options_.steps;
  std::sort(steps_.begin(), steps_.end(), std::greater<>());
  tolerances_ = options_.tolerances;
  std::sort(tolerances_.begin(), tolerances_.end(), std::greater<>());
  if (any_fixed && steps_.size() < 2)
    throw InputError("--levels: a fixed-step sweep needs at least 2 steps");
  if (any_adaptive && tolerances_.size() < 2)
    throw InputError("--levels: a tolerance sweep needs at least 2 tolerances");
  if (kind == ReferenceKind::richardson && steps_.size() < 3)
    throw InputError("--reference richardson: needs at least 3 levels (h, h/r, h/r^2)");
  const Real span = problem_.t_end - problem_.t0;
  for (Real h : steps_)
    if (h > span)
      throw InputError("--dt0: the step " + num(h) + " exceeds the time span " + num(span));
  local_start_ = options_.local_start.value_or(problem_.t0 + span / 3);
  if (options_.error == ErrorKind::local &&
      !(local_start_ >= problem_.t0 && local_start_ + steps_.front() <= problem_.t_end))
    throw InputError("local_start: the local steps must lie within [t0, t_end]");
  if (!options_.trace_method.empty()) {
    bool found = false;
    for (const auto& name : options_.methods) found = found || name == options_.trace_method;
    if (!found)
      throw InputError("--trace-method: '" + options_.trace_method + "' is not in --methods");
  }
}

void Study::plan_runs() {
  for (std::size_t m = 0; m < infos_.size(); ++m) {
    const MethodInfo& info = *infos_[m];
    const std::size_t levels = info.adaptive ? tolerances_.size() : steps_.size();
    const bool traced_method = options_.trace_method == info.name;
    const std::size_t traced_level =
        options_.trace_level < 0 ? levels - 1 : static_cast<std::size_t>(options_.trace_level);
    if (traced_method && traced_level >= levels)
      throw InputError("--trace-level: must be < " + std::to_string(levels) + " for " + info.name);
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
  const Real t0 = problem_.t0, span = problem_.t_end - problem_.t0;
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
    for (int j = 1; j <= options_.output_times; ++j)
      times.push_back(j == options_.output_times ? problem_.t_end
                                                 : t0 + span * j / options_.output_times);
  times.push_back(problem_.t_end);
  return times;
}

void Study::make_reference() {
  switch (options_.reference.kind) {
    case ReferenceKind::analytic:
      reference_ = ReferenceSolution::analytic(problem_);
      break;
    case ReferenceKind::sundials:
      reference_ =
          sundials_reference(problem_, options_.reference, reference_times(), options_.jobs > 1);
      break;
    case ReferenceKind::file: {
      reference_ = *file_reference_;
      if (!reference_.has(problem_.t_end))
        throw InputError("--reference: the file has no state at t_end = " +
                         num(problem_.t_end, 17));
      Vector y(problem_.system->size());
      if (!reference_.states().empty() && reference_.states().front().size() != y.size())
        throw InputError("--reference: the file's states have " +
                         std::to_string(reference_.states().front().size()) +
                         " components; the problem has " + std::to_string(y.size()));
      if (options_.error == ErrorKind::local)
        for (Real t : reference_times())
          if (!reference_.has(t))
            throw InputError("--reference: the file has no state at t = " + num(t, 17) +
                             ", which the local errors need (use sundials)");
      break;
    }
    case ReferenceKind::richardson:
      break;
  }
  // The solution's size, for the floors.
  Vector y_end = problem_.y0;
  if (options_.reference.kind != ReferenceKind::richardson) reference_.state(problem_.t_end, y_end);
  // positions only for the particle-position measure (y = [x; v])
  const Index n_size = norm_ == ErrorNorm::position ? y_end.size() / 2 : y_end.size();
  Real size = std::max(problem_.y0.head(n_size).cwiseAbs().maxCoeff(),
                       y_end.head(n_size).cwiseAbs().maxCoeff());
  if (norm_ == ErrorNorm::wrms) size = 1;  // its weights make it relative
  scale_ = size > 0 && std::isfinite(size) ? size : 1;
  machine_floor_ =
      (options_.error == ErrorKind::local ? floor_ulps_local : floor_ulps_global) * eps * scale_;
  const Real acc = reference_.accuracy().get(norm_);
  reference_floor_ =
      options_.error == ErrorKind::global && std::isfinite(acc) ? reference_floor_factor * acc : 0;
}

Vector Study::local_start_state(const Run& run) const {
  Vector y(problem_.system->size());
  if (options_.reference.kind != ReferenceKind::richardson) {
    reference_.state(local_start_, y);
    return y;
  }
  // No reference: the method's own solution with the finest step (any smooth state will do for
  // a one-step error).
  if (local_start_ == problem_.t0) return problem_.y0;
  IntegratorOptions o = options_for(*infos_[run.method], options_.method_options);
  o.h = steps_.back();
  const auto integrator = make_integrator(infos_[run.method]->name, o);
  integrator->init(*problem_.system, problem_.t0, problem_.y0);
  integrator->advance_to(local_start_);
  return integrator->state();
}

RunOutput Study::execute_local(const Run& run) const {
  RunOutput out;
  ConvergencePoint& p = out.point;
  const std::string& name = infos_[run.method]->name;
  const Vector y_s = local_start_state(run);
  const Real t1 = local_start_ + run.h;
  IntegratorOptions o = options_for(*infos_[run.method], options_.method_options);
  o.h = run.h;
  const auto integrator = make_integrator(name, o);
  integrator->init(*problem_.system, local_start_, y_s);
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
    p.excluded = "diverged: the step gave a non-finite state";
    return out;
  }
  Vector y_ref(problem_.system->size());
  if (options_.reference.kind == ReferenceKind::richardson) {
    o.h = run.h / 2;  // two half steps from the same state: the step-doubling estimate
    const auto half = make_integrator(name, o);
    half->init(*problem_.system, local_start_, y_s);
    half->advance_to(t1);
    y_ref = half->state();
  } else {
    reference_.state(t1, y_ref);
  }
  p.errors = final_errors(problem_, out.y_end, y_ref);
  if (problem_.system->has_energy())
    p.energy_drift = problem_.system->energy(t1, out.y_end) - problem_.system->energy(t1, y_ref);
  return out;
}

RunOutput Study::execute_global(const Run& run) const {
  RunOutput out;
  ConvergencePoint& p = out.point;
  const MethodInfo& info = *infos_[run.method];
  IntegratorOptions o = options_for(info, options_.method_options);
  if (run.adaptive) {
    o.rtol = run.rtol;
    o.atol = options_.atol_ratio * run.rtol;
    p.tolerance = run.rtol;
  } else {
    o.h = run.h;
    p.requested_h = run.requested_h;
  }
  const auto integrator = make_integrator(info.name, o);
  const bool has_ref = options_.reference.kind != ReferenceKind::richardson;
  std::vector<TraceRecord>* trace = run.traced ? &out.trace : nullptr;
  // Step doubling reports every attempt itself; other methods are traced step by step.
  auto* doubling = trace ? dynamic_cast<StepDoublingIntegrator*>(integrator.get()) : nullptr;
  if (doubling)
    doubling->set_attempt_callback([trace](Real t, Real h, Real err, bool accepted) {
      trace->push_back({t, h, err, accepted, 0});
    });
  StudyObserver obs(problem_, has_ref ? &reference_ : nullptr, *integrator,
                    doubling ? nullptr : trace);
  obs.e0 = problem_.system->has_energy() ? problem_.system->energy(problem_.t0, problem_.y0) : nan;
  integrator->init(*problem_.system, problem_.t0, problem_.y0);
  obs.reset_time(problem_.t0);
  RunResult rr;
  try {
    if (run.adaptive) {
      const Real span = problem_.t_end - problem_.t0;
      for (int j = 1; j <= options_.output_times && !rr.diverged; ++j) {
        const Real t_j = j == options_.output_times
                             ? problem_.t_end
                             : problem_.t0 + span * j / options_.output_times;
        rr = run_to(*integrator, t_j, &obs);
        if (!rr.diverged) obs.record(integrator->time(), integrator->state());
      }
    } else {
      obs.record_steps = output_steps(run.n, options_.output_times);
      obs.record_steps.pop_back();  // the final state is recorded below
      rr = run_to(*integrator, problem_.t_end, &obs);
      if (!rr.diverged) obs.record(integrator->time(), integrator->state());
    }
  } catch (const SolverError& e) {
    p.excluded = std::string("the solver failed: ") + e.what();
    p.diverged = true;
  }
  const IntegrationStats s = integrator->stats();
  p.steps = s.steps;
  p.failed_steps = s.failed_steps;
  p.rhs_evals = s.rhs_evals;
  p.wall_s = s.wall_s;
  p.h = run.adaptive
            ? (problem_.t_end - problem_.t0) / static_cast<Real>(std::max<std::int64_t>(s.steps, 1))
            : run.h;
  if (rr.diverged) {
    p.diverged = true;
    p.excluded = "unstable: " + rr.message;
  }
  if (p.diverged) return out;
  out.y_end = integrator->state();
  if (has_ref) {
    Vector y_ref(problem_.system->size());
    reference_.state(problem_.t_end, y_ref);
    p.errors = final_errors(problem_, out.y_end, y_ref);
    p.errors.max_times = obs.max_error;
  }
  if (problem_.system->has_energy()) {
    p.energy_drift = problem_.system->energy(problem_.t_end, out.y_end) - obs.e0;
    p.energy_drift_max = obs.max_drift;
  }
  return out;
}

RunOutput Study::execute(const Run& run) const {
  return options_.error == ErrorKind::local ? execute_local(run) : execute_global(run);
}

void Study::run_all() {
  outputs_.resize(runs_.size());
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex mutex;
  std::exception_ptr failure;
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= runs_.size()) return;
      {
        const std::lock_guard<std::mutex> lock(mutex);
        if (failure) return;
      }
      try {
        outputs_[i] = execute(runs_[i]);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        return;
      }
      const std::lock_guard<std::mutex> lock(mutex);
      ++done;
      if (options_.progress) options_.progress(done, runs_.size());
    }
  };
  const std::size_t threads =
      std::min<std::size_t>(static_cast<std::size_t>(options_.jobs), runs_.size());
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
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
    outputs_[i].point.errors = final_errors(problem_, outputs_[i].y_end, m.extrapolated);
}

void Study::assess(MethodConvergence& m) {
  std::vector<Real> h, e;
  std::vector<std::string> pre;
  for (const auto& p : m.points) {
    h.push_back(p.h);
    e.push_back(p.error);
    pre.push_back(p.excluded);
  }
  const MethodInfo& info = method_info(m.method);
  // SUNDIALS' own controllers vary the order: their mean-step slope is reported, not judged.
  const bool sundials_adaptive = m.adaptive && info.provider != Provider::ordo;
  const OrderFit fit =
      fit_order(h, e, pre, machine_floor_, reference_floor_, scale_, !sundials_adaptive);
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    m.points[i].excluded = fit.excluded[i];
    m.points[i].local_slope = fit.local_slopes[i];
  }
  m.fitted_points = fit.used;
  if (result_.ill_conditioned) {
    for (auto& p : m.points)
      if (p.excluded.empty()) p.excluded = "ill-conditioned problem: the reference is not trusted";
    m.fitted_points = 0;
    m.verdict = "ill-conditioned";
    m.note =
        "the problem amplifies perturbations at this setting (the two references disagree); "
        "no order is fitted";
    return;
  }
  m.observed_order = fit.order;
  m.constant = fit.constant;

  if (m.adaptive) {
    // tolerance proportionality: slope of log error over log rtol on the fitted points
    std::vector<Real> lt, le;
    Real worst = 0;
    bool any = false;
    for (const auto& p : m.points) {
      if (p.diverged || !std::isfinite(p.error)) continue;
      if (p.excluded.empty()) {
        lt.push_back(std::log(p.tolerance));
        le.push_back(std::log(p.error));
      }
      if (std::isfinite(p.tolerance_ratio)) {
        worst = std::max(worst, p.tolerance_ratio);
        any = true;
      }
    }
    if (lt.size() >= 2) {
      const Real mx = std::accumulate(lt.begin(), lt.end(), 0.0) / static_cast<Real>(lt.size());
      const Real my = std::accumulate(le.begin(), le.end(), 0.0) / static_cast<Real>(le.size());
      Real sxx = 0, sxy = 0;
      for (std::size_t i = 0; i < lt.size(); ++i) {
        sxx += (lt[i] - mx) * (lt[i] - mx);
        sxy += (lt[i] - mx) * (le[i] - my);
      }
      if (sxx > 0) m.tolerance_slope = sxy / sxx;
    }
    if (sundials_adaptive) {
      // variable order / SUNDIALS' own control: judged by meeting the tolerance
      if (!any) {
        m.verdict = "no-fit";
        m.note = "no run gave a finite error";
      } else if (worst <= tolerance_factor) {
        m.verdict = "pass";
        m.note = "meets its tolerance: error <= " + num(worst) +
                 " (rtol scale + atol) at every tolerance";
      } else {
        m.verdict = "fail";
        m.note = "misses its tolerance: error up to " + num(worst) + " (rtol scale + atol)";
      }
      m.note += "; slope of log error over log rtol " + num(m.tolerance_slope) +
                ", over log mean step " + num(m.observed_order) +
                " (variable order: informative, not judged)";
      return;
    }
  }
  if (fit.all_at_floor) {
    m.verdict = "exact";
    m.observed_order = nan;
    m.constant = nan;
    m.note =
        "exact to round-off: every error is at the round-off floor (the method integrates "
        "this problem exactly)";
    return;
  }
  if (fit.used < 2 || !std::isfinite(fit.order)) {
    m.verdict = "no-fit";
    m.observed_order = nan;
    m.constant = nan;
    std::size_t unstable = 0, pre_asym = 0, floor = 0;
    for (const auto& p : m.points) {
      unstable += p.diverged || starts_with(p.excluded, "no correct digit");
      pre_asym += starts_with(p.excluded, "pre-asymptotic");
      floor += starts_with(p.excluded, "at the round-off") ||
               starts_with(p.excluded, "at the reference") ||
               starts_with(p.excluded, "approaching");
    }
    std::ostringstream s;
    s << "fewer than two points in the asymptotic range (" << unstable << " unstable or "
      << "unresolved, " << pre_asym << " pre-asymptotic, " << floor
      << " at the error floor): refine the sweep";
    m.note = s.str();
    return;
  }
  // Two points give one slope, which cannot show that it is steady: if the coarser points were
  // unstable or pre-asymptotic, the finest pair may be too.
  bool coarse_cut = fit.pre_asymptotic;
  for (const auto& p : m.points) {
    if (p.excluded.empty()) break;
    coarse_cut = true;
  }
  if (fit.used == 2 && coarse_cut) {
    m.verdict = "pre-asymptotic";
    m.note = "only the finest pair is usable and its slope " + num(fit.order) +
             " cannot be shown to be steady (the coarser points are unstable or "
             "pre-asymptotic): no order yet; refine the sweep (smaller --dt0 or more --levels)";
    m.observed_order = nan;
    m.constant = nan;
    return;
  }
  const Real diff = std::abs(fit.order - m.expected_order);
  m.verdict = diff <= options_.order_tol ? "pass" : "fail";
  std::ostringstream s;
  s << "observed " << num(fit.order) << " over " << fit.used << " points, expected "
    << m.expected_order << " (|difference| " << num(diff, 2)
    << (m.verdict == "pass" ? " <= " : " > ") << num(options_.order_tol, 2) << ")";
  if (fit.used == 2) s << "; from 2 points only";
  if (std::isfinite(m.self_convergence_order))
    s << "; self-convergence order from the finest three " << num(m.self_convergence_order);
  if (m.adaptive && std::isfinite(m.tolerance_slope))
    s << "; slope over log rtol " << num(m.tolerance_slope);
  if (!m.note.empty()) s << "; " << m.note;
  m.note = s.str();
}

ConvergenceResult Study::run() {
  check_inputs();
  plan_runs();
  make_reference();
  run_all();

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

  for (std::size_t mi = 0; mi < infos_.size(); ++mi) {
    MethodConvergence m;
    m.method = infos_[mi]->name;
    m.adaptive = infos_[mi]->adaptive;
    m.expected_order = infos_[mi]->order + (options_.error == ErrorKind::local ? 1 : 0);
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
        p.tolerance_ratio = p.error / (p.tolerance * scale_ + options_.atol_ratio * p.tolerance);
      m.points.push_back(std::move(p));
      if (runs_[i].traced) result_.trace = outputs_[i].trace;
    }
    result_.methods.push_back(std::move(m));
  }

  // Trust in the reference: compare its two runs with the smallest error measured.
  if (options_.reference.kind == ReferenceKind::sundials ||
      options_.reference.kind == ReferenceKind::file) {
    const Real acc = reference_.accuracy().get(norm_);
    Real e_min = std::numeric_limits<Real>::infinity();
    std::string where;
    for (const auto& m : result_.methods)
      for (const auto& p : m.points)
        if (std::isfinite(p.error) && p.error > machine_floor_ && p.error < e_min) {
          e_min = p.error;
          where = m.method + " at h = " + num(p.h);
        }
    if (std::isfinite(acc) && std::isfinite(e_min) && acc * reference_margin > e_min) {
      result_.warnings.push_back("the reference's estimated error " + num(acc) +
                                 " is not 100x below the smallest error " + num(e_min) + " (" +
                                 where + "); points at or below it are not fitted");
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
  }
  for (auto& m : result_.methods) assess(m);

  // What was compared with, for --save-reference.
  if (options_.reference.kind == ReferenceKind::richardson) {
    for (const auto& m : result_.methods)
      if (m.extrapolated.size()) {
        result_.reference_solution = ReferenceSolution::from_states(
            ReferenceKind::richardson, "richardson extrapolation of " + m.method, {problem_.t_end},
            {m.extrapolated});
        break;
      }
  } else {
    std::vector<Real> times = reference_times();
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    result_.reference_solution = reference_.is_exact()
                                     ? reference_.materialized(times, problem_.system->size())
                                     : reference_;
  }
  return std::move(result_);
}

}  // namespace

ConvergenceResult run_convergence_study(const Problem& problem, const ConvergenceOptions& options,
                                        const ReferenceSolution* file_reference) {
  Study study(problem, options, file_reference);
  return study.run();
}

}  // namespace ordo
