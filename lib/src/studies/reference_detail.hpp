// SPDX-License-Identifier: BSD-3-Clause
// Pieces shared by the computed references (SUNDIALS, precise): the times to land on, the
// perturbed start of a check run, and the estimate from a run and its check run.
#pragma once

#include <vector>

#include "ordo/problems/problem.hpp"
#include "ordo/studies/error_norms.hpp"

namespace ordo::detail {

/// Sorted, without duplicates (within 1e-12 of the span), within (t0, t_end], t_end included.
std::vector<Real> clean_times(std::vector<Real> times, Real t0, Real t_end);

/// y0 perturbed by a deterministic pattern of relative size rel (absolute abs where y0 is 0):
/// u_i in [-1, 1] from a fixed hash of i, so runs are reproducible and symmetric scenes lose
/// their symmetry (a perturbation that keeps a symmetry cannot excite an unstable asymmetric mode).
Vector perturbed(ConstVectorRef y0, Real rel, Real abs);

/// The measures of `check` against `run` (two runs at the same times): final_errors() at the
/// last time, max_times the largest measure_error() over all times.
ErrorMeasures run_differences(const Problem& problem, const std::vector<Vector>& check,
                              const std::vector<Vector>& run, ConstVectorRef floors);

}  // namespace ordo::detail
