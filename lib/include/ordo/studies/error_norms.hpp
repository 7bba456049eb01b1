// SPDX-License-Identifier: BSD-3-Clause
// The error measures of a convergence study: every run stores all of them at once (final max
// norm, final WRMS norm, the max over output times, and the particle-position error of scenes),
// and a study fits the one it is asked for (ErrorNorm).
#pragma once

#include <limits>
#include <string_view>

#include "ordo/core/types.hpp"
#include "ordo/problems/problem.hpp"

namespace ordo {

/// Which error measure a convergence study fits (`--norm`).
enum class ErrorNorm {
  max,        ///< max_i |y_i - y_ref,i| at t_end
  wrms,       ///< WRMS norm at t_end, weights 1 / (1 + |y_ref,i|) (see wrms_error())
  max_times,  ///< the largest error, under the problem's measure, over the output times
  position    ///< largest Euclidean distance of a free particle's position at t_end (scenes)
};

/// "max", "wrms", "max-times", "position".
std::string_view to_string(ErrorNorm norm);

/// @brief The norm named by text ("max", "wrms", "max-times", "position").
/// @throws OptionError on "norm" ("must be max, wrms, max-times or position (got text)") for
///         any other text.
ErrorNorm parse_error_norm(std::string_view text);

/// @brief All error measures of one run; a measure that does not apply is NaN.
struct ErrorMeasures {
  static constexpr Real none = std::numeric_limits<Real>::quiet_NaN();
  Real max = none;        ///< ErrorNorm::max
  Real wrms = none;       ///< ErrorNorm::wrms
  Real max_times = none;  ///< ErrorNorm::max_times
  Real position = none;   ///< ErrorNorm::position (NaN unless the problem is a particle scene)

  /// The measure selected by norm.
  Real get(ErrorNorm norm) const;
};

/// @brief max_i |y_i - y_ref,i| (0 for empty states).
Real max_norm_error(ConstVectorRef y, ConstVectorRef y_ref);

/// @brief The weighted root-mean-square norm of SUNDIALS, sqrt(mean_i (e_i w_i)^2), of
/// e = y - y_ref with weights w_i = 1 / (atol + rtol |y_ref,i|).
/// @param[in] rtol, atol the weights' parameters; the study uses rtol = atol = 1, a relative
///            error for components larger than 1 and an absolute one below.
Real wrms_error(ConstVectorRef y, ConstVectorRef y_ref, Real rtol = 1, Real atol = 1);

/// @brief The final-time measures of y against y_ref: max, wrms, and position for particle
/// scenes (ErrorMeasure::particle_position); max_times is left NaN.
ErrorMeasures final_errors(const Problem& problem, ConstVectorRef y, ConstVectorRef y_ref);

/// @brief The problem's own measure (measure_error()): position for scenes, max norm otherwise.
/// It is the default fitted norm and the measure used over the output times.
ErrorNorm default_norm(const Problem& problem);

}  // namespace ordo
