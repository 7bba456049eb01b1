// SPDX-License-Identifier: BSD-3-Clause
// Work-precision studies: each method at a sweep of steps (fixed-step methods) or tolerances
// (adaptive ones), its error against one reference (measured as a convergence study measures it)
// and its cost: wall time as the median of R repeats after W warm-ups, counters and peak memory.
// Then the Pareto front over all points and the cheapest point reaching a target error.
// How it is measured: docs/bench.md.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ordo/problems/problem.hpp"
#include "ordo/studies/error_norms.hpp"
#include "ordo/studies/reference_solution.hpp"

namespace ordo {

/// @brief The accuracy axis of a work-precision diagram: the final-time error, or the largest
/// drift of the energy or of one invariant over the output times (symplectic-method studies
/// plot max |H - H0|).
struct AccuracyAxis {
  enum class Kind { error, energy, invariant };
  Kind kind = Kind::error;
  std::string invariant{};  ///< Kind::invariant: its name (Problem::invariants)

  /// @brief Parses "error", "energy" or "invariant:NAME".
  /// @throws OptionError on "accuracy" for anything else
  static AccuracyAxis parse(const std::string& text);
};
/// "error", "energy" or "invariant:NAME" (what parse() reads).
std::string to_string(const AccuracyAxis& axis);

/// @brief How the cheapest answer is confirmed (docs/bench.md, "Ties"): after the study, the close
/// contenders at the target are timed again, interleaved, until the confidence intervals of their
/// medians separate by more than the margin, or the budget is spent; then they are a tie.
struct TieOptions {
  /// Rounds at most (one timed run of every contender each). Fewer than
  /// min_sample_for_interval(level) (6 at 0.95) cannot separate anything: two or more methods at
  /// the target are then a tie. 0: no confirmation runs.
  int max_rounds = 128;
  double budget_s = 10;  ///< wall time of one confirmation, warm-ups included (checked per round)
  double level = 0.95;   ///< of each median's interval
  /// Practical equivalence: A is cheaper than B only when hi_A (1 + margin) < lo_B, so that
  /// differences of a few percent (the run-to-run drift of a shared machine) are never called.
  double margin = 0.05;
  /// The contenders: the best and the runner-up, and every other method whose study median is at
  /// most contender_factor times the best's.
  double contender_factor = 3;

  /// @throws OptionError on "tie_rounds" (in [0, 100000]), "tie_budget" (> 0), "tie_level" (in
  ///         (0, 1)), "tie_margin" (in [0, 1]) or "tie_contender_factor" (>= 1)
  void validate() const;
};

/// @brief What a work-precision study does.
struct WorkPrecisionOptions {
  std::vector<std::string> methods;  ///< registry names, in report order
  std::vector<Real> steps;           ///< fixed-step methods: requested h; empty: default_steps()
  std::vector<Real> tolerances;      ///< adaptive methods: rtol; empty: default_tolerances()
  Real atol_ratio = 1;               ///< adaptive methods: atol = atol_ratio * rtol (as converge)
  Vector atol_ratios;  ///< per component, as ConvergenceOptions::atol_ratios (empty: atol_ratio)
  std::optional<Real> t_end;      ///< replaces the problem's t_end
  ReferenceOptions reference;     ///< analytic, sundials or file (not richardson)
  std::optional<ErrorNorm> norm;  ///< final-time measure; default: default_norm(problem)
  /// The diagram's accuracy axis (WorkPrecisionPoint::accuracy): the Pareto front, the target and
  /// the cheapest points use it. A drift needs the problem's energy or that invariant
  /// (OptionError on "accuracy" before any run).
  AccuracyAxis accuracy;
  /// Output times (equally spaced, the last at t_end) of the untimed drift run: a problem with
  /// an energy or invariants is run once more per setting with RunOptions::output_times, outside
  /// the timed region, for the largest drifts over these times. 0: no drift run (drifts NaN;
  /// only with the error as the accuracy axis).
  int output_times = 10;
  /// Method options shared by the methods (linear solver, ordering, Newton, table, max order);
  /// each method takes the fields it has (options_for()); h, rtol, atol and max_steps are the
  /// study's.
  IntegratorOptions method_options;
  int repeat = 3;  ///< timed runs per setting (the median is reported)
  int warmup = 1;  ///< untimed runs before them
  /// A setting whose first run takes >= budget_s seconds is timed by that run alone (runs = 1):
  /// first-run effects are noise at that length, and the sweep stays affordable.
  double budget_s = 2;
  std::optional<Real> target_error;  ///< default: geometric mean of the smallest and largest error
  TieOptions ties;                   ///< the confirmation of the cheapest answer
  Real tolerance_margin = 1e3;       ///< omit an adaptive point with error > margin * rtol * scale
  /// Step budget of one run (accepted + failed steps); the cost guard of long sweeps. A fixed-step
  /// setting needing more steps is not run; an adaptive run that exhausts it is omitted.
  std::int64_t max_steps = 10'000'000;
  bool isolate = true;  ///< measure each setting in a forked child (honest peak_rss_kb)
  /// Threads for the untimed work: the default steps' spectrum estimates, the reference's two
  /// runs and (crossover) the grid points' preparation, each thread on its own instance
  /// (Problem::rebuild). The timed runs run one at a time on the calling thread while no worker
  /// is busy, so they never share a core; results do not depend on jobs (timings aside).
  int jobs = 1;
  /// The clock of the timed region, seconds (tests inject one); default std::steady_clock.
  std::function<double()> clock;
  /// Called after each finished setting with (done, total).
  std::function<void(std::size_t, std::size_t)> progress;

  /// @brief Checks the values on their own (not against a problem).
  /// @throws OptionError naming the first bad field: "methods", "steps", "tolerances" (each in
  ///         (0, 1)), "atol_ratio", "t_end", "reference.*", "repeat", "warmup", "target_error",
  ///         "budget_s", "tolerance_margin", "max_steps", "jobs" (in [1, 256]), "norm" (not
  ///         max_times), "reference" (not richardson), "output_times" (>= 0), "accuracy" (a drift
  ///         with output_times 0), or as ties.validate().
  void validate() const;
  /// @return true when validate() would not throw; otherwise false with its what() in *why.
  bool is_valid(std::string* why) const;
};

/// @brief One (method, setting) measurement.
struct WorkPrecisionPoint {
  Real h = ErrorMeasures::none;      ///< fixed-step: the step used, span / round(span / h_req)
  Real rtol = ErrorMeasures::none;   ///< adaptive: the relative tolerance
  Real atol = ErrorMeasures::none;   ///< adaptive: the absolute tolerance (the largest component's)
  ErrorMeasures errors;              ///< every final-time measure
  Real error = ErrorMeasures::none;  ///< the selected final-time measure (errors.get(norm))
  /// max |E(t) - E(t0)| over the output times (NaN without an energy), from the untimed run
  Real energy_drift_max = ErrorMeasures::none;
  /// Per invariant (WorkPrecisionResult::invariants) max |I(t) - I(t0)| over the output times
  std::vector<Real> invariant_drift_max;
  /// The value on the accuracy axis (WorkPrecisionOptions::accuracy): error by default
  Real accuracy = ErrorMeasures::none;
  double median_s = 0, min_s = 0, max_s = 0;
  std::vector<double> times_s;  ///< the timed runs (repeat, or 1 over the budget), in run order
  std::int64_t steps = 0, failed_steps = 0, rhs_evals = 0, jac_evals = 0, lin_setups = 0,
               lin_solves = 0;
  long peak_rss_kb = -1;  ///< peak resident memory of the measuring process (-1: unknown)

  /// "dt=0.001" or "rtol=1e-06".
  std::string setting() const;
};

/// @brief The sweep of one method, and every setting it ran with.
struct MethodWorkPrecision {
  std::string method;
  bool adaptive = false;
  /// Every solver setting, as (key, value) text: kind, order, table, linear solver, controller,
  /// tolerances or steps, step budget, and what is left to the library's defaults.
  std::vector<std::pair<std::string, std::string>> settings;
  std::vector<WorkPrecisionPoint> points;  ///< kept points, coarse to fine
};

/// @brief Why a setting gave no point: a kind to test (OmittedSetting::reason is its sentence).
enum class Omission {
  not_run_over_budget,       ///< a fixed-step setting needs more steps than max_steps: not run
  not_run_budget_exhausted,  ///< a looser tolerance of the method exhausted it: not run
  budget_exhausted,          ///< the run exhausted max_steps
  solver_failed,             ///< the run threw (a SUNDIALS failure, a Newton failure, ...)
  diverged,                  ///< non-finite, or |y| > 1e8 max(1, |y0|), at t_end
  isolated_run_failed,       ///< the forked child of an isolated run died or sent no result
  no_finite_error,           ///< the error is not finite
  no_correct_digit,          ///< fixed step: error >= the solution's size
  misses_tolerance           ///< adaptive: error > tolerance_margin rtol scale
};
/// The stable word of a kind (bench JSON `omitted[].kind`): "not-run-over-budget",
/// "not-run-budget-exhausted", "budget-exhausted", "solver-failed", "diverged",
/// "isolated-run-failed", "no-finite-error", "no-correct-digit", "misses-tolerance".
std::string_view to_string(Omission kind);

/// @brief A setting that did not give a point, and why.
struct OmittedSetting {
  std::string method, setting;
  std::string reason;        ///< the sentence, with the numbers
  bool over_budget = false;  ///< over the step budget (max_steps): exhausted it, or not run
  Omission kind = Omission::solver_failed;  ///< the reason as a kind
};

/// @brief A point named by method and index (into MethodWorkPrecision::points).
struct PointRef {
  std::size_t method = 0, point = 0;
};

/// @brief An (error, time) pair for pareto_front() and cheapest_points().
struct Cost {
  Real error = 0;
  double seconds = 0;
  std::size_t group = 0;  ///< the method it belongs to
};

/// @brief A distribution-free confidence interval of a median from order statistics: for the
/// sorted sample x_(1) <= ... <= x_(n), [x_(l), x_(n+1-l)] with l the largest rank such that
/// P(Bin(n, 1/2) <= l - 1) <= (1 - level) / 2. Its coverage, 1 - 2 P(Bin(n, 1/2) <= l - 1), is at
/// least level for any continuous distribution of independent runs.
struct MedianInterval {
  double median = ErrorMeasures::none;
  double lo = ErrorMeasures::none, hi = ErrorMeasures::none;  ///< NaN: too few runs for the level
  double coverage = ErrorMeasures::none;                      ///< exact, >= level; NaN when none
  std::size_t runs = 0;
  bool valid() const { return !std::isnan(lo); }
};

/// @brief The interval of the median of sample at level (in (0, 1)); see MedianInterval.
MedianInterval median_interval(std::vector<double> sample, double level);

/// @brief The fewest runs that give a median interval at level: 6 at 0.95 (coverage 0.969).
std::size_t min_sample_for_interval(double level);

/// @brief The tie decision between contenders' timed runs.
struct TieDecision {
  std::vector<MedianInterval> intervals;  ///< per contender, in the order given
  /// The contenders: order[0] has the smallest median; then those tied with it (not separated),
  /// then the separated ones, each group by median (equal medians: the order given).
  std::vector<std::size_t> order;
  std::size_t tied = 0;  ///< order[0..tied) are tied for cheapest; 1: order[0] is cheaper
};

/// @brief Decides which contenders are tied with the fastest one: contender j is separated from
/// the fastest f when both intervals exist and hi_f (1 + margin) < lo_j; otherwise tied.
/// Deterministic; samples may differ in size.
TieDecision decide_tie(const std::vector<std::vector<double>>& samples, double level,
                       double margin);

/// @brief Why a confirmation stopped.
enum class TieStop {
  not_needed,  ///< fewer than two methods reach the target
  separated,   ///< the intervals separated (tied == 1)
  rounds,      ///< TieOptions::max_rounds run
  time         ///< TieOptions::budget_s spent
};
/// "not needed", "separated", "round budget spent", "time budget spent" (JSON
/// confirmation.stopped).
std::string_view to_string(TieStop stop);

/// @brief The cheapest answer at one target error and its confidence.
struct CheapestAnswer {
  Real target_error = ErrorMeasures::none;
  /// Per method its cheapest point reaching the target: the contenders first, in
  /// TieDecision::order (the tied ones, then the separated ones), then the other methods by
  /// study median. Empty: no method reaches the target.
  std::vector<PointRef> ranked;
  /// The confirmation runs of the contenders, ranked[0..contenders()), in that order: their
  /// times (seconds, in run order) and median intervals. Empty when not_needed.
  std::vector<std::vector<double>> times_s;
  std::vector<MedianInterval> intervals;
  std::size_t tied = 0;  ///< ranked[0..tied) are tied for cheapest (1: a clear answer; 0: none)
  int rounds = 0;        ///< confirmation rounds run
  double seconds = 0;    ///< wall time of the confirmation, warm-ups included
  TieStop stop = TieStop::not_needed;

  bool tie() const { return tied > 1; }
  std::size_t contenders() const { return intervals.size(); }
};

/// @brief Where a study's wall time went, in seconds of std::chrono::steady_clock; the timed runs
/// and warm-ups in those of the study's clock (WorkPrecisionOptions::clock, the same unless a
/// test injects one). The parts do not overlap; what is in none of them is other_s(): checks,
/// error measures, Pareto fronts, the plan's bookkeeping.
struct StudyTime {
  double wall_s = 0;          ///< the whole study, from the first check to the last answer
  double reference_s = 0;     ///< computing the reference (or taking it from a cache)
  double timed_s = 0;         ///< the timed runs: the settings' and the confirmation rounds'
  double warmup_s = 0;        ///< the warm-up runs before them
  double untimed_runs_s = 0;  ///< the untimed drift runs (energy and invariants at output times)
  double planning_s = 0;      ///< the default steps: the spectrum estimates of the stability limit
  /// Process isolation: forking, reporting and reaping the measuring children (the parent's wall
  /// time of each isolated measurement less the runs the child timed inside it).
  double isolation_s = 0;
  int references_cached = 0;  ///< references taken from ReferenceOptions::cache (0 or 1)

  /// wall_s less every part: the study's own overhead.
  double other_s() const {
    return wall_s - reference_s - timed_s - warmup_s - untimed_runs_s - planning_s - isolation_s;
  }
  /// Adds every part and the wall time of another study (a crossover's points).
  StudyTime& operator+=(const StudyTime& other);
};

/// @brief A whole study.
struct WorkPrecisionResult {
  std::string problem;
  Real t0 = 0, t_end = 1;
  ErrorNorm norm = ErrorNorm::max;
  AccuracyAxis accuracy;                ///< the axis of pareto, target_error and cheapest
  std::vector<std::string> invariants;  ///< the problem's invariants (Problem::invariants)
  int output_times = 0;                 ///< of the drift runs (0: no drift run, none to measure)
  ReferenceKind reference = ReferenceKind::analytic;
  std::string reference_description;
  ErrorMeasures reference_accuracy;
  Real scale = 1;  ///< size of the solution, as the convergence study computes it
  int repeat = 0, warmup = 0;
  TieOptions ties;  ///< of the answers' confirmation
  bool isolated = false;
  std::string peak_rss_method;  ///< how peak_rss_kb was measured
  std::vector<MethodWorkPrecision> methods;
  std::vector<OmittedSetting> omitted;
  std::vector<PointRef> pareto;  ///< by increasing median time (so decreasing accuracy value)
  Real target_error = ErrorMeasures::none;  ///< on the accuracy axis
  /// Per method its cheapest point reaching target_error, ranked (answers.front().ranked).
  std::vector<PointRef> cheapest;
  /// The confirmed answers: front() at target_error, then one per further target asked for
  /// (the crossover's other target errors).
  std::vector<CheapestAnswer> answers;
  std::vector<std::string> warnings;
  StudyTime time;  ///< where the wall time went (timings: not part of the study's answer)

  const WorkPrecisionPoint& at(const PointRef& r) const {
    return methods[r.method].points[r.point];
  }
  /// "to reach error E on P, the cheapest method is M at setting S, taking T s (95% CI A-B s,
  /// N runs); the next is ..."; "to reach error E on P, tie: M1 at S1 (...) and M2 at S2 (...),
  /// not separated after N interleaved rounds (why); the next is ..."; "energy drift E" or
  /// "<name> drift E" on those accuracy axes.
  std::string cheapest_sentence() const;
};

/// @brief The median (mean of the two middle values for an even count); NaN for none.
double median(std::vector<double> values);

/// @brief Indices of the non-dominated points: no other point has error <= and time <= with one
/// of them strictly smaller. Non-finite errors are never on the front. Sorted by time, then error.
std::vector<std::size_t> pareto_front(const std::vector<Cost>& points);

/// @brief For each group, its cheapest point with error <= target (ties: the smaller error);
/// the answer sorted by time. Groups that never reach the target are absent.
std::vector<std::size_t> cheapest_points(const std::vector<Cost>& points, Real target);

/// @brief The (accuracy, median time, method) of every kept point of a study, in method then point
/// order; refs (when given) receives the point each cost belongs to.
std::vector<Cost> point_costs(const WorkPrecisionResult& result,
                              std::vector<PointRef>* refs = nullptr);

/// @brief Per method its cheapest point with error <= target, by median time: cheapest_points()
/// on point_costs(), before any confirmation (WorkPrecisionResult::answers holds the confirmed
/// ranking, which may reorder the contenders).
std::vector<PointRef> cheapest_at(const WorkPrecisionResult& result, Real target);

/// @brief Default target: the geometric mean of the smallest and largest positive finite error.
Real default_target_error(const std::vector<Cost>& points);

/// @brief Default steps of a fixed-step method: 6 steps from 0.8 of the predicted stability
/// limit (estimate_spectrum at t0 and predict_h_max) down by factors of sqrt(2); from span / 64
/// when the method has no stability model or nothing limits h; never above span / 8.
std::vector<Real> default_steps(const Problem& problem, const std::string& method);

/// @brief Default tolerances of adaptive methods: 1e-3 down to 1e-7 (5 tolerances).
std::vector<Real> default_tolerances();

/// @brief Runs a work-precision study.
/// @param[in] file_reference the reference for ReferenceKind::file (ignored otherwise)
/// Contract:
/// - bad options and methods the problem cannot take throw OptionError (an InputError) naming
///   the field before any run;
/// - the reference is computed once, before and outside every timed region;
/// - with jobs > 1 the untimed preparation (default steps, reference) runs on worker threads,
///   each with its own problem instance (OptionError on "jobs" when the problem has no
///   rebuild); the timed runs never overlap any other work of the study;
/// - the timed region of one run is make_integrator(), init() and advance_to(t_end): no
///   observer, no output, no error computation; the error, the divergence check and the counters
///   are read after it from the first run of the setting (runs are deterministic);
/// - for a problem with an energy or invariants, one more untimed run per setting, with
///   RunOptions::output_times (the same steps), gives the largest drifts over the output times;
/// - a point is kept or omitted by its error (below), whatever the accuracy axis;
/// - each setting runs warmup + repeat times; median_s, min_s and max_s are over the repeat
///   timed runs; a first run of budget_s or more is the setting's only (timed) run;
/// - after every setting, the cheapest answer is confirmed (options.ties): the contenders' timed
///   runs are repeated, interleaved and with the study's warm-ups, in one forked child when
///   isolated, while no worker thread exists, until their median intervals separate by the
///   margin or the budget is spent (a tie); cheapest and answers hold the result;
/// - a setting whose run fails (SolverError, exhausted step budget), diverges (non-finite state
///   or |y| > 1e8 max(1, |y0|)), has an error >= the solution's size (fixed-step), or an error
///   above tolerance_margin * rtol * scale (adaptive) is listed in omitted with the reason;
/// - the step budget is checked before running where it can be: a fixed-step setting of more
///   than max_steps steps, and an adaptive setting after a looser tolerance of the same method
///   exhausted the budget (a tighter one needs more steps), are omitted without a run
///   (over_budget, as are settings whose run exhausted it).
WorkPrecisionResult run_work_precision(const Problem& problem, const WorkPrecisionOptions& options,
                                       const ReferenceSolution* file_reference = nullptr);

}  // namespace ordo
