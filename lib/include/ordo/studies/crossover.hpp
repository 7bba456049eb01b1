// SPDX-License-Identifier: BSD-3-Clause
// Crossover studies: one work-precision study per point of a parameter grid (the Cartesian
// product of sweeps such as k=1e3:1e7:5 and c=0.01:10:4), and for each point and target error
// the cheapest method and the runner-up, explicit or implicit: where explicit methods give way
// to implicit ones, and where they never do. `ordo bench --sweep`; docs/bench.md,
// docs/crossover.md.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ordo/methods/registry.hpp"
#include "ordo/studies/parameter_sweep.hpp"
#include "ordo/studies/work_precision.hpp"

namespace ordo {

/// @brief What a crossover study does.
struct CrossoverOptions {
  /// The default step budget of one run in a crossover study: the cost guard that keeps an
  /// explicit method at the stiff end of a sweep from running for minutes per setting.
  static constexpr std::int64_t default_max_steps = 200'000;

  std::vector<ParameterSweep> sweeps;  ///< at least one; the grid is their Cartesian product
  /// The study run at every grid point. Its target_error is replaced by target_errors.front();
  /// its reference must not be a file (a file holds one problem's reference).
  WorkPrecisionOptions study = default_study();
  std::vector<Real> target_errors = {1e-4, 1e-6};  ///< each > 0
  /// Called after each finished grid point with (done, total, the point's parameters).
  std::function<void(std::size_t, std::size_t, const ParamMap&)> progress;

  /// WorkPrecisionOptions with max_steps = default_max_steps.
  static WorkPrecisionOptions default_study();
  /// @brief Checks the values on their own.
  /// @throws OptionError on "sweeps" (none), "target_errors" (none, or one not > 0),
  ///         "reference" (a file), or as study.validate().
  void validate() const;
  /// @return true when validate() would not throw; otherwise false with its what() in *why.
  bool is_valid(std::string* why) const;
};

/// @brief One method at one setting, as an answer.
struct CrossoverChoice {
  std::string method, setting;  ///< "rk4", "dt=0.0008"
  MethodKind kind = MethodKind::explicit_method;
  Real error = 0;
  double median_s = 0;       ///< the study's median
  MedianInterval confirmed;  ///< of the confirmation runs (not valid when not confirmed)
};

/// @brief The answer at one grid point for one target error.
struct CrossoverAnswer {
  Real target_error = 0;
  std::optional<CrossoverChoice> cheapest;   ///< null: no method reaches the target
  std::optional<CrossoverChoice> runner_up;  ///< the next method's cheapest point, if any
  /// Methods tied for cheapest (CheapestAnswer::tied): 2 or more when the cheapest and the
  /// runner-up (and maybe more) are not separated; 1 a clear answer; 0 none reaches the target.
  std::size_t tied = 0;
  std::vector<std::string> tied_methods;  ///< their names, the cheapest first
  /// Whether the tied methods are of both kinds (explicit, and implicit or IMEX): then the kind
  /// of the answer is itself undecided ('=' in the crossover lines).
  bool kinds_tied = false;
  bool tie() const { return tied > 1; }
};

/// @brief One grid point: its parameters, its whole work-precision study and the answers.
struct CrossoverPoint {
  std::vector<Real> values;  ///< one per sweep, in the order of the sweeps
  ParamMap params;           ///< every parameter given (base and swept)
  WorkPrecisionResult study;
  std::vector<CrossoverAnswer> answers;  ///< one per target error, in their order
  /// Settings omitted for the step budget (exhausted or not run): the answer holds within the
  /// budget; a method might still reach the target with more steps.
  std::size_t over_budget = 0;
};

/// @brief Along the first sweep, with the other sweeps fixed: where the cheapest method stops
/// being explicit, for one target error.
struct CrossoverLine {
  Real target_error = 0;
  std::vector<std::pair<std::string, Real>> fixed;  ///< the other sweeps' keys and values
  std::vector<std::size_t> points;                  ///< into CrossoverResult::points, by value
  /// The first value from which on the cheapest method is implicit (or IMEX) at every point that
  /// has an answer, with an explicit one before it; null when that never happens.
  std::optional<Real> implicit_from;
  /// "explicit at every k", "implicit at every k", "explicit up to k = 1e+05, implicit from
  /// k = 1e+06", "mixed", "no method reaches it", then the sequence "(k=1000 E, k=10000 I, ...)"
  /// with E explicit, I implicit or IMEX, - none, = a tie between an explicit and an implicit
  /// method (the '-' and '=' points are left out of the classification, and the summary says so).
  std::string summary;
};

/// @brief A whole crossover study.
struct CrossoverResult {
  std::string problem;
  ParamMap base_params;
  std::vector<ParameterSweep> sweeps;
  std::vector<Real> target_errors;
  std::vector<CrossoverPoint> points;  ///< row-major: the first sweep outermost (sweep_grid())
  std::vector<CrossoverLine> lines;    ///< per target error, per value of the other sweeps
};

/// @brief The answer at one study for one target error: the cheapest point of the fastest
/// method and of the next one, from the study's confirmed answer at that target
/// (WorkPrecisionResult::answers), with the tie; a target the study did not confirm gives the
/// unconfirmed ranking (cheapest_at()) as a tie of the first two.
CrossoverAnswer crossover_answer(const WorkPrecisionResult& study, Real target_error);

/// @brief The lines of a finished grid (CrossoverResult::lines), from its points' answers.
std::vector<CrossoverLine> crossover_lines(const CrossoverResult& result);

/// @brief Runs a crossover study on a built-in problem.
/// @param[in] problem a built-in problem name; base its parameters (the swept ones are set)
/// Contract:
/// - bad options, sweeps or parameters throw InputError (OptionError naming the field) before
///   any run (sweep_grid());
/// - each grid point runs run_work_precision() with options.study, its own reference and its
///   own default steps (the stability limit moves with the parameters); an InputError at a later
///   point names the point in its message;
/// - every point's untimed part (checks, default steps, reference) runs first, on up to
///   options.study.jobs threads (one point per task); then the timed runs, point by point on the
///   calling thread with no worker busy; so a bad later point is reported before any timed run;
/// - the answers reuse the study's cheapest-at-target logic: per target error, the cheapest
///   point of the fastest method and of the runner-up, null when no point reaches it, each
///   confirmed by the study's tie rule (every target error's contenders re-timed; ties).
CrossoverResult run_crossover(const std::string& problem, const ParamMap& base,
                              const CrossoverOptions& options);

/// @name A crossover study in units of work, one grid point each (the tool's `--jobs`, `--resume`
/// and MPI ranks: docs/scaling.md). run_crossover() is crossover_grid(), run_crossover_point() on
/// every point and assemble_crossover(), apart from where the untimed parts run.
/// @{
/// @brief The grid, with the options and every point's problem, methods, norm and accuracy axis
/// checked before any run.
/// @throws InputError as run_crossover() before its first run
std::vector<SweepPoint> crossover_grid(const std::string& problem, const ParamMap& base,
                                       const CrossoverOptions& options);
/// @brief Grid point `index`'s whole study (its untimed part with up to `jobs` threads, then its
/// timed runs on the calling thread) and its answers; options.progress is not called.
/// @throws InputError at a point after the first with the point in its message
CrossoverPoint run_crossover_point(const std::vector<SweepPoint>& grid, std::size_t index,
                                   const CrossoverOptions& options, int jobs);
/// @brief The result of a study from its points, in grid order (the crossover lines).
CrossoverResult assemble_crossover(const std::string& problem, const ParamMap& base,
                                   const CrossoverOptions& options,
                                   std::vector<CrossoverPoint> points);
/// @}

}  // namespace ordo
