// SPDX-License-Identifier: BSD-3-Clause
// One convergence study per method, and their merge into the all-methods result.
#include "converge_units.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "ordo/methods/registry.hpp"
#include "results_json.hpp"

namespace ordo::cli {
namespace {

/// The smallest error above the round-off floor of a part's points: the library's measure of
/// trust in the reference (the smallest error of all methods, compared with its estimated error).
Real smallest_error(const ConvergenceResult& r) {
  Real e_min = std::numeric_limits<Real>::infinity();
  for (const MethodConvergence& m : r.methods)
    for (const ConvergencePoint& p : m.points)
      if (std::isfinite(p.error) && p.error > r.error_floor && p.error < e_min) e_min = p.error;
  return e_min;
}

bool has_states(const ReferenceSolution& r) { return r.is_exact() || !r.times().empty(); }

/// A part's fields that do not depend on its methods, as lossless JSON.
nlohmann::json shared_fields(ConvergenceResult r) {
  r.methods.clear();
  r.warnings.clear();
  r.ill_conditioned = false;
  r.trace.clear();
  if (r.reference == ReferenceKind::analytic || r.reference == ReferenceKind::richardson)
    r.reference_solution = ReferenceSolution();  // merged on its own (merged_reference())
  return to_json_lossless(r);
}

/// What the whole study compared with: an analytic reference at every time a part needed (the
/// library sorts them and drops repeats), a richardson one from the first part with one.
ReferenceSolution merged_reference(const Problem& problem,
                                   const std::vector<ConvergenceResult>& parts) {
  if (parts.front().reference == ReferenceKind::richardson) {
    for (const ConvergenceResult& p : parts)
      if (has_states(p.reference_solution)) return p.reference_solution;
    return {};
  }
  if (parts.front().reference != ReferenceKind::analytic) return parts.front().reference_solution;
  std::vector<Real> times;
  for (const ConvergenceResult& p : parts)
    times.insert(times.end(), p.reference_solution.times().begin(),
                 p.reference_solution.times().end());
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return ReferenceSolution::analytic(problem).materialized(times, problem.system->size());
}

}  // namespace

std::string per_method_obstacle(const Problem& problem, const ConvergenceOptions& study) {
  bool any_fixed = false, any_adaptive = false;
  for (const std::string& name : study.methods)
    (method_info(name).adaptive ? any_adaptive : any_fixed) = true;
  const ReferenceKind kind = study.reference.kind;
  if (any_fixed && any_adaptive &&
      (kind == ReferenceKind::precise || kind == ReferenceKind::sundials ||
       kind == ReferenceKind::file))
    return "fixed-step and adaptive methods need the reference at different output times";
  if (any_adaptive && (study.error == ErrorKind::local || kind == ReferenceKind::richardson))
    return "the study refuses an adaptive method here before any run";
  const Real span = study.t_end.value_or(problem.t_end) - problem.t0;
  if (any_fixed)
    for (Real h : study.steps)
      if (h > span) return "the study refuses a step longer than the interval before any run";
  return "";
}

ConvergenceOptions method_unit_options(const ConvergenceOptions& study, std::size_t i) {
  ConvergenceOptions o = study;
  o.methods = {study.methods.at(i)};
  // The method's own share of the shared options (what the study gives it, options_for()): a
  // field set for another method (--linsol for an implicit one) is no error of this unit.
  o.method_options = options_for(method_info(o.methods.front()), study.method_options);
  if (o.trace_method != o.methods.front()) {
    o.trace_method.clear();
    o.trace_level = -1;
  }
  return o;
}

std::optional<ConvergenceResult> merge_method_units(const Problem& problem,
                                                    std::vector<ConvergenceResult> parts,
                                                    std::string* why) {
  const nlohmann::json shared = shared_fields(parts.front());
  for (std::size_t i = 1; i < parts.size(); ++i)
    if (shared_fields(parts[i]) != shared) {
      if (why) *why = "the study of " + parts[i].methods.front().method + " has another setup";
      return std::nullopt;
    }
  // Trust: the part whose smallest error is the study's (the first on ties), if it warned.
  const ConvergenceResult* trust = nullptr;
  std::size_t ill = 0;
  for (const ConvergenceResult& p : parts) {
    ill += p.ill_conditioned ? 1 : 0;
    if (!p.warnings.empty() && (!trust || smallest_error(p) < smallest_error(*trust))) trust = &p;
  }
  if (ill != 0 && ill != parts.size()) {
    if (why) *why = "some methods' studies are ill-conditioned and others not";
    return std::nullopt;
  }
  ConvergenceResult merged = parts.front();
  merged.methods.clear();
  merged.trace.clear();
  merged.warnings = trust ? trust->warnings : std::vector<std::string>();
  merged.ill_conditioned = ill != 0;
  merged.reference_solution = merged_reference(problem, parts);
  for (ConvergenceResult& p : parts) {
    for (MethodConvergence& m : p.methods) merged.methods.push_back(std::move(m));
    for (TraceRecord& t : p.trace) merged.trace.push_back(t);
  }
  return merged;
}

}  // namespace ordo::cli
