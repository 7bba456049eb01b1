// SPDX-License-Identifier: BSD-3-Clause
// Splitting and composition methods for second-order systems x'' = a(t, x, v): one generic
// stepper over a list of kick and drift coefficients (Yoshida's and Forest-Ruth's compositions of
// velocity Verlet, the Blanes-Moan optimised splitting).
#pragma once

#include <string>
#include <vector>

#include "ordo/steppers/stepper.hpp"

namespace ordo {

/// @brief The coefficients of a splitting method on y = [x; v]:
///   kick b_0, drift a_1, kick b_1, drift a_2, ..., drift a_s, kick b_s,
/// where "kick b" is v += b h a(t_k, x, v) and "drift a" is x += a h v. A kick takes place at
/// t_k = t + (a_1 + ... + a_k) h, the time its position belongs to (t is a coordinate that the
/// drifts advance). A kick with b = 0 is left out (no evaluation).
///
/// A composition of velocity Verlet substeps of weights gamma_1..gamma_s (Verlet is kick h/2,
/// drift h, kick h/2) is drifts gamma_i and kicks gamma_1/2, (gamma_1 + gamma_2)/2, ...,
/// gamma_s/2: adjacent half kicks merge (verlet_composition()).
struct SplittingCoefficients {
  std::string name;          ///< registry id
  int order = 0;             ///< classical order for velocity-independent forces
  std::vector<Real> kicks;   ///< b_0 .. b_s (s + 1 values)
  std::vector<Real> drifts;  ///< a_1 .. a_s
  /// @brief Consistency: s >= 1, s + 1 kicks, all finite, the drifts and the kicks each sum to 1
  /// (to 1e-14): the conditions of order 1.
  bool validate(std::string* why = nullptr) const;
  /// Acceleration evaluations of a step from a fresh start: the non-zero kicks.
  int evaluations() const;
  /// True when the first and the last kick are both non-zero: the last evaluation (at x_{n+1},
  /// t_{n+1}) is the next step's first when the force does not depend on v.
  bool first_same_as_last() const;
};

/// @brief The kick and drift coefficients of velocity Verlet substeps of weights gammas.
SplittingCoefficients verlet_composition(std::string name, int order,
                                         const std::vector<Real>& gammas);

/// @brief Forest-Ruth / Yoshida's fourth-order triple jump: Verlet substeps gamma_1, gamma_0,
/// gamma_1 with gamma_1 = 1 / (2 - 2^(1/3)), gamma_0 = 1 - 2 gamma_1. 4 kicks, FSAL (3 evaluations
/// per step after the first). Forest & Ruth, Physica D 43 (1990) 105; Yoshida, Phys. Lett. A 150
/// (1990) 262; Hairer, Lubich, Wanner, Geometric Numerical Integration, sec. II.4 (eq. 4.4).
/// OrdinaryDiffEq's `CandyRoz4` is the same triple jump on position Verlet (drift first).
const SplittingCoefficients& yoshida4_coefficients();

/// @brief Yoshida's sixth-order composition, solution A (Yoshida 1990, Table 1): 7 Verlet
/// substeps w3 w2 w1 w0 w1 w2 w3, w1 = -1.17767998417887, w2 = 0.235573213359357,
/// w3 = 0.784513610477560, w0 = 1 - 2 (w1 + w2 + w3). 8 kicks, FSAL (7 evaluations per step).
/// OrdinaryDiffEq: `Yoshida6`.
const SplittingCoefficients& yoshida6_coefficients();

/// @brief Blanes & Moan's optimised fourth-order splitting S6 (the PRK method of Blanes & Moan,
/// J. Comput. Appl. Math. 142 (2002) 313), drift first:
///   drifts a1 a2 a3 a4 a3 a2 a1, kicks b1 b2 b3 b3 b2 b1 between them, with
///   a1 = 0.0792036964311957, a2 = 0.353172906049774, a3 = -0.0420650803577195,
///   a4 = 1 - 2 (a1 + a2 + a3), b1 = 0.209515106613362, b2 = -0.143851773179818,
///   b3 = 1/2 - (b1 + b2).
/// 6 kicks, 6 evaluations per step, no FSAL (the outer operations are drifts). Drift first is
/// the more accurate assignment here: on kepler (e = 0.6, h = T/200, 10 periods) its global error
/// is 1.3e-4 and its energy error 1.6e-7, against 5.0e-4 and 4.3e-7 with the roles swapped (kick
/// first, 7 kicks).
const SplittingCoefficients& blanes_moan_coefficients();

/// @brief The splitting method of a coefficient list on a second-order system.
///
/// Order: SplittingCoefficients::order for velocity-independent forces (symplectic and, for a
/// palindromic list, time-reversible: the energy error stays bounded over long runs). Stages:
/// the non-zero kicks; FSAL when the first and last kicks are non-zero (as velocity_verlet: the
/// end acceleration is reused when the next step starts from this step's end state).
///
/// Velocity-dependent forces (damping, drag) are handled as velocity_verlet handles them, with
/// one evaluation per kick: the first kick of a step evaluates a(t_k, x, v) at the velocity before
/// the kick (explicit), the last at the predicted velocity after it, v + b h a_prev (a_prev the
/// step's previous evaluation), so that for a palindromic list their O(h^2) errors cancel as in
/// velocity Verlet; a kick between them evaluates a at its predicted midpoint v + (b h / 2)
/// a_prev, which is second-order accurate. A single Verlet substep is exactly velocity_verlet's
/// predictor form. The method is then neither symplectic nor of its order: order 2 in the
/// damping terms (tests/unit/test_composition_steppers.cpp measures it on `damped`); no
/// evaluation is reused across steps.
///
/// Stability model: oscillator; oscillator_increment() is the product of the substeps' 2x2 maps
/// on x'' = -w^2 x - 2 zeta w x' (with the predictor), accumulated as increments so that E = M - I
/// keeps its digits at small h w.
class CompositionStepper final : public Stepper {
 public:
  /// @throws std::invalid_argument when coefficients.validate() fails
  explicit CompositionStepper(SplittingCoefficients coefficients);
  std::string_view name() const override { return c_.name; }
  int order() const override { return c_.order; }
  int stages() const override { return c_.evaluations(); }
  bool needs_second_order() const override { return true; }
  bool fsal() const override { return c_.first_same_as_last(); }
  void init(const OdeSystem& sys) override;
  void step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) override;
  StabilityModel stability_model() const override { return StabilityModel::oscillator; }
  Eigen::Matrix2d oscillator_increment(Real hw, Real zeta) const override;
  const SplittingCoefficients& coefficients() const { return c_; }

 private:
  /// Where a kick stands in the step: it decides the velocity a is evaluated at.
  enum class KickPlace { first, middle, last };
  /// The weight w of the predictor v + w b h a_prev of a kick at `place` (velocity-dependent a).
  static Real predictor_weight(KickPlace place);
  KickPlace place_of(std::size_t kick_index, bool first) const;
  int last_kick() const;
  /// The kick v += b h a at time tk (the FSAL reuse, or an evaluation at v or the predictor).
  void kick(const OdeSystem& sys, Real tk, Real b, Real h, VectorRef x, VectorRef v,
            KickPlace place);

  SplittingCoefficients c_;
  int last_kick_ = -1;  ///< index of the last non-zero kick
  Vector a_, v_pred_;
  // FSAL cache (velocity-independent forces): a_ holds a(t_cache_, x_cache_) when cache_valid_.
  Vector x_cache_;
  Real t_cache_ = 0;
  bool cache_valid_ = false;
  bool velocity_dependent_ = true;
};

}  // namespace ordo
