// SPDX-License-Identifier: BSD-3-Clause
// Small systems for unit tests, written out here so that a test does not depend on the code it
// checks. Each states its equations.
#pragma once

#include <cmath>
#include <complex>
#include <string_view>

#include "ordo/core/ode_system.hpp"
#include "ordo/steppers/stepper.hpp"

namespace ordo::test {

/// Damped pendulum pair, x'' = -sin(x) - gamma v + coupling, 2 degrees of freedom:
///   a_0 = -sin(x_0) - gamma v_0 + eps (x_1 - x_0)
///   a_1 = -sin(x_1) - gamma v_1 + eps (x_0 - x_1)
/// Nonlinear, velocity dependent when gamma != 0; used to check one step of each method
/// against its formula written out by hand.
class Pendulums final : public SecondOrderSystem {
 public:
  explicit Pendulums(Real gamma = 0.1, Real eps = 0.3) : gamma_(gamma), eps_(eps) {}
  Index dofs() const override { return 2; }
  std::string_view name() const override { return "pendulums"; }
  bool acceleration_depends_on_velocity() const override { return gamma_ != 0; }
  void acceleration(Real, ConstVectorRef x, ConstVectorRef v, VectorRef a) const override {
    a[0] = -std::sin(x[0]) - gamma_ * v[0] + eps_ * (x[1] - x[0]);
    a[1] = -std::sin(x[1]) - gamma_ * v[1] + eps_ * (x[0] - x[1]);
  }

 private:
  Real gamma_, eps_;
};

/// Non-autonomous scalar problem y' = -y + sin(t) (tests that stage times t + c_i h are used):
/// y(t) = (y0 + 1/2) e^{-t} + (sin t - cos t) / 2.
class ForcedDecay final : public OdeSystem {
 public:
  Index size() const override { return 1; }
  std::string_view name() const override { return "forced-decay"; }
  void rhs(Real t, ConstVectorRef y, VectorRef ydot) const override {
    ydot[0] = -y[0] + std::sin(t);
  }
  static Real exact(Real t, Real y0) {
    return (y0 + 0.5) * std::exp(-t) + (std::sin(t) - std::cos(t)) / 2;
  }
};

/// y' = [[a, -b], [b, a]] y: the real form of y' = lambda y, lambda = a + i b; J constant (a
/// dense 2 x 2 pattern). One step of a method multiplies y = (1, 0) by R(h lambda).
class ComplexDecay final : public OdeSystem {
 public:
  explicit ComplexDecay(std::complex<Real> lambda) : l_(lambda) {}
  Index size() const override { return 2; }
  std::string_view name() const override { return "complex-decay"; }
  void rhs(Real, ConstVectorRef y, VectorRef ydot) const override {
    ydot[0] = l_.real() * y[0] - l_.imag() * y[1];
    ydot[1] = l_.imag() * y[0] + l_.real() * y[1];
  }
  bool has_jacobian() const override { return true; }
  void jacobian_pattern(SparseMatrix& J) const override {
    J.resize(2, 2);
    for (Index j = 0; j < 2; ++j)
      for (Index i = 0; i < 2; ++i) J.insert(i, j) = 1;
    J.makeCompressed();
  }
  void jacobian(Real, ConstVectorRef, SparseMatrix& J) const override {
    J.coeffRef(0, 0) = l_.real();
    J.coeffRef(0, 1) = -l_.imag();
    J.coeffRef(1, 0) = l_.imag();
    J.coeffRef(1, 1) = l_.real();
  }

 private:
  std::complex<Real> l_;
};

/// One step of stepper on y' = lambda y, z = h lambda, from y0 = 1 (ComplexDecay): y1 as a
/// complex number, R(z) for a method with a Dahlquist-model stability function.
inline std::complex<Real> one_step_factor(Stepper& stepper, std::complex<Real> z, Real h) {
  const ComplexDecay sys(z / h);
  stepper.init(sys);
  Vector y(2), y1(2);
  y << 1, 0;
  stepper.step(sys, 0, h, y, y1);
  return {y1[0], y1[1]};
}

}  // namespace ordo::test
