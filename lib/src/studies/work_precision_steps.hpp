// SPDX-License-Identifier: BSD-3-Clause
// Private: run_work_precision() in its two parts, so that a crossover study can prepare every
// grid point on worker threads (untimed) and then time the runs one at a time. Part 1 (checks,
// plan, reference) may use threads; part 2 (the timed runs) runs on the calling thread only, and
// its callers start it while no worker of theirs is busy: timed runs never share a core.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ordo/studies/work_precision.hpp"

namespace ordo::detail {

/// One (method, setting) of the plan.
struct WorkPrecisionSetting {
  std::string method;
  IntegratorOptions options;
  std::int64_t fixed_steps = 0;  ///< fixed-step methods: the number of steps of a run
};

/// A work-precision study up to its timed runs.
struct PreparedWorkPrecision {
  Problem problem;                                      ///< on the study's interval
  std::vector<std::vector<WorkPrecisionSetting>> plan;  ///< per method, loosest first
  WorkPrecisionResult result;  ///< described, with the methods' settings; no point yet
  Vector y_ref;                ///< the reference at t_end
  Vector floors;               ///< of the wrms and scd measures (error_floors())
};

/// @brief Part 1: the checks, the plan and the reference, untimed. With jobs > 1 the default
/// steps (a spectrum estimate per fixed-step method) run on up to `jobs` threads and the
/// reference's two runs on two, each thread on its own instance (Problem::rebuild).
/// @throws OptionError as run_work_precision(), and on "jobs" (jobs > 1 without a rebuild)
PreparedWorkPrecision prepare_work_precision(const Problem& problem,
                                             const WorkPrecisionOptions& options,
                                             const ReferenceSolution* file_reference, int jobs);

/// @brief Part 2: every setting's runs (warm-ups and timed runs), one at a time on the calling
/// thread, then the Pareto front, the warnings and the cheapest answers, confirmed
/// (TieOptions): at the study's target error (answers.front()), then at each of more_targets.
WorkPrecisionResult measure_work_precision(PreparedWorkPrecision prepared,
                                           const WorkPrecisionOptions& options,
                                           const std::vector<Real>& more_targets = {});

/// @brief The cheapest answer at target without confirmation runs: ranked by study median, tied
/// = tied_without_runs when two or more methods reach the target (0 rounds), else 0 or 1.
CheapestAnswer unconfirmed_answer(const WorkPrecisionResult& result, Real target,
                                  std::size_t tied_without_runs);

}  // namespace ordo::detail
