// SPDX-License-Identifier: BSD-3-Clause
// `ordo converge` in units of work: one convergence study per method, merged into the result the
// all-methods study returns, bit for bit (docs/cli.md, "ordo converge"; docs/scaling.md). Kept
// apart from cmd_converge.cpp so that a test can hold the merge against the library's own
// all-methods result.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "ordo/problems/problem.hpp"
#include "ordo/studies/convergence.hpp"

namespace ordo::cli {

/// @brief Why one study per method would not give the all-methods study's result, or "" when it
/// does. Not exact (so the study is one unit):
/// - fixed-step and adaptive methods together against a computed or file reference: the
///   reference is computed (or its error estimated) at the output times of every method, and the
///   two kinds need different times (a precise reference lands on each, so its states differ);
/// - a check the library makes per method before any run (an adaptive method with local errors
///   or a richardson reference, a step longer than the interval): the all-methods study refuses
///   it before any work, and so must the command.
/// @param[in] problem the built problem (its t0 and t_end, unless study.t_end replaces it)
std::string per_method_obstacle(const Problem& problem, const ConvergenceOptions& study);

/// The options of the study of method i alone: that method, with its share of the method
/// options (options_for(), as the study gives it), traced when it is the traced one.
ConvergenceOptions method_unit_options(const ConvergenceOptions& study, std::size_t i);

/// @brief The all-methods result from the per-method ones (parts[i] the study of method i, with
/// method_unit_options()). Methods concatenated in order; the fields that do not depend on the
/// methods from the first part, after checking that every part has the same; the trace from the
/// traced method's part; the reference_solution (what was compared with) of an analytic
/// reference at the union of the parts' times, of a richardson one from the first part that has
/// one, of any other from the first part (checked the same in every part); the
/// reference-trust warnings and ill_conditioned from the part with the smallest error above the
/// round-off floor (the library judges trust by the smallest error of all methods, the first
/// method on ties), which are then those of the whole study.
/// @return nullopt with the reason in *why when the parts cannot be merged exactly: they differ
///         in a field that does not depend on the methods, or some but not all parts are
///         ill-conditioned (the whole study would judge every method ill-conditioned).
/// @param[in] problem the study's problem, for an analytic reference's states
std::optional<ConvergenceResult> merge_method_units(const Problem& problem,
                                                    std::vector<ConvergenceResult> parts,
                                                    std::string* why);

}  // namespace ordo::cli
