// SPDX-License-Identifier: BSD-3-Clause
// The work-precision study: the plan of settings, the reference (once, untimed), one measurement
// per (method, setting) -- in a forked child by default (isolated_run.hpp), so that its peak
// memory is its own --, the omission rules, the Pareto front and the cheapest points. The checks
// and the reference are the convergence study's (study_setup.hpp). See docs/bench.md.
#include "ordo/studies/work_precision.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"
#include "ordo/integrate/run.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/studies/spectrum.hpp"
#include "ordo/studies/stability.hpp"
#include "studies/drift_tracker.hpp"
#include "studies/isolated_run.hpp"
#include "studies/study_setup.hpp"
#include "studies/work_precision_steps.hpp"
#include "studies/worker_pool.hpp"

namespace ordo {
namespace {

constexpr Real nan = ErrorMeasures::none;
constexpr Real divergence_factor = 1e8;  // as RunOptions::divergence_factor
/// Significant digits of the numbers in messages; settings and parameters take 6.
constexpr int digits = 3;

/// What one setting's measurement gives.
struct Measurement {
  bool ok = true;
  bool over_budget = false;                 ///< failed by exhausting the step budget
  Omission kind = Omission::solver_failed;  ///< when !ok
  std::string reason;
  std::vector<double> times;
  IntegrationStats stats;
  ErrorMeasures errors;
  Real energy_drift_max = nan;
  std::vector<double> invariant_drift_max;
  long peak_rss_kb = -1;
  double runs_s = 0;   ///< every run to t_end, warm-ups and timed runs (StudyTime)
  double drift_s = 0;  ///< the untimed drift run
};

using Setting = detail::WorkPrecisionSetting;

struct Context {
  const Problem& problem;
  const Vector* y_ref;   ///< reference at t_end
  const Vector* floors;  ///< of the wrms and scd measures (error_floors())
  int warmup, repeat;
  double budget_s;
  const std::function<double()>& clock;
  int output_times;  ///< of the drift run; 0: none (no energy, no invariants)
};

/// std::chrono::steady_clock in seconds: the clock of the time split (StudyTime), never the
/// injected clock of the timed region, whose calls a test counts.
double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// The study's clock of the timed region: options.clock, or now_s().
std::function<double()> study_clock(const WorkPrecisionOptions& options) {
  if (options.clock) return options.clock;
  return now_s;
}

/// Records the energy and invariant drifts at the output times of a run.
class DriftObserver final : public Observer {
 public:
  explicit DriftObserver(const Problem& problem) : drifts_(problem) {}
  bool observe(std::int64_t, Real t, const Vector& y) override {
    drifts_.update(t, y);
    return true;
  }
  const detail::DriftTracker& drifts() const { return drifts_; }

 private:
  detail::DriftTracker drifts_;
};

/// The untimed drift run of a setting: the largest energy and invariant drifts over the output
/// times, from the dense output (RunOptions::output_times: the steps of the timed runs).
void measure_drifts(const Context& c, const Setting& s, Measurement& m) {
  const Problem& p = c.problem;
  RunOptions run;
  for (int j = 1; j <= c.output_times; ++j)
    run.output_times.push_back(j == c.output_times ? p.t_end
                                                   : p.t0 + (p.t_end - p.t0) * j / c.output_times);
  const std::unique_ptr<Integrator> integrator = make_integrator(s.method, s.options);
  integrator->init(*p.system, p.t0, p.y0);
  DriftObserver observer(p);
  run_to(*integrator, p.t_end, &observer, run);
  m.energy_drift_max = observer.drifts().energy_max();
  m.invariant_drift_max = observer.drifts().invariant_max();
}

/// One run of a setting to t_end, the timed region (make_integrator, init, advance_to): the
/// caller reads the clock around it and destroys the integrator after. On a SolverError,
/// *over_budget (when given) says whether the run exhausted the step budget.
std::unique_ptr<Integrator> run_once(const Context& c, const Setting& s, bool* over_budget) {
  const Problem& p = c.problem;
  std::unique_ptr<Integrator> integrator = make_integrator(s.method, s.options);
  integrator->init(*p.system, p.t0, p.y0);
  try {
    integrator->advance_to(p.t_end);
  } catch (const SolverError&) {
    const IntegrationStats st = integrator->stats();
    if (over_budget) *over_budget = st.steps + st.failed_steps >= s.options.max_steps;
    throw;
  }
  return integrator;
}

/// warmup + repeat runs; the first one is checked and measured after its timed region.
Measurement measure(const Context& c, const Setting& s) {
  Measurement m;
  const Problem& p = c.problem;
  const Real bound = divergence_factor * std::max<Real>(1, p.y0.cwiseAbs().maxCoeff());
  try {
    int warmups_left = c.warmup;
    for (int r = 0; static_cast<int>(m.times.size()) < c.repeat; ++r) {
      const double start = c.clock();
      const std::unique_ptr<Integrator> integrator = run_once(c, s, &m.over_budget);
      const double stop = c.clock();
      m.runs_s += stop - start;
      if (r == 0) {
        const Vector& y = integrator->state();  // outside the timed region from here
        m.stats = integrator->stats();
        if (!y.allFinite() || y.cwiseAbs().maxCoeff() > bound) {
          m.ok = false;
          m.kind = Omission::diverged;
          m.reason = y.allFinite() ? "diverged: |y| exceeds 1e8 max(1, |y0|) at t_end"
                                   : "diverged: non-finite state at t_end";
          return m;
        }
        m.errors = final_errors(p, y, *c.y_ref, *c.floors);
        if (stop - start >= c.budget_s) {  // a long run: its first-run effects are noise
          m.times.push_back(stop - start);
          break;
        }
      }
      if (warmups_left > 0)
        --warmups_left;
      else
        m.times.push_back(stop - start);
    }
    if (c.output_times > 0) {  // after the timed runs, untimed
      const double start = now_s();
      measure_drifts(c, s, m);
      m.drift_s = now_s() - start;
    }
  } catch (const std::exception& e) {
    m.ok = false;
    m.kind = m.over_budget ? Omission::budget_exhausted : Omission::solver_failed;
    m.reason = std::string("the solver failed: ") + e.what();
  }
  return m;
}

/// A Measurement as the fields of an isolated run's message (every field the parent reads).
void write(detail::MessageWriter& out, const Measurement& m) {
  out.put(static_cast<std::int64_t>(m.ok));
  out.put(static_cast<std::int64_t>(m.over_budget));
  out.put(static_cast<std::int64_t>(m.kind));
  out.put(m.reason);
  out.put(m.times);
  const IntegrationStats& st = m.stats;
  for (std::int64_t c :
       {st.steps, st.failed_steps, st.rhs_evals, st.jac_evals, st.lin_setups, st.lin_solves})
    out.put(c);
  for (double e : {m.errors.max, m.errors.wrms, m.errors.scd, m.errors.max_times, m.errors.position,
                   m.energy_drift_max, m.runs_s, m.drift_s})
    out.put(e);
  out.put(m.invariant_drift_max);
}

/// The Measurement write() sent, read back in its order.
Measurement read_measurement(detail::MessageReader& in) {
  Measurement m;
  m.ok = in.get_int() != 0;
  m.over_budget = in.get_int() != 0;
  m.kind = static_cast<Omission>(in.get_int());
  m.reason = in.get_string();
  m.times = in.get_doubles();
  IntegrationStats& st = m.stats;
  for (std::int64_t* c :
       {&st.steps, &st.failed_steps, &st.rhs_evals, &st.jac_evals, &st.lin_setups, &st.lin_solves})
    *c = in.get_int();
  for (Real* e : {&m.errors.max, &m.errors.wrms, &m.errors.scd, &m.errors.max_times,
                  &m.errors.position, &m.energy_drift_max, &m.runs_s, &m.drift_s})
    *e = in.get_double();
  m.invariant_drift_max = in.get_doubles();
  return m;
}

/// The measurement in a forked child: its peak memory is the setting's own on top of the
/// resident baseline inherited at the fork (ru_maxrss when VmHWM cannot be reset: *hwm_reset
/// false). A child that dies gives a failed measurement with the reason.
Measurement measure_isolated(const Context& c, const Setting& s, bool* hwm_reset) {
  detail::IsolatedRun run =
      detail::run_isolated([&](detail::MessageWriter& out) { write(out, measure(c, s)); });
  if (!run.reported) {
    Measurement m;
    m.ok = false;
    m.kind = Omission::isolated_run_failed;
    m.reason = run.failure;
    return m;
  }
  Measurement m = read_measurement(run.result);
  m.peak_rss_kb = static_cast<long>(run.peak_rss_kb);
  *hwm_reset = run.peak_reset;
  return m;
}

/// Every setting of a method, as text: the study's own (kind, order, atol ratio) and every
/// setting the initialised integrator reports (Integrator::settings(): table, controller,
/// Newton and linear-solver options, all set explicitly by the adapters).
std::vector<std::pair<std::string, std::string>> describe(const MethodInfo& info,
                                                          const Integrator& integrator,
                                                          const WorkPrecisionOptions& wp) {
  std::vector<std::pair<std::string, std::string>> s;
  s.emplace_back("provider", std::string(to_string(info.provider)));
  s.emplace_back("kind", std::string(to_string(info.kind)));
  s.emplace_back("order", std::to_string(method_order(info, options_for(info, wp.method_options))));
  if (!info.adaptive) {
    s.emplace_back("step", "fixed: h = span / round(span / h_requested)");
  } else {
    IntegratorOptions ratios;  // atol_text() of the ratios
    ratios.atol = wp.atol_ratio;
    ratios.atol_components = wp.atol_ratios;
    s.emplace_back("atol", std::string(wp.atol_ratios.size() > 0 ? "atol_ratios_i" : "atol_ratio") +
                               " * rtol, atol_ratio" + (wp.atol_ratios.size() > 0 ? "s" : "") +
                               " = " + ratios.atol_text());
  }
  for (auto& [key, value] : integrator.settings()) {
    // the swept quantities are given per point
    if (key == "rtol" || key == "atol" || key == "h" || key == "method") continue;
    s.emplace_back(key, value);
  }
  // The methods with their own estimate report their controller (pi) in their settings.
  if (info.adaptive && info.provider == Provider::ordo && !info.own_error_estimate)
    s.emplace_back("controller", "ordo's step doubling: " + info.description);
  return s;
}

// ------------------------------------------------------------------------------ 1. the plan

/// The settings of one method, loosest first: its tolerances (adaptive) or steps (fixed step,
/// each rounded to a whole number of steps over the span).
std::vector<Setting> method_settings(const MethodInfo& info, const Problem& problem,
                                     const WorkPrecisionOptions& options, const Vector& floors) {
  IntegratorOptions base = options_for(info, options.method_options);
  base.max_steps = options.max_steps;
  std::vector<Setting> settings;
  if (info.adaptive) {
    std::vector<Real> tols = options.tolerances.empty() ? default_tolerances() : options.tolerances;
    std::sort(tols.begin(), tols.end(), std::greater<>());
    for (Real rtol : tols) {
      Setting s{info.name, base};
      s.options.rtol = rtol;
      s.options.atol = options.atol_ratio * rtol;
      if (options.atol_ratios.size() > 0) s.options.atol_components = rtol * floors;
      settings.push_back(s);
    }
    return settings;
  }
  const Real span = problem.t_end - problem.t0;
  std::vector<Real> steps =
      options.steps.empty() ? default_steps(problem, info.name) : options.steps;
  std::sort(steps.begin(), steps.end(), std::greater<>());
  for (Real h : steps) {
    if (h > span)
      throw OptionError("steps", "the step " + format_number(h, digits) +
                                     " exceeds the time span " + format_number(span, digits));
    Setting s{info.name, base};
    s.fixed_steps = std::max<std::int64_t>(1, std::llround(span / h));
    s.options.h = span / static_cast<Real>(s.fixed_steps);
    settings.push_back(s);
  }
  return settings;
}

/// The method's entry of the result with its settings as used, read from an integrator made with
/// its first setting (which also checks the linear solver before any run).
MethodWorkPrecision method_entry(const MethodInfo& info, const Setting& first,
                                 const Problem& problem, const WorkPrecisionOptions& options) {
  MethodWorkPrecision m;
  m.method = info.name;
  m.adaptive = info.adaptive;
  try {
    const auto probe = make_integrator(info.name, first.options);
    probe->init(*problem.system, problem.t0, problem.y0);
    m.settings = describe(info, *probe, options);
  } catch (const OptionError&) {
    throw;  // names its field already
  } catch (const InputError& e) {
    throw OptionError("methods", e.what());
  }
  return m;
}

/// The result's description of the study, before any run.
WorkPrecisionResult empty_result(const detail::StudySetup& setup,
                                 const WorkPrecisionOptions& options) {
  WorkPrecisionResult result;
  result.problem = setup.problem.name;
  result.t0 = setup.problem.t0;
  result.t_end = setup.problem.t_end;
  result.norm = setup.norm;
  result.repeat = options.repeat;
  result.warmup = options.warmup;
  result.ties = options.ties;
  result.isolated = options.isolate;
  result.accuracy = options.accuracy;
  for (const Invariant& inv : setup.problem.invariants) result.invariants.push_back(inv.name);
  const bool drifts = setup.problem.system->has_energy() || !setup.problem.invariants.empty();
  result.output_times = drifts ? options.output_times : 0;
  return result;
}

/// @brief Throws OptionError on "accuracy" when the axis needs a drift the problem lacks.
void check_accuracy(const AccuracyAxis& axis, const Problem& problem) {
  if (axis.kind == AccuracyAxis::Kind::energy && !problem.system->has_energy())
    throw OptionError("accuracy", "energy: " + problem.name + " has no energy");
  if (axis.kind != AccuracyAxis::Kind::invariant || find_invariant(problem, axis.invariant) >= 0)
    return;
  std::string names;
  for (const Invariant& inv : problem.invariants) names += (names.empty() ? "" : ", ") + inv.name;
  throw OptionError("accuracy", "invariant:" + axis.invariant + ": " + problem.name +
                                    " has no invariant '" + axis.invariant + "' (" +
                                    (names.empty() ? "it declares none" : "it has " + names) + ")");
}

/// The value on the accuracy axis of a measured point.
Real accuracy_of(const WorkPrecisionPoint& p, const AccuracyAxis& axis,
                 const std::vector<std::string>& invariants) {
  switch (axis.kind) {
    case AccuracyAxis::Kind::error:
      return p.error;
    case AccuracyAxis::Kind::energy:
      return p.energy_drift_max;
    case AccuracyAxis::Kind::invariant:
      for (std::size_t i = 0; i < invariants.size() && i < p.invariant_drift_max.size(); ++i)
        if (invariants[i] == axis.invariant) return p.invariant_drift_max[i];
  }
  return nan;
}

// ------------------------------------------------------------------------- 2. the reference

/// The reference at t_end, once, outside every timed region; sets the result's reference and
/// the solution's scale.
Vector reference_at_end(const Problem& problem, const WorkPrecisionOptions& options,
                        const Vector& floors, const ReferenceSolution* file_reference,
                        WorkPrecisionResult& result, bool parallel) {
  ReferenceOptions reference_options = options.reference;
  reference_options.error_floors = floors;
  bool cached = false;
  const ReferenceSolution reference = detail::make_reference(
      problem, reference_options, file_reference, {problem.t_end}, parallel, &cached);
  result.time.references_cached = cached ? 1 : 0;
  result.reference = options.reference.kind;
  result.reference_description = reference.description();
  result.reference_accuracy = reference.accuracy();
  Vector y_ref(problem.system->size());
  reference.state(problem.t_end, y_ref);
  result.scale = detail::solution_scale(problem, result.norm, y_ref);
  return y_ref;
}

// ---------------------------------------------------------------------- 3. the measurements

/// A kind with its sentence; an empty sentence means no omission.
struct OmissionReason {
  Omission kind = Omission::solver_failed;
  std::string text;
};

/// Why a setting is not run (empty text runs it): its step budget is known to be too small
/// before any run. A fixed-step setting knows its steps; an adaptive one after a looser
/// tolerance ran out of steps would need more still.
OmissionReason skip_reason(const Setting& s, bool budget_exhausted) {
  const std::string budget = std::to_string(s.options.max_steps);
  if (s.fixed_steps > s.options.max_steps)
    return {Omission::not_run_over_budget, "not run: needs " + std::to_string(s.fixed_steps) +
                                               " steps, over the step budget of " + budget};
  if (budget_exhausted)
    return {Omission::not_run_budget_exhausted,
            "not run: a looser tolerance exhausted the step budget of " + budget +
                " (a tighter one needs more steps)"};
  return {};
}

/// The point of a setting, its measurement not yet in.
WorkPrecisionPoint setting_point(const Setting& s, bool adaptive) {
  WorkPrecisionPoint p;
  if (adaptive) {
    p.rtol = s.options.rtol;
    p.atol = s.options.per_component_atol() ? s.options.atol_components.maxCoeff() : s.options.atol;
  } else {
    p.h = s.options.h;
  }
  return p;
}

/// The measurement into its point: errors, the selected one, drifts, the accuracy, times and
/// counters.
void record(const Measurement& meas, const WorkPrecisionResult& result, WorkPrecisionPoint& p) {
  p.errors = meas.errors;
  p.error = p.errors.get(result.norm);
  p.energy_drift_max = meas.energy_drift_max;
  p.invariant_drift_max = meas.invariant_drift_max;
  p.invariant_drift_max.resize(result.invariants.size(), nan);
  p.accuracy = accuracy_of(p, result.accuracy, result.invariants);
  p.times_s = meas.times;
  p.median_s = median(meas.times);
  p.min_s = *std::min_element(meas.times.begin(), meas.times.end());
  p.max_s = *std::max_element(meas.times.begin(), meas.times.end());
  p.steps = meas.stats.steps;
  p.failed_steps = meas.stats.failed_steps;
  p.rhs_evals = meas.stats.rhs_evals;
  p.jac_evals = meas.stats.jac_evals;
  p.lin_setups = meas.stats.lin_setups;
  p.lin_solves = meas.stats.lin_solves;
  p.peak_rss_kb = meas.peak_rss_kb;
}

/// Why a measured point is not kept (empty text keeps it): no finite error, no correct digit
/// (fixed step), or an error far above its tolerance (adaptive).
OmissionReason rejection(const WorkPrecisionPoint& p, bool adaptive, Real scale, Real margin) {
  if (!std::isfinite(p.error)) return {Omission::no_finite_error, "the error is not finite"};
  if (!adaptive && p.error >= scale)
    return {Omission::no_correct_digit, "error " + format_number(p.error, digits) +
                                            " >= the solution's size " +
                                            format_number(scale, digits) + ": no correct digit"};
  if (adaptive && p.error > margin * p.rtol * scale)
    return {Omission::misses_tolerance,
            "error " + format_number(p.error, digits) + " > " + format_number(margin, digits) +
                " x rtol x scale = " + format_number(margin * p.rtol * scale, digits) +
                ": misses its tolerance by a wide margin"};
  return {};
}

/// Per method, the setting of each kept point (MethodWorkPrecision::points).
using KeptSettings = std::vector<std::vector<const Setting*>>;

/// Every setting of the plan, each method loosest first, kept as a point or omitted with the
/// reason; *kept receives the settings of the kept points. Returns whether every isolated run
/// could reset its peak resident set.
bool measure_all(const Context& context, const std::vector<std::vector<Setting>>& plan,
                 const WorkPrecisionOptions& options, WorkPrecisionResult& result,
                 KeptSettings* kept) {
  // The parts of the wall time: timed runs, warm-ups, drift runs, and the isolation around them.
  const auto account = [&](const Measurement& meas, double wall_s) {
    double timed_s = 0;
    for (double t : meas.times) timed_s += t;
    result.time.timed_s += timed_s;
    result.time.warmup_s += meas.runs_s - timed_s;
    result.time.untimed_runs_s += meas.drift_s;
    if (options.isolate) result.time.isolation_s += wall_s - meas.runs_s - meas.drift_s;
  };
  std::size_t total = 0, done = 0;
  for (const auto& settings : plan) total += settings.size();
  const auto finished = [&] {
    if (options.progress) options.progress(++done, total);
  };
  bool hwm_reset = true;
  kept->assign(plan.size(), {});
  for (std::size_t mi = 0; mi < plan.size(); ++mi) {
    MethodWorkPrecision& m = result.methods[mi];
    bool budget_exhausted = false;  // by a looser tolerance of this method
    for (const Setting& s : plan[mi]) {
      WorkPrecisionPoint p = setting_point(s, m.adaptive);
      if (const OmissionReason skip = skip_reason(s, budget_exhausted); !skip.text.empty()) {
        result.omitted.push_back({m.method, p.setting(), skip.text, true, skip.kind});
        finished();
        continue;
      }
      bool reset = false;
      const double start = now_s();
      const Measurement meas =
          options.isolate ? measure_isolated(context, s, &reset) : measure(context, s);
      account(meas, now_s() - start);
      hwm_reset = hwm_reset && reset;
      finished();
      if (!meas.ok) {
        result.omitted.push_back({m.method, p.setting(), meas.reason, meas.over_budget, meas.kind});
        budget_exhausted = budget_exhausted || (m.adaptive && meas.over_budget);
        continue;
      }
      record(meas, result, p);
      if (const OmissionReason why =
              rejection(p, m.adaptive, result.scale, options.tolerance_margin);
          !why.text.empty()) {
        result.omitted.push_back({m.method, p.setting(), why.text, false, why.kind});
      } else {
        m.points.push_back(std::move(p));
        (*kept)[mi].push_back(&s);
      }
    }
  }
  return hwm_reset;
}

/// How peak_rss_kb was measured.
std::string peak_rss_method(bool isolated, bool hwm_reset) {
  if (!isolated) return "not measured (runs not isolated)";
  return hwm_reset ? "VmHWM of a forked child per setting, reset (clear_refs 5) when it starts: "
                     "the resident baseline inherited at the fork plus the setting's own peak"
                   : "ru_maxrss of a forked child per setting (VmHWM could not be reset): "
                     "includes the parent's resident set at the fork";
}

// ---------------------------------------------------------------------------- 4. the report

/// The Pareto front, the target error, and the warnings.
void report(const WorkPrecisionOptions& options, WorkPrecisionResult& result) {
  std::vector<PointRef> refs;
  const std::vector<Cost> costs = point_costs(result, &refs);
  for (std::size_t i : pareto_front(costs)) result.pareto.push_back(refs[i]);
  result.target_error = options.target_error.value_or(default_target_error(costs));
  for (const auto& m : result.methods)
    if (m.points.size() < 2)
      result.warnings.push_back(m.method + ": only " + std::to_string(m.points.size()) +
                                " point(s) kept (see omitted)");
  const Real acc = result.reference_accuracy.get(result.norm);
  for (const auto& m : result.methods)
    for (const auto& p : m.points)
      if (std::isfinite(acc) && p.error < 10 * acc) {
        result.warnings.push_back(
            m.method + " at " + p.setting() + ": error " + format_number(p.error, digits) +
            " is within 10x the reference's estimated error " + format_number(acc, digits));
        break;
      }
}

// ----------------------------------------------------------------------- 5. the confirmation

/// The interleaved timed runs of the contenders.
struct Confirmation {
  std::vector<std::vector<double>> times;  ///< per contender, in run order
  int rounds = 0;
  double seconds = 0;
  double warmup_s = 0;  ///< of the warm-ups before the rounds
  TieStop stop = TieStop::rounds;
};

/// Whether the decision is looked at after `rounds` rounds: at 8, 16, 32, ... only, so that
/// looking repeatedly adds little to the chance of a false separation (docs/bench.md, "Ties").
/// The last round is looked at too (by the caller, on every run).
bool is_look(int rounds) { return rounds >= 8 && (rounds & (rounds - 1)) == 0; }

/// The contenders' warm-ups (interleaved), then rounds of one timed run of each, the order
/// rotated every round (A B, B A, A B, ...: a slow drift hits every contender alike), until the
/// intervals separate at a look, max_rounds are run or budget_s is spent (checked per round).
Confirmation confirm_runs(const Context& c, const std::vector<const Setting*>& settings,
                          const std::vector<int>& warmups, const TieOptions& ties) {
  Confirmation conf;
  const std::size_t n = settings.size();
  conf.times.resize(n);
  const double start = c.clock();
  const double warmup_start = now_s();
  const int most_warmups = *std::max_element(warmups.begin(), warmups.end());
  for (int w = 0; w < most_warmups; ++w)
    for (std::size_t k = 0; k < n; ++k)
      if (w < warmups[k]) run_once(c, *settings[k], nullptr);
  conf.warmup_s = now_s() - warmup_start;
  while (conf.rounds < ties.max_rounds) {
    if (c.clock() - start >= ties.budget_s) {
      conf.stop = TieStop::time;
      break;
    }
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = (k + static_cast<std::size_t>(conf.rounds)) % n;
      const double run_start = c.clock();
      const std::unique_ptr<Integrator> integrator = run_once(c, *settings[i], nullptr);
      conf.times[i].push_back(c.clock() - run_start);
    }
    ++conf.rounds;
    if (is_look(conf.rounds) && decide_tie(conf.times, ties.level, ties.margin).tied == 1) {
      conf.stop = TieStop::separated;
      break;
    }
  }
  conf.seconds = c.clock() - start;
  return conf;
}

/// confirm_runs() in a forked child, as the study's measurements are: the same conditions.
Confirmation confirm_isolated(const Context& c, const std::vector<const Setting*>& settings,
                              const std::vector<int>& warmups, const TieOptions& ties) {
  detail::IsolatedRun run = detail::run_isolated([&](detail::MessageWriter& out) {
    const Confirmation conf = confirm_runs(c, settings, warmups, ties);
    out.put(static_cast<std::int64_t>(conf.rounds));
    out.put(conf.seconds);
    out.put(conf.warmup_s);
    out.put(static_cast<std::int64_t>(conf.stop));
    for (const auto& t : conf.times) out.put(t);
  });
  if (!run.reported) throw SolverError("the confirmation of the cheapest method: " + run.failure);
  Confirmation conf;
  conf.rounds = static_cast<int>(run.result.get_int());
  conf.seconds = run.result.get_double();
  conf.warmup_s = run.result.get_double();
  conf.stop = static_cast<TieStop>(run.result.get_int());
  for (std::size_t k = 0; k < settings.size(); ++k) conf.times.push_back(run.result.get_doubles());
  return conf;
}

/// How many of ranked (by study median) are contenders: the best, the runner-up, and every other
/// method within contender_factor of the best's median.
std::size_t contender_count(const WorkPrecisionResult& r, const std::vector<PointRef>& ranked,
                            double factor) {
  std::size_t n = std::min<std::size_t>(2, ranked.size());
  while (n < ranked.size() && r.at(ranked[n]).median_s <= factor * r.at(ranked[0]).median_s) ++n;
  return n;
}

/// The cheapest answer at target, its contenders confirmed (options.ties) and re-ranked.
CheapestAnswer confirmed_answer(const Context& c, const KeptSettings& kept,
                                const WorkPrecisionOptions& options, WorkPrecisionResult& r,
                                Real target) {
  CheapestAnswer a = detail::unconfirmed_answer(r, target, 0);
  if (a.ranked.size() < 2) return a;
  const std::size_t n = contender_count(r, a.ranked, options.ties.contender_factor);
  std::vector<const Setting*> settings;
  std::vector<int> warmups;  // the study's rule: none for a run of budget_s or more
  for (std::size_t k = 0; k < n; ++k) {
    const WorkPrecisionPoint& p = r.at(a.ranked[k]);
    settings.push_back(kept[a.ranked[k].method][a.ranked[k].point]);
    warmups.push_back(p.times_s.size() == 1 && p.median_s >= c.budget_s ? 0 : c.warmup);
  }
  Confirmation conf;
  conf.times.resize(n);
  if (options.ties.max_rounds > 0) {
    const double start = now_s();
    conf = options.isolate ? confirm_isolated(c, settings, warmups, options.ties)
                           : confirm_runs(c, settings, warmups, options.ties);
    for (const auto& times : conf.times)
      for (double t : times) r.time.timed_s += t;
    r.time.warmup_s += conf.warmup_s;
    if (options.isolate) r.time.isolation_s += now_s() - start - conf.seconds;
  }
  const TieDecision d = decide_tie(conf.times, options.ties.level, options.ties.margin);
  std::vector<PointRef> ranked;
  for (std::size_t k : d.order) {
    ranked.push_back(a.ranked[k]);
    a.times_s.push_back(conf.times[k]);
    a.intervals.push_back(d.intervals[k]);
  }
  std::copy(a.ranked.begin() + static_cast<std::ptrdiff_t>(n), a.ranked.end(),
            std::back_inserter(ranked));
  a.ranked = std::move(ranked);
  a.tied = d.tied;
  a.rounds = conf.rounds;
  a.seconds = conf.seconds;
  a.stop = d.tied == 1 ? TieStop::separated : conf.stop;
  return a;
}

}  // namespace

StudyTime& StudyTime::operator+=(const StudyTime& other) {
  wall_s += other.wall_s;
  reference_s += other.reference_s;
  timed_s += other.timed_s;
  warmup_s += other.warmup_s;
  untimed_runs_s += other.untimed_runs_s;
  planning_s += other.planning_s;
  isolation_s += other.isolation_s;
  references_cached += other.references_cached;
  return *this;
}

void WorkPrecisionOptions::validate() const {
  detail::validate_sweep_fields(detail::sweep_fields(*this), 1);
  if (jobs < 1 || jobs > 256) throw OptionError("jobs", "must be an integer in [1, 256]");
  if (repeat < 1 || repeat > 1000) throw OptionError("repeat", "must be an integer in [1, 1000]");
  if (warmup < 0 || warmup > 1000) throw OptionError("warmup", "must be an integer in [0, 1000]");
  if (target_error && !(*target_error > 0)) throw OptionError("target_error", "must be > 0");
  if (!(budget_s > 0)) throw OptionError("budget_s", "must be > 0");
  if (!(tolerance_margin > 1)) throw OptionError("tolerance_margin", "must be > 1");
  if (max_steps < 1) throw OptionError("max_steps", "must be >= 1");
  ties.validate();
  if (output_times < 0) throw OptionError("output_times", "must be >= 0");
  if (output_times == 0 && accuracy.kind != AccuracyAxis::Kind::error)
    throw OptionError("accuracy", to_string(accuracy) + " needs output times (output_times >= 1)");
  if (norm && *norm == ErrorNorm::max_times)
    throw OptionError("norm",
                      "max-times is not possible in a benchmark (it needs the reference inside "
                      "the timed region)");
  if (reference.kind == ReferenceKind::richardson)
    throw OptionError("reference", "richardson is not possible in a benchmark (use sundials)");
}

bool WorkPrecisionOptions::is_valid(std::string* why) const {
  return detail::valid_by_validate(*this, why);
}

std::string_view to_string(Omission kind) {
  switch (kind) {
    case Omission::not_run_over_budget:
      return "not-run-over-budget";
    case Omission::not_run_budget_exhausted:
      return "not-run-budget-exhausted";
    case Omission::budget_exhausted:
      return "budget-exhausted";
    case Omission::solver_failed:
      return "solver-failed";
    case Omission::diverged:
      return "diverged";
    case Omission::isolated_run_failed:
      return "isolated-run-failed";
    case Omission::no_finite_error:
      return "no-finite-error";
    case Omission::no_correct_digit:
      return "no-correct-digit";
    case Omission::misses_tolerance:
      return "misses-tolerance";
  }
  return "unknown";
}

std::string WorkPrecisionPoint::setting() const {
  return std::isfinite(rtol) ? "rtol=" + format_number(rtol, 6) : "dt=" + format_number(h, 6);
}

AccuracyAxis AccuracyAxis::parse(const std::string& text) {
  AccuracyAxis axis;
  if (text == "error") return axis;
  if (text == "energy") {
    axis.kind = Kind::energy;
    return axis;
  }
  const std::string prefix = "invariant:";
  if (text.rfind(prefix, 0) == 0 && text.size() > prefix.size()) {
    axis.kind = Kind::invariant;
    axis.invariant = text.substr(prefix.size());
    return axis;
  }
  throw OptionError("accuracy", "must be error, energy or invariant:NAME (got " + text + ")");
}

std::string to_string(const AccuracyAxis& axis) {
  switch (axis.kind) {
    case AccuracyAxis::Kind::error:
      return "error";
    case AccuracyAxis::Kind::energy:
      return "energy";
    case AccuracyAxis::Kind::invariant:
      return "invariant:" + axis.invariant;
  }
  return "error";
}

namespace {

/// "M at S (T s, 95% CI A to B s)" of ranked[k]: the confirmed median and interval for a
/// contender, the study's median otherwise.
std::string ranked_text(const WorkPrecisionResult& r, const CheapestAnswer& a, std::size_t k) {
  const WorkPrecisionPoint& p = r.at(a.ranked[k]);
  std::string s = r.methods[a.ranked[k].method].method + " at " + p.setting() + " (";
  const bool confirmed = k < a.contenders() && a.intervals[k].runs > 0;
  if (!confirmed || !a.intervals[k].valid())
    return s + format_number(confirmed ? a.intervals[k].median : p.median_s, digits) + " s)";
  const MedianInterval& m = a.intervals[k];
  return s + format_number(m.median, digits) + " s, " + format_number(100 * r.ties.level, digits) +
         "% CI " + format_number(m.lo, digits) + " to " + format_number(m.hi, digits) + " s)";
}

/// Why a tie was not resolved: "not separated by more than 5% after 128 interleaved rounds
/// (round budget spent)".
std::string tie_reason(const TieOptions& ties, const CheapestAnswer& a) {
  std::string s = "not separated by more than " + format_number(100 * ties.margin, digits) +
                  "% after " + std::to_string(a.rounds) + " interleaved round" +
                  (a.rounds == 1 ? "" : "s") + " (" + std::string(to_string(a.stop));
  const std::size_t fewest = min_sample_for_interval(ties.level);
  if (a.rounds < static_cast<int>(fewest))
    s += "; " + std::to_string(fewest) + " give the first interval";
  return s + ")";
}

}  // namespace

std::string WorkPrecisionResult::cheapest_sentence() const {
  const std::string what = accuracy.kind == AccuracyAxis::Kind::error ? "error"
                           : accuracy.kind == AccuracyAxis::Kind::energy
                               ? "energy drift"
                               : accuracy.invariant + " drift";
  std::string s =
      "to reach " + what + " " + format_number(target_error, digits) + " on " + problem + ", ";
  if (answers.empty() || answers.front().ranked.empty())
    return s + "no method reaches it with the settings tried";
  const CheapestAnswer& a = answers.front();
  if (a.tie()) {
    s += "tie between ";
    for (std::size_t k = 0; k < a.tied; ++k)
      s += (k == 0 ? "" : k + 1 == a.tied ? " and " : ", ") + ranked_text(*this, a, k);
    s += ": " + tie_reason(ties, a);
  } else {
    s += "the cheapest method is " + ranked_text(*this, a, 0);
  }
  for (std::size_t k = a.tied; k < a.ranked.size(); ++k)
    s += (k == a.tied ? "; the next is " : ", then ") + ranked_text(*this, a, k);
  return s;
}

double median(std::vector<double> values) {
  if (values.empty()) return nan;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

std::vector<std::size_t> pareto_front(const std::vector<Cost>& points) {
  std::vector<std::size_t> front;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Cost& a = points[i];
    if (!std::isfinite(a.error)) continue;
    bool dominated = false;
    for (std::size_t j = 0; j < points.size() && !dominated; ++j) {
      const Cost& b = points[j];
      dominated = j != i && std::isfinite(b.error) && b.error <= a.error &&
                  b.seconds <= a.seconds && (b.error < a.error || b.seconds < a.seconds);
    }
    if (!dominated) front.push_back(i);
  }
  std::sort(front.begin(), front.end(), [&](std::size_t i, std::size_t j) {
    return points[i].seconds != points[j].seconds ? points[i].seconds < points[j].seconds
                                                  : points[i].error < points[j].error;
  });
  return front;
}

std::vector<std::size_t> cheapest_points(const std::vector<Cost>& points, Real target) {
  std::vector<std::size_t> best;  // one per group
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Cost& p = points[i];
    if (!(p.error <= target)) continue;
    auto it = std::find_if(best.begin(), best.end(),
                           [&](std::size_t j) { return points[j].group == p.group; });
    if (it == best.end())
      best.push_back(i);
    else if (p.seconds < points[*it].seconds ||
             (p.seconds == points[*it].seconds && p.error < points[*it].error))
      *it = i;
  }
  std::stable_sort(best.begin(), best.end(), [&](std::size_t i, std::size_t j) {
    return points[i].seconds < points[j].seconds;
  });
  return best;
}

Real default_target_error(const std::vector<Cost>& points) {
  Real lo = nan, hi = nan;
  for (const Cost& p : points)
    if (std::isfinite(p.error) && p.error > 0) {
      lo = std::isnan(lo) ? p.error : std::min(lo, p.error);
      hi = std::isnan(hi) ? p.error : std::max(hi, p.error);
    }
  return std::sqrt(lo * hi);
}

std::vector<Cost> point_costs(const WorkPrecisionResult& result, std::vector<PointRef>* refs) {
  std::vector<Cost> costs;
  if (refs) refs->clear();
  for (std::size_t mi = 0; mi < result.methods.size(); ++mi)
    for (std::size_t pi = 0; pi < result.methods[mi].points.size(); ++pi) {
      const auto& p = result.methods[mi].points[pi];
      costs.push_back({p.accuracy, p.median_s, mi});
      if (refs) refs->push_back({mi, pi});
    }
  return costs;
}

std::vector<PointRef> cheapest_at(const WorkPrecisionResult& result, Real target) {
  std::vector<PointRef> refs, out;
  const std::vector<Cost> costs = point_costs(result, &refs);
  for (std::size_t i : cheapest_points(costs, target)) out.push_back(refs[i]);
  return out;
}

std::vector<Real> default_steps(const Problem& problem, const std::string& method) {
  const Real span = problem.t_end - problem.t0;
  Real top = span / 64;
  if (const auto stepper = make_stepper(method)) {
    const Spectrum spectrum = estimate_spectrum(*problem.system, problem.t0, problem.y0);
    const PredictedLimit limit = predict_h_max(*stepper, spectrum);
    if (limit.applicable && limit.h_max) top = 0.8 * *limit.h_max;
  }
  top = std::min(top, span / 8);
  std::vector<Real> steps;
  for (int k = 0; k < 6; ++k) steps.push_back(top / std::pow(std::sqrt(Real(2)), k));
  return steps;
}

std::vector<Real> default_tolerances() { return {1e-3, 1e-4, 1e-5, 1e-6, 1e-7}; }

namespace {

/// The plan of every method, loosest setting first; the default steps' spectrum estimates on up
/// to `jobs` threads (one task per fixed-step method), each on its worker's problem instance.
std::vector<std::vector<Setting>> plan_settings(const std::vector<const MethodInfo*>& methods,
                                                const Problem& problem,
                                                const WorkPrecisionOptions& options,
                                                const Vector& floors, int jobs) {
  const auto spectral = options.steps.empty()
                            ? std::count_if(methods.begin(), methods.end(),
                                            [](const MethodInfo* m) { return !m->adaptive; })
                            : 0;
  const std::size_t workers = detail::worker_count(jobs, static_cast<std::size_t>(spectral));
  const std::vector<Problem> instances = detail::worker_instances(problem, workers);
  std::vector<std::vector<Setting>> plan(methods.size());
  detail::for_each_task(methods.size(), workers, [&](std::size_t m, std::size_t worker) {
    plan[m] = method_settings(*methods[m], instances[worker], options, floors);
  });
  return plan;
}

}  // namespace

namespace detail {

PreparedWorkPrecision prepare_work_precision(const Problem& problem,
                                             const WorkPrecisionOptions& options,
                                             const ReferenceSolution* file_reference, int jobs) {
  options.validate();
  require_rebuild(problem, jobs);
  const double start = now_s();
  StudySetup setup = setup_study(problem, sweep_fields(options), file_reference, false);
  check_accuracy(options.accuracy, setup.problem);
  PreparedWorkPrecision w{setup.problem, {}, empty_result(setup, options), {}, {}};
  w.floors = error_floors(options.atol_ratio, options.atol_ratios, w.problem.y0.size());
  const double plan_start = now_s();
  w.plan = plan_settings(setup.methods, w.problem, options, w.floors, jobs);
  w.result.time.planning_s = now_s() - plan_start;
  for (std::size_t m = 0; m < setup.methods.size(); ++m)
    w.result.methods.push_back(
        method_entry(*setup.methods[m], w.plan[m].front(), w.problem, options));
  const double reference_start = now_s();
  w.y_ref = reference_at_end(w.problem, options, w.floors, file_reference, w.result, jobs > 1);
  w.result.time.reference_s = now_s() - reference_start;
  w.result.time.wall_s = now_s() - start;
  return w;
}

CheapestAnswer unconfirmed_answer(const WorkPrecisionResult& result, Real target,
                                  std::size_t tied_without_runs) {
  CheapestAnswer a;
  a.target_error = target;
  a.ranked = cheapest_at(result, target);
  a.tied = a.ranked.size() < 2 ? a.ranked.size() : tied_without_runs;
  a.stop = a.ranked.size() < 2 ? TieStop::not_needed : TieStop::rounds;
  return a;
}

WorkPrecisionResult measure_work_precision(PreparedWorkPrecision w,
                                           const WorkPrecisionOptions& options,
                                           const std::vector<Real>& more_targets) {
  const std::function<double()> clock = study_clock(options);
  const double start = now_s();
  const Context context{w.problem,      &w.y_ref,         &w.floors, options.warmup,
                        options.repeat, options.budget_s, clock,     w.result.output_times};
  KeptSettings kept;
  const bool hwm_reset = measure_all(context, w.plan, options, w.result, &kept);
  w.result.peak_rss_method = peak_rss_method(options.isolate, hwm_reset);
  report(options, w.result);
  w.result.answers.push_back(
      confirmed_answer(context, kept, options, w.result, w.result.target_error));
  for (Real target : more_targets)
    w.result.answers.push_back(confirmed_answer(context, kept, options, w.result, target));
  w.result.cheapest = w.result.answers.front().ranked;
  w.result.time.wall_s += now_s() - start;
  return std::move(w.result);
}

}  // namespace detail

WorkPrecisionResult run_work_precision(const Problem& problem, const WorkPrecisionOptions& options,
                                       const ReferenceSolution* file_reference) {
  // 1. Checks, the plan and the reference, before and outside every timed region (on
  // options.jobs threads); 2. the timed runs, one at a time on this thread, and the report.
  return detail::measure_work_precision(
      detail::prepare_work_precision(problem, options, file_reference, options.jobs), options);
}

}  // namespace ordo
