// SPDX-License-Identifier: BSD-3-Clause
// Butcher tableaux of the Runge-Kutta methods ordo runs from a tableau (explicit, and diagonally
// implicit), as plain data, with a check of the row-sum and order conditions. Named
// SUNDIALS-style: <method>_<stages>_<order>.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ordo/core/types.hpp"

namespace ordo {

/// @brief A Runge-Kutta method: c, A, b. Explicit (A strictly lower triangular) or diagonally
/// implicit (A lower triangular, its diagonal a_ii the implicit stages; a_ii = 0 is an explicit
/// stage, as in the first stage of an ESDIRK).
struct ButcherTableau {
  std::string name;
  int order = 0;
  Eigen::MatrixXd A;
  Vector b;
  Vector c;
  bool diagonally_implicit = false;  ///< false: explicit, A must be strictly lower triangular
  /// The weights of an embedded method (empty: none), whose solution y + h sum_i bhat_i k_i is
  /// of order embedded_order; y_{n+1} - yhat_{n+1} is the error estimate of an adaptive step.
  Vector b_embedded;
  int embedded_order = 0;

  int stages() const { return static_cast<int>(b.size()); }
  bool has_embedding() const { return b_embedded.size() > 0; }
  /// True when b_i = a_si (the last stage is the solution: R(-inf) = 0 for an A-stable DIRK).
  bool stiffly_accurate() const;
  /// True for an explicit tableau whose last stage is evaluated at the solution (b_i = a_si):
  /// its last evaluation is the next step's first (FSAL).
  bool first_same_as_last() const { return !diagonally_implicit && stiffly_accurate(); }
  /// @return true when c_i = sum_j a_ij, A is strictly lower triangular (explicit) or lower
  ///         triangular (diagonally_implicit) and the order conditions hold (to 1e-14) up to
  ///         order() (order() <= 4); otherwise false with the first failed condition in *why.
  ///         The conditions are those of general Runge-Kutta methods, so they hold for DIRKs too.
  ///         An embedding is checked the same way at embedded_order (< order).
  bool validate(std::string* why = nullptr) const;
};

/// @brief R(z) - 1 of an explicit or diagonally implicit tableau,
/// R(z) = 1 + z b^T (I - z A)^{-1} 1, by forward substitution
/// g_i = (1 + z sum_{j<i} a_ij g_j) / (1 - z a_ii), R - 1 = z sum_i b_i g_i (no cancellation
/// near 0). For an explicit tableau the division is skipped (a_ii = 0).
/// @param[in] tableau a tableau with A lower triangular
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
/// Bogacki and Shampine's 3(2) pair (MATLAB's ode23, scipy's RK23, ARKODE's
/// ARKODE_BOGACKI_SHAMPINE_4_2_3): 4 stages, FSAL, c = (0, 1/2, 3/4, 1), a21 = 1/2, a32 = 3/4,
/// a4 = b = (2/9, 1/3, 4/9, 0), bhat = (7/24, 1/4, 1/3, 1/8) (Bogacki, Shampine, Appl. Math.
/// Lett. 2, 1989).
const ButcherTableau& bogacki_shampine_4_3_2();
/// TR-BDF2 as a three-stage ESDIRK (ARKODE's ARKODE_TRBDF2_3_3_2 without its embedding), with
/// d = 1 - sqrt(2)/2: c = (0, 2d, 1), a21 = a22 = d, a31 = a32 = sqrt(2)/4, a33 = d,
/// b = (sqrt(2)/4, sqrt(2)/4, d). Order 2, stiffly accurate, L-stable (Bank et al., IEEE Trans.
/// CAD 4, 1985; Hosea, Shampine, Appl. Numer. Math. 20, 1996).
const ButcherTableau& trbdf2_3_2();
/// Every explicit tableau above.
std::vector<const ButcherTableau*> tableaux();
/// Every diagonally implicit tableau above.
std::vector<const ButcherTableau*> dirk_tableaux();

}  // namespace ordo
