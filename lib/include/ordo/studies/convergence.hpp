// SPDX-License-Identifier: BSD-3-Clause
// Convergence-order studies: runs each method at a sweep of steps (fixed-step methods) or
// tolerances (adaptive ones), measures every run against one reference, and fits the observed
// order over the asymptotic range only, saying which points were left out and why.
// How the fit works: docs/convergence.md.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ordo/problems/problem.hpp"
#include "ordo/studies/error_norms.hpp"
#include "ordo/studies/reference_solution.hpp"

namespace ordo {

/// Global error at t_end (order p) or the local error of one step from the reference (p + 1).
enum class ErrorKind { global, local };

/// "global" or "local".
std::string_view to_string(ErrorKind kind);

/// One step of a traced run (ConvergenceOptions::trace_method).
struct TraceRecord {
  Real t = 0;  ///< start of the attempted step
  Real h = 0;  ///< its size
  Real error_estimate =
      ErrorMeasures::none;  ///< the controller's error (accept when <= 1); NaN if none
  bool accepted = true;
  std::int64_t rejected_before = 0;  ///< rejected attempts reported only as counts (SUNDIALS)
};

/// @brief How adaptive runs give their states at the output times (ErrorNorm::max_times, the
/// drifts over the output times).
enum class OutputAt {
  /// From the dense output (Integrator::interpolate()) within the step that covers each time:
  /// the steps are those of a run without output times.
  interpolate,
  /// By stopping there (run_to each output time): every output time is a step end, and the
  /// steps differ from those of a plain run.
  stop
};
/// "interpolate" or "stop" (the CLI's words).
std::string_view to_string(OutputAt at);

/// @brief Where a method's states at the output times came from, as its report says.
enum class OutputSource {
  none,           ///< no output times (local errors)
  step_ends,      ///< fixed-step runs: the output times are grid points, reached by steps
  interpolation,  ///< adaptive runs with OutputAt::interpolate
  stopping        ///< adaptive runs with OutputAt::stop
};
/// "none", "step-ends", "interpolation", "stopping".
std::string_view to_string(OutputSource source);

/// @brief A verdict: on a fixed-step method's fitted order (MethodConvergence::verdict), or on an
/// adaptive method's tolerance proportionality (ToleranceProportionality::verdict).
enum class Verdict {
  pass,             ///< |observed - expected| <= order_tol; the error follows rtol (tolerance)
  fail,             ///< the observed order is not the expected one; the error does not follow rtol
  exact,            ///< every error at round-off: the method is exact on the problem
  pre_asymptotic,   ///< the local slope is still changing at the finest levels
  no_fit,           ///< fewer than two points in the asymptotic range (or above the floors)
  ill_conditioned,  ///< the problem amplifies perturbations too much for anything to be measured
  /// The order of an adaptive method (over its mean step): reported, not judged; such a method
  /// is judged by its tolerance verdict.
  informative
};
/// "pass", "fail", "exact", "pre-asymptotic", "no-fit", "ill-conditioned", "informative" (the
/// report's words).
std::string_view to_string(Verdict verdict);

/// @brief Whether a verdict confirms the method: pass or exact. Every other verdict is one a CI
/// check should worry about (`ordo converge --check`): fail, and also pre-asymptotic, no-fit and
/// ill-conditioned, which confirm nothing. (informative is never a method's decisive verdict.)
bool confirms(Verdict verdict);

/// @brief Why a point of a sweep is left out of the order fit: a kind to test, with the detail
/// sentence for the report. The kinds, in the order the fit applies them (docs/convergence.md).
enum class Exclusion {
  none,                ///< used in the fit
  diverged,            ///< the run diverged (non-finite, or beyond the divergence bound)
  solver_failed,       ///< the solver failed (SolverError)
  no_finite_error,     ///< no finite error was measured
  round_off,           ///< error at or below the round-off floor
  reference_accuracy,  ///< error at or below the reference's estimated error
  no_correct_digit,    ///< error >= the solution's size
  approaching_floor,   ///< fine end: the local slope falls while the error nears a floor
  pre_asymptotic,      ///< coarse end: the local slope is far from the steady one
  ill_conditioned      ///< the problem is ill-conditioned: the reference is not trusted
};
/// The stable word of a kind (JSON/CSV `excluded_kind`): "none", "diverged", "solver-failed",
/// "no-finite-error", "round-off", "reference-accuracy", "no-correct-digit",
/// "approaching-floor", "pre-asymptotic", "ill-conditioned".
std::string_view to_string(Exclusion kind);

/// @brief A point's exclusion: its kind, and the sentence that explains it (with the numbers).
struct ExclusionReason {
  Exclusion kind = Exclusion::none;
  std::string detail;  ///< "" when kind is none
  /// true when the point is left out of the fit
  explicit operator bool() const { return kind != Exclusion::none; }
};

/// @brief Whether an exclusion leaves a point's error untrusted (a failed run, no finite error,
/// at a floor, ill-conditioned) rather than only outside the order fit's asymptotic range
/// (no correct digit, pre-asymptotic): the tolerance measure uses the points it does not.
bool untrusted_error(Exclusion kind);

/// @brief What a convergence study does.
struct ConvergenceOptions {
  std::vector<std::string> methods;  ///< registry names, in report order
  std::vector<Real> steps;           ///< fixed-step methods: the requested steps h (any order)
  std::vector<Real> tolerances;      ///< adaptive methods: rtol of each run
  Real atol_ratio = 1;               ///< adaptive methods: atol = atol_ratio * rtol, ...
  /// ... or per component, atol_i = atol_ratios_i * rtol, when not empty (one per component, each
  /// finite and >= 0). The wrms and scd measures use the same ratios as their floors
  /// (error_floors()).
  Vector atol_ratios;
  std::optional<Real> t_end;   ///< replaces the problem's t_end
  ReferenceOptions reference;  ///< kind, and the SUNDIALS settings
  /// Method options shared by the methods (linear solver, ordering, Newton, table, max order,
  /// step budget); each method takes the fields it has (options_for()), the study sets h, rtol
  /// and atol per run.
  IntegratorOptions method_options;
  ErrorKind error = ErrorKind::global;
  std::optional<ErrorNorm> norm;  ///< the fitted measure; default: default_norm(problem)
  Real order_tol = 0.15;          ///< verdict pass when |observed - expected| <= order_tol
  /// Number of output times (>= 1), equally spaced, the last at t_end: ErrorNorm::max_times
  /// and the largest drifts (energy, invariants) are taken over them. Fixed-step runs use the
  /// nearest grid points.
  int output_times = 10;
  /// How adaptive runs give the states at the output times (fixed-step runs: at step ends).
  OutputAt output_at = OutputAt::interpolate;
  std::optional<Real> local_start;  ///< start of the local-error steps; default t0 + (t_end-t0)/3
  /// Threads for the runs and the reference's two runs, each thread on its own instance of the
  /// system (Problem::rebuild); results do not depend on it (wall_s aside).
  int jobs = 1;
  /// Called after each finished run with (done, total), serialised by the study.
  std::function<void(std::size_t, std::size_t)> progress;
  std::string trace_method;  ///< record every step of one run of this method ("" = none)
  int trace_level = -1;      ///< index of the traced run in the sweep (-1: the finest)

  /// @brief Checks the values on their own (not against a problem).
  /// @throws OptionError naming the first bad field: "methods" (none, or one given twice),
  ///         "steps", "tolerances" (each finite and > 0), "atol_ratio", "t_end", "order_tol",
  ///         "output_times", "jobs", "norm" (max_times with a richardson reference),
  ///         "reference.*".
  void validate() const;
  /// @return true when validate() would not throw; otherwise false with its what() in *why.
  bool is_valid(std::string* why) const;
};

/// @brief One run of a study.
struct ConvergencePoint {
  Real h = 0;  ///< the step actually used (fixed) or the mean step t_span / steps (adaptive)
  Real requested_h = ErrorMeasures::none;  ///< the step asked for (fixed-step methods)
  Real tolerance = ErrorMeasures::none;    ///< rtol (adaptive methods)
  ErrorMeasures errors;                    ///< every measure
  Real error = ErrorMeasures::none;        ///< the fitted measure
  std::int64_t steps = 0, failed_steps = 0, rhs_evals = 0;
  double wall_s = 0;
  Real energy_drift = ErrorMeasures::none;      ///< E(t_end) - E(t0), NaN without an energy
  Real energy_drift_max = ErrorMeasures::none;  ///< max |E(t) - E(t0)| over the output times
  /// Per invariant of the problem (ConvergenceResult::invariants), max |I(t) - I(t0)| over the
  /// output times (NaN for local errors or a failed run).
  std::vector<Real> invariant_drift_max;
  Real tolerance_ratio = ErrorMeasures::none;  ///< error / (rtol scale + largest atol) (adaptive)
  bool diverged = false;     ///< the run did not finish (diverged or the solver failed)
  ExclusionReason excluded;  ///< kind none: used in the fit; otherwise why it was left out
  Real local_slope = ErrorMeasures::none;  ///< slope to the next coarser point (NaN for the first)
};

/// @brief Tolerance proportionality of an adaptive method: how its global error follows rtol.
/// Measured on the points whose error is trusted (untrusted_error() false); judged, in order:
/// - fail when a run diverged or its solver failed (a controlled run should do neither);
/// - pass when every measured error is within its tolerance (error / (rtol scale + atol) <= 1):
///   a run accurate to its tolerance is never a failure, proportional or not;
/// - no-fit when fewer than two trusted points (distinct rtol) give a slope;
/// - fail when the largest error / tolerance exceeds 1e3 (the tolerance does not control the
///   error; the margin at which `ordo bench` omits a point as missing its tolerance);
/// - fail when |slope - 1| > 0.6 (the error does not follow the tolerance: not decreasing with
///   it, or falling far faster), unless the points that miss their tolerance (error / tolerance
///   > 1, at least two) have a slope within that band: points within their tolerance, such as
///   stability-limited steps at loose rtol, may flatten the slope without being a failure;
/// - pass otherwise; the error / tolerance is then a calibration, reported, not judged.
/// The slope band: a controller of the local error per step gives a global error proportional
/// to tol^(q/(q+1)) for a method of order q (slopes 1/2, 2/3, 4/5 for step doubling on Euler,
/// midpoint, RK4; measured 0.49 ... 0.82 on harmonic, damped, kepler), and tol^1 with local
/// extrapolation; the lowest, 1/2, less 0.1 of scatter gives 0.4: every correctly working
/// controller of order >= 1 passes (docs/convergence.md).
struct ToleranceProportionality {
  Real slope = ErrorMeasures::none;  ///< least-squares slope of log(error) over log(rtol)
  Real error_over_tol_max = ErrorMeasures::none;     ///< of the trusted points (else all measured)
  Real error_over_tol_median = ErrorMeasures::none;  ///< the same, the median
  int points = 0;                                    ///< trusted points (in the slope)
  Verdict verdict = Verdict::no_fit;                 ///< pass, fail, no-fit or ill-conditioned
  std::string note;                                  ///< why, in one sentence
};

/// @brief The tolerance proportionality of an adaptive method's points (their tolerance, error,
/// tolerance_ratio and excluded kind; any order). Does not judge ill-conditioning (the study
/// does). Exposed for tests; used by run_convergence_study().
ToleranceProportionality judge_tolerance(const std::vector<ConvergencePoint>& points);

/// @brief The study of one method.
struct MethodConvergence {
  std::string method;
  bool adaptive = false;
  int expected_order = 0;  ///< registry order (+1 for local errors)
  Real observed_order = ErrorMeasures::none;
  Real constant = ErrorMeasures::none;  ///< C in error = C h^p over the fitted range
  /// On the order: pass, fail, exact, pre-asymptotic, no-fit, ill-conditioned (fixed-step
  /// methods); informative, exact, no-fit or ill-conditioned (adaptive methods, judged by
  /// `tolerance`).
  Verdict verdict = Verdict::no_fit;
  std::string note;                      ///< why, in one sentence
  std::vector<ConvergencePoint> points;  ///< coarse to fine
  /// Where the states at the output times came from (the errors in max_times, the drifts).
  OutputSource output_source = OutputSource::none;
  int fitted_points = 0;
  Real self_convergence_order = ErrorMeasures::none;  ///< richardson: p from the finest three
  /// Adaptive methods: how the error follows rtol, with its verdict (empty for fixed steps).
  std::optional<ToleranceProportionality> tolerance;
  Vector extrapolated;  ///< richardson: the extrapolated final state

  /// The verdict that decides whether the method checks out: the tolerance verdict for adaptive
  /// methods, the order verdict otherwise.
  Verdict decisive_verdict() const;
  /// One line: "rk4: expected 4, observed 4.01 (5 of 5 points), pass"; adaptive methods add
  /// "; tolerance slope 0.93, pass".
  std::string brief_report() const;
};

/// @brief A whole study.
struct ConvergenceResult {
  std::string problem;
  ReferenceKind reference = ReferenceKind::analytic;
  std::string reference_description;
  ErrorNorm norm = ErrorNorm::max;
  ErrorKind error = ErrorKind::global;
  Real t0 = 0, t_end = 1;
  Real error_floor = 0;              ///< round-off floor 1e3 eps scale of the fitted measure
  ErrorMeasures reference_accuracy;  ///< estimated error of the reference
  bool ill_conditioned = false;
  std::vector<std::string> warnings;
  std::vector<std::string> invariants;  ///< the problem's invariants (Problem::invariants)
  std::vector<MethodConvergence> methods;
  ReferenceSolution reference_solution;  ///< what was compared with (for --save-reference)
  /// The methods whose decisive verdict does not confirm them (confirms() false), in order:
  /// what `ordo converge --check` fails on.
  std::vector<const MethodConvergence*> unconfirmed() const;
  std::vector<TraceRecord> trace;  ///< the traced run's steps

  /// One line per method, then the warnings.
  std::string brief_report() const;
};

/// @brief The fit of one sweep (exposed for tests; used by run_convergence_study()).
struct OrderFit {
  Real order = ErrorMeasures::none;
  Real constant = ErrorMeasures::none;
  int used = 0;
  bool all_at_floor = false;    ///< every point not excluded beforehand is at the round-off floor
  bool pre_asymptotic = false;  ///< some coarse points were cut as pre-asymptotic
  std::vector<ExclusionReason> excluded;  ///< per point: kind none (used) or why not
  std::vector<Real> local_slopes;         ///< per point: slope to the previous (coarser) point
};

/// @brief Least-squares slope of log(error) over log(h) on the asymptotic range.
/// @param[in] h steps, coarse to fine (h[i] > h[i+1])
/// @param[in] error errors (any value; non-finite ones are excluded)
/// @param[in] pre_excluded reasons decided before (divergence), kind none for none; may be empty
/// @param[in] machine_floor errors at or below it are round-off (1e3 eps scale)
/// @param[in] reference_floor errors at or below it are within the reference's accuracy
/// @param[in] scale the solution's size: an error >= scale has no correct digit
/// @param[in] detect_pre_asymptotic cut coarse points whose local slope leaves the steady one
///            (off for variable-order methods, whose slope over the mean step is not a constant)
OrderFit fit_order(const std::vector<Real>& h, const std::vector<Real>& error,
                   std::vector<ExclusionReason> pre_excluded, Real machine_floor,
                   Real reference_floor, Real scale, bool detect_pre_asymptotic = true);

/// @brief Runs a convergence study.
/// @param[in] problem the problem (its t_end is replaced by options.t_end if given)
/// @param[in] file_reference the reference for ReferenceKind::file (ignored otherwise)
/// Contract:
/// - the reference is computed (or checked) once, before any run, at every time a run needs;
/// - runs are independent and their results do not depend on options.jobs (timings aside);
///   with jobs > 1 each worker thread uses its own instance from problem.rebuild (OptionError
///   on "jobs", before any run, when the problem has none);
/// - bad options, methods that the system cannot take and references that lack a needed time
///   throw OptionError (an InputError) naming the field before any run; a failing reference
///   run throws SolverError; a failing or diverging study run is recorded as an excluded point
///   with the reason.
ConvergenceResult run_convergence_study(const Problem& problem, const ConvergenceOptions& options,
                                        const ReferenceSolution* file_reference = nullptr);

/// @brief The registry's hand-written fixed-step methods (provider "ordo", not adaptive), in
/// registry order: the `fixed` selector of `--methods`.
std::vector<std::string> fixed_step_method_names();

}  // namespace ordo
