// SPDX-License-Identifier: BSD-3-Clause
// XPBD with substeps: extended position-based dynamics, the graphics baseline, on a system's
// springs seen as compliant distance constraints (OdeSystem::distance_constraints()).
#pragma once

#include <vector>

#include "ordo/integrate/options.hpp"
#include "ordo/steppers/stepper.hpp"

namespace ordo {

/// @brief XPBD with n substeps and one constraint iteration each (Macklin, Mueller, Chentanez,
/// "XPBD: position-based simulation of compliant constrained dynamics", MIG 2016; Macklin et al.,
/// "Small steps in physics simulation", SCA 2019).
///
/// A step of h is n substeps of dt = h/n from (x, v) at t_s = t + s h/n:
/// 1. predict with the forces that are not springs: v += dt a_E(t_s, x, v) (the system's
///    f_E = [0; a_E], gravity and drag for a scene), x_p = x, x += dt v;
/// 2. one Gauss-Seidel sweep over the springs, in a greedy colouring order fixed by init() (the
///    system's order within a colour: consecutive projections rarely share a particle and do
///    not wait for each other; docs/methods.md measures what the order costs on chains). Spring
///    (k, rest r, damping c) is the constraint C = |x_a - x_b| - r with compliance alpha = 1/k
///    and damping beta = c (alpha~ = alpha/dt^2, gamma = alpha~ beta dt^2 / dt = alpha beta / dt).
///    With lambda = 0 at the single iteration, u = (x_a - x_b)/|x_a - x_b|, w = w_a + w_b
///    (inverse masses, 0 for a fixed end) and XPBD's update multiplied through by k dt^2 (finite
///    for k = 0):
///      dlambda = -(k dt^2 C + c dt u.((x_a - x_pa) - (x_b - x_pb))) / ((k dt^2 + c dt) w + 1),
///      x_a += w_a dlambda u,  x_b -= w_b dlambda u;
/// 3. v = (x - x_p)/dt.
///
/// Order 1 in dt = h/n (not in h alone): on one linear spring a substep is exactly backward
/// Euler, m (v1 - v)/dt = -k (x1 - r) - c v1, x1 = x + dt v1; on a network one Gauss-Seidel sweep
/// is an approximation of that backward Euler step (position-based projection, not a converged
/// solve), and the error is first order in dt. stages() = n: one evaluation of a_E and one
/// sweep per substep (rhs_evals() counts substeps). Not FSAL.
///
/// Stability (oscillator model): the model is n backward Euler steps of dt, M = M_BE(h w/n,
/// zeta)^n, M_BE = [[1 + 2 zeta s, s], [-s, 1]] / (1 + 2 zeta s + s^2), s = dt w: its eigenvalues
/// have modulus (1 + 2 zeta s + s^2)^(-1/2) < 1, so it is unconditionally stable on one spring and
/// damps undamped oscillations. Exact for one spring (tested); on a network of springs the sweep
/// is not backward Euler and ordo's stability study measures its growth.
///
/// Requirements: sys.is_second_order(), sys.has_distance_constraints() and sys.has_split();
/// init() throws std::invalid_argument otherwise. Positions of fixed ends (pins) come from the
/// constraints' anchors: pins have inverse mass 0. step() does not allocate after init().
class Xpbd final : public Stepper {
 public:
  static constexpr int default_substeps = 10;
  /// @param substeps the substeps per step, >= 1 (0: default_substeps)
  /// @throws OptionError on "substeps" for a negative value
  explicit Xpbd(int substeps = default_substeps);
  /// Reads options.substeps (0: default_substeps).
  explicit Xpbd(const IntegratorOptions& options) : Xpbd(options.substeps) {}

  std::string_view name() const override { return "xpbd"; }
  int order() const override { return 1; }
  /// The substeps: one evaluation of a_E and one constraint sweep each.
  int stages() const override { return substeps_; }
  bool needs_second_order() const override { return true; }
  bool needs_distance_constraints() const override { return true; }
  int substeps() const { return substeps_; }
  void init(const OdeSystem& sys) override;
  void step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) override;
  std::vector<std::pair<std::string, std::string>> settings() const override;

  StabilityModel stability_model() const override { return StabilityModel::oscillator; }
  /// E = M_BE(hw/n, zeta)^n - I, accumulated as E <- E + E_BE + E E_BE without cancellation,
  /// E_BE = [[-s^2, s], [-s, -2 zeta s - s^2]] / (1 + 2 zeta s + s^2), s = hw/n.
  Eigen::Matrix2d oscillator_increment(Real hw, Real zeta) const override;

 private:
  /// A constraint as the sweep reads it: ends, inverse masses and the substep's coefficients.
  struct Projection {
    Index a = 0, b = -1;  ///< offsets in x (b = -1: fixed at anchor)
    Real wa = 0, wb = 0;  ///< inverse masses (wb = 0 for a fixed end)
    Real k = 0, c = 0, rest = 0;
    Real kdt2 = 0, cdt = 0, inv_denominator = 0;  ///< k dt^2, c dt, 1 / ((k dt^2 + c dt) w + 1)
    Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
  };
  /// Sets the coefficients of the substep dt (when it changes).
  void prepare(Real dt);
  /// One Gauss-Seidel sweep over the constraints (step 2 above).
  void project(VectorRef x) const;

  int substeps_;
  std::vector<Projection> projections_;  ///< the system's constraints, in colouring order
  Real prepared_dt_ = 0;                 ///< the substep the coefficients are for
  Vector x_prev_;                        ///< positions at the start of the substep
  Vector f_explicit_;                    ///< f_E = [0; a_E]
};

}  // namespace ordo
