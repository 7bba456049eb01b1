// SPDX-License-Identifier: BSD-3-Clause
// Butcher tableaux of the explicit Runge-Kutta methods ordo runs from a tableau or hand-writes,
// as plain data, with a check of the row-sum and order conditions. Named SUNDIALS-style:
// <method>_<stages>_<order>.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ordo/core/types.hpp"

namespace ordo {

/// @brief An explicit Runge-Kutta method: c, A (strictly lower triangular), b.
struct ButcherTableau {
  std::string name;
  int order = 0;
  Eigen::MatrixXd A;
  Vector b;
  Vector c;

  int stages() const { return static_cast<int>(b.size()); }
  /// @return true when c_i = sum_j a_ij, A is strictly lower triangular and the order
  ///         conditions hold (to 1e-14) up to order() (order() <= 4); otherwise false with the
  ///         first failed condition in *why.
  bool validate(std::string* why = nullptr) const;
};

/// @brief R(z) - 1 of an explicit tableau, R(z) = 1 + z b^T (I - z A)^{-1} 1, by forward
/// substitution g_i = 1 + z sum_{j<i} a_ij g_j, R - 1 = z sum_i b_i g_i (no cancellation near 0).
/// @param[in] tableau an explicit tableau (A strictly lower triangular)
std::complex<Real> butcher_stability_increment(const ButcherTableau& tableau, std::complex<Real> z);

const ButcherTableau& euler_1_1();     ///< explicit Euler
const ButcherTableau& midpoint_2_2();  ///< explicit midpoint rule
/// Ralston's second-order method, a21 = 2/3, b = (1/4, 3/4): the two-stage second-order method
/// with the smallest bound on the local error (Ralston, Math. Comp. 16, 1962).
const ButcherTableau& ralston_2_2();
/// Shu and Osher's strong-stability-preserving third-order method SSPRK(3,3): c = (0, 1, 1/2),
/// a21 = 1, a31 = a32 = 1/4, b = (1/6, 1/6, 2/3) (Shu, Osher, J. Comput. Phys. 77, 1988;
/// Gottlieb, Shu, Math. Comp. 67, 1998).
const ButcherTableau& ssprk3_3_3();
const ButcherTableau& rk4_4_4();  ///< classical Runge-Kutta (Kutta 1901)
/// Every tableau above.
std::vector<const ButcherTableau*> tableaux();

}  // namespace ordo
