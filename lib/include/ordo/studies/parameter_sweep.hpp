// SPDX-License-Identifier: BSD-3-Clause
// Parameter sweeps of built-in problems: "key=lo:hi:n" (log-spaced), the Cartesian product of
// several sweeps with the problem built at every point, and parameter values written so that
// make_problem reads them back exactly. Used by `ordo stability --sweep` and the crossover study
// (`ordo bench --sweep`).
#pragma once

#include <string>
#include <vector>

#include "ordo/problems/problem.hpp"

namespace ordo {

/// @brief A log-spaced parameter sweep "key=lo:hi:n".
///
/// Always log-spaced (one rule for every sweep): stiffness, damping and sizes span decades, and
/// a linear sweep would put almost every point in the top decade. lo > hi sweeps downwards.
struct ParameterSweep {
  std::string key;
  Real lo = 0, hi = 0;
  int count = 0;
  /// lo (hi/lo)^(i/(n-1)), i = 0..n-1, the ends exactly lo and hi; a value within 1e-9 relative
  /// of an integer is that integer, and one within 1e-12 relative of a number of at most 6
  /// significant digits is that number (so 0.01:10:4 gives 0.01, 0.1, 1, 10 exactly).
  std::vector<Real> values() const;
};

/// @brief Parses "key=lo:hi:n" (lo, hi non-zero, of one sign; 1 <= n <= 1000).
/// @throws OptionError on "sweeps" naming the defect.
ParameterSweep parse_sweep(const std::string& text);

/// @brief A parameter value as make_problem reads it back exactly ("%.17g", shortest form).
std::string format_param_value(Real value);

/// @brief One point of a sweep grid.
struct SweepPoint {
  std::vector<Real> values;  ///< one per sweep, in the order of the sweeps
  ParamMap params;           ///< the base parameters with the swept ones set
  Problem problem;           ///< make_problem(name, params)
};

/// @brief The Cartesian product of sweeps over a built-in problem, every problem built.
/// @param[in] base parameters of every point; a swept key given here too is overridden
/// @return the points in row-major order: the first sweep outermost, the last one fastest
///         (for k=1e3:1e7:5 and c=0.01:10:4: (1e3, 0.01), (1e3, 0.1), ..., (1e7, 10))
/// @throws OptionError on "sweeps": "'key' is not a parameter of <problem> (known: ...)",
///         "'key' is swept twice", or "key=value: <why make_problem rejects it>"; the errors of
///         the base parameters as make_problem words them
std::vector<SweepPoint> sweep_grid(const std::string& problem, const ParamMap& base,
                                   const std::vector<ParameterSweep>& sweeps);

}  // namespace ordo
