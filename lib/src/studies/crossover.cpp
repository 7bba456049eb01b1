// SPDX-License-Identifier: BSD-3-Clause
// The crossover study: the grid of sweeps, one work-precision study per point, the cheapest
// method and the runner-up per target error (the study's own cheapest-at-target logic), and the
// lines along the first sweep where explicit methods give way to implicit ones.
#include "ordo/studies/crossover.hpp"

#include <algorithm>
#include <cmath>

#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"
#include "studies/study_setup.hpp"
#include "studies/work_precision_steps.hpp"
#include "studies/worker_pool.hpp"

namespace ordo {
namespace {

/// ranked[k] of the answer as a choice, with its confirmed interval when it is a contender.
CrossoverChoice choice(const WorkPrecisionResult& study, const CheapestAnswer& a, std::size_t k) {
  const PointRef& ref = a.ranked[k];
  CrossoverChoice c;
  c.method = study.methods[ref.method].method;
  c.setting = study.at(ref).setting();
  c.kind = method_info(c.method).kind;
  c.error = study.at(ref).error;
  c.median_s = study.at(ref).median_s;
  if (k < a.contenders()) c.confirmed = a.intervals[k];
  return c;
}

/// 'E' explicit, 'I' implicit or IMEX, '-' no method reaches the target, '=' a tie of both kinds.
char kind_letter(const CrossoverAnswer& a) {
  if (!a.cheapest) return '-';
  if (a.kinds_tied) return '=';
  return a.cheapest->kind == MethodKind::explicit_method ? 'E' : 'I';
}

}  // namespace

WorkPrecisionOptions CrossoverOptions::default_study() {
  WorkPrecisionOptions o;
  o.max_steps = default_max_steps;
  return o;
}

void CrossoverOptions::validate() const {
  if (sweeps.empty()) throw OptionError("sweeps", "at least one sweep is required");
  if (target_errors.empty())
    throw OptionError("target_errors", "at least one target error is required");
  for (Real e : target_errors)
    if (!(e > 0) || !std::isfinite(e))
      throw OptionError("target_errors",
                        "every target error must be > 0 (got " + format_number(e, 3) + ")");
  if (study.reference.kind == ReferenceKind::file)
    throw OptionError("reference", "a file holds the reference of one problem; not with a sweep");
  study.validate();
}

bool CrossoverOptions::is_valid(std::string* why) const {
  return detail::valid_by_validate(*this, why);
}

CrossoverAnswer crossover_answer(const WorkPrecisionResult& study, Real target_error) {
  CrossoverAnswer a;
  a.target_error = target_error;
  const auto confirmed =
      std::find_if(study.answers.begin(), study.answers.end(),
                   [&](const CheapestAnswer& c) { return c.target_error == target_error; });
  const CheapestAnswer answer = confirmed != study.answers.end()
                                    ? *confirmed
                                    : detail::unconfirmed_answer(study, target_error, 2);
  if (!answer.ranked.empty()) a.cheapest = choice(study, answer, 0);
  if (answer.ranked.size() > 1) a.runner_up = choice(study, answer, 1);
  a.tied = answer.tied;
  for (std::size_t k = 0; k < answer.tied; ++k) {
    a.tied_methods.push_back(study.methods[answer.ranked[k].method].method);
    const bool explicit_k = method_info(a.tied_methods.back()).kind == MethodKind::explicit_method;
    a.kinds_tied = a.kinds_tied || explicit_k != (a.cheapest->kind == MethodKind::explicit_method);
  }
  return a;
}

std::vector<CrossoverLine> crossover_lines(const CrossoverResult& result) {
  std::vector<CrossoverLine> lines;
  if (result.sweeps.empty() || result.points.empty()) return lines;
  const std::vector<Real> axis = result.sweeps.front().values();
  const std::size_t stride = result.points.size() / axis.size();  // points per axis value
  const std::string& key = result.sweeps.front().key;
  for (std::size_t t = 0; t < result.target_errors.size(); ++t)
    for (std::size_t j = 0; j < stride; ++j) {
      CrossoverLine line;
      line.target_error = result.target_errors[t];
      const CrossoverPoint& first = result.points[j];
      for (std::size_t s = 1; s < result.sweeps.size(); ++s)
        line.fixed.emplace_back(result.sweeps[s].key, first.values[s]);
      std::string letters, sequence;
      for (std::size_t i = 0; i < axis.size(); ++i) {
        const std::size_t index = i * stride + j;
        line.points.push_back(index);
        const char letter = kind_letter(result.points[index].answers[t]);
        letters += letter;
        sequence += (i ? ", " : "") + key + "=" + format_param_value(axis[i]) + " " + letter;
      }
      // The letters of the points with a one-kind answer: E...EI...I is a crossover.
      std::string reached;
      std::vector<std::size_t> where;
      for (std::size_t i = 0; i < letters.size(); ++i)
        if (letters[i] != '-' && letters[i] != '=') {
          reached += letters[i];
          where.push_back(i);
        }
      const bool gaps = letters.find('-') != std::string::npos;
      const bool ties = letters.find('=') != std::string::npos;
      const std::string at_every =
          " at every " + key + (gaps ? " where a method reaches it" : "") +
          (ties ? (gaps ? " and" : " where") + std::string(" no kinds tie") : "");
      const std::size_t first_i = reached.find('I');
      if (reached.empty()) {
        line.summary = ties ? "explicit and implicit tie at every " + key +
                                  (gaps ? " where a method reaches it" : "")
                            : "no method reaches it";
      } else if (first_i == std::string::npos) {
        line.summary = "explicit" + at_every;
      } else if (first_i == 0 && reached.find('E') == std::string::npos) {
        line.summary = "implicit" + at_every;
      } else if (reached.find('E', first_i) == std::string::npos) {
        line.implicit_from = axis[where[first_i]];
        line.summary = "explicit up to " + key + " = " +
                       format_param_value(axis[where[first_i - 1]]) + ", implicit from " + key +
                       " = " + format_param_value(*line.implicit_from);
      } else {
        line.summary = "mixed";
      }
      line.summary += " (" + sequence + ")";
      lines.push_back(std::move(line));
    }
  return lines;
}

namespace {

/// e as the same error, its message prefixed with the grid point ("at k=1e+05, c=0.1: ...").
[[noreturn]] void rethrow_at(const InputError& e, const CrossoverOptions& options,
                             const std::vector<Real>& values) {
  std::string at = "at ";
  for (std::size_t s = 0; s < options.sweeps.size(); ++s)
    at += (s ? ", " : "") + options.sweeps[s].key + "=" + format_param_value(values[s]);
  if (const auto* option = dynamic_cast<const OptionError*>(&e))
    throw OptionError(option->field(), at + ": " + option->message());
  throw OptionError("sweeps", at + ": " + e.what());
}

/// Part 1 of every grid point's study (checks, plan, reference; untimed), on up to
/// study.jobs threads, one point per task: the points are distinct problems, so each is used by
/// one thread at a time. A single point uses the threads inside its own study instead.
std::vector<detail::PreparedWorkPrecision> prepare_points(const std::vector<SweepPoint>& grid,
                                                          const WorkPrecisionOptions& study,
                                                          const CrossoverOptions& options) {
  const std::size_t workers = detail::worker_count(study.jobs, grid.size());
  const int inner_jobs = workers == 1 ? study.jobs : 1;
  std::vector<detail::PreparedWorkPrecision> prepared(grid.size());
  detail::for_each_task(grid.size(), workers, [&](std::size_t i, std::size_t) {
    try {
      prepared[i] = detail::prepare_work_precision(grid[i].problem, study, nullptr, inner_jobs);
    } catch (const InputError& e) {
      if (i == 0) throw;  // the first point's error is the options'
      rethrow_at(e, options, grid[i].values);
    }
  });
  return prepared;
}

/// The study of every point: the crossover's study with its first target error.
WorkPrecisionOptions point_study(const CrossoverOptions& options) {
  WorkPrecisionOptions study = options.study;
  study.target_error = options.target_errors.front();
  return study;
}

/// The point's answers per target error, from its study.
CrossoverPoint finish_point(const SweepPoint& at, WorkPrecisionResult study,
                            const CrossoverOptions& options) {
  CrossoverPoint point;
  point.values = at.values;
  point.params = at.params;
  point.study = std::move(study);
  for (const auto& o : point.study.omitted) point.over_budget += o.over_budget ? 1 : 0;
  for (Real target : options.target_errors)
    point.answers.push_back(crossover_answer(point.study, target));
  return point;
}

}  // namespace

std::vector<SweepPoint> crossover_grid(const std::string& problem, const ParamMap& base,
                                       const CrossoverOptions& options) {
  options.validate();
  std::vector<SweepPoint> grid = sweep_grid(problem, base, options.sweeps);
  const WorkPrecisionOptions study = point_study(options);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    try {
      detail::setup_study(grid[i].problem, detail::sweep_fields(study), nullptr, false);
    } catch (const InputError& e) {
      if (i == 0) throw;
      rethrow_at(e, options, grid[i].values);
    }
  }
  return grid;
}

CrossoverPoint run_crossover_point(const std::vector<SweepPoint>& grid, std::size_t index,
                                   const CrossoverOptions& options, int jobs) {
  const WorkPrecisionOptions study = point_study(options);
  const std::vector<Real> more_targets(options.target_errors.begin() + 1,
                                       options.target_errors.end());
  try {
    return finish_point(
        grid[index],
        detail::measure_work_precision(
            detail::prepare_work_precision(grid[index].problem, study, nullptr, jobs), study,
            more_targets),
        options);
  } catch (const InputError& e) {
    if (index == 0) throw;
    rethrow_at(e, options, grid[index].values);
  }
}

CrossoverResult assemble_crossover(const std::string& problem, const ParamMap& base,
                                   const CrossoverOptions& options,
                                   std::vector<CrossoverPoint> points) {
  CrossoverResult result;
  result.problem = points.empty() ? problem : points.front().study.problem;
  result.base_params = base;
  result.sweeps = options.sweeps;
  result.target_errors = options.target_errors;
  result.points = std::move(points);
  result.lines = crossover_lines(result);
  return result;
}

CrossoverResult run_crossover(const std::string& problem, const ParamMap& base,
                              const CrossoverOptions& options) {
  std::vector<SweepPoint> grid = crossover_grid(problem, base, options);
  const WorkPrecisionOptions study = point_study(options);
  const std::vector<Real> more_targets(options.target_errors.begin() + 1,
                                       options.target_errors.end());
  // Every point prepared first (threads), then timed point by point on this thread alone.
  std::vector<detail::PreparedWorkPrecision> prepared = prepare_points(grid, study, options);
  std::vector<CrossoverPoint> points;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    WorkPrecisionResult measured;
    try {
      measured = detail::measure_work_precision(std::move(prepared[i]), study, more_targets);
    } catch (const InputError& e) {
      if (i == 0) throw;
      rethrow_at(e, options, grid[i].values);
    }
    points.push_back(finish_point(grid[i], std::move(measured), options));
    if (options.progress) options.progress(i + 1, grid.size(), points.back().params);
  }
  return assemble_crossover(problem, base, options, std::move(points));
}

}  // namespace ordo
