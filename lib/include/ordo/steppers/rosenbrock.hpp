// SPDX-License-Identifier: BSD-3-Clause
// Rosenbrock (linearly implicit Runge-Kutta) methods driven by a coefficient table: one matrix
// I - h gamma J per step, factorised through ordo::NewtonSystem (dense, klu, reduced-klu,
// reduced-cg), and s linear solves. The table's `ros34pw2` and `rodas4` (and their fixed-step
// twins) are this stepper on ros34pw2_tableau() and rodas4_tableau().
#pragma once

#include <complex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ordo/steppers/butcher_tableau.hpp"
#include "ordo/steppers/implicit_steppers.hpp"

namespace ordo {

/// @brief A Rosenbrock method in the form of Hairer and Wanner (Solving ODEs II, sec. IV.7,
/// eq. 7.4): with J = df/dy(t_n, y_n) and f_t = df/dt(t_n, y_n),
///   k_i = h f(t_n + alpha_i h, y_n + sum_{j<i} alpha_ij k_j) + h J sum_{j<=i} Gamma_ij k_j
///         + gamma_i h^2 f_t,
///   y_{n+1} = y_n + sum_i b_i k_i,  the embedded solution y_n + sum_i b_hat_i k_i,
/// where Gamma is lower triangular with the constant diagonal gamma, alpha_i = sum_j alpha_ij and
/// gamma_i = sum_j Gamma_ij.
struct RosenbrockTableau {
  std::string name;
  int order = 0;           ///< order of y_{n+1}
  int embedded_order = 0;  ///< order of the embedded solution
  Real gamma = 0;          ///< the diagonal of Gamma
  Eigen::MatrixXd alpha;   ///< s x s, strictly lower triangular
  Eigen::MatrixXd Gamma;   ///< s x s, lower triangular, diagonal gamma
  Vector b, b_hat;

  int stages() const { return static_cast<int>(b.size()); }
  /// @brief The Rosenbrock order conditions up to order() for b and embedded_order() for
  /// b_hat (HW II, table 7.1, trees up to order 4; W-method conditions are not checked), the
  /// shapes, and the diagonal. @return false with the first failed condition in *why.
  bool validate(std::string* why = nullptr) const;
};

/// @brief The same method in the transformed variables U_i = sum_{j<=i} Gamma_ij k_j
/// (HW II, eq. 7.4'), which need one matrix I - h gamma J per step:
///   (I - h gamma J) U_i = h gamma [ f(t_n + alpha_i h, y_n + sum_{j<i} a_ij U_j)
///                                   + sum_{j<i} (c_ij / h) U_j + gamma_i h f_t ],
///   y_{n+1} = y_n + sum_i m_i U_i,  error = sum_i (m_i - m_hat_i) U_i,
/// with a = alpha Gamma^{-1}, C = diag(1/gamma) - Gamma^{-1} (strictly lower part),
/// m^T = b^T Gamma^{-1}, m_hat^T = b_hat^T Gamma^{-1}.
struct RosenbrockCoefficients {
  Eigen::MatrixXd a, c;  ///< s x s, strictly lower triangular
  Vector m, m_hat;
  Vector alpha_sum, gamma_sum;  ///< alpha_i and gamma_i (time nodes and f_t weights)
  Real gamma = 0;
};
RosenbrockCoefficients transformed(const RosenbrockTableau& tableau);

/// @brief ROS34PW2 (Rang and Angermann, BIT 45, 2005, table 4.1 and sec. 4): 4 stages, order 3,
/// embedded order 2, gamma = 0.435866521508459 (that of the L-stable SDIRK3), stiffly accurate
/// (b_i = alpha_4i + Gamma_4i), L-stable; a W-method (order 3 with any approximation of J) that
/// satisfies the Prothero-Robinson conditions of order 3 (no order reduction on stiff-decay).
/// OrdinaryDiffEq's ROS34PW2.
const RosenbrockTableau& ros34pw2_tableau();

/// @brief RODAS4 (Hairer and Wanner, Solving ODEs II, sec. VI.4, table 6.3; Hairer's
/// rodas.f, METH = 1): 6 stages, order 4, embedded order 3, gamma = 1/4, stiffly accurate
/// (both solutions are stages: alpha_6 = alpha_5 = 1), L-stable. Published in the transformed
/// form (a_ij, c_ij, gamma_i); rodas4_tableau() converts it back (Gamma = (diag(1/gamma) -
/// C)^{-1}, alpha = a Gamma, b^T = m^T Gamma). OrdinaryDiffEq's Rodas4, Hairer's RODAS.
const RosenbrockTableau& rodas4_tableau();

/// @brief R(z) - 1 = z b^T (I - z (alpha + Gamma))^{-1} 1 of a Rosenbrock method on y' = lambda y
/// (alpha + Gamma is lower triangular: forward substitution, as butcher_stability_increment()).
std::complex<Real> rosenbrock_stability_increment(const RosenbrockTableau& tableau,
                                                  std::complex<Real> z);

/// @brief The generic Rosenbrock stepper on a RosenbrockTableau.
///
/// Contract (in addition to NewtonStepper's):
/// - One NewtonSystem setup per step, at (t_n, y_n) with gamma_NS = h gamma (one Jacobian
///   evaluation and one factorisation), then one linear solve per stage; no Newton iteration, so
///   step() never fails to converge (a singular matrix throws SolverError). A step from the
///   same (t_n, y_n) as the last (a retry after a rejected step) reuses the Jacobian and only
///   refactors.
/// - f_t by the forward difference (f(t + delta, y) - f(t, y)) / delta,
///   delta = sqrt(eps) max(|t|, h): one more f evaluation per step. On an autonomous system the
///   difference is exactly zero (f(t + delta, y) and f(t, y) are the same numbers).
/// - f evaluations per step: s + 1 (stages() reports s, the stages of the formula;
///   rhs_evals() counts all); step_with_error() takes f0 = f(t_n, y_n) from the driver: s.
/// - Exact for every step size on a linear autonomous system with J exact up to the
///   linear solver's accuracy: the stability function is the R(z) below.
/// - The Newton settings (newton.*) do not apply (no iteration); the reduced-cg solver's
///   tolerance is newton.tol (1 + |y_n|) as for the linearly implicit Euler step.
class Rosenbrock final : public NewtonStepper {
 public:
  /// @param[in] name the registry id name() reports (empty: the tableau's name)
  /// @throws std::invalid_argument when the tableau does not validate()
  Rosenbrock(RosenbrockTableau tableau, std::string name, const IntegratorOptions& options = {});
  std::string_view name() const override { return name_; }
  int order() const override { return tableau_.order; }
  int stages() const override { return tableau_.stages(); }
  void init(const OdeSystem& sys) override;
  void step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) override;
  /// One step from y with f0 = f(t, y) given; error = y_{n+1} - y_hat_{n+1} (order
  /// embedded_order + 1 locally).
  void step_with_error(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, ConstVectorRef f0,
                       VectorRef y_next, VectorRef f_next, VectorRef error) override;
  /// The embedded order: the estimate is O(h^{embedded_order + 1}) per step.
  int error_order() const override { return tableau_.embedded_order; }
  StabilityModel stability_model() const override { return StabilityModel::dahlquist; }
  std::complex<Real> stability_increment(std::complex<Real> z) const override {
    return rosenbrock_stability_increment(tableau_, z);
  }
  std::vector<std::pair<std::string, std::string>> settings() const override;
  const RosenbrockTableau& tableau() const { return tableau_; }

 protected:
  bool iterates() const override { return false; }

 private:
  /// The stages U_i (columns of U_), given f0 = f(t, y) in f0_.
  void stages_from(const OdeSystem& sys, Real t, Real h, ConstVectorRef y);

  RosenbrockTableau tableau_;
  RosenbrockCoefficients coef_;
  std::string name_;
  Eigen::MatrixXd U_;  ///< n x s
  Vector f0_, f_t_;
  Vector jacobian_y_;  ///< the y of the last Jacobian
  Real jacobian_t_ = 0;
  bool jacobian_valid_ = false;
};

}  // namespace ordo
