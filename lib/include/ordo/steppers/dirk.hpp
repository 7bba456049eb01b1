// SPDX-License-Identifier: BSD-3-Clause
// A generic diagonally implicit Runge-Kutta stepper driven by a DIRK tableau (butcher_tableau.hpp),
// on the Newton machinery of the hand-written implicit methods (NewtonStepper). The table's
// `trbdf2` is this stepper on trbdf2_3_2, cross-checked against ARKODE's ARKStep with the same
// table (tests/sundials/test_arkode_dirk.cpp).
#pragma once

#include <string>

#include "ordo/steppers/butcher_tableau.hpp"
#include "ordo/steppers/implicit_steppers.hpp"
#include "ordo/steppers/tableau_stepper.hpp"

namespace ordo {

/// @brief Diagonally implicit Runge-Kutta from a tableau with A lower triangular. Stage by stage,
/// with base_i = y_n + h sum_{j<i} a_ij k_j:
/// - a_ii > 0: z = h a_ii f(t_n + c_i h, base_i + z) is solved by simplified Newton
///   (NewtonStepper::solve_stage, gamma = h a_ii, the Newton matrix at (t_n + c_i h, base_i)),
///   and k_i = z / (h a_ii) (no extra evaluation of f);
/// - a_ii = 0 (an explicit stage, e.g. the first of an ESDIRK): k_i = f(t_n + c_i h, base_i);
/// then y_{n+1} = y_n + h sum_i b_i k_i.
///
/// Order and stages are the tableau's; no embedded method is used. Not FSAL: an explicit first
/// stage is evaluated afresh each step, so a step depends on (t, h, y) only (a stiffly accurate
/// ESDIRK could reuse k_s; its k_s = z_s / (h a_ss) equals f(t_{n+1}, y_{n+1}) only to the
/// Newton tolerance). One Newton matrix set-up per implicit stage (plus re-set-ups when Newton
/// contracts slowly). R(z) from the tableau: g_i = (1 + z sum_{j<i} a_ij g_j) / (1 - z a_ii),
/// R - 1 = z sum_i b_i g_i (butcher_stability_increment()); for a stiffly accurate, A-stable
/// tableau R(-inf) = 0 (L-stable).
/// Reference: Hairer, Wanner, Solving ODEs II, sec. IV.6 (DIRK methods) and IV.8 (Newton).
class Dirk final : public TableauStepper<NewtonStepper> {
 public:
  /// @param[in] tableau a tableau with diagonally_implicit set (std::invalid_argument otherwise)
  /// @param[in] name the registry id the stepper reports (name()); empty: the tableau's name
  /// @param[in] options linsol, ordering and newton, as for every NewtonStepper
  Dirk(ButcherTableau tableau, std::string name, const IntegratorOptions& options = {});
  void init(const OdeSystem& sys) override;
  void step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) override;

 private:
  Vector base_;
};

}  // namespace ordo
