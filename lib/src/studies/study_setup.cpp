// SPDX-License-Identifier: BSD-3-Clause
// Private: the setup the sweep studies share -- option checks, interval, measure, reference and
// methods, and the solution's scale.
#include "studies/study_setup.hpp"

#include <algorithm>
#include <cmath>

#include "ordo/core/format.hpp"

namespace ordo::detail {

void validate_sweep_fields(const SweepFields& f, Real max_tolerance) {
  if (f.methods.empty()) throw OptionError("methods", "at least one method is required");
  for (std::size_t i = 0; i < f.methods.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (f.methods[i] == f.methods[j])
        throw OptionError("methods", "'" + f.methods[i] + "' given twice");
  for (Real h : f.steps)
    if (!(std::isfinite(h) && h > 0)) throw OptionError("steps", "every step must be > 0");
  const bool bounded = std::isfinite(max_tolerance);
  for (Real r : f.tolerances)
    if (!(std::isfinite(r) && r > 0 && r < max_tolerance))
      throw OptionError("tolerances", bounded ? "every tolerance must be in (0, " +
                                                    format_number(max_tolerance, 6) + ")"
                                              : "every tolerance must be > 0");
  if (!(std::isfinite(f.atol_ratio) && f.atol_ratio > 0))
    throw OptionError("atol_ratio", "must be > 0 (atol = 0 is not valid)");
  for (Index i = 0; i < f.atol_ratios.size(); ++i)
    if (!(std::isfinite(f.atol_ratios[i]) && f.atol_ratios[i] > 0))
      throw OptionError("atol_ratio", "component " + std::to_string(i + 1) + " must be > 0");
  if (f.t_end && !std::isfinite(*f.t_end)) throw OptionError("t_end", "must be finite");
  f.reference.validate();
}

namespace {
/// @brief Throws OptionError on "problem" when the problem has events that change its solution
/// (terminal or resetting ones): the studies integrate without events, so their runs and
/// references would follow another trajectory. Events that are only reported are fine.
void check_no_answered_events(const Problem& problem) {
  if (!problem.events) return;
  for (const EventSpec& spec : problem.events->specs) {
    if (!spec.terminal && !spec.resets) continue;
    throw OptionError("problem", problem.name + "'s event '" + spec.name + "' " +
                                     (spec.resets ? "resets the state" : "ends the run") +
                                     ", which the studies do not apply (use `ordo run`, or the "
                                     "library's run_to with RunOptions::events)");
  }
}
}  // namespace

Real study_t_end(const Problem& problem, const std::optional<Real>& t_end) {
  check_no_answered_events(problem);  // every study asks for its interval first
  if (!t_end) return problem.t_end;
  if (!(*t_end > problem.t0))
    throw OptionError("t_end", "must be > t0 = " + format_number(problem.t0, 6) + " (got " +
                                   format_number(*t_end, 6) + ")");
  return *t_end;
}

StudySetup setup_study(const Problem& problem, const SweepFields& f,
                       const ReferenceSolution* file_reference, bool richardson) {
  StudySetup s{problem, f.norm.value_or(default_norm(problem)), {}};
  s.problem.t_end = study_t_end(problem, f.t_end);
  if (s.norm == ErrorNorm::position && problem.measure != ErrorMeasure::particle_position)
    throw OptionError("norm",
                      "position is only for particle scenes; " + problem.name + " is not one");
  const ReferenceKind kind = f.reference.kind;
  if (kind == ReferenceKind::analytic && !problem.exact)
    throw OptionError("reference", "analytic needs an exact solution; problem '" + problem.name +
                                       "' has none (use precise, sundials" +
                                       (richardson ? " or richardson)" : ")"));
  if (kind == ReferenceKind::file && !file_reference)
    throw OptionError("reference", "no reference file given");
  s.methods = study_methods(f.methods, *problem.system, f.method_options);
  return s;
}

namespace {

/// A reference computed by its kind (no cache).
ReferenceSolution compute_reference(const Problem& problem, const ReferenceOptions& options,
                                    const ReferenceSolution* file_reference,
                                    const std::vector<Real>& times, bool parallel) {
  switch (options.kind) {
    case ReferenceKind::analytic:
      return ReferenceSolution::analytic(problem);
    case ReferenceKind::precise:
      return precise_reference(problem, options, times, parallel);
    case ReferenceKind::sundials:
      return sundials_reference(problem, options, times, parallel);
    case ReferenceKind::richardson:
      return {};
    case ReferenceKind::file:
      break;
  }
  const ReferenceSolution& file = *file_reference;
  if (!file.has(problem.t_end))
    throw OptionError("reference",
                      "the file has no state at t_end = " + format_number(problem.t_end, 17));
  const Index size = problem.system->size();
  if (!file.states().empty() && file.states().front().size() != size)
    throw OptionError("reference", "the file's states have " +
                                       std::to_string(file.states().front().size()) +
                                       " components; the problem has " + std::to_string(size));
  return with_estimated_accuracy(problem, options, file, times, parallel);
}

}  // namespace

ReferenceSolution make_reference(const Problem& problem, const ReferenceOptions& options,
                                 const ReferenceSolution* file_reference,
                                 const std::vector<Real>& times, bool parallel, bool* cached) {
  if (cached) *cached = false;
  const bool cacheable = options.cache && (options.kind == ReferenceKind::precise ||
                                           options.kind == ReferenceKind::sundials);
  if (!cacheable) return compute_reference(problem, options, file_reference, times, parallel);
  const std::string key = reference_key(problem, options, times);
  if (std::optional<ReferenceSolution> found = options.cache->find(key)) {
    if (cached) *cached = true;
    return std::move(*found);
  }
  ReferenceSolution reference =
      compute_reference(problem, options, file_reference, times, parallel);
  options.cache->store(key, reference);
  return reference;
}

Real solution_scale(const Problem& problem, ErrorNorm norm, ConstVectorRef y_end) {
  if (norm == ErrorNorm::wrms) return 1;  // its weights make it relative
  // positions only for the particle-position measure (y = [x; v])
  const Index n = norm == ErrorNorm::position ? y_end.size() / 2 : y_end.size();
  const Real size =
      std::max(problem.y0.head(n).cwiseAbs().maxCoeff(), y_end.head(n).cwiseAbs().maxCoeff());
  return size > 0 && std::isfinite(size) ? size : 1;
}

}  // namespace ordo::detail
