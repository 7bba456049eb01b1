// SPDX-License-Identifier: BSD-3-Clause
// The work-precision study: checks, the reference (once, untimed), one measurement per
// (method, setting) -- in a forked child by default, so that its peak memory is its own --, the
// omission rules, the Pareto front and the cheapest points. See docs/bench.md.
#include "ordo/studies/work_precision.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "ordo/core/errors.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/studies/spectrum.hpp"
#include "ordo/studies/stability.hpp"
#include "ordo/sundials/arkode_integrator.hpp"
#include "ordo/sundials/cvode_integrator.hpp"

namespace ordo {
namespace {

constexpr Real nan = ErrorMeasures::none;
constexpr Real divergence_factor = 1e8;  // as RunOptions::divergence_factor

std::string g(Real x, int digits = 3) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

/// What one setting's measurement gives.
struct Measurement {
  bool ok = true;
  bool over_budget = false;  ///< failed by exhausting the step budget
  std::string reason;
  std::vector<double> times;
  IntegrationStats stats;
  ErrorMeasures errors;
  long peak_rss_kb = -1;
};

/// The wire format of a Measurement from a child (times follow as doubles).
struct Wire {
  int ok = 1;  ///< 1 ok, 0 failed, 2 failed by exhausting the step budget
  int n_times = 0;
  long peak_rss_kb = -1;
  std::int64_t counters[6] = {};
  double errors[3] = {};
  char reason[1024] = {};
};

long status_kb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::size_t n = std::strlen(key);
  while (std::getline(in, line))
    if (line.compare(0, n, key) == 0) return std::strtol(line.c_str() + n, nullptr, 10);
  return -1;
}

/// Resets the process's peak resident set (VmHWM) to its current one (Linux >= 4.0).
bool reset_peak_rss() {
  std::ofstream f("/proc/self/clear_refs");
  f << "5" << std::flush;
  return static_cast<bool>(f);
}

struct Setting {
  std::string method;
  IntegratorOptions options;
  std::int64_t fixed_steps = 0;  ///< fixed-step methods: the number of steps of a run
};

struct Context {
  const Problem& problem;
  const Vector* y_ref;  ///< reference at t_end
  int warmup, repeat;
  double budget_s;
  const std::function<double()>& clock;
};

/// warmup + repeat runs; the first one is checked and measured after its timed region.
Measurement measure(const Context& c, const Setting& s) {
  Measurement m;
  const Problem& p = c.problem;
  const Real bound = divergence_factor * std::max<Real>(1, p.y0.cwiseAbs().maxCoeff());
  try {
    int warmups_left = c.warmup;
    for (int r = 0; static_cast<int>(m.times.size()) < c.repeat; ++r) {
      const double start = c.clock();
      const std::unique_ptr<Integrator> integrator = make_integrator(s.method, s.options);
      integrator->init(*p.system, p.t0, p.y0);
      try {
        integrator->advance_to(p.t_end);
      } catch (const SolverError&) {
        const IntegrationStats st = integrator->stats();
        m.over_budget = st.steps + st.failed_steps >= s.options.max_steps;
        throw;
      }
      const double stop = c.clock();
      if (r == 0) {
        const Vector& y = integrator->state();  // outside the timed region from here
        m.stats = integrator->stats();
        if (!y.allFinite() || y.cwiseAbs().maxCoeff() > bound) {
          m.ok = false;
          m.reason = y.allFinite() ? "diverged: |y| exceeds 1e8 max(1, |y0|) at t_end"
                                   : "diverged: non-finite state at t_end";
          return m;
        }
        m.errors = final_errors(p, y, *c.y_ref);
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
  } catch (const std::exception& e) {
    m.ok = false;
    m.reason = std::string("the solver failed: ") + e.what();
  }
  return m;
}

bool write_all(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

bool read_all(int fd, void* data, std::size_t size) {
  char* p = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = ::read(fd, p, size);
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

/// The measurement in a forked child: its VmHWM, reset at the start, is the setting's own peak
/// on top of the resident baseline inherited at the fork. Falls back to ru_maxrss.
Measurement measure_isolated(const Context& c, const Setting& s, bool* hwm_reset) {
  int fds[2];
  if (::pipe(fds) != 0) throw SolverError("bench: pipe() failed");
  const pid_t pid = ::fork();
  if (pid < 0) throw SolverError("bench: fork() failed");
  if (pid == 0) {  // the child: measure, send, _exit (no atexit handlers, no stdio flush)
    ::close(fds[0]);
    const bool reset = reset_peak_rss();
    const Measurement m = measure(c, s);
    Wire w;
    w.ok = m.ok ? 1 : m.over_budget ? 2 : 0;
    w.n_times = static_cast<int>(m.times.size());
    w.peak_rss_kb = reset ? status_kb("VmHWM:") : -1;
    if (w.peak_rss_kb < 0) {
      rusage u{};
      ::getrusage(RUSAGE_SELF, &u);
      w.peak_rss_kb = u.ru_maxrss;
    }
    const IntegrationStats& st = m.stats;
    const std::int64_t counters[6] = {st.steps,     st.failed_steps, st.rhs_evals,
                                      st.jac_evals, st.lin_setups,   st.lin_solves};
    std::copy(counters, counters + 6, w.counters);
    w.errors[0] = m.errors.max;
    w.errors[1] = m.errors.wrms;
    w.errors[2] = m.errors.position;
    std::snprintf(w.reason, sizeof w.reason, "%s%s", reset ? "" : "\x01", m.reason.c_str());
    const bool sent = write_all(fds[1], &w, sizeof w) &&
                      write_all(fds[1], m.times.data(), m.times.size() * sizeof(double));
    ::close(fds[1]);
    ::_exit(sent ? 0 : 1);
  }
  ::close(fds[1]);
  Wire w;
  Measurement m;
  bool got = read_all(fds[0], &w, sizeof w);
  if (got && w.n_times >= 0 && w.n_times <= c.repeat) {
    m.times.resize(static_cast<std::size_t>(w.n_times));
    got = read_all(fds[0], m.times.data(), m.times.size() * sizeof(double));
  }
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!got || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    m.ok = false;
    m.reason = WIFSIGNALED(status)
                   ? "the measuring process died (signal " + std::to_string(WTERMSIG(status)) + ")"
                   : "the measuring process failed to report";
    return m;
  }
  w.reason[sizeof w.reason - 1] = 0;
  const char* reason = w.reason;
  *hwm_reset = reason[0] != '\x01';
  if (!*hwm_reset) ++reason;
  m.ok = w.ok == 1;
  m.over_budget = w.ok == 2;
  m.reason = reason;
  m.peak_rss_kb = w.peak_rss_kb;
  m.stats.steps = w.counters[0];
  m.stats.failed_steps = w.counters[1];
  m.stats.rhs_evals = w.counters[2];
  m.stats.jac_evals = w.counters[3];
  m.stats.lin_setups = w.counters[4];
  m.stats.lin_solves = w.counters[5];
  m.errors.max = w.errors[0];
  m.errors.wrms = w.errors[1];
  m.errors.position = w.errors[2];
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
  s.emplace_back("order", std::to_string(info.order));
  if (!info.adaptive) {
    s.emplace_back("step", "fixed: h = span / round(span / h_requested)");
  } else {
    s.emplace_back("atol", "atol_ratio * rtol, atol_ratio = " + g(wp.atol_ratio, 6));
  }
  for (auto& [key, value] : integrator.settings()) {
    // the swept quantities are given per point
    if (key == "rtol" || key == "atol" || key == "h" || key == "method") continue;
    s.emplace_back(key, value);
  }
  if (info.adaptive && info.provider == Provider::ordo)
    s.emplace_back("controller", "ordo's step doubling: " + info.description);
  return s;
}

/// The solution's size under the measure, as the convergence study computes it.
Real solution_scale(const Problem& p, ErrorNorm norm, const Vector& y_end) {
  if (norm == ErrorNorm::wrms) return 1;
  const Index n = norm == ErrorNorm::position ? y_end.size() / 2 : y_end.size();
  const Real size =
      std::max(p.y0.head(n).cwiseAbs().maxCoeff(), y_end.head(n).cwiseAbs().maxCoeff());
  return size > 0 && std::isfinite(size) ? size : 1;
}

}  // namespace

bool WorkPrecisionOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& what) {
    if (why) *why = what;
    return false;
  };
  if (methods.empty()) return fail("--methods: at least one method is required");
  for (Real h : steps)
    if (!(h > 0) || !std::isfinite(h)) return fail("--dts: every step must be > 0");
  for (Real r : tolerances)
    if (!(r > 0) || !(r < 1)) return fail("--tols: every tolerance must be in (0, 1)");
  if (!(atol_ratio >= 0)) return fail("--atol-ratio: must be >= 0");
  if (repeat < 1 || repeat > 1000) return fail("--repeat: must be an integer in [1, 1000]");
  if (warmup < 0 || warmup > 1000) return fail("--warmup: must be an integer in [0, 1000]");
  if (target_error && !(*target_error > 0)) return fail("--target-error: must be > 0");
  if (!(budget_s > 0)) return fail("--budget: must be > 0");
  if (!(tolerance_margin > 1)) return fail("tolerance_margin: must be > 1");
  if (max_steps < 1) return fail("--max-steps: must be >= 1");
  if (norm && *norm == ErrorNorm::max_times)
    return fail(
        "--norm max-times: not in a benchmark (it needs the reference inside the timed region)");
  if (reference.kind == ReferenceKind::richardson)
    return fail("--reference richardson: not in a benchmark (use sundials)");
  return reference.is_valid(why);
}

std::string WorkPrecisionPoint::setting() const {
  return std::isfinite(rtol) ? "rtol=" + g(rtol, 6) : "dt=" + g(h, 6);
}

std::string WorkPrecisionResult::cheapest_sentence() const {
  std::string s = "to reach error " + g(target_error) + " on " + problem + ", ";
  if (cheapest.empty()) return s + "no method reaches it with the settings tried";
  for (std::size_t i = 0; i < cheapest.size(); ++i) {
    const auto& m = methods[cheapest[i].method];
    const auto& p = at(cheapest[i]);
    if (i == 0)
      s += "the cheapest method is " + m.method + " at " + p.setting() + ", taking " +
           g(p.median_s) + " s";
    else
      s += (i == 1 ? "; the next is " : ", then ") + m.method + " at " + p.setting() + " (" +
           g(p.median_s) + " s)";
  }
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
      costs.push_back({p.error, p.median_s, mi});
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

WorkPrecisionResult run_work_precision(const Problem& problem_in,
                                       const WorkPrecisionOptions& options,
                                       const ReferenceSolution* file_reference) {
  // 1. Checks, before any run.
  std::string why;
  if (!options.is_valid(&why)) throw InputError(why);
  Problem problem = problem_in;
  if (options.t_end) {
    if (!(*options.t_end > problem.t0))
      throw InputError("--t-end: must be > t0 = " + g(problem.t0, 6) + " (got " +
                       g(*options.t_end, 6) + ")");
    problem.t_end = *options.t_end;
  }
  const Real span = problem.t_end - problem.t0;
  WorkPrecisionResult result;
  result.problem = problem.name;
  result.t0 = problem.t0;
  result.t_end = problem.t_end;
  result.norm = options.norm.value_or(default_norm(problem));
  result.repeat = options.repeat;
  result.warmup = options.warmup;
  result.isolated = options.isolate;
  if (result.norm == ErrorNorm::position && problem.measure != ErrorMeasure::particle_position)
    throw InputError("--norm position: only for particle scenes; " + problem.name + " is not one");
  const ReferenceKind kind = options.reference.kind;
  if (kind == ReferenceKind::analytic && !problem.exact)
    throw InputError("--reference analytic: problem '" + problem.name +
                     "' has no exact solution (use sundials)");
  if (kind == ReferenceKind::file && !file_reference)
    throw InputError("--reference: no reference file given");

  std::vector<std::vector<Setting>> plan;
  for (const MethodInfo* info :
       study_methods(options.methods, *problem.system, options.method_options)) {
    const std::string& name = info->name;
    IntegratorOptions base = options_for(*info, options.method_options);
    base.max_steps = options.max_steps;
    std::vector<Setting> settings;
    if (info->adaptive) {
      std::vector<Real> tols =
          options.tolerances.empty() ? default_tolerances() : options.tolerances;
      std::sort(tols.begin(), tols.end(), std::greater<>());
      for (Real rtol : tols) {
        Setting s{name, base};
        s.options.rtol = rtol;
        s.options.atol = options.atol_ratio * rtol;
        settings.push_back(s);
      }
    } else {
      std::vector<Real> steps =
          options.steps.empty() ? default_steps(problem, name) : options.steps;
      std::sort(steps.begin(), steps.end(), std::greater<>());
      for (Real h : steps) {
        if (h > span)
          throw InputError("--dts: the step " + g(h) + " exceeds the time span " + g(span));
        Setting s{name, base};
        s.fixed_steps = std::max<std::int64_t>(1, std::llround(span / h));
        s.options.h = span / static_cast<Real>(s.fixed_steps);
        settings.push_back(s);
      }
    }
    // The settings as used, read from an integrator (also checks the linear solver early).
    MethodWorkPrecision m;
    m.method = name;
    m.adaptive = info->adaptive;
    try {
      const auto probe = make_integrator(name, settings.front().options);
      probe->init(*problem.system, problem.t0, problem.y0);
      m.settings = describe(*info, *probe, options);
    } catch (const OptionError&) {
      throw;  // names its field already
    } catch (const InputError& e) {
      throw OptionError("methods", e.what());
    }
    result.methods.push_back(std::move(m));
    plan.push_back(std::move(settings));
  }

  // 2. The reference, once, outside every timed region.
  ReferenceSolution reference;
  if (kind == ReferenceKind::analytic)
    reference = ReferenceSolution::analytic(problem);
  else if (kind == ReferenceKind::sundials)
    reference = sundials_reference(problem, options.reference, {problem.t_end});
  else {
    reference = *file_reference;
    if (!reference.has(problem.t_end))
      throw InputError("--reference: the file has no state at t_end = " + g(problem.t_end, 17));
  }
  result.reference = kind;
  result.reference_description = reference.description();
  result.reference_accuracy = reference.accuracy();
  Vector y_ref(problem.system->size());
  reference.state(problem.t_end, y_ref);
  result.scale = solution_scale(problem, result.norm, y_ref);

  // 3. The measurements.
  const std::function<double()> clock = options.clock ? options.clock : [] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  };
  const Context context{problem, &y_ref, options.warmup, options.repeat, options.budget_s, clock};
  std::size_t total = 0, done = 0;
  for (const auto& settings : plan) total += settings.size();
  bool hwm_reset = true;
  for (std::size_t mi = 0; mi < plan.size(); ++mi) {
    MethodWorkPrecision& m = result.methods[mi];
    bool budget_exhausted = false;  // by a looser tolerance of this method
    for (const Setting& s : plan[mi]) {
      WorkPrecisionPoint p;
      if (m.adaptive) {
        p.rtol = s.options.rtol;
        p.atol = s.options.atol;
      } else {
        p.h = s.options.h;
      }
      // The step budget, before any run: a fixed-step setting knows its steps; an adaptive one
      // after a looser tolerance ran out of steps would need more still.
      const std::string budget = std::to_string(s.options.max_steps);
      std::string skip;
      if (s.fixed_steps > s.options.max_steps)
        skip = "not run: needs " + std::to_string(s.fixed_steps) +
               " steps, over the step budget of " + budget;
      else if (budget_exhausted)
        skip = "not run: a looser tolerance exhausted the step budget of " + budget +
               " (a tighter one needs more steps)";
      if (!skip.empty()) {
        result.omitted.push_back({m.method, p.setting(), skip, true});
        if (options.progress) options.progress(++done, total);
        continue;
      }
      bool reset = false;
      const Measurement meas =
          options.isolate ? measure_isolated(context, s, &reset) : measure(context, s);
      hwm_reset = hwm_reset && reset;
      if (options.progress) options.progress(++done, total);
      if (!meas.ok) {
        result.omitted.push_back({m.method, p.setting(), meas.reason, meas.over_budget});
        budget_exhausted = budget_exhausted || (m.adaptive && meas.over_budget);
        continue;
      }
      p.errors = meas.errors;
      p.error = p.errors.get(result.norm);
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
      std::string reason;
      if (!std::isfinite(p.error))
        reason = "the error is not finite";
      else if (!m.adaptive && p.error >= result.scale)
        reason = "error " + g(p.error) + " >= the solution's size " + g(result.scale) +
                 ": no correct digit";
      else if (m.adaptive && p.error > options.tolerance_margin * p.rtol * result.scale)
        reason = "error " + g(p.error) + " > " + g(options.tolerance_margin) +
                 " x rtol x scale = " + g(options.tolerance_margin * p.rtol * result.scale) +
                 ": misses its tolerance by a wide margin";
      if (!reason.empty())
        result.omitted.push_back({m.method, p.setting(), reason});
      else
        m.points.push_back(std::move(p));
    }
  }
  result.peak_rss_method =
      !options.isolate ? "not measured (runs not isolated)"
      : hwm_reset
          ? "VmHWM of a forked child per setting, reset (clear_refs 5) when it starts: the "
            "resident baseline inherited at the fork plus the setting's own peak"
          : "ru_maxrss of a forked child per setting (VmHWM could not be reset): includes the "
            "parent's resident set at the fork";

  // 4. Pareto front and the cheapest points.
  std::vector<PointRef> refs;
  const std::vector<Cost> costs = point_costs(result, &refs);
  for (std::size_t i : pareto_front(costs)) result.pareto.push_back(refs[i]);
  result.target_error = options.target_error.value_or(default_target_error(costs));
  result.cheapest = cheapest_at(result, result.target_error);
  for (const auto& m : result.methods)
    if (m.points.size() < 2)
      result.warnings.push_back(m.method + ": only " + std::to_string(m.points.size()) +
                                " point(s) kept (see omitted)");
  const Real acc = result.reference_accuracy.get(result.norm);
  for (const auto& m : result.methods)
    for (const auto& p : m.points)
      if (std::isfinite(acc) && p.error < 10 * acc) {
        result.warnings.push_back(m.method + " at " + p.setting() + ": error " + g(p.error) +
                                  " is within 10x the reference's estimated error " + g(acc));
        break;
      }
  return result;
}

}  // namespace ordo
