// SPDX-License-Identifier: BSD-3-Clause
// Fully implicit collocation Runge-Kutta methods solved the RADAU5 way (Hairer, Wanner, Solving
// ODEs II, sec. IV.8): Radau IIA of order 5 (radau5, with its embedded error estimate) and the
// Gauss-Legendre methods of orders 2, 4 and 6 (gauss2, gauss4, gauss6), on one engine.
#pragma once

#include <algorithm>
#include <complex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ordo/core/types.hpp"
#include "ordo/steppers/implicit_steppers.hpp"

namespace ordo {

/// @brief An s-stage collocation method: nodes c, its full A and b, and whether it carries the
/// Radau IIA embedded error estimate.
///
/// A and b follow from the nodes (collocation): a_ij = int_0^{c_i} l_j, b_j = int_0^1 l_j, with
/// l_j the Lagrange polynomials on c, computed by solving sum_j a_ij c_j^{k-1} = c_i^k / k,
/// sum_j b_j c_j^{k-1} = 1 / k (k = 1..s).
struct CollocationTableau {
  std::string name;
  int order = 0;
  Vector c;
  DenseMatrix A;
  Vector b;
  bool radau_estimate = false;  ///< Radau IIA 3: HW II (8.19)-(8.20) applies

  int stages() const { return static_cast<int>(c.size()); }
};

/// @brief The collocation tableau on the nodes c (distinct, in (0, 1]).
CollocationTableau collocation_tableau(std::string name, int order, const Vector& nodes);

/// Radau IIA, 3 stages, order 5: c = ((4 - sqrt 6)/10, (4 + sqrt 6)/10, 1). Stiffly accurate,
/// L-stable (HW II sec. IV.5, Table 5.6).
const CollocationTableau& radau_iia_3_5();
/// Gauss-Legendre, 1 stage, order 2 (the implicit midpoint rule): c = 1/2.
const CollocationTableau& gauss_legendre_1_2();
/// Gauss-Legendre, 2 stages, order 4: c = 1/2 -+ sqrt(3)/6.
const CollocationTableau& gauss_legendre_2_4();
/// Gauss-Legendre, 3 stages, order 6: c = 1/2 - sqrt(15)/10, 1/2, 1/2 + sqrt(15)/10.
const CollocationTableau& gauss_legendre_3_6();

/// @brief The s-stage collocation methods on the transformed simplified-Newton system.
///
/// With Z_i = Y_i - y_n the stage system is Z = h (A x I) F(Z). T (computed from A at
/// construction, Eigen's real eigen-decomposition of A^{-1}) makes Lambda = T^{-1} A^{-1} T block
/// diagonal: a real eigenvalue gamma gives one real system (gamma/h I - J) dW_k = R_k, a complex
/// pair alpha +- i beta one complex system ((alpha + i beta)/h I - J)(dW_k + i dW_{k+1}) =
/// R_k + i R_{k+1}, both through NewtonSystem (setup/solve and setup_complex/solve_complex) with
/// one Jacobian at (t_n, y_n) per step. Radau IIA 3 and Gauss 6: 1 real + 1 pair; Gauss 4: 1
/// pair; Gauss 2: 1 real. y_{n+1} = y_n + sum_j d_j Z_j, d^T = b^T A^{-1} (no f at the solution).
///
/// Contract (in addition to NewtonStepper's):
/// - Predictor: the previous step's collocation polynomial extrapolated to the new stage times
///   when the step starts where the last one ended, else Z = 0.
/// - Convergence (HW II (8.10)-(8.12)): theta_k = |dZ_k| / |dZ_{k-1}|, eta_k = theta_k / (1 -
///   theta_k) (first iteration: step(): 1, step_with_error(): max(eta of the last step,
///   eps)^0.8); converged when
///   eta_k |dZ_k| <= tol. step(): |.|_inf with tol = newton.tol (1 + |y_n|_inf);
///   step_with_error(): the weighted RMS norm with weights 1 / (atol + rtol |y_n|) and
///   tol = max(10 eps / rtol, min(0.03, sqrt(rtol))) (RADAU5's fnewt). SolverError when
///   theta_k >= 2 or after newton.max_iterations iterations. step() re-evaluates J once per step
///   at the mean of the stage iterates when theta_k > newton.max_contraction.
/// - rhs_evals(): s per Newton iteration (+ 1 per estimate on a first or retried step).
/// - linsol dense, klu, reduced-klu; reduced-cg solves the real system by CG and the complex one
///   by complex KLU on the reduced matrix.
class CollocationStepper : public NewtonStepper {
 public:
  /// @throws std::invalid_argument when A^{-1} has more than one real eigenvalue or more than
  ///         one complex pair (the engine holds one real and one complex factorisation).
  CollocationStepper(const CollocationTableau& tableau, std::string_view name,
                     const IntegratorOptions& options = {});

  std::string_view name() const override { return name_; }
  int order() const override { return tableau_.order; }
  int stages() const override { return tableau_.stages(); }
  void init(const OdeSystem& sys) override;
  void step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) override;
  StabilityModel stability_model() const override { return StabilityModel::dahlquist; }
  /// R(z) - 1 = (N(z) - D(z)) / D(z), D = det(I - z A), N = det(I - z A + z 1 b^T) (HW II
  /// Prop. IV.3.2), polynomials from A's principal minors; N(z) = D(-z) exactly for the
  /// symmetric Gauss methods, so |R(iy)| = 1 to a few ulps at every y.
  std::complex<Real> stability_increment(std::complex<Real> z) const override;
  std::vector<std::pair<std::string, std::string>> settings() const override;

  /// @name Adaptive stepping (radau5 only has an estimate)
  ///@{
  /// 3 for Radau IIA (the embedded method of HW II (8.16) has order 3), 0 otherwise.
  int error_order() const override;
  bool error_per_unit_step() const override { return false; }
  /// @brief One step with the Newton test of the adaptive mode and HW II (8.19)-(8.20):
  /// error = (I - h gamma0 J)^{-1} (gamma0 h f0 + sum e_i Z_i), and on the first step or a step
  /// retried from the same t (the driver rejected the last one) the filtered variant with
  /// f(t, y + error) in place of f0 (one more f evaluation and solve). f_next is not written.
  void step_with_error(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, ConstVectorRef f0,
                       VectorRef y_next, VectorRef f_next, VectorRef error) override;
  /// s, the order of the collocation polynomial, where it is not below the cubic Hermite
  /// interpolant's min(p, 3) (radau5, gauss6: 3, and no f evaluation at the step's end); 0 for
  /// gauss2 and gauss4 (orders 1 and 2 < 2 and 3: the drivers use Hermite). interpolate() works
  /// either way.
  int interpolant_order() const override { return stages() >= std::min(order(), 3) ? stages() : 0; }
  /// @brief y = u(t_n + theta h), the collocation polynomial of the last step, theta in [0, 1].
  void interpolate(Real theta, VectorRef y) const override;
  ///@}

  const CollocationTableau& tableau() const { return tableau_; }
  /// T and Lambda = T^{-1} A^{-1} T (block diagonal: the real eigenvalues first).
  const DenseMatrix& transformation() const { return T_; }
  const DenseMatrix& transformed_inverse() const { return lambda_; }
  /// RADAU5's dd_i = e_i / gamma0 of the estimate (empty without one).
  const Vector& estimate_weights() const { return dd_; }

 private:
  enum class Test { fixed, weighted };
  void solve_stages(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, Test test);
  void predict(Real t, Real h);
  void setup_matrices(Real t, ConstVectorRef y, Real h);
  /// dW from the residual R (n x s), block by block.
  void solve_blocks(Real h, Real y_norm);
  Real correction_norm(Test test) const;
  /// 1e3 eps (1 + max(|y|, |Z|, h |F|)), max norms: below it a correction is round-off.
  Real roundoff_floor(Real y_norm, Real h) const;
  /// RADAU5's fnewt = max(10 eps / rtol, min(0.03, sqrt(rtol))), the WRMS Newton tolerance of
  /// step_with_error().
  Real adaptive_newton_tolerance() const;
  /// The Newton tolerance of the test (weighted: also sets the error weights at y).
  Real newton_tolerance(ConstVectorRef y, Test test);
  /// P(theta) = sum_j L_j(theta) Z_j over nodes {0, c}, of the last step, into out.
  void polynomial(Real theta, VectorRef out) const;
  /// y_next from the converged stages; keeps the step for the predictor and interpolate().
  /// den_ (D's coefficients) and r_increment_ (N - D's) from the tableau.
  void set_stability_polynomials();
  void finish_step(Real t, Real h, ConstVectorRef y, VectorRef y_next, bool adaptive);
  void radau_estimate(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, ConstVectorRef f0,
                      bool filtered, VectorRef error);

  CollocationTableau tableau_;
  std::string name_;
  DenseMatrix T_, T_inv_, lambda_;
  Vector d_;                                  // y_{n+1} = y_n + Z d
  Vector dd_;                                 // radau estimate
  Vector den_, r_increment_;                  // R(z): D coefficients, N - D coefficients
  int real_block_ = -1, complex_block_ = -1;  // first column of each (-1: none)
  Real gamma_real_ = 0;                       // real eigenvalue of A^{-1}
  Complex mu_ = 0;                            // alpha + i beta of the pair
  Real rtol_ = 1e-6, atol_ = 1e-9;
  Vector atol_components_;

  DenseMatrix Z_, W_, F_, R_, dW_, dZ_;
  Vector ys_, rhs_, sol_, weights_;
  ComplexVector crhs_, csol_;
  Real eta_ = 1;
  // the last step: start, step, start value (for the predictor and interpolate())
  bool have_last_ = false;
  Real last_t_ = 0, last_h_ = 0;
  Vector last_y_;
  DenseMatrix last_Z_;
  bool last_was_adaptive_ = false;
};

}  // namespace ordo
