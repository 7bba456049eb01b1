// SPDX-License-Identifier: BSD-3-Clause
// Private: the least-squares line and the two-point log-log slope that every order and slope of
// the studies is computed with (fit_order(), the tolerance slope of adaptive methods).
// fit_order() itself is public (ordo/studies/convergence.hpp); it is defined in order_fit.cpp.
#pragma once

#include <vector>

#include "ordo/core/types.hpp"
#include "ordo/studies/error_norms.hpp"

namespace ordo::detail {

/// @brief A least-squares line y = intercept + slope x.
struct LineFit {
  Real slope = ErrorMeasures::none;
  Real intercept = ErrorMeasures::none;
};

/// @brief The least-squares line through the points (x_i, y_i).
/// @return NaN slope and intercept for fewer than two points or when every x is the same.
LineFit least_squares(const std::vector<Real>& x, const std::vector<Real>& y);

/// @brief The slope log(e0 / e1) / log(h0 / h1) between two points of a log-log plot; NaN unless
/// both errors are finite and > 0 and h0 != h1.
Real log_slope(Real h0, Real e0, Real h1, Real e1);

}  // namespace ordo::detail
