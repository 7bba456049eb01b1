// SPDX-License-Identifier: BSD-3-Clause
// The generic Rosenbrock stepper (Hairer, Wanner, Solving ODEs II, sec. IV.7) and its tables:
// ROS34PW2 (Rang and Angermann 2005) and RODAS4 (Hairer and Wanner, Hairer's rodas.f).
#include "ordo/steppers/rosenbrock.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/LU>

#include "ordo/core/format.hpp"

namespace ordo {
namespace {

constexpr Real eps = std::numeric_limits<Real>::epsilon();

/// The order conditions are met to this (the published coefficients have 16 digits).
constexpr Real condition_tol = 1e-12;

Eigen::MatrixXd lower(int s, std::initializer_list<Real> rows_below_diagonal) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(s, s);
  auto it = rows_below_diagonal.begin();
  for (int i = 1; i < s; ++i)
    for (int j = 0; j < i; ++j) m(i, j) = *it++;
  return m;
}

/// The conditions of HW II table 7.1 for weights w up to order p; beta = alpha + Gamma off the
/// diagonal. @return the first failed condition's name, or empty.
std::string failed_condition(const RosenbrockTableau& t, const Vector& w, int p) {
  const int s = t.stages();
  const Real g = t.gamma;
  Eigen::MatrixXd beta = t.alpha + t.Gamma;
  beta.diagonal().setZero();
  const Vector one = Vector::Ones(s);
  const Vector a = t.alpha * one;  // alpha_i
  const Vector bb = beta * one;    // beta'_i
  struct Condition {
    int order;
    const char* name;
    Real value, expected;
  };
  const Condition conditions[] = {
      {1, "sum b = 1", w.sum(), 1},
      {2, "sum b beta = 1/2 - gamma", w.dot(bb), 0.5 - g},
      {3, "sum b alpha^2 = 1/3", w.dot(a.cwiseProduct(a)), 1.0 / 3},
      {3, "sum b beta beta' = 1/6 - gamma + gamma^2", w.dot(beta * bb), 1.0 / 6 - g + g * g},
      {4, "sum b alpha^3 = 1/4", w.dot(a.cwiseProduct(a).cwiseProduct(a)), 0.25},
      {4, "sum b alpha (alpha beta') = 1/8 - gamma/3", w.dot(a.cwiseProduct(t.alpha * bb)),
       1.0 / 8 - g / 3},
      {4, "sum b beta alpha^2 = 1/12 - gamma/3", w.dot(beta * a.cwiseProduct(a)), 1.0 / 12 - g / 3},
      {4, "sum b beta beta beta' = 1/24 - gamma/2 + 3/2 gamma^2 - gamma^3", w.dot(beta * beta * bb),
       1.0 / 24 - g / 2 + 1.5 * g * g - g * g * g},
  };
  for (const Condition& c : conditions)
    if (c.order <= p && !(std::abs(c.value - c.expected) <= condition_tol))
      return std::string(c.name) + " (off by " + format_number(c.value - c.expected, 3) + ")";
  return {};
}

}  // namespace

bool RosenbrockTableau::validate(std::string* why) const {
  const auto fail = [&](const std::string& what) {
    if (why) *why = name + ": " + what;
    return false;
  };
  const int s = stages();
  if (s < 1 || b_hat.size() != s || alpha.rows() != s || alpha.cols() != s || Gamma.rows() != s ||
      Gamma.cols() != s)
    return fail("alpha, Gamma, b and b_hat must have the stages' sizes");
  if (!(gamma > 0)) return fail("gamma must be positive");
  for (int i = 0; i < s; ++i) {
    if (Gamma(i, i) != gamma) return fail("the diagonal of Gamma must be gamma");
    for (int j = i; j < s; ++j)
      if (alpha(i, j) != 0 || (j > i && Gamma(i, j) != 0))
        return fail("alpha must be strictly and Gamma lower triangular");
  }
  if (std::string f = failed_condition(*this, b, order); !f.empty())
    return fail("order " + std::to_string(order) + ": " + f);
  if (std::string f = failed_condition(*this, b_hat, embedded_order); !f.empty())
    return fail("embedded order " + std::to_string(embedded_order) + ": " + f);
  return true;
}

RosenbrockCoefficients transformed(const RosenbrockTableau& t) {
  const int s = t.stages();
  const Eigen::MatrixXd inv =
      t.Gamma.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(s, s));
  RosenbrockCoefficients c;
  c.gamma = t.gamma;
  c.a = t.alpha * inv;
  c.c = -inv;
  c.c.diagonal().setZero();
  c.m = inv.transpose() * t.b;
  c.m_hat = inv.transpose() * t.b_hat;
  c.alpha_sum = t.alpha.rowwise().sum();
  c.gamma_sum = t.Gamma.rowwise().sum();
  return c;
}

const RosenbrockTableau& ros34pw2_tableau() {
  static const RosenbrockTableau t = [] {
    RosenbrockTableau r;
    r.name = "ros34pw2";
    r.order = 3;
    r.embedded_order = 2;
    r.gamma = 4.3586652150845900e-01;
    r.alpha = lower(
        4, {8.7173304301691801e-01, 8.4457060015369423e-01, -1.1299064236484185e-01, 0, 0, 1});
    r.Gamma = lower(4, {-8.7173304301691801e-01, -9.0338057013044082e-01, 5.4180672388095326e-02,
                        2.4212380706095346e-01, -1.2232505839045147e+00, 5.4526025533510214e-01});
    r.Gamma.diagonal().setConstant(r.gamma);
    r.b = Vector{{2.4212380706095346e-01, -1.2232505839045147e+00, 1.5452602553351020e+00,
                  4.3586652150845900e-01}};
    r.b_hat = Vector{{3.7810903145819369e-01, -9.6042292212423178e-02, 5.0000000000000000e-01,
                      2.1793326075422950e-01}};
    return r;
  }();
  return t;
}

const RosenbrockTableau& rodas4_tableau() {
  static const RosenbrockTableau t = [] {
    // rodas.f (ROCOE, METH = 1) in the transformed form: a_ij, c_ij (with the sign of
    // c = diag(1/gamma) - Gamma^{-1}); stage 6 is y + sum_{j<5} a_5j U_j + U_5, and the
    // solutions are y + that + U_6 (order 4) and the stage itself (order 3).
    const int s = 6;
    Eigen::MatrixXd a =
        lower(s, {1.544000000000000, 0.9466785280815826, 0.2557011698983284, 3.314825187068521,
                  2.896124015972201, 0.9986419139977817, 1.221224509226641, 6.019134481288629,
                  12.53708332932087, -0.6878860361058950, 1.221224509226641, 6.019134481288629,
                  12.53708332932087, -0.6878860361058950, 1});
    const Eigen::MatrixXd c =
        lower(s, {-5.668800000000000, -2.430093356833875, -0.2063599157091915, -0.1073529058151375,
                  -9.594562251023355, -20.47028614809616, 7.496443313967647, -10.24680431464352,
                  -33.99990352819905, 11.70890893206160, 8.083246795921522, -7.981132988064893,
                  -31.52159432874371, 16.31930543123136, -6.058818238834054});
    RosenbrockTableau r;
    r.name = "rodas4";
    r.order = 4;
    r.embedded_order = 3;
    r.gamma = 0.25;
    Eigen::MatrixXd inv = -c;
    inv.diagonal().setConstant(1 / r.gamma);
    r.Gamma = inv.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(s, s));
    r.Gamma.diagonal().setConstant(r.gamma);
    r.alpha = (a * r.Gamma).triangularView<Eigen::StrictlyLower>();
    const Vector m{{a(4, 0), a(4, 1), a(4, 2), a(4, 3), 1, 1}};
    const Vector m_hat{{a(4, 0), a(4, 1), a(4, 2), a(4, 3), 1, 0}};
    r.b = r.Gamma.transpose() * m;
    r.b_hat = r.Gamma.transpose() * m_hat;
    return r;
  }();
  return t;
}

std::complex<Real> rosenbrock_stability_increment(const RosenbrockTableau& tableau,
                                                  std::complex<Real> z) {
  ButcherTableau equivalent;  // the DIRK with A = alpha + Gamma has the same R(z)
  equivalent.A = tableau.alpha + tableau.Gamma;
  equivalent.b = tableau.b;
  equivalent.diagonally_implicit = true;
  return butcher_stability_increment(equivalent, z);
}

// ------------------------------------------------------------------------------ the stepper

Rosenbrock::Rosenbrock(RosenbrockTableau tableau, std::string name,
                       const IntegratorOptions& options)
    : NewtonStepper(options),
      tableau_(std::move(tableau)),
      coef_(transformed(tableau_)),
      name_(name.empty() ? tableau_.name : std::move(name)) {
  std::string why;
  if (!tableau_.validate(&why)) throw std::invalid_argument("Rosenbrock: " + why);
}

void Rosenbrock::init(const OdeSystem& sys) {
  NewtonStepper::init(sys);
  U_.setZero(sys.size(), tableau_.stages());
  f0_.setZero(sys.size());
  f_t_.setZero(sys.size());
  jacobian_y_.setZero(sys.size());
  jacobian_valid_ = false;
}

std::vector<std::pair<std::string, std::string>> Rosenbrock::settings() const {
  auto s = NewtonStepper::settings();
  s.back() = {"newton", "none: one matrix I - h gamma J per step at (t_n, y_n), " +
                            std::to_string(tableau_.stages()) + " linear solves"};
  s.emplace_back("df_dt", "forward difference, delta = sqrt(eps) max(|t|, h)");
  return s;
}

void Rosenbrock::stages_from(const OdeSystem& sys, Real t, Real h, ConstVectorRef y) {
  const int s = tableau_.stages();
  const Real gamma_h = h * coef_.gamma;
  // f_t by a forward difference; the step actually taken in t is (t + delta) - t.
  const Real delta = ((t + std::sqrt(eps) * std::max(std::abs(t), h)) - t);
  sys.rhs(t + delta, y, f_t_);
  ++rhs_evals_;
  f_t_ = (f_t_ - f0_) / delta;
  // A step retried from the same (t, y) after a rejection keeps its Jacobian: only the matrix
  // I - h gamma J changes with h.
  const bool same_point = jacobian_valid_ && t == jacobian_t_ && y == jacobian_y_;
  setup(t, y, gamma_h, t, h, same_point);
  if (!same_point) {
    jacobian_t_ = t;
    jacobian_y_ = y;
    jacobian_valid_ = true;
  }
  const Real y_norm = y.lpNorm<Eigen::Infinity>();
  for (int i = 0; i < s; ++i) {
    if (i == 0) {
      f_ = f0_;
    } else {
      y_stage_ = y;
      for (int j = 0; j < i; ++j)
        if (coef_.a(i, j) != 0.0) y_stage_ += coef_.a(i, j) * U_.col(j);
      sys.rhs(t + coef_.alpha_sum(i) * h, y_stage_, f_);
      ++rhs_evals_;
    }
    // r = h gamma [f_i + sum_j (c_ij / h) U_j + gamma_i h f_t]
    r_ = gamma_h * f_;
    for (int j = 0; j < i; ++j)
      if (coef_.c(i, j) != 0.0) r_ += (coef_.gamma * coef_.c(i, j)) * U_.col(j);
    if (coef_.gamma_sum(i) != 0.0) r_ += (gamma_h * coef_.gamma_sum(i) * h) * f_t_;
    linear_solve(gamma_h, y_norm);
    U_.col(i) = dz_;
  }
}

void Rosenbrock::step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) {
  sys.rhs(t, y, f0_);
  ++rhs_evals_;
  stages_from(sys, t, h, y);
  y_next = y;
  for (int i = 0; i < tableau_.stages(); ++i)
    if (coef_.m(i) != 0.0) y_next += coef_.m(i) * U_.col(i);
}

void Rosenbrock::step_with_error(const OdeSystem& sys, Real t, Real h, ConstVectorRef y,
                                 ConstVectorRef f0, VectorRef y_next, VectorRef /*f_next*/,
                                 VectorRef error) {
  f0_ = f0;
  stages_from(sys, t, h, y);
  y_next = y;
  error.setZero();
  for (int i = 0; i < tableau_.stages(); ++i) {
    if (coef_.m(i) != 0.0) y_next += coef_.m(i) * U_.col(i);
    const Real e = coef_.m(i) - coef_.m_hat(i);
    if (e != 0.0) error += e * U_.col(i);
  }
}

}  // namespace ordo
