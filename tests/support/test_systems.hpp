// SPDX-License-Identifier: BSD-3-Clause
// Small systems for unit tests, written out here so that a test does not depend on the code it
// checks. Each states its equations.
#pragma once

#include <cmath>
#include <string_view>

#include "ordo/core/ode_system.hpp"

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

}  // namespace ordo::test
