// SPDX-License-Identifier: BSD-3-Clause
// Small systems with exact solutions for the SUNDIALS adapter tests (independent of the built-in
// problem library): a harmonic oscillator whose Jacobian has no diagonal, the semi-discrete heat
// equation (stiff, tridiagonal Jacobian, explicit/implicit split), a forced pendulum, and wrappers
// that hide a Jacobian or throw.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "ordo/core/ode_system.hpp"
#include "ordo/sundials/cvode_integrator.hpp"

namespace ordo::sundials_test {

/// The names of the SUNDIALS methods' linear solvers, for loops over them in tests.
inline std::vector<std::string> sundials_linsol_names() {
  std::vector<std::string> names;
  for (LinearSolver l : sundials_linear_solvers()) names.emplace_back(to_string(l));
  return names;
}
/// A linear solver by name, "" for automatic (the method's default).
inline LinearSolver linsol_of(std::string_view name) {
  return name.empty() ? LinearSolver::automatic : parse_linear_solver(name);
}
/// A KLU ordering by name, "" for unset.
inline std::optional<KluOrdering> ordering_of(std::string_view name) {
  if (name.empty()) return std::nullopt;
  return parse_klu_ordering(name);
}
inline bool is_reduced_linsol(std::string_view name) {
  return name == "reduced-klu" || name == "reduced-cg";
}

/// Sets J to the given pattern with zero values (every structural nonzero present, compressed).
inline void set_pattern(SparseMatrix& J, Index n, const std::vector<std::pair<Index, Index>>& ij) {
  std::vector<Eigen::Triplet<Real, std::int64_t>> triplets;
  for (const auto& [i, j] : ij) triplets.emplace_back(i, j, 0.0);
  J.resize(n, n);
  J.setFromTriplets(triplets.begin(), triplets.end());
  J.makeCompressed();
}

/// Harmonic oscillator x'' = -omega^2 x as y = [x, v]:
///   y' = [v, -omega^2 x],  J = [[0, 1], [-omega^2, 0]]  (no diagonal entries),
///   exact x(t) = x0 cos(omega t) + v0/omega sin(omega t), v(t) = x'(t). Non-stiff, |y| = O(1).
class Oscillator final : public OdeSystem, public ExactSolution {
 public:
  explicit Oscillator(Real omega = 2.0, Real x0 = 1.0, Real v0 = 0.5)
      : omega_(omega), x0_(x0), v0_(v0) {}
  Index size() const override { return 2; }
  std::string_view name() const override { return "test-oscillator"; }
  void rhs(Real, ConstVectorRef y, VectorRef ydot) const override {
    ydot[0] = y[1];
    ydot[1] = -omega_ * omega_ * y[0];
  }
  bool has_jacobian() const override { return true; }
  void jacobian_pattern(SparseMatrix& J) const override { set_pattern(J, 2, {{1, 0}, {0, 1}}); }
  void jacobian(Real, ConstVectorRef, SparseMatrix& J) const override {
    J.coeffRef(1, 0) = -omega_ * omega_;
    J.coeffRef(0, 1) = 1.0;
  }
  void exact(Real t, VectorRef y) const override {
    y[0] = x0_ * std::cos(omega_ * t) + v0_ / omega_ * std::sin(omega_ * t);
    y[1] = -x0_ * omega_ * std::sin(omega_ * t) + v0_ * std::cos(omega_ * t);
  }
  Vector y0() const { return Vector{{x0_, v0_}}; }

 private:
  Real omega_, x0_, v0_;
};

/// Semi-discrete heat equation with decay, u_t = u_xx - a u on (0, 1), u = 0 at both ends, on n
/// interior points x_i = i h, h = 1/(n+1):
///   y' = D y - a y,  D = tridiag(1, -2, 1) / h^2,
///   split f_I = D y (stiff, implicit), f_E = -a y (explicit).
/// The sine vectors s_k,i = sin(k pi x_i) are eigenvectors of D with eigenvalues
/// mu_k = -(4/h^2) sin^2(k pi h / 2), so y0 = sum_k c_k s_k gives the exact solution
/// y(t) = sum_k c_k exp((mu_k - a) t) s_k. With modes 1, 3 and n the stiffness ratio is
/// |mu_n / mu_1| ~ 4 (n+1)^2 / pi^2 (about 390 for n = 30).
class Heat final : public OdeSystem, public ExactSolution {
 public:
  explicit Heat(Index n = 30, Real a = 1.0) : n_(n), a_(a), h_(1.0 / static_cast<Real>(n + 1)) {}
  Index size() const override { return n_; }
  std::string_view name() const override { return "test-heat"; }
  void rhs(Real t, ConstVectorRef y, VectorRef ydot) const override {
    rhs_implicit(t, y, ydot);
    ydot -= a_ * y;
  }
  bool has_jacobian() const override { return true; }
  void jacobian_pattern(SparseMatrix& J) const override {
    std::vector<std::pair<Index, Index>> ij;
    for (Index i = 0; i < n_; ++i) {
      if (i > 0) ij.emplace_back(i, i - 1);
      ij.emplace_back(i, i);
      if (i + 1 < n_) ij.emplace_back(i, i + 1);
    }
    set_pattern(J, n_, ij);
  }
  void jacobian(Real t, ConstVectorRef y, SparseMatrix& J) const override {
    implicit_jacobian(t, y, J);
    for (Index i = 0; i < n_; ++i) J.coeffRef(i, i) -= a_;
  }
  bool has_split() const override { return true; }
  void rhs_explicit(Real, ConstVectorRef y, VectorRef f) const override { f = -a_ * y; }
  void rhs_implicit(Real, ConstVectorRef y, VectorRef f) const override {
    const Real s = 1.0 / (h_ * h_);
    for (Index i = 0; i < n_; ++i) {
      const Real left = i > 0 ? y[i - 1] : 0.0;
      const Real right = i + 1 < n_ ? y[i + 1] : 0.0;
      f[i] = s * (left - 2.0 * y[i] + right);
    }
  }
  void implicit_jacobian(Real, ConstVectorRef, SparseMatrix& J) const override {
    const Real s = 1.0 / (h_ * h_);
    for (Index j = 0; j < n_; ++j) {
      for (SparseMatrix::InnerIterator it(J, j); it; ++it) {
        it.valueRef() = it.row() == j ? -2.0 * s : s;
      }
    }
  }
  void exact(Real t, VectorRef y) const override {
    y.setZero();
    for (const auto& [k, c] : modes()) {
      const Real mu = -4.0 / (h_ * h_) * std::pow(std::sin(k * M_PI * h_ / 2.0), 2);
      for (Index i = 0; i < n_; ++i) {
        y[i] += c * std::exp((mu - a_) * t) * std::sin(k * M_PI * h_ * static_cast<Real>(i + 1));
      }
    }
  }
  Vector y0() const {
    Vector y(n_);
    exact(0.0, y);
    return y;
  }
  /// The largest |eigenvalue| of the Jacobian, 4/h^2 + a.
  Real stiffness() const { return 4.0 / (h_ * h_) + a_; }

 private:
  std::vector<std::pair<Real, Real>> modes() const {
    return {{1.0, 1.0}, {3.0, 0.5}, {static_cast<Real>(n_), 0.1}};
  }
  Index n_;
  Real a_, h_;
};

/// Forced pendulum y1' = y2, y2' = -sin(y1) + 0.1 cos(t): nonlinear and non-autonomous, so that
/// a Runge-Kutta comparison exercises A, b and c. No exact solution.
class ForcedPendulum final : public OdeSystem {
 public:
  Index size() const override { return 2; }
  std::string_view name() const override { return "test-forced-pendulum"; }
  void rhs(Real t, ConstVectorRef y, VectorRef ydot) const override {
    ydot[0] = y[1];
    ydot[1] = -std::sin(y[0]) + 0.1 * std::cos(t);
  }
};

/// The same f as `inner`, without the Jacobian (forces difference-quotient Jacobians) and split.
class WithoutJacobian final : public OdeSystem {
 public:
  explicit WithoutJacobian(const OdeSystem& inner) : inner_(inner) {}
  Index size() const override { return inner_.size(); }
  std::string_view name() const override { return "test-without-jacobian"; }
  void rhs(Real t, ConstVectorRef y, VectorRef ydot) const override { inner_.rhs(t, y, ydot); }

 private:
  const OdeSystem& inner_;
};

/// The oscillator with an rhs() that throws once t > t_throw, and a jacobian() that throws when
/// jacobian_throws is set (has_jacobian() stays true, so an explicit method must not call it).
class Throwing final : public OdeSystem {
 public:
  explicit Throwing(Real t_throw, bool jacobian_throws = false)
      : t_throw_(t_throw), jacobian_throws_(jacobian_throws) {}
  Index size() const override { return 2; }
  std::string_view name() const override { return "test-throwing"; }
  void rhs(Real t, ConstVectorRef y, VectorRef ydot) const override {
    if (t > t_throw_) throw std::runtime_error("deliberate failure in rhs at t > t_throw");
    inner_.rhs(t, y, ydot);
  }
  bool has_jacobian() const override { return true; }
  void jacobian_pattern(SparseMatrix& J) const override { inner_.jacobian_pattern(J); }
  void jacobian(Real t, ConstVectorRef y, SparseMatrix& J) const override {
    if (jacobian_throws_) throw std::runtime_error("deliberate failure in jacobian");
    inner_.jacobian(t, y, J);
  }
  bool has_split() const override { return true; }
  void rhs_explicit(Real t, ConstVectorRef y, VectorRef f) const override { rhs(t, y, f); }
  void rhs_implicit(Real, ConstVectorRef, VectorRef f) const override { f.setZero(); }
  void implicit_jacobian(Real t, ConstVectorRef y, SparseMatrix& J) const override {
    if (jacobian_throws_) throw std::runtime_error("deliberate failure in jacobian");
    inner_.jacobian(t, y, J);
    J.coeffs().setZero();
  }
  Vector y0() const { return inner_.y0(); }

 private:
  Oscillator inner_;
  Real t_throw_;
  bool jacobian_throws_;
};

/// Records the largest time at which f or its Jacobian was evaluated (forwards f and J only).
class TimeRecorder final : public OdeSystem {
 public:
  explicit TimeRecorder(const OdeSystem& inner) : inner_(inner) {}
  Index size() const override { return inner_.size(); }
  std::string_view name() const override { return "test-time-recorder"; }
  void rhs(Real t, ConstVectorRef y, VectorRef ydot) const override {
    t_max = std::max(t_max, t);
    inner_.rhs(t, y, ydot);
  }
  bool has_jacobian() const override { return inner_.has_jacobian(); }
  void jacobian_pattern(SparseMatrix& J) const override { inner_.jacobian_pattern(J); }
  void jacobian(Real t, ConstVectorRef y, SparseMatrix& J) const override {
    t_max = std::max(t_max, t);
    inner_.jacobian(t, y, J);
  }
  mutable Real t_max = -std::numeric_limits<Real>::infinity();

 private:
  const OdeSystem& inner_;
};

/// Max-norm error of integrator-like state y against the exact solution at t.
inline Real max_error(const ExactSolution& exact, Real t, const Vector& y) {
  Vector y_exact = Vector::Zero(y.size());
  exact.exact(t, y_exact);
  return (y - y_exact).lpNorm<Eigen::Infinity>();
}

}  // namespace ordo::sundials_test
