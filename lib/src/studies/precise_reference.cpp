// SPDX-License-Identifier: BSD-3-Clause
// The precise reference: Gragg-Bulirsch-Stoer extrapolation (order 12) in extended precision at
// fixed steps below the stability limit, checked by runs at 2x and 4x the step and by a run from a
// perturbed start.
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
// h lambda_max of the first finest run: the top mode's local error |R(iz) - e^{iz}| is 2e-12 at
// 0.7 and 1e-15 at 0.35, but the stiff modes of a scene carry little of its motion, so the check
// decides: the step is halved while the estimate is above the target (the rope at k = 1e3 needs
// one halving, the membrane none, half the cost of starting at 0.35). The 4h run at 2.8 stays
// inside the stability bound 3.3 of six columns; a decay faster than order + 4 (a 4h run near
// its bound) does not count as confirmed.
constexpr Real step_z = 0.7;
constexpr Real target_relative = 1e-14;    // the wanted estimate, times the solution's size
constexpr int min_order_seen = order - 4;  // a decay of 2^8 per halving or more
constexpr int max_halvings = 4;
// The budget of a reference: f evaluations times the state's size over all four runs (with the
// extended-precision vector work and the Jacobian correction about 8 ns each, measured on
// membrane N = 32, the largest default scene that stays under it: 5.1e9, some 40 s on one core).
// Above it the SUNDIALS reference is used.
constexpr Real work_budget = 6e9;
constexpr Real eps = std::numeric_limits<Real>::epsilon();

/// Extended precision (x87 80-bit on x86-64: 64-bit mantissa) for the state, the increments and
/// the extrapolation table; f itself is evaluated in double at the state rounded once.
using Wide = long double;
using WideVector = Eigen::Matrix<Wide, Eigen::Dynamic, 1>;

/// One Gragg-Bulirsch-Stoer step on the increment, in extended precision.
///
/// f sees the state rounded to double, and on stiff springs that rounding is what limits the
/// reference: a position rounded by eps |x| moves the spring force by k eps |x| (rope k = 1e3:
/// a difference of 3e-14 between the h and 2h runs). With an analytic Jacobian the rounding is
/// put back to first order, f(y) ~ f(fl(y)) + J (y - fl(y)), J taken once per step at its start
/// (J changes by O(H) within the step: the neglected part is O(H |J'| eps |y|)).
class GbsStepper {
 public:
  GbsStepper(const OdeSystem& sys, Index n)
      : point_(n),
        f_(n),
        rest_(n),
        f0_(n),
        u_prev_(n),
        u_(n),
        next_(n),
        corrects_(sys.has_jacobian()) {
    for (auto& column : table_) column.resize(n);
    if (corrects_) sys.jacobian_pattern(jacobian_);
  }

  /// y <- y + T_kk, the extrapolated increment over [t, t + H].
  void step(const OdeSystem& sys, Real t, Real H, WideVector& y) {
    point_ = y.cast<Real>();
    if (corrects_) {
      // A pattern that follows the state is taken at this point (allocating only then).
      if (sys.jacobian_pattern_varies()) sys.jacobian_pattern_at(t, point_, jacobian_);
      sys.jacobian(t, point_, jacobian_);
    }
    f0_ = rhs_at(sys, t, y);
    for (int j = 0; j < columns; ++j) {
      const int n = 2 * (j + 1);
      const Wide h = static_cast<Wide>(H) / n;
      u_prev_.setZero();
      u_ = h * f0_;
      for (int i = 1; i < n; ++i) {  // u_{i+1} = u_{i-1} + 2 h f(y + u_i)
        u_prev_ += 2 * h * rhs_at(sys, t + static_cast<Real>(i * h), y + u_);
        u_.swap(u_prev_);
      }
      extrapolate(j);
    }
    y += table_[static_cast<std::size_t>(columns - 1)];
  }

 private:
  /// f at a wide state: f(fl(y)), plus J (y - fl(y)) with a Jacobian.
  template <class Wides>
  WideVector rhs_at(const OdeSystem& sys, Real t, const Wides& y) {
    point_ = y.template cast<Real>();
    sys.rhs(t, point_, f_);
    if (corrects_) {
      rest_ = (y - point_.cast<Wide>()).template cast<Real>();
      f_.noalias() += jacobian_ * rest_;
    }
    return f_.cast<Wide>();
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

  Vector point_, f_, rest_;
  WideVector f0_, u_prev_, u_, next_;
  std::array<WideVector, columns> table_;
  bool corrects_;
  SparseMatrix jacobian_;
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
  GbsStepper stepper(*problem.system, y0.size());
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

/// Runs at 4h, 2h, h (multiples 1, 2, 4 of the plan, from y0) and h again from y0 perturbed by
/// 1 ulp: the three steps show the truncation error's decay, the two h runs the round-off (and
/// how much the problem amplifies a perturbation), each measured rather than assumed. In
/// parallel on instances when asked.
struct RunSet {
  std::vector<std::vector<Vector>> states;  // [0] 4h, [1] 2h, [2] h, [3] h from the perturbed y0
};

RunSet run_four(const Problem& problem, const StepPlan& plan, bool parallel,
                std::vector<Vector> coarse = {}) {
  RunSet r;
  r.states.resize(4);
  r.states[0] = std::move(coarse);
  const std::size_t workers = parallel ? 2 : 1;
  const std::vector<Problem> instances = detail::worker_instances(problem, workers);
  const Vector y_check = detail::perturbed(problem.y0, eps, eps);
  // the two finest runs (8/11 of the work) first, so two workers share the work evenly
  detail::for_each_task(4, workers, [&](std::size_t task, std::size_t worker) {
    const Problem& p = instances[worker];
    if (task == 0) r.states[2] = run_gbs(p, plan, 4, p.y0);
    if (task == 1) r.states[3] = run_gbs(p, plan, 4, y_check);
    if (task == 2) r.states[1] = run_gbs(p, plan, 2, p.y0);
    if (task == 3 && r.states[0].empty()) r.states[0] = run_gbs(p, plan, 1, p.y0);
  });
  return r;
}

/// The outcome of one set of runs against the theory.
struct Check {
  Real d_coarse = 0, d_fine = 0;  // max_times differences 4h-2h and 2h-h
  Real d_noise = 0;               // h against h from the perturbed y0: the round-off
  Real target = 0;                // the wanted estimate
  Real observed_order() const { return std::log2(d_coarse / d_fine); }
  /// 2h-h no larger than twice the round-off measured between the h runs.
  bool at_round_off() const { return d_fine <= 2 * d_noise; }
  /// The decay confirms the order: between min_order_seen and order + 4 (faster means the 4h
  /// run is not yet asymptotic, e.g. near its stability bound), or 2h-h is at round-off.
  bool decays() const {
    const Real p = observed_order();
    return at_round_off() || (p >= min_order_seen && p <= order + 4);
  }
  /// The h run's truncation error over its 2h one's: 2^-p, p the observed order up to the
  /// method's (Richardson: e_h ~ d_fine / (2^p - 1)); 1 when the decay is not confirmed.
  Real truncation_factor() const {
    if (!decays()) return 1;
    const Real p = std::min<Real>(order, std::max<Real>(min_order_seen, observed_order()));
    return 1 / (std::exp2(p) - 1);
  }
  Real estimate() const { return truncation_factor() * d_fine + d_noise; }
  bool done() const { return decays() && estimate() <= target; }
  std::string text() const {
    const std::string diffs = "differences " + format_number(d_coarse, 3) + " (4h-2h), " +
                              format_number(d_fine, 3) + " (2h-h), " + format_number(d_noise, 3) +
                              " (h from y0 perturbed by 1 ulp)";
    if (!decays())
      return diffs + ": CHECK FAILED, the difference does not decay as order " +
             std::to_string(order) + " (observed " + format_measured(observed_order(), 3) +
             ") nor is it at round-off" +
             (d_noise >= d_fine ? " (the problem amplifies the 1-ulp perturbation of y0, so no "
                                  "reference is more accurate)"
                                : "");
    const std::string estimate_text = "; estimate " + format_number(estimate(), 3) +
                                      " = truncation " +
                                      format_number(truncation_factor() * d_fine, 3) +
                                      " + round-off " + format_number(d_noise, 3);
    return diffs +
           (at_round_off() ? ": 2h-h at round-off"
                           : ": decaying at order " + format_number(observed_order(), 3)) +
           estimate_text +
           (done() ? ""
            : d_noise > truncation_factor() * d_fine
                ? ", above 1e-14 of the solution's size: the problem amplifies a 1-ulp "
                  "perturbation of y0 to that, so no reference is more accurate"
                : ", above 1e-14 of the solution's size");
  }
};

Check check_runs(const Problem& problem, const RunSet& r, const StepPlan& plan) {
  Check c;
  for (std::size_t i = 0; i < plan.times.size(); ++i) {
    c.d_coarse = std::max(c.d_coarse, measure_error(problem, r.states[0][i], r.states[1][i]));
    c.d_fine = std::max(c.d_fine, measure_error(problem, r.states[1][i], r.states[2][i]));
    c.d_noise = std::max(c.d_noise, measure_error(problem, r.states[3][i], r.states[2][i]));
  }
  const Real scale = detail::solution_scale(problem, default_norm(problem), r.states[2].back());
  c.target = target_relative * scale;
  return c;
}

/// The h run's estimated error per measure: the truncation part (the 2h-h difference times the
/// check's factor) plus the round-off part (the two h runs' difference).
ErrorMeasures estimated_accuracy(const Problem& problem, const RunSet& r, const Check& check,
                                 ConstVectorRef floors) {
  const ErrorMeasures fine = detail::run_differences(problem, r.states[1], r.states[2], floors);
  const ErrorMeasures noise = detail::run_differences(problem, r.states[3], r.states[2], floors);
  const Real f = check.truncation_factor();
  ErrorMeasures e = fine;
  e.max = f * fine.max + noise.max;
  e.wrms = f * fine.wrms + noise.wrms;
  e.max_times = f * fine.max_times + noise.max_times;
  e.position = f * fine.position + noise.position;  // NaN stays NaN without positions
  e.scd = std::min(fine.scd, noise.scd);            // digits of agreement: the lower bounds them
  return e;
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
    return static_cast<Real>(p.total(11)) * evals_per_step * static_cast<Real>(size) > work_budget;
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
    RunSet runs = run_four(problem, plan, parallel, std::move(coarse));
    Check check = check_runs(problem, runs, plan);
    for (int halving = 0; halving < max_halvings && !check.done(); ++halving) {
      StepPlan finer = plan;
      for (auto& m : finer.coarse_steps) m *= 2;
      if (too_costly(finer)) break;
      plan = finer;  // the old 2h run is the new 4h one
      runs = run_four(problem, plan, parallel, std::move(runs.states[1]));
      const Real previous = check.estimate();
      check = check_runs(problem, runs, plan);
      if (!(check.estimate() < previous / 2)) break;  // halving no longer helps: round-off
    }
    const Real mean_h = span / static_cast<Real>(plan.total(4));  // of the h run
    std::string description = "Gragg-Bulirsch-Stoer order " + std::to_string(order) + ", " +
                              std::to_string(plan.total(4)) + " steps (mean h " +
                              format_number(mean_h, 3) + ", h lambda_max " +
                              format_number(mean_h * lambda, 2) +
                              "), checked against 2h, 4h and a perturbed start: " + check.text();
    const ErrorMeasures accuracy = estimated_accuracy(problem, runs, check, options.error_floors);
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
