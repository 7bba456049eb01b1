// SPDX-License-Identifier: BSD-3-Clause
// The precise reference: Gragg-Bulirsch-Stoer extrapolation (order 12) in extended precision at
// fixed steps below the stability limit, checked by runs at 2x and 4x the step.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"
#include "ordo/studies/reference_solution.hpp"
#include "ordo/studies/spectrum.hpp"
#include "studies/reference_detail.hpp"
#include "studies/study_setup.hpp"
#include "studies/worker_pool.hpp"

namespace ordo {
namespace {

// Measured (harmonic, kepler, rope; docs/convergence.md): 8 columns (order 16) amplify the
// round-off of the table by their Lebesgue constant 119, 6 columns by 26 at 37 evaluations a
// step; odd column counts have almost no imaginary-axis stability (|z| <= 0.44 for 5).
constexpr int columns = 6;                             // n_j = 2, 4, ..., 12
constexpr int order = 2 * columns;                     // of the extrapolated value T_kk: 12
constexpr int evals_per_step = 1 + columns * columns;  // f(y_n) shared: 1 + sum (n_j - 1)
// h lambda_max of the finest run: the top mode's local error |R(iz) - e^{iz}| is 1e-15 at 0.35
// and 2e-12 at 0.7 (2h); the 4h run at 1.4 is well inside the stability bound 3.3.
constexpr Real step_z = 0.35;
constexpr Real target_relative = 1e-14;    // the wanted estimate, times the solution's size
constexpr int min_order_seen = order - 4;  // a decay of 2^8 per halving or more
constexpr int max_halvings = 4;
// Round-off of n steps: a random walk of a few ulps of the state per step (measured on harmonic,
// kepler and rope: the h and 2h runs at round-off differ by up to 6 eps sqrt(n) |y|).
constexpr Real round_off_ulps = 8;
// The budget of a reference: f evaluations times the state's size over all runs (about 10 ns
// each for the scenes with the extended-precision vector work, measured on cloth N=16: some
// 30 s on one core). Above it the SUNDIALS reference is used.
constexpr Real work_budget = 3e9;
constexpr Real eps = std::numeric_limits<Real>::epsilon();

/// Extended precision (x87 80-bit on x86-64: 64-bit mantissa) for the state, the increments and
/// the extrapolation table; f itself is evaluated in double at the state rounded once.
using Wide = long double;
using WideVector = Eigen::Matrix<Wide, Eigen::Dynamic, 1>;

/// One Gragg-Bulirsch-Stoer step on the increment, in extended precision.
class GbsStepper {
 public:
  explicit GbsStepper(Index n) : point_(n), f_(n), f0_(n), u_prev_(n), u_(n), next_(n) {
    for (auto& column : table_) column.resize(n);
  }

  /// y <- y + T_kk, the extrapolated increment over [t, t + H].
  void step(const OdeSystem& sys, Real t, Real H, WideVector& y) {
    point_ = y.cast<Real>();
    sys.rhs(t, point_, f_);
    f0_ = f_.cast<Wide>();
    for (int j = 0; j < columns; ++j) {
      const int n = 2 * (j + 1);
      const Wide h = static_cast<Wide>(H) / n;
      u_prev_.setZero();
      u_ = h * f0_;
      for (int i = 1; i < n; ++i) {  // u_{i+1} = u_{i-1} + 2 h f(y + u_i)
        point_ = (y + u_).cast<Real>();
        sys.rhs(t + static_cast<Real>(i * h), point_, f_);
        u_prev_ += 2 * h * f_.cast<Wide>();
        u_.swap(u_prev_);
      }
      extrapolate(j);
    }
    y += table_[static_cast<std::size_t>(columns - 1)];
  }

 private:
  /// Aitken-Neville in h^2: table_[l] holds T_{j-1,l} on entry and T_{j,l} on return.
  void extrapolate(int j) {
    for (int l = 1; l <= j; ++l) {
      const Wide ratio = static_cast<Wide>(j + 1) / static_cast<Wide>(j + 1 - l);  // n_j/n_{j-l}
      auto& previous = table_[static_cast<std::size_t>(l - 1)];
      next_ = u_ + (u_ - previous) / (ratio * ratio - 1);
      previous = u_;
      u_.swap(next_);
    }
    table_[static_cast<std::size_t>(j)] = u_;
  }

  Vector point_, f_;
  WideVector f0_, u_prev_, u_, next_;
  std::array<WideVector, columns> table_;
};

/// The plan of a run: steps per interval between the times (coarsest run) and their multiple.
struct StepPlan {
  std::vector<Real> times;                 // landed on, t_end last
  std::vector<std::int64_t> coarse_steps;  // of the 4h run, per interval from t0
  std::int64_t total(int multiple) const {
    std::int64_t n = 0;
    for (auto m : coarse_steps) n += m * multiple;
    return n;
  }
};

StepPlan plan_steps(Real t0, std::vector<Real> times, Real coarse_h) {
  StepPlan plan{std::move(times), {}};
  Real from = t0;
  for (Real t : plan.times) {
    plan.coarse_steps.push_back(std::max<std::int64_t>(
        1, static_cast<std::int64_t>(std::ceil((t - from) / coarse_h * (1 - 1e-12)))));
    from = t;
  }
  return plan;
}

/// The states at plan.times of the run with multiple x the coarse steps, from y0.
std::vector<Vector> run_gbs(const Problem& problem, const StepPlan& plan, int multiple,
                            const Vector& y0) {
  GbsStepper stepper(y0.size());
  WideVector y = y0.cast<Wide>();
  std::vector<Vector> states;
  Real from = problem.t0;
  for (std::size_t k = 0; k < plan.times.size(); ++k) {
    const std::int64_t n = plan.coarse_steps[k] * multiple;
    const Real h = (plan.times[k] - from) / static_cast<Real>(n);
    for (std::int64_t i = 0; i < n; ++i)  // times from + i h (never t += h)
      stepper.step(*problem.system, from + static_cast<Real>(i) * h, h, y);
    states.push_back(y.cast<Real>());
    if (!states.back().allFinite())
      throw SolverError("precise reference: the state became non-finite at t = " +
                        format_number(plan.times[k], 6));
    from = plan.times[k];
  }
  return states;
}

Real lambda_max_at(const Problem& problem, Real t, ConstVectorRef y) {
  const Real lambda = estimate_spectrum(*problem.system, t, y).lambda_max;
  return std::isfinite(lambda) ? lambda : 0;
}

/// Runs at 4h, 2h and h (multiples 1, 2, 4 of the plan; 2h from a y0 perturbed by 1 ulp, so a
/// mode that amplifies round-off shows in the estimate), in parallel on instances when asked.
struct RunSet {
  std::vector<std::vector<Vector>> states;  // [0] 4h, [1] 2h, [2] h
};

RunSet run_three(const Problem& problem, const StepPlan& plan, bool parallel,
                 std::vector<Vector> coarse = {}) {
  RunSet r;
  r.states.resize(3);
  r.states[0] = std::move(coarse);
  const std::size_t workers = parallel ? 2 : 1;
  const std::vector<Problem> instances = detail::worker_instances(problem, workers);
  const Vector y_check = detail::perturbed(problem.y0, eps, eps);
  // task 0 the finest run (4/7 of the work) first, so two workers share it evenly
  detail::for_each_task(3, workers, [&](std::size_t task, std::size_t worker) {
    const Problem& p = instances[worker];
    if (task == 0) r.states[2] = run_gbs(p, plan, 4, p.y0);
    if (task == 1) r.states[1] = run_gbs(p, plan, 2, y_check);
    if (task == 2 && r.states[0].empty()) r.states[0] = run_gbs(p, plan, 1, p.y0);
  });
  return r;
}

/// The outcome of one set of runs against the theory.
struct Check {
  Real d_coarse = 0, d_fine = 0;  // max_times differences 4h-2h and 2h-h
  Real floor = 0, target = 0;     // round-off of the h run; the wanted estimate
  Real observed_order() const { return std::log2(d_coarse / d_fine); }
  bool at_round_off() const { return d_fine <= floor; }
  bool decays() const { return at_round_off() || observed_order() >= min_order_seen; }
  bool done() const { return at_round_off() || (decays() && d_fine <= target); }
  std::string text() const {
    const std::string diffs = "differences " + format_number(d_coarse, 3) + " (4h-2h), " +
                              format_number(d_fine, 3) + " (2h-h)";
    if (at_round_off()) return diffs + ": at round-off (<= " + format_number(floor, 3) + ")";
    if (decays())
      return diffs + ": decaying at order " + format_number(observed_order(), 3) +
             (done() ? "" : ", still above 1e-14 of the solution's size");
    return diffs + ": CHECK FAILED, the difference does not decay as order " +
           std::to_string(order) + " (observed " + format_measured(observed_order(), 3) +
           ") nor is it at round-off" +
           (observed_order() < 0 ? " (it grows: the problem amplifies the 1-ulp perturbation of "
                                   "y0 of the 2h run, so no reference is more accurate)"
                                 : "");
  }
};

Check check_runs(const Problem& problem, const RunSet& r, const StepPlan& plan) {
  Check c;
  for (std::size_t i = 0; i < plan.times.size(); ++i) {
    c.d_coarse = std::max(c.d_coarse, measure_error(problem, r.states[0][i], r.states[1][i]));
    c.d_fine = std::max(c.d_fine, measure_error(problem, r.states[1][i], r.states[2][i]));
  }
  const Real scale = detail::solution_scale(problem, default_norm(problem), r.states[2].back());
  c.floor = round_off_ulps * eps * std::sqrt(static_cast<Real>(plan.total(4))) * scale;
  c.target = target_relative * scale;
  return c;
}

ReferenceSolution fall_back(const Problem& problem, const ReferenceOptions& options,
                            std::vector<Real> times, bool parallel, const std::string& why) {
  ReferenceSolution r = sundials_reference(problem, options, std::move(times), parallel);
  r.set_description("sundials (the precise reference " + why + "): " + r.description());
  return r;
}

}  // namespace

ReferenceSolution precise_reference(const Problem& problem, const ReferenceOptions& options,
                                    std::vector<Real> times, bool parallel) {
  times = detail::clean_times(std::move(times), problem.t0, problem.t_end);
  const Real span = problem.t_end - problem.t0;
  const Index size = problem.system->size();
  Real lambda = lambda_max_at(problem, problem.t0, problem.y0);
  auto plan_for = [&](Real l) {
    return plan_steps(problem.t0, times, 4 * std::min(step_z / l, span / 8));
  };
  auto too_costly = [&](const StepPlan& p) {
    return static_cast<Real>(p.total(7)) * evals_per_step * static_cast<Real>(size) > work_budget;
  };
  auto too_stiff = [&](const StepPlan& p) {
    return fall_back(problem, options, times, parallel,
                     "would need " + std::to_string(p.total(4)) + " steps of order " +
                         std::to_string(order) + " at lambda_max " + format_number(lambda, 3));
  };
  StepPlan plan = plan_for(lambda);
  if (too_costly(plan)) return too_stiff(plan);
  try {
    // The spectrum along the way: the coarse run's end state may be stiffer than y0.
    std::vector<Vector> coarse = run_gbs(problem, plan, 1, problem.y0);
    const Real lambda_end = lambda_max_at(problem, problem.t_end, coarse.back());
    if (lambda_end > 1.05 * lambda) {
      lambda = lambda_end;
      plan = plan_for(lambda);
      coarse.clear();
      if (too_costly(plan)) return too_stiff(plan);
    }
    RunSet runs = run_three(problem, plan, parallel, std::move(coarse));
    Check check = check_runs(problem, runs, plan);
    for (int halving = 0; halving < max_halvings && !check.done(); ++halving) {
      StepPlan finer = plan;
      for (auto& m : finer.coarse_steps) m *= 2;
      if (too_costly(finer)) break;
      plan = finer;  // the old 2h run (from the perturbed y0) is the new 4h one
      runs = run_three(problem, plan, parallel, std::move(runs.states[1]));
      const Real previous = check.d_fine;
      check = check_runs(problem, runs, plan);
      if (!(check.d_fine < previous / 2)) break;  // halving no longer helps: amplified round-off
    }
    const Real mean_h = span / static_cast<Real>(plan.total(4));  // of the h run
    std::string description = "Gragg-Bulirsch-Stoer order " + std::to_string(order) + ", " +
                              std::to_string(plan.total(4)) + " steps (mean h " +
                              format_number(mean_h, 3) + ", h lambda_max " +
                              format_number(mean_h * lambda, 2) +
                              "), checked against 2h and 4h: " + check.text();
    const ErrorMeasures accuracy =
        detail::run_differences(problem, runs.states[1], runs.states[2], options.error_floors);
    ReferenceSolution r = ReferenceSolution::from_states(
        ReferenceKind::precise, std::move(description), times, std::move(runs.states[2]));
    r.set_accuracy(accuracy);
    return r;
  } catch (const SolverError& e) {
    return fall_back(problem, options, times, parallel, std::string("failed: ") + e.what());
  }
}

ReferenceSolution with_estimated_accuracy(const Problem& problem, const ReferenceOptions& options,
                                          ReferenceSolution file, const std::vector<Real>& times,
                                          bool parallel) {
  ErrorMeasures accuracy;
  if (!std::isnan(options.file_error)) {
    accuracy.max = accuracy.wrms = accuracy.max_times = options.file_error;
    if (problem.measure == ErrorMeasure::particle_position) accuracy.position = options.file_error;
    file.set_accuracy(accuracy);
    file.set_description(file.description() + " (estimated error " +
                         format_number(options.file_error, 3) + ", given by --reference-error)");
    return file;
  }
  std::vector<Real> needed;  // the study's times that the file has (t_end it must have)
  for (Real t : times)
    if (file.has(t)) needed.push_back(t);
  const ReferenceSolution check = precise_reference(problem, options, needed, parallel);
  std::vector<Vector> from_file;
  for (Real t : check.times()) {
    Vector y(problem.system->size());
    if (!file.state(t, y))
      throw OptionError("reference", "the file has no state at t = " + format_number(t, 17));
    from_file.push_back(std::move(y));
  }
  accuracy = detail::run_differences(problem, from_file, check.states(), options.error_floors);
  const ErrorMeasures& own = check.accuracy();
  accuracy.max += own.max;
  accuracy.wrms += own.wrms;
  accuracy.max_times += own.max_times;
  accuracy.position += own.position;  // NaN stays NaN for problems without positions
  file.set_accuracy(accuracy);
  file.set_description(file.description() + " (estimated error: its difference to ordo's " +
                       check.description() + "; plus that one's estimate)");
  return file;
}

}  // namespace ordo
