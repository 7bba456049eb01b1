// SPDX-License-Identifier: BSD-3-Clause
// Lossless JSON of the studies' results: the format of a study's results file (one JSON line per
// finished unit of work), from which `--resume` and MPI rank 0 rebuild the very result structs an
// uninterrupted run would have had. Not the report JSON of the commands (cmd_bench.cpp and the
// others drop and round fields for readers); this keeps every field, bit for bit.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "ordo/problems/problem.hpp"
#include "ordo/studies/convergence.hpp"
#include "ordo/studies/crossover.hpp"
#include "ordo/studies/reference_solution.hpp"
#include "ordo/studies/stability.hpp"
#include "ordo/studies/work_precision.hpp"

namespace ordo::cli {

/// @name Lossless JSON of study results
/// Contract of every pair:
/// - to_json_lossless() writes every field of the struct and of the structs it holds; a finite
///   double as a JSON number (nlohmann writes the shortest text that reads back to the same
///   bits), NaN as "nan" ("-nan" when its sign bit is set), infinities as "inf" and "-inf";
///   integers as JSON integers; enums as the library's stable words (its to_string()); an
///   empty optional as null; a complex number as [re, im];
/// - the matching *_from_json() rebuilds a struct whose to_json_lossless() is the same JSON, so
///   dump() of the two is the same text; keys it does not know are ignored;
/// - a malformed or incomplete object throws ordo::InputError naming the key path from the
///   object given, "methods[1].points[0].error: missing" or "...: expected a number (got
///   string)"; nothing else escapes (the caller prefixes the file and line).
///@{
nlohmann::json to_json_lossless(const ReferenceSolution& reference);
/// @param[in] problem rebuilds an exact (analytic) reference, which the JSON cannot carry, with
///            ReferenceSolution::analytic(*problem), then the description and accuracy from the
///            JSON; may be null when the reference is not exact (InputError when it is).
ReferenceSolution reference_from_json(const nlohmann::json& json, const Problem* problem);

nlohmann::json to_json_lossless(const WorkPrecisionResult& result);
WorkPrecisionResult work_precision_from_json(const nlohmann::json& json);

nlohmann::json to_json_lossless(const CrossoverPoint& point);
CrossoverPoint crossover_point_from_json(const nlohmann::json& json);

/// @param[in] problem as reference_from_json(), for ConvergenceResult::reference_solution
nlohmann::json to_json_lossless(const ConvergenceResult& result);
ConvergenceResult convergence_from_json(const nlohmann::json& json, const Problem* problem);

/// One problem of `ordo stability` (study_stability() of one problem, or one point of a sweep).
nlohmann::json to_json_lossless(const ProblemStability& result);
ProblemStability stability_from_json(const nlohmann::json& json);

/// A stability sweep (study_stability() of several problems): a JSON array of the problems.
nlohmann::json to_json_lossless(const std::vector<ProblemStability>& results);
std::vector<ProblemStability> stability_sweep_from_json(const nlohmann::json& json);
///@}

}  // namespace ordo::cli
