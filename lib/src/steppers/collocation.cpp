// SPDX-License-Identifier: BSD-3-Clause
// The collocation engine: tableaux from their nodes, the transformation T of A^{-1} to real
// block-diagonal form, simplified Newton on the transformed stage increments with one real and
// one complex linear system, the predictor from the last collocation polynomial, and RADAU5's
// error estimate (Hairer, Wanner, Solving ODEs II, sec. IV.8).
#include "ordo/steppers/collocation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"
#include "ordo/core/interrupt.hpp"

namespace ordo {
namespace {

constexpr Real eps = std::numeric_limits<Real>::epsilon();
constexpr int digits = 9;

/// The s x s Vandermonde-type matrix V_kj = c_j^k (k = 0..s-1).
DenseMatrix powers(const Vector& c) {
  const Index s = c.size();
  DenseMatrix V(s, s);
  for (Index k = 0; k < s; ++k)
    for (Index j = 0; j < s; ++j) V(k, j) = std::pow(c[j], static_cast<Real>(k));
  return V;
}

/// out_k = sum_j M(k, j) in_j over the columns (n x s matrices; s <= 3: no allocation).
void combine(const DenseMatrix& M, const DenseMatrix& in, DenseMatrix& out) {
  for (Index k = 0; k < M.rows(); ++k) {
    out.col(k) = M(k, 0) * in.col(0);
    for (Index j = 1; j < M.cols(); ++j) out.col(k) += M(k, j) * in.col(j);
  }
}

/// Coefficients c_0..c_s of det(I - z M) for an s x s M, s <= 3, from its principal minors:
/// c_k = (-1)^k e_k(M), e_k the sum of the k x k principal minors.
Vector det_coefficients(const DenseMatrix& M) {
  const Index s = M.rows();
  Vector c = Vector::Zero(s + 1);
  c[0] = 1;
  c[1] = -M.trace();
  if (s >= 2) {
    Real e2 = 0;
    for (Index i = 0; i < s; ++i)
      for (Index j = i + 1; j < s; ++j) e2 += M(i, i) * M(j, j) - M(i, j) * M(j, i);
    c[2] = e2;
  }
  if (s >= 3) c[3] = -M.determinant();
  return c;
}

/// Lagrange basis on the nodes {0, c_1..c_s} at x, for node c_j (j = 0..s-1).
Real lagrange(const Vector& c, Index j, Real x) {
  Real l = x / c[j];  // the factor of node 0
  for (Index m = 0; m < c.size(); ++m)
    if (m != j) l *= (x - c[m]) / (c[j] - c[m]);
  return l;
}

}  // namespace

CollocationTableau collocation_tableau(std::string name, int order, const Vector& nodes) {
  CollocationTableau t;
  t.name = std::move(name);
  t.order = order;
  t.c = nodes;
  const Index s = nodes.size();
  const DenseMatrix V = powers(nodes);
  const Eigen::PartialPivLU<DenseMatrix> lu(V);
  t.A.resize(s, s);
  Vector rhs(s);
  for (Index i = 0; i < s; ++i) {
    for (Index k = 0; k < s; ++k) rhs[k] = std::pow(nodes[i], static_cast<Real>(k + 1)) / (k + 1);
    t.A.row(i) = lu.solve(rhs).transpose();
  }
  for (Index k = 0; k < s; ++k) rhs[k] = Real(1) / static_cast<Real>(k + 1);
  t.b = lu.solve(rhs);
  return t;
}

const CollocationTableau& radau_iia_3_5() {
  static const CollocationTableau t = [] {
    const Real r6 = std::sqrt(6.0);
    Vector c(3);
    c << (4 - r6) / 10, (4 + r6) / 10, 1;
    CollocationTableau tab = collocation_tableau("radau_iia_3_5", 5, c);
    tab.b = tab.A.row(2).transpose();  // stiffly accurate, exactly
    tab.radau_estimate = true;
    return tab;
  }();
  return t;
}

const CollocationTableau& gauss_legendre_1_2() {
  static const CollocationTableau t =
      collocation_tableau("gauss_legendre_1_2", 2, Vector::Constant(1, 0.5));
  return t;
}

const CollocationTableau& gauss_legendre_2_4() {
  static const CollocationTableau t = [] {
    const Real r = std::sqrt(3.0) / 6;
    Vector c(2);
    c << 0.5 - r, 0.5 + r;
    return collocation_tableau("gauss_legendre_2_4", 4, c);
  }();
  return t;
}

const CollocationTableau& gauss_legendre_3_6() {
  static const CollocationTableau t = [] {
    const Real r = std::sqrt(15.0) / 10;
    Vector c(3);
    c << 0.5 - r, 0.5, 0.5 + r;
    return collocation_tableau("gauss_legendre_3_6", 6, c);
  }();
  return t;
}

// ----------------------------------------------------------------------------- the stepper

CollocationStepper::CollocationStepper(const CollocationTableau& tableau, std::string_view name,
                                       const IntegratorOptions& options)
    : NewtonStepper(options),
      tableau_(tableau),
      name_(name),
      rtol_(options.rtol),
      atol_(options.atol),
      atol_components_(options.atol_components) {
  const Index s = tableau.stages();
  const DenseMatrix A_inv = tableau.A.inverse();
  const Eigen::EigenSolver<DenseMatrix> es(A_inv);
  T_.setZero(s, s);
  Index col = 0;
  // the real eigenvalues first, then one column pair (Re v, Im v) per pair with Im lambda > 0
  for (int pass = 0; pass < 2; ++pass) {
    for (Index k = 0; k < s; ++k) {
      const Complex lambda = es.eigenvalues()[k];
      const bool real = std::abs(lambda.imag()) <= 1e-12 * std::abs(lambda);
      if (pass == 0 && real) {
        if (real_block_ >= 0) throw std::invalid_argument("collocation: two real eigenvalues");
        real_block_ = static_cast<int>(col);
        T_.col(col++) = es.eigenvectors().col(k).real();
      } else if (pass == 1 && !real && lambda.imag() > 0) {
        if (complex_block_ >= 0) throw std::invalid_argument("collocation: two complex pairs");
        complex_block_ = static_cast<int>(col);
        T_.col(col++) = es.eigenvectors().col(k).real();
        T_.col(col++) = es.eigenvectors().col(k).imag();
      }
    }
  }
  if (col != s) throw std::invalid_argument("collocation: A^{-1} is not diagonalisable here");
  T_inv_ = T_.inverse();
  lambda_ = T_inv_ * A_inv * T_;
  if (real_block_ >= 0) gamma_real_ = lambda_(real_block_, real_block_);
  if (complex_block_ >= 0) {
    // the block [[alpha, -beta], [beta, alpha]] acts on (u, v) as alpha + i beta on u + i v
    mu_ = Complex(lambda_(complex_block_, complex_block_),
                  lambda_(complex_block_ + 1, complex_block_));
  }
  set_stability_polynomials();
  d_ = A_inv.transpose() * tableau.b;
  if (tableau.c[s - 1] == 1 && tableau.b == tableau.A.row(s - 1).transpose())
    d_ = Vector::Unit(s, s - 1);  // stiffly accurate: y_{n+1} = Y_s exactly
  if (tableau.radau_estimate) {
    // the embedded method of order 3 with weight gamma0 = 1 / gamma at c = 0 (HW II (8.16)):
    // gamma0 + sum b^_j = 1, sum b^_j c_j^{k-1} = 1/k (k = 2, 3); e = A^{-T} (b^ - b)
    const Real gamma0 = 1 / gamma_real_;
    Vector rhs(s);
    rhs[0] = 1 - gamma0;
    for (Index k = 1; k < s; ++k) rhs[k] = Real(1) / static_cast<Real>(k + 1);
    const Vector b_hat = powers(tableau.c).partialPivLu().solve(rhs);
    dd_ = A_inv.transpose() * (b_hat - tableau.b) / gamma0;
  }
}

void CollocationStepper::set_stability_polynomials() {
  // R(z) = det(I - z A + z 1 b^T) / det(I - z A) (HW II Prop. IV.3.2)
  const Index s = stages();
  if (s > 3) throw std::invalid_argument("collocation: R(z) is implemented for s <= 3 stages");
  den_ = det_coefficients(tableau_.A);
  const Vector num = det_coefficients(tableau_.A - Vector::Ones(s) * tableau_.b.transpose());
  // A symmetric method (Gauss) has N(z) = D(-z), so |R(iy)| = 1: kept exactly, not to round-off
  bool symmetric = true;
  for (Index k = 0; k <= s; ++k)
    symmetric = symmetric && std::abs(num[k] - (k % 2 ? -1 : 1) * den_[k]) <= 1e-12;
  r_increment_.setZero(s + 1);
  for (Index k = 1; k <= s; ++k)
    r_increment_[k] = symmetric ? (k % 2 ? -2 * den_[k] : 0) : num[k] - den_[k];
}

void CollocationStepper::init(const OdeSystem& sys) {
  NewtonStepper::init(sys);
  const Index n = sys.size();
  const Index s = stages();
  for (DenseMatrix* m : {&Z_, &W_, &F_, &R_, &dW_, &dZ_, &last_Z_}) m->setZero(n, s);
  for (Vector* v : {&ys_, &rhs_, &sol_, &weights_, &last_y_}) v->setZero(n);
  crhs_.setZero(n);
  csol_.setZero(n);
  eta_ = 1;
  have_last_ = false;
  if (atol_components_.size() != 0 && atol_components_.size() != n)
    throw OptionError("atol", "per-component atol has " + std::to_string(atol_components_.size()) +
                                  " entries, the system " + std::to_string(n));
}

int CollocationStepper::error_order() const { return tableau_.radau_estimate ? 3 : 0; }

void CollocationStepper::polynomial(Real theta, VectorRef out) const {
  out.setZero();
  for (Index j = 0; j < stages(); ++j) out += lagrange(tableau_.c, j, theta) * last_Z_.col(j);
}

void CollocationStepper::interpolate(Real theta, VectorRef y) const {
  polynomial(theta, y);
  y += last_y_;
}

void CollocationStepper::predict(Real t, Real h) {
  const bool continues =
      have_last_ && std::abs(t - (last_t_ + last_h_)) <= 8 * eps * (std::abs(t) + last_h_);
  if (!continues) {
    Z_.setZero();
    return;
  }
  polynomial(1, sol_);  // u(t) - y_last
  for (Index i = 0; i < stages(); ++i) {
    polynomial(1 + tableau_.c[i] * h / last_h_, Z_.col(i));
    Z_.col(i) -= sol_;
  }
}

void CollocationStepper::setup_matrices(Real t, ConstVectorRef y, Real h) {
  const auto singular = [&](const std::string& which) {
    return SolverError(std::string(name()) + ": the " + which +
                       " Newton matrix is singular at t = " + format_number(t, digits) +
                       " (h = " + format_number(h, digits) + ")");
  };
  if (real_block_ >= 0 && !newton_->setup(t, y, h / gamma_real_)) throw singular("real");
  if (complex_block_ >= 0 && !newton_->setup_complex(t, y, h / mu_, real_block_ >= 0))
    throw singular("complex");
}

void CollocationStepper::solve_blocks(Real h, Real y_norm) {
  // R = G - (1/h) (Lambda x I) W with G = (T^{-1} x I) F; (I - g J) x = g R_k per block
  if (real_block_ >= 0) {
    const auto k = static_cast<Index>(real_block_);
    const Real g = h / gamma_real_;
    rhs_ = g * (R_.col(k) - (gamma_real_ / h) * W_.col(k));
    const Real tol = std::max(0.1 * newton_options_.tol * (1 + y_norm), 1e-12 * rhs_.norm());
    newton_->solve(rhs_, sol_, g, tol);
    dW_.col(k) = sol_;
  }
  if (complex_block_ >= 0) {
    const auto k = static_cast<Index>(complex_block_);
    const Complex g = h / mu_;
    const Complex i(0, 1);
    crhs_ = g * (R_.col(k).cast<Complex>() + i * R_.col(k + 1).cast<Complex>()) -
            (W_.col(k).cast<Complex>() + i * W_.col(k + 1).cast<Complex>());
    newton_->solve_complex(crhs_, csol_);
    dW_.col(k) = csol_.real();
    dW_.col(k + 1) = csol_.imag();
  }
}

Real CollocationStepper::correction_norm(Test test) const {
  if (test == Test::fixed) return dZ_.lpNorm<Eigen::Infinity>();
  Real sum = 0;
  for (Index j = 0; j < dZ_.cols(); ++j) sum += (dZ_.col(j).cwiseProduct(weights_)).squaredNorm();
  return std::sqrt(sum / static_cast<Real>(dZ_.size()));
}

namespace {
/// The smallest contraction a first Newton iteration is credited with (see solve_stages).
constexpr Real first_contraction_floor = 0.01;
}  // namespace

Real CollocationStepper::roundoff_floor(Real y_norm, Real h) const {
  // At the round-off floor the corrections stop contracting: what is left is noise. The residual
  // (T^{-1} x I)(F - (h A)^{-1} Z) cancels terms of the size of y, Z and h F (stiff springs:
  // h |F| >> |y|), so the floor is relative to the largest.
  const Real terms =
      std::max({y_norm, Z_.lpNorm<Eigen::Infinity>(), h * F_.lpNorm<Eigen::Infinity>()});
  return roundoff_ulps * eps * (1 + terms);
}

Real CollocationStepper::adaptive_newton_tolerance() const {
  return std::max(10 * eps / rtol_, std::min(0.03, std::sqrt(rtol_)));  // RADAU5's fnewt
}

Real CollocationStepper::newton_tolerance(ConstVectorRef y, Test test) {
  if (test == Test::fixed) return newton_options_.tol * (1 + y.lpNorm<Eigen::Infinity>());
  for (Index i = 0; i < y.size(); ++i) {
    const Real a = atol_components_.size() != 0 ? atol_components_[i] : atol_;
    weights_[i] = 1 / (a + rtol_ * std::abs(y[i]));
  }
  return adaptive_newton_tolerance();
}

void CollocationStepper::solve_stages(const OdeSystem& sys, Real t, Real h, ConstVectorRef y,
                                      Test test) {
  const Index s = stages();
  predict(t, h);
  combine(T_inv_, Z_, W_);
  setup_matrices(t, y, h);
  const Real y_norm = y.lpNorm<Eigen::Infinity>();
  const Real tol = newton_tolerance(y, test);
  Real previous = 0, correction = 0;
  int on_matrix = 0;  // iterations on the current Newton matrices
  // The first iteration's contraction is not measured yet: the adaptive mode takes the last
  // step's (HW II (8.12)), but no less than first_contraction_floor: after steps on which
  // Newton converged at once (free flight: a linear ODE) the last contraction is near zero and
  // RADAU5's floor, eps^0.8, would accept any first correction, so a step into a contact
  // kept its unconverged stages and its error estimate missed it (error 0.12 at rtol 1e-6 on
  // tests/unit/test_varying_pattern.cpp; 4e-7 with the floor, as scipy's Radau). The fixed
  // step asks |dZ_1| <= tol, so that a run of many steps does not accumulate Newton errors of
  // size tol / eta_last (the order tests see that).
  Real eta = test == Test::weighted
                 ? std::max(std::pow(std::max(eta_, eps), 0.8), first_contraction_floor)
                 : 1;
  for (int it = 1; it <= newton_options_.max_iterations; ++it) {
    throw_if_interrupted();
    for (Index i = 0; i < s; ++i) {
      ys_ = y + Z_.col(i);
      sys.rhs(t + tableau_.c[i] * h, ys_, F_.col(i));
    }
    rhs_evals_ += s;
    ++newton_iterations_;
    combine(T_inv_, F_, R_);
    solve_blocks(h, y_norm);
    W_ += dW_;
    combine(T_, dW_, dZ_);
    Z_ += dZ_;
    correction = correction_norm(test);
    if (!std::isfinite(correction))
      throw SolverError(std::string(name()) + ": Newton iterate is not finite at t = " +
                        format_number(t, digits) + " (h = " + format_number(h, digits) + ")");
    if (it > 1) {
      const Real theta = correction / previous;
      if (test == Test::fixed && correction <= roundoff_floor(y_norm, h)) break;
      if (theta >= 2)
        throw SolverError(
            std::string(name()) + ": Newton diverges at t = " + format_number(t, digits) +
            " (h = " + format_number(h, digits) + ", contraction " + format_number(theta, 3) + ")");
      eta = theta < 1 ? theta / (1 - theta) : eta;
      if (theta < 1) eta_ = eta;
      if (test == Test::fixed && (theta > newton_options_.max_contraction ||
                                  ++on_matrix >= newton_options_.iterations_per_setup)) {
        // a fixed step cannot shrink: J at the stages' mean iterate, as NewtonStepper does
        ys_ = y + Z_.rowwise().mean();
        setup_matrices(t + tableau_.c.mean() * h, ys_, h);
        on_matrix = 0;
      }
    }
    if (eta * correction <= tol || correction == 0) return;
    previous = correction;
    if (it == newton_options_.max_iterations) break;
  }
  if (test == Test::fixed && correction <= roundoff_floor(y_norm, h)) return;
  throw SolverError(std::string(name()) + ": Newton did not converge at t = " +
                    format_number(t, digits) + ", |dZ| = " + format_number(correction, digits) +
                    " after " + std::to_string(newton_options_.max_iterations) +
                    " iterations (h = " + format_number(h, digits) + ")");
}

void CollocationStepper::step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y,
                              VectorRef y_next) {
  solve_stages(sys, t, h, y, Test::fixed);
  finish_step(t, h, y, y_next, false);
}

void CollocationStepper::finish_step(Real t, Real h, ConstVectorRef y, VectorRef y_next,
                                     bool adaptive) {
  y_next = y;
  for (Index j = 0; j < stages(); ++j) y_next += d_[j] * Z_.col(j);
  have_last_ = true;
  last_was_adaptive_ = adaptive;
  last_t_ = t;
  last_h_ = h;
  last_y_ = y;
  last_Z_ = Z_;
}

void CollocationStepper::radau_estimate(const OdeSystem& sys, Real t, Real h, ConstVectorRef y,
                                        ConstVectorRef f0, bool filtered, VectorRef error) {
  // HW II (8.19): err = (gamma/h I - J)^{-1} (f0 + (1/h) sum dd_i Z_i), with the real matrix
  // (I - (h/gamma) J) of the step: err = solve(g (f0 + ...)), g = h / gamma
  const Real g = h / gamma_real_;
  sol_.setZero();
  for (Index j = 0; j < stages(); ++j) sol_ += (dd_[j] / h) * Z_.col(j);  // sol_: the Z part
  rhs_ = g * (f0 + sol_);
  newton_->solve(rhs_, error, g);
  if (!filtered) return;
  // (8.20): the same with f(t, y + err) in place of f0, damping stiff components of err
  ys_ = y + error;
  sys.rhs(t, ys_, F_.col(0));
  ++rhs_evals_;
  rhs_ = g * (F_.col(0) + sol_);
  newton_->solve(rhs_, error, g);
}

void CollocationStepper::step_with_error(const OdeSystem& sys, Real t, Real h, ConstVectorRef y,
                                         ConstVectorRef f0, VectorRef y_next, VectorRef f_next,
                                         VectorRef error) {
  (void)f_next;
  const bool retried = have_last_ && last_was_adaptive_ && t == last_t_;
  const bool first = !have_last_;
  solve_stages(sys, t, h, y, Test::weighted);
  if (tableau_.radau_estimate) {
    radau_estimate(sys, t, h, y, f0, first || retried, error);
  } else {
    error.setZero();
  }
  finish_step(t, h, y, y_next, true);
}

std::complex<Real> CollocationStepper::stability_increment(std::complex<Real> z) const {
  // R - 1 = (N(z) - D(z)) / D(z), both by Horner (no cancellation near 0: the constant terms
  // cancel exactly and are left out)
  Complex num = 0, den = 0;
  for (Index k = den_.size() - 1; k >= 1; --k) {
    num = num * z + r_increment_[k];
    den = den * z + den_[k];
  }
  return num * z / (den * z + den_[0]);
}
std::vector<std::pair<std::string, std::string>> CollocationStepper::settings() const {
  auto s = NewtonStepper::settings();
  for (auto& [key, value] : s)
    if (key == "newton")
      value =
          "simplified Newton on the transformed stages (one real and/or one complex system), "
          "Jacobian at (t_n, y_n), predictor from the last collocation polynomial";
  if (tableau_.radau_estimate) {
    // with an error estimate (radau5 under AdaptiveIntegrator) the test is RADAU5's fnewt
    s.emplace_back("newton_tol_adaptive", format_number(adaptive_newton_tolerance(), digits) +
                                              " (WRMS; max(10 eps / rtol, min(0.03, rtol^0.5)))");
  }
  return s;
}

}  // namespace ordo
