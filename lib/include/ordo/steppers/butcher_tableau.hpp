// SPDX-License-Identifier: BSD-3-Clause
// Butcher tableaux of the Runge-Kutta methods ordo runs from a tableau (explicit, and diagonally
// implicit), as plain data, with a check of the row-sum and order conditions. Named
// SUNDIALS-style: <method>_<stages>_<order>.
#pragma once

#include <complex>
#include <string>
#include <string_view>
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
  /// The embedded method's weights b^ (the error estimate is h sum_i (b_i - b^_i) k_i); empty
  /// when the method has none.
  Vector b_embedded;
  int embedded_order = 0;  ///< the order of the embedded method (0: none)
  /// A continuous extension of the step: y(t + theta h) ~ y + h sum_i b_i(theta) k_i with
  /// b_i(theta) = sum_k dense(i, k) theta^(k+1) (s x degree; empty: none), of order dense_order.
  Eigen::MatrixXd dense;
  int dense_order = 0;  ///< the order of the continuous extension (0: none)

  int stages() const { return static_cast<int>(b.size()); }
  bool has_embedding() const { return b_embedded.size() > 0; }
  /// True when b_i = a_si (the last stage is the solution: R(-inf) = 0 for an A-stable DIRK).
  bool stiffly_accurate() const;
  /// True for an explicit tableau whose last stage is evaluated at the solution (b_i = a_si):
  /// its last evaluation is the next step's first (FSAL).
  bool first_same_as_last() const { return !diagonally_implicit && stiffly_accurate(); }
  /// @return true when c_i = sum_j a_ij, A is strictly lower triangular (explicit) or lower
  ///         triangular (diagonally_implicit) and the order conditions hold up to order
  ///         (order <= 8): sum_i b_i Phi_i(t) = 1/gamma(t) for every rooted tree t with at most
  ///         order vertices (Butcher's elementary weights Phi and densities gamma; 200 trees up
  ///         to order 8), to 1e-14 relative to sum_i |b_i Phi_i(t)|. The same for the embedded
  ///         weights up to embedded_order, and for the continuous extension up to dense_order
  ///         (sum_i b_i(theta) Phi_i(t) = theta^|t| / gamma(t) at as many theta in (0, 1] as its
  ///         degree, which proves the polynomial identity; and b_i(1) = b_i). Otherwise false
  ///         with the first failed condition in *why. The conditions are those of general
  ///         Runge-Kutta methods, so they hold for DIRKs too.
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
/// Every explicit tableau above (the embedded pairs are in embedded_tableaux()).
std::vector<const ButcherTableau*> tableaux();

/// @name Embedded pairs (lib/src/steppers/embedded_tableaux.cpp), named <method>_<stages>_<order>
///@{
/// Dormand-Prince 5(4), 7 stages, FSAL (a_7j = b_j), with Shampine's continuous extension of
/// order 4 (Dormand, Prince, J. Comput. Appl. Math. 6, 1980; Shampine, Math. Comp. 46, 1986;
/// Hairer, Norsett, Wanner, Solving ODEs I, sec. II.5 and II.6, DOPRI5's dense output).
/// Exact rationals. MATLAB ode45, scipy RK45, OrdinaryDiffEq DP5, ARKODE_DORMAND_PRINCE_7_4_5.
const ButcherTableau& dopri5_7_5();
/// Tsitouras 5(4), 7 stages, FSAL, with its continuous extension of order 4 (Tsitouras, Comput.
/// Math. Appl. 62, 2011, table 1 and the b_i(theta) of its section 4). OrdinaryDiffEq Tsit5.
/// The embedding is the paper's (ARKODE_TSITOURAS_7_4_5 of SUNDIALS 7 uses another one).
const ButcherTableau& tsit5_7_5();
/// Verner's "most efficient" 6(5), 9 stages, FSAL (Verner, Numer. Algorithms 53, 2010, the
/// 9-stage pair of his list of efficient pairs). OrdinaryDiffEq Vern6, ARKODE_VERNER_9_5_6.
const ButcherTableau& vern6_9_6();
/// Verner's "most efficient" 8(7), 13 stages, not FSAL (Verner 2010 as above).
/// OrdinaryDiffEq Vern8, ARKODE_VERNER_13_7_8.
const ButcherTableau& vern8_13_8();
/// The four pairs above.
std::vector<const ButcherTableau*> embedded_tableaux();
///@}

/// @brief One of ordo's own tableaux by name ("rk4_4_4", "dopri5_7_5", ...; those of
/// tableaux() and dirk_tableaux()), or nullptr.
const ButcherTableau* find_tableau(std::string_view name);
/// Every diagonally implicit tableau above.
std::vector<const ButcherTableau*> dirk_tableaux();

}  // namespace ordo
