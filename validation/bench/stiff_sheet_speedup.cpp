// SPDX-License-Identifier: BSD-3-Clause
// "ordo against raw CVODE at its own game" (issue 6): the stiff, damped membrane (N=64, k=1e5,
// c=1), every contender run to t_end at each tolerance (or at a step near its stability limit),
// its error against one tight reference, its wall time (median of repeats) and peak memory (a
// forked child per setting), then each contender's time to reach a target error, the speed-up
// of ordo's paths over raw CVODE BDF + KLU with SUNDIALS' defaults, and ordo's best implicit path
// against the best explicit one. Described, with the command lines, in docs/performance.md
// ("Stiff sheets: ordo against raw CVODE").
//
// Sample runs:
//   stiff_sheet_speedup                                  # the case (the raw path: hours)
//   stiff_sheet_speedup --t-end 0.1                      # a tenth of the window
//   stiff_sheet_speedup --N 32 --t-end 0.1 --repeat 3    # a small case, minutes
//   stiff_sheet_speedup --N 6 --t-end 0.01 --repeat 1    # the CTest smoke run
#include <malloc.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ordo/core/errors.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/studies/reference_solution.hpp"
#include "ordo/studies/spectrum.hpp"
#include "ordo/studies/stability.hpp"
#include "ordo/studies/work_precision.hpp"  // ordo::median
#include "raw_cvode.hpp"

namespace {

using ordo::Index;
using ordo::Real;
using ordo::Vector;

constexpr Real nan = std::numeric_limits<Real>::quiet_NaN();
constexpr int max_repeat = 100;
constexpr std::int64_t step_budget = 10'000'000;  // IntegratorOptions::max_steps' default
constexpr Real divergence_factor = 1e8;           // as ordo run and ordo bench

// ---------------------------------------------------------------- options

struct Options {
  std::string N = "64", k = "1e5", c = "1";  // as given, for make_problem's ParamMap
  Real t_end = 1;
  std::vector<Real> rtols{1e-4, 1e-5, 1e-6};
  Real atol_ratio = 1e-3;
  int repeat = 3;
  double budget_s = 30;
  std::vector<std::string> contenders;  // empty: all
  Real reference_rtol = 1e-10;
  std::string reference_linsol = "reduced-klu";
  Real target_error = 1e-5;
  std::vector<Real> dt_fractions{0.9};
  std::optional<Real> rk4_dt, verlet_dt;
};

/// What a contender is: ordo through the registry, or raw CVODE through its C API.
struct Contender {
  std::string name;    ///< as given to --contenders
  std::string method;  ///< registry id ("" for the raw path)
  std::string linsol;  ///< IntegratorOptions::linsol ("" for none)
  enum class Family { raw, implicit_path, explicit_path } family;
  std::string what;
};

const std::vector<Contender>& all_contenders() {
  using F = Contender::Family;
  static const std::vector<Contender> list = {
      {"cvode-bdf+klu", "cvode-bdf", "klu", F::implicit_path,
       "ordo cvode-bdf --linsol klu: the full 6n x 6n Jacobian, KLU (AMD)"},
      {"cvode-bdf+reduced-klu", "cvode-bdf", "reduced-klu", F::implicit_path,
       "ordo cvode-bdf --linsol reduced-klu: KLU on the 3n x 3n I - gC - g^2 K"},
      {"cvode-bdf+reduced-cg", "cvode-bdf", "reduced-cg", F::implicit_path,
       "ordo cvode-bdf --linsol reduced-cg: block-Jacobi CG on the 3n x 3n system"},
      {"arkode-dirk+reduced-cg", "arkode-dirk", "reduced-cg", F::implicit_path,
       "ordo arkode-dirk --linsol reduced-cg (ARKODE's default DIRK table)"},
      {"arkode-imex+reduced-cg", "arkode-imex", "reduced-cg", F::implicit_path,
       "ordo arkode-imex --linsol reduced-cg (ARKODE's default ARK table)"},
      {"rk4", "rk4", "", F::explicit_path, "ordo rk4 at a fixed step"},
      {"verlet", "verlet", "", F::explicit_path, "ordo verlet at a fixed step"},
      {"arkode-erk", "arkode-erk", "", F::explicit_path,
       "ordo arkode-erk (ARKODE's default ERK table)"},
      {"raw-cvode-klu-defaults", "", "", F::raw,
       "CVODE BDF through its C API: NVECTOR_SERIAL, CSC matrix with J's pattern, KLU with "
       "SUNDIALS' default ordering (COLAMD), analytic Jacobian, one CVode(t_end, CV_NORMAL) "
       "call; SUNDIALS' defaults but max steps 1e7"},
  };
  return list;
}

const char* usage_text =
    "stiff_sheet_speedup: ordo against raw CVODE BDF + KLU on the stiff, damped membrane.\n"
    "\n"
    "  --N N                 sheet size (default 64: 3844 free particles, 23064 unknowns)\n"
    "  --k K, --c C          spring stiffness and damping (default 1e5, 1)\n"
    "  --t-end T             end of the window [0, T] (default 1). The raw path at N=64 takes\n"
    "                        very long over [0, 1] (hours per run); shorter windows, e.g. 0.1,\n"
    "                        give similar per-step costs at a tenth of the price (the ratios\n"
    "                        are not identical: state the window with the figures)\n"
    "  --rtols LIST          relative tolerances of the adaptive contenders (default\n"
    "                        1e-4,1e-5,1e-6); atol = atol-ratio * rtol, scalar\n"
    "  --atol-ratio R        (default 1e-3)\n"
    "  --repeat R            timed runs per setting, the median is reported (default 3)\n"
    "  --budget S            a run of S seconds or more is the setting's only run (default 30)\n"
    "  --contenders LIST     (default all, in this order): cvode-bdf+klu,\n"
    "                        cvode-bdf+reduced-klu, cvode-bdf+reduced-cg,\n"
    "                        arkode-dirk+reduced-cg, arkode-imex+reduced-cg, rk4, verlet,\n"
    "                        arkode-erk, raw-cvode-klu-defaults\n"
    "  --reference-rtol R    rtol of the reference (cvode-bdf, atol 1e-3 R, checked against\n"
    "                        the run at 10 R; default 1e-10)\n"
    "  --reference-linsol L  linear solver of the reference (default reduced-klu; reduced-cg is\n"
    "                        several times faster on large sheets)\n"
    "  --target-error E      error at which times are compared (default 1e-5)\n"
    "  --dt-fractions LIST   rk4 and verlet run at these fractions of their predicted stability\n"
    "                        limit (default 0.9)\n"
    "  --rk4-dt H, --verlet-dt H   use this step instead (the limit is not estimated)\n"
    "  --help\n";

[[noreturn]] void fail_input(const std::string& what) {
  std::fprintf(stderr, "stiff_sheet_speedup: %s\n(see --help)\n", what.c_str());
  std::exit(2);
}

Real parse_real(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(x))
    fail_input(flag + ": not a number: '" + text + "'");
  return x;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) items.push_back(item);
  return items;
}

std::vector<Real> parse_reals(const std::string& flag, const std::string& text) {
  std::vector<Real> xs;
  for (const auto& item : split_list(text)) xs.push_back(parse_real(flag, item));
  if (xs.empty()) fail_input(flag + ": an empty list");
  return xs;
}

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    std::string flag = argv[i], value;
    if (flag == "--help" || flag == "-h") {
      std::fputs(usage_text, stdout);
      std::exit(0);
    }
    if (const auto eq = flag.find('='); eq != std::string::npos) {
      value = flag.substr(eq + 1);
      flag = flag.substr(0, eq);
    } else {
      if (i + 1 >= argc) fail_input(flag + ": needs a value");
      value = argv[++i];
    }
    auto positive = [&](Real x) {
      if (!(x > 0)) fail_input(flag + ": must be > 0 (got " + value + ")");
      return x;
    };
    if (flag == "--N") {
      const Real n = parse_real(flag, value);
      if (n != std::floor(n) || n < 3) fail_input("--N: must be an integer >= 3");
      o.N = value;
    } else if (flag == "--k") {
      positive(parse_real(flag, value));
      o.k = value;
    } else if (flag == "--c") {
      if (!(parse_real(flag, value) >= 0)) fail_input("--c: must be >= 0");
      o.c = value;
    } else if (flag == "--t-end") {
      o.t_end = positive(parse_real(flag, value));
    } else if (flag == "--rtols") {
      o.rtols = parse_reals(flag, value);
      for (Real r : o.rtols)
        if (!(r > 0 && r < 1)) fail_input("--rtols: every tolerance must be in (0, 1)");
      std::sort(o.rtols.begin(), o.rtols.end(), std::greater<>());
    } else if (flag == "--atol-ratio") {
      o.atol_ratio = positive(parse_real(flag, value));
    } else if (flag == "--repeat") {
      const Real r = parse_real(flag, value);
      if (r != std::floor(r) || r < 1 || r > max_repeat)
        fail_input("--repeat: must be an integer in [1, " + std::to_string(max_repeat) + "]");
      o.repeat = static_cast<int>(r);
    } else if (flag == "--budget") {
      o.budget_s = positive(parse_real(flag, value));
    } else if (flag == "--contenders") {
      o.contenders = split_list(value);
      for (const auto& name : o.contenders) {
        const auto& all = all_contenders();
        if (std::none_of(all.begin(), all.end(),
                         [&](const Contender& c) { return c.name == name; }))
          fail_input("--contenders: unknown contender '" + name + "'");
      }
    } else if (flag == "--reference-rtol") {
      o.reference_rtol = positive(parse_real(flag, value));
    } else if (flag == "--reference-linsol") {
      o.reference_linsol = value;
    } else if (flag == "--target-error") {
      o.target_error = positive(parse_real(flag, value));
    } else if (flag == "--dt-fractions") {
      o.dt_fractions = parse_reals(flag, value);
      for (Real f : o.dt_fractions) positive(f);
      std::sort(o.dt_fractions.begin(), o.dt_fractions.end(), std::greater<>());
    } else if (flag == "--rk4-dt") {
      o.rk4_dt = positive(parse_real(flag, value));
    } else if (flag == "--verlet-dt") {
      o.verlet_dt = positive(parse_real(flag, value));
    } else {
      fail_input("unknown flag '" + flag + "'");
    }
  }
  return o;
}

// ---------------------------------------------------------------- one run

/// One setting of a contender: a tolerance (adaptive) or a fixed step.
struct Setting {
  Real rtol = nan, atol = nan;
  Real h = nan;  ///< fixed step, span / steps
  /// "rtol=1e-05", "rtol=1.5e-04" or "dt=4.464e-05".
  std::string label() const {
    char buf[64];
    if (!std::isfinite(rtol)) {
      std::snprintf(buf, sizeof buf, "dt=%.4g", h);
      return buf;
    }
    std::snprintf(buf, sizeof buf, "%.2e", rtol);  // d.dde-XX: drop the mantissa's zeros
    std::string text = buf;
    const std::size_t e = text.find('e');
    std::string mantissa = text.substr(0, e);
    while (mantissa.back() == '0') mantissa.pop_back();
    if (mantissa.back() == '.') mantissa.pop_back();
    return "rtol=" + mantissa + text.substr(e);
  }
};

struct Counters {
  std::int64_t steps = 0, failed = 0, rhs = 0, jac = 0, setups = 0, factorizations = 0,
               lin_solves = 0, lin_iters = 0, fallbacks = 0, matrix_nnz = 0, factor_nnz = 0;
};

/// CPU time of this process (a forked child: its own), seconds.
double cpu_s() {
  timespec ts{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// One run from t0 to t_end; returns its wall time, its CPU time in *cpu. The timed region builds
/// the solver (ordo: make_integrator + init; raw: every SUNDIALS object) and integrates; counters
/// and the final state are read after it.
double run_once(const Contender& c, const Setting& s, const ordo::Problem& p, double* cpu,
                Counters* counters, Vector* y_end) {
  if (c.family == Contender::Family::raw) {
    ordo::bench::RawCvodeSettings settings;  // SUNDIALS' defaults but:
    settings.rtol = s.rtol;
    settings.atol = s.atol;
    settings.max_steps = step_budget;  // one CVode call to t_end needs more than 500 steps
    const double start = now_s(), cpu_start = cpu_s();
    ordo::bench::RawCvode raw(*p.system, p.t0, p.y0, settings);
    raw.run(p.t_end);
    const double seconds = now_s() - start;
    *cpu = cpu_s() - cpu_start;
    if (counters) {
      const ordo::bench::RawCvodeStats st = raw.stats();
      counters->steps = st.steps;
      counters->failed = st.failed_steps;
      counters->rhs = st.rhs_evals;
      counters->jac = st.jac_evals;
      counters->setups = st.lin_setups;
      counters->factorizations = st.lin_setups;  // each KLU setup is one numeric factorisation
      counters->lin_solves = st.nonlin_iters;
      counters->matrix_nnz = st.matrix_nonzeros;
      counters->factor_nnz = st.factor_nonzeros;
    }
    if (y_end) *y_end = raw.state();
    return seconds;
  }
  ordo::IntegratorOptions options;
  options.max_steps = step_budget;
  options.linsol = ordo::parse_linear_solver(c.linsol);
  if (std::isfinite(s.h)) {
    options.h = s.h;
  } else {
    options.rtol = s.rtol;
    options.atol = s.atol;
  }
  const double start = now_s(), cpu_start = cpu_s();
  const std::unique_ptr<ordo::Integrator> integrator = ordo::make_integrator(c.method, options);
  integrator->init(*p.system, p.t0, p.y0);
  integrator->advance_to(p.t_end);
  const double seconds = now_s() - start;
  *cpu = cpu_s() - cpu_start;
  if (counters) {
    const ordo::IntegrationStats st = integrator->stats();
    counters->steps = st.steps;
    counters->failed = st.failed_steps;
    counters->rhs = st.rhs_evals;
    counters->jac = st.jac_evals;
    counters->setups = st.lin_setups;
    counters->factorizations = st.factorizations;
    counters->lin_solves = st.lin_solves;
    counters->lin_iters = st.lin_iters;
    counters->fallbacks = st.lin_fallbacks;
    counters->matrix_nnz = st.matrix_nonzeros;
    counters->factor_nnz = st.factor_nonzeros;
  }
  if (y_end) *y_end = integrator->state();
  return seconds;
}

// ---------------------------------------------------------------- one setting, in a child

/// A setting's measurement; plain data, so that a forked child can send it through a pipe.
struct Measurement {
  enum Status : int { ok = 0, failed = 1, diverged = 2 } status = ok;
  int runs = 0;
  double times[max_repeat] = {};  ///< wall time of each run
  double cpu[max_repeat] = {};    ///< its CPU time
  Counters counters;
  double error = nan;      ///< the problem's measure at t_end against the reference
  long peak_kb = -1;       ///< VmHWM of the child at its end
  long baseline_kb = -1;   ///< VmHWM of the child right after the reset (inherited pages)
  char message[512] = {};  ///< why it failed
};

/// A line "Key:   123 kB" of /proc/self/status, in kB (-1 if absent).
long proc_status_kb(const std::string& key) {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind(key, 0) == 0) return std::atol(line.c_str() + key.size());
  return -1;
}

/// repeat runs (one if the first takes budget_s or more); the first run gives the error and
/// the counters, read outside its timed region.
void measure(const Contender& c, const Setting& s, const ordo::Problem& p, const Vector& y_ref,
             const Options& o, Measurement& m) {
  try {
    Vector y;
    for (int r = 0; r < o.repeat; ++r) {
      const double t =
          run_once(c, s, p, &m.cpu[m.runs], r == 0 ? &m.counters : nullptr, r == 0 ? &y : nullptr);
      m.times[m.runs++] = t;
      if (r == 0) {
        const Real bound = divergence_factor * std::max<Real>(1, p.y0.cwiseAbs().maxCoeff());
        if (!y.allFinite() || y.cwiseAbs().maxCoeff() > bound) {
          m.status = Measurement::diverged;
          std::snprintf(m.message, sizeof m.message, "diverged: %s at t_end",
                        y.allFinite() ? "|y| > 1e8 max(1, |y0|)" : "non-finite state");
          return;
        }
        m.error = ordo::measure_error(p, y, y_ref);
        if (t >= o.budget_s) return;
      }
    }
  } catch (const std::exception& e) {
    m.status = Measurement::failed;
    std::snprintf(m.message, sizeof m.message, "%s", e.what());
  }
}

/// measure() in a forked child: the child's peak resident set (VmHWM, reset through
/// /proc/self/clear_refs when it starts) is the setting's own, on top of the pages inherited at
/// the fork (baseline_kb). The approach of ordo bench (lib/src/studies/work_precision.cpp).
Measurement measure_in_child(const Contender& c, const Setting& s, const ordo::Problem& p,
                             const Vector& y_ref, const Options& o) {
  Measurement m;
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("pipe() failed");
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork() failed");
  if (pid == 0) {
    ::close(fds[0]);
    {
      std::ofstream clear("/proc/self/clear_refs");
      clear << "5" << std::flush;  // VmHWM := VmRSS (Linux >= 4.0)
      if (clear) m.baseline_kb = proc_status_kb("VmHWM:");
    }
    measure(c, s, p, y_ref, o, m);
    if (m.baseline_kb >= 0) m.peak_kb = proc_status_kb("VmHWM:");
    const char* data = reinterpret_cast<const char*>(&m);
    std::size_t left = sizeof m;
    while (left > 0) {
      const ssize_t n = ::write(fds[1], data, left);
      if (n <= 0) ::_exit(1);
      data += n;
      left -= static_cast<std::size_t>(n);
    }
    ::_exit(0);
  }
  ::close(fds[1]);
  char* data = reinterpret_cast<char*>(&m);
  std::size_t got = 0;
  while (got < sizeof m) {
    const ssize_t n = ::read(fds[0], data + got, sizeof m - got);
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (got != sizeof m || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    m = Measurement{};
    m.status = Measurement::failed;
    if (WIFSIGNALED(status))
      std::snprintf(m.message, sizeof m.message, "the measuring process died (signal %d)",
                    WTERMSIG(status));
    else
      std::snprintf(m.message, sizeof m.message, "the measuring process did not report");
  }
  m.message[sizeof m.message - 1] = '\0';
  return m;
}

// ---------------------------------------------------------------- results

struct Point {
  Setting setting;
  Measurement m;
  double median_s = nan, min_s = nan, max_s = nan;  ///< wall time
  double median_cpu_s = nan;
};

struct ContenderResult {
  const Contender* contender = nullptr;
  std::vector<Setting> settings;  ///< loose to tight (adaptive), large to small steps (fixed)
  std::vector<Point> points;      ///< one per setting
  std::string note;               ///< how the settings were chosen (fixed-step contenders)
};

/// The time to reach a target error.
struct TargetTime {
  bool reached = false;
  double seconds = nan;
  std::string how;
};

/// Log-log interpolation of (error, time) between the first pair of consecutive settings whose
/// errors bracket the target; without such a pair, the cheapest setting with error <= target.
TargetTime time_to_target(const ContenderResult& r, Real target) {
  std::vector<const Point*> pts;
  for (const auto& p : r.points)
    if (p.m.status == Measurement::ok && std::isfinite(p.m.error)) pts.push_back(&p);
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Point &a = *pts[i], &b = *pts[i + 1];
    if (a.m.error > target && b.m.error <= target && b.m.error > 0) {
      const double w = std::log(target / a.m.error) / std::log(b.m.error / a.m.error);
      TargetTime t{true, std::exp(std::log(a.median_s) + w * std::log(b.median_s / a.median_s)),
                   "interpolated " + a.setting.label() + ".." + b.setting.label()};
      return t;
    }
  }
  const Point* best = nullptr;
  for (const Point* p : pts)
    if (p->m.error <= target && (!best || p->median_s < best->median_s)) best = p;
  if (!best) return {false, nan, "not reached"};
  const bool fixed = std::isfinite(best->setting.h);
  const char* why = best != pts.front() ? " (cheapest with error <= target)"
                    : fixed             ? " (largest step tried, all below the target)"
                                        : " (loosest rtol tried, already below the target)";
  return {true, best->median_s, best->setting.label() + why};
}

std::string mib(long kb) {
  if (kb < 0) return "?";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", static_cast<double>(kb) / 1024.0);
  return buf;
}

std::string num(double x, const char* fmt = "%.3g") {
  if (!std::isfinite(x)) return "-";
  char buf[40];
  std::snprintf(buf, sizeof buf, fmt, x);
  return buf;
}

void print_header_row() {
  std::printf("%-13s %9s %9s %9s %9s %4s %7s %5s %8s %5s %6s %6s %7s %5s %9s %8s %8s\n", "setting",
              "median s", "min s", "max s", "cpu s", "runs", "steps", "fail", "rhs", "jac",
              "setups", "LU", "CG its", "fallb", "error", "peak MiB", "+MiB");
}

void print_point(const Point& pt) {
  const Measurement& m = pt.m;
  if (m.status != Measurement::ok) {
    std::printf("%-13s %s\n", pt.setting.label().c_str(), m.message);
    return;
  }
  const Counters& k = m.counters;
  std::printf(
      "%-13s %9s %9s %9s %9s %4d %7lld %5lld %8lld %5lld %6lld %6lld %7lld %5lld %9s %8s %8s\n",
      pt.setting.label().c_str(), num(pt.median_s, "%.4g").c_str(), num(pt.min_s, "%.4g").c_str(),
      num(pt.max_s, "%.4g").c_str(), num(pt.median_cpu_s, "%.4g").c_str(), m.runs,
      static_cast<long long>(k.steps), static_cast<long long>(k.failed),
      static_cast<long long>(k.rhs), static_cast<long long>(k.jac),
      static_cast<long long>(k.setups), static_cast<long long>(k.factorizations),
      static_cast<long long>(k.lin_iters), static_cast<long long>(k.fallbacks),
      num(m.error, "%.2e").c_str(), mib(m.peak_kb).c_str(),
      mib(m.peak_kb >= 0 ? m.peak_kb - m.baseline_kb : -1).c_str());
}

/// The fixed steps of rk4 or verlet: fractions of the predicted stability limit (or --X-dt),
/// each rounded down to divide the window.
std::vector<Setting> fixed_settings(const std::string& method, const ordo::Problem& p,
                                    const Options& o, const ordo::Spectrum* spectrum,
                                    std::string* note) {
  const std::optional<Real> given = method == "rk4" ? o.rk4_dt : o.verlet_dt;
  std::vector<Real> requested;
  char buf[256];
  if (given) {
    requested.push_back(*given);
    std::snprintf(buf, sizeof buf, "step from --%s-dt %.4g", method.c_str(), *given);
  } else {
    const auto stepper = ordo::make_stepper(method);
    const ordo::PredictedLimit limit = ordo::predict_h_max(*stepper, *spectrum);
    if (!limit.applicable || !limit.h_max) {
      *note = "no predicted stability limit (give --" + method + "-dt)";
      return {};
    }
    std::string fractions;
    for (Real f : o.dt_fractions) {
      requested.push_back(f * *limit.h_max);
      fractions += (fractions.empty() ? "" : ", ") + num(f, "%g");
    }
    std::snprintf(buf, sizeof buf,
                  "predicted stability limit h_max = %.4g (limiting eigenvalue %.4g%+.4gi, "
                  "spectrum at t0); steps at %s of it",
                  *limit.h_max, limit.limiting_eigenvalue.real(), limit.limiting_eigenvalue.imag(),
                  fractions.c_str());
  }
  *note = buf;
  std::vector<Setting> settings;
  const Real span = p.t_end - p.t0;
  for (Real h : requested) {
    Setting s;
    const Real steps = std::max<Real>(1, std::ceil(span / h * (1 - 1e-12)));
    s.h = span / steps;
    settings.push_back(s);
  }
  return settings;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse_options(argc, argv);

  ordo::Problem problem;
  try {
    problem = ordo::make_problem("membrane", {{"N", o.N}, {"k", o.k}, {"c", o.c}});
  } catch (const ordo::InputError& e) {
    fail_input(e.what());
  }
  problem.t_end = o.t_end;
  const Index n = problem.system->size();
  std::printf("membrane N=%s k=%s c=%s: %lld unknowns (%lld free particles), t in [%g, %g]\n",
              o.N.c_str(), o.k.c_str(), o.c.c_str(), static_cast<long long>(n),
              static_cast<long long>(n / 6), problem.t0, problem.t_end);
  {
    ordo::SparseMatrix J;
    problem.system->jacobian_pattern(J);
    std::printf("full Jacobian: %lld x %lld, %lld nonzeros\n", static_cast<long long>(n),
                static_cast<long long>(n), static_cast<long long>(J.nonZeros()));
  }
  std::fflush(stdout);  // the reference can take long: show what is being run first

  // The contenders, in --contenders order (default: all, raw last).
  std::vector<const Contender*> contenders;
  if (o.contenders.empty()) {
    for (const auto& c : all_contenders()) contenders.push_back(&c);
  } else {
    for (const auto& name : o.contenders)
      for (const auto& c : all_contenders())
        if (c.name == name) contenders.push_back(&c);
  }

  // The settings of every contender (rk4 and verlet: from the spectrum at t0).
  std::vector<ContenderResult> results;
  {
    std::optional<ordo::Spectrum> spectrum;
    for (const Contender* c : contenders) {
      ContenderResult r;
      r.contender = c;
      const bool fixed = !c->method.empty() && !ordo::method_info(c->method).adaptive;
      if (fixed) {
        const bool given = c->method == "rk4" ? o.rk4_dt.has_value() : o.verlet_dt.has_value();
        if (!given && !spectrum)
          spectrum = ordo::estimate_spectrum(*problem.system, problem.t0, problem.y0);
        r.settings =
            fixed_settings(c->method, problem, o, spectrum ? &*spectrum : nullptr, &r.note);
      } else {
        for (Real rtol : o.rtols) {
          Setting s;
          s.rtol = rtol;
          s.atol = o.atol_ratio * rtol;
          r.settings.push_back(s);
        }
      }
      results.push_back(std::move(r));
    }
  }

  // The reference, once, before and outside every timed run.
  ordo::ReferenceOptions ref;
  ref.kind = ordo::ReferenceKind::sundials;
  ref.method = "cvode-bdf";
  ref.linsol = ordo::parse_linear_solver(o.reference_linsol);
  ref.rtol = o.reference_rtol;
  ref.atol = 1e-3 * o.reference_rtol;
  Vector y_ref(n);
  {
    const double start = now_s();
    ordo::ReferenceSolution reference;
    try {
      reference = ordo::sundials_reference(problem, ref, {problem.t_end});
    } catch (const std::exception& e) {
      std::fprintf(stderr, "stiff_sheet_speedup: the reference failed: %s\n", e.what());
      return 1;
    }
    reference.state(problem.t_end, y_ref);
    std::printf("reference: %s, linsol %s; its estimated error (position) %.2e; %.3g s, untimed\n",
                reference.description().c_str(), std::string(ordo::to_string(ref.linsol)).c_str(),
                reference.accuracy().position, now_s() - start);
  }
  // The memory of the reference and spectrum runs back to the system: a child would otherwise
  // inherit it as resident and reuse it without raising its peak.
  ::malloc_trim(0);

  std::printf(
      "error: the largest distance of a free particle's position from the reference at t_end\n"
      "timed: building the solver and integrating to t_end; median of %d runs (a run of %g s or "
      "more is timed once), wall time (cpu s: the median CPU time, for information on a shared "
      "machine); adaptive: atol = %g rtol\n"
      "memory: peak resident set (VmHWM) of a forked child per setting; +MiB: above the child's "
      "resident set when it starts\n",
      o.repeat, o.budget_s, o.atol_ratio);

  for (ContenderResult& r : results) {
    const Contender* c = r.contender;
    std::printf("\n== %s: %s\n", c->name.c_str(), c->what.c_str());
    if (!r.note.empty()) std::printf("   %s\n", r.note.c_str());
    print_header_row();
    std::fflush(stdout);
    for (const Setting& s : r.settings) {
      Point pt;
      pt.setting = s;
      pt.m = measure_in_child(*c, s, problem, y_ref, o);
      if (pt.m.status == Measurement::ok && pt.m.runs > 0) {
        const std::vector<double> times(pt.m.times, pt.m.times + pt.m.runs);
        pt.median_s = ordo::median(times);
        pt.min_s = *std::min_element(times.begin(), times.end());
        pt.max_s = *std::max_element(times.begin(), times.end());
        pt.median_cpu_s = ordo::median(std::vector<double>(pt.m.cpu, pt.m.cpu + pt.m.runs));
      }
      print_point(pt);
      std::fflush(stdout);
      r.points.push_back(pt);
    }
    if (!r.points.empty() && r.points.back().m.status == Measurement::ok) {
      const Counters& k = r.points.back().m.counters;
      if (k.matrix_nnz > 0)
        std::printf("   matrix nonzeros %lld, LU nonzeros %lld (%s)\n",
                    static_cast<long long>(k.matrix_nnz), static_cast<long long>(k.factor_nnz),
                    r.points.back().setting.label().c_str());
    }
  }

  // Time to the target error, and the comparisons.
  const Real target = o.target_error;
  std::printf("\n== time to reach error %.2g (position at t_end)\n", target);
  std::printf("%-24s %12s %9s  %s\n", "contender", "seconds", "speed-up", "how");
  const ContenderResult* raw = nullptr;
  std::map<const ContenderResult*, TargetTime> at_target;
  for (const auto& r : results) {
    at_target[&r] = time_to_target(r, target);
    if (r.contender->family == Contender::Family::raw) raw = &r;
  }
  const TargetTime raw_t = raw ? at_target[raw] : TargetTime{};
  for (const auto& r : results) {
    const TargetTime& t = at_target[&r];
    const std::string ratio =
        raw_t.reached && t.reached && &r != raw ? num(raw_t.seconds / t.seconds, "%.2fx") : "-";
    std::printf("%-24s %12s %9s  %s\n", r.contender->name.c_str(),
                t.reached ? num(t.seconds, "%.4g").c_str() : "not reached", ratio.c_str(),
                t.how.c_str());
  }

  auto best_of = [&](Contender::Family family) -> const ContenderResult* {
    const ContenderResult* best = nullptr;
    for (const auto& r : results)
      if (r.contender->family == family && at_target[&r].reached &&
          (!best || at_target[&r].seconds < at_target[best].seconds))
        best = &r;
    return best;
  };
  const ContenderResult* best_implicit = best_of(Contender::Family::implicit_path);
  const ContenderResult* best_explicit = best_of(Contender::Family::explicit_path);
  std::printf("\n");
  if (!best_implicit) {
    std::printf("ordo's best implicit path: none reached error %.2g (or none was run)\n", target);
  } else {
    const double t = at_target[best_implicit].seconds;
    std::printf("ordo's best implicit path: %s, %.4g s\n", best_implicit->contender->name.c_str(),
                t);
    if (!raw)
      std::printf("speed-up over raw-cvode-klu-defaults: not measured (not in --contenders)\n");
    else if (!raw_t.reached)
      std::printf("speed-up over raw-cvode-klu-defaults: raw not reached\n");
    else
      std::printf("speed-up over raw-cvode-klu-defaults: %.2fx (issue: at least 3x: %s)\n",
                  raw_t.seconds / t, raw_t.seconds / t >= 3 ? "met" : "not met");
    if (!best_explicit)
      std::printf("best explicit method: none reached error %.2g (or none run)\n", target);
    else {
      const double te = at_target[best_explicit].seconds;
      std::printf("best explicit method: %s, %.4g s; the implicit path is %s (%.2fx)\n",
                  best_explicit->contender->name.c_str(), te, t < te ? "faster" : "not faster",
                  te / t);
    }
  }

  // Memory: the largest peak of each contender over its settings.
  std::printf(
      "\n== peak memory (largest over the settings; +MiB above the child's starting resident "
      "set)\n");
  std::map<std::string, long> growth;
  for (const auto& r : results) {
    long peak = -1, plus = -1;
    for (const auto& pt : r.points)
      if (pt.m.status == Measurement::ok && pt.m.peak_kb >= 0) {
        peak = std::max(peak, pt.m.peak_kb);
        plus = std::max(plus, pt.m.peak_kb - pt.m.baseline_kb);
      }
    growth[r.contender->name] = plus;
    std::printf("%-24s %10s MiB %10s +MiB\n", r.contender->name.c_str(), mib(peak).c_str(),
                mib(plus).c_str());
  }
  if (growth.count("cvode-bdf+klu") && growth["cvode-bdf+klu"] >= 0)
    for (const char* reduced : {"cvode-bdf+reduced-klu", "cvode-bdf+reduced-cg"})
      if (growth.count(reduced) && growth[reduced] >= 0)
        std::printf("%s below the full-Jacobian path (cvode-bdf+klu): %s\n", reduced,
                    growth[reduced] < growth["cvode-bdf+klu"] ? "yes" : "no");
  return 0;
}
