// SPDX-License-Identifier: BSD-3-Clause
// The growth limit (growth_h_max): the finite-difference linearisation of real steps against
// the stability functions on linear problems, the three limits on `harmonic` (k = 1e4) and
// `stiff-decay`, the trajectory states, and a linear system whose flow grows.
#define BOOST_TEST_MODULE stability_growth
#include "ordo/studies/stability.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"

using ordo::Real;
using ordo::Vector;
namespace tt = boost::test_tools;

namespace {

/// y' = diag(a, b) y (a > 0 grows, b < 0 decays), y0 = (1, 1), on [0, 1]: no exact solution is
/// declared, so the trajectory comes from the tight adaptive run.
class GrowDecay final : public ordo::OdeSystem {
 public:
  GrowDecay(Real a, Real b) : a_(a), b_(b) {}
  ordo::Index size() const override { return 2; }
  std::string_view name() const override { return "grow-decay"; }
  void rhs(Real, ordo::ConstVectorRef y, ordo::VectorRef ydot) const override {
    ydot[0] = a_ * y[0];
    ydot[1] = b_ * y[1];
  }

 private:
  Real a_, b_;
};

ordo::Problem grow_decay(Real a, Real b) {
  ordo::Problem p;
  p.name = "grow-decay";
  p.system = std::make_shared<GrowDecay>(a, b);
  p.y0 = Vector::Ones(2);
  p.t0 = 0;
  p.t_end = 1;
  return p;
}

const ordo::MethodStability& method(const ordo::ProblemStability& s, const std::string& name) {
  for (const auto& m : s.methods)
    if (m.method == name) return m;
  BOOST_FAIL("no method " << name);
  return s.methods.front();
}

}  // namespace

// On a linear problem one step is M = R(h J): the multiplier on an eigenvector is R(h lambda).
// The finite differences are exact up to round-off, u |Phi(y)| / eps ~ 1e-16 x 3e2 / 3e-4 = 1e-10
// (|Phi(y)| reaches h w^2 = 300): 1e-9 of |R| allowed, 100x below tau.
BOOST_AUTO_TEST_CASE(multiplier_is_the_stability_function_on_harmonic) {
  const ordo::Problem p = ordo::make_problem("harmonic", {{"k", "1e4"}});
  const auto states = ordo::trajectory_states(p, p.t_end, {});
  BOOST_REQUIRE_EQUAL(states.size(), 5u);
  for (const char* name : {"euler", "midpoint", "rk4", "ssprk3", "implicit-euler"}) {
    const auto stepper = ordo::make_stepper(name);
    stepper->init(*p.system);
    for (const auto& state : states) {
      BOOST_REQUIRE(state.dense);
      for (const Real h : {1e-3, 1e-2, 3e-2}) {
        const auto& pair = state.pairs.front();
        const std::complex<Real> mu =
            ordo::step_multiplier(*stepper, *p.system, state.t, state.y, pair.vector, h);
        const std::complex<Real> r = stepper->stability_function(h * pair.lambda);
        BOOST_TEST_CONTEXT(name << " t " << state.t << " h " << h) {
          BOOST_TEST(std::abs(mu - r) <= 1e-9 * std::abs(r));
        }
      }
    }
  }
}

// The oscillator methods' M is not a function of J; on the (x, v) plane of the mode its spectral
// radius is that of the amplification matrix M(h w, zeta) (tested against the step in
// test_stability.cpp). Steps away from the boundary h w = 2 (sqrt(zeta^2 + 1) - zeta) = 1.9025
// of symplectic Euler, where the two eigenvalues meet and their sensitivity to the 1e-10
// finite-difference error is its square root.
BOOST_AUTO_TEST_CASE(amplification_is_the_oscillator_matrix_on_damped) {
  const Real w = 100, zeta = 0.05;
  const ordo::Problem p =
      ordo::make_problem("damped", {{"k", "1e4"}, {"c", std::to_string(2 * zeta * w)}});
  Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2);
  for (const char* name : {"symplectic-euler", "verlet", "const-accel"}) {
    const auto stepper = ordo::make_stepper(name);
    stepper->init(*p.system);
    for (const Real h : {1e-3, 1e-2, 1.5e-2}) {
      const Real rho = ordo::step_amplification(*stepper, *p.system, p.t0, p.y0, Q, h);
      const Real exact =
          Eigen::EigenSolver<Eigen::Matrix2d>(stepper->amplification_matrix(h * w, zeta), false)
              .eigenvalues()
              .cwiseAbs()
              .maxCoeff();
      BOOST_TEST_CONTEXT(name << " h " << h) { BOOST_TEST(std::abs(rho - exact) <= 1e-9); }
    }
  }
}

// Acceptance: harmonic k = 1e4 (w = 100), growth, measured and predicted within 1% of each other
// (h w = 2 sqrt 2, 2, 2). Growth resolves the limit to the bisection's 1e-3 plus tau; the
// measured limit of symplectic Euler stops 0.5% short (docs/stability.md, worked example).
BOOST_AUTO_TEST_CASE(harmonic_limits_agree) {
  const ordo::Problem p = ordo::make_problem("harmonic", {{"k", "1e4"}});
  const auto s = ordo::study_stability(p, {"rk4", "symplectic-euler", "verlet"}, {});
  const Real expected[] = {2 * std::sqrt(2.0) / 100, 0.02, 0.02};
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& m = s.methods[i];
    BOOST_TEST_CONTEXT(m.method) {
      BOOST_REQUIRE(m.growth_h_max && m.measured_h_max && m.predicted_h_max);
      BOOST_TEST(*m.growth_h_max == expected[i], tt::tolerance(2e-3));
      BOOST_TEST(*m.growth_h_max == *m.measured_h_max, tt::tolerance(0.01));
      BOOST_TEST(*m.growth_h_max == *m.predicted_h_max, tt::tolerance(0.01));
      BOOST_TEST(*m.measured_h_max == *m.predicted_h_max, tt::tolerance(0.01));
      BOOST_TEST(m.state_growth.size() == 5u);  // t0 and four states of the exact solution
    }
  }
}

// stiff-decay, lambda = -1e4: Euler 2/|lambda|, RK4 2.785293563405282/|lambda| (the real root
// of |R| = 1); the growth criterion exits at |R| = 1 + tau, within the bisection's 1e-3.
BOOST_AUTO_TEST_CASE(stiff_decay_limits) {
  const ordo::Problem p = ordo::make_problem("stiff-decay", {});
  const auto s = ordo::study_stability(p, {"euler", "rk4"}, {});
  BOOST_REQUIRE(method(s, "euler").growth_h_max);
  BOOST_REQUIRE(method(s, "rk4").growth_h_max);
  BOOST_TEST(*method(s, "euler").growth_h_max == 2e-4, tt::tolerance(2e-3));
  BOOST_TEST(*method(s, "rk4").growth_h_max == 2.785293563405282e-4, tt::tolerance(2e-3));
}

// Undamped harmonic: Euler is amplified at every h (|R(i y)|^2 = 1 + y^2 exceeds 1 + tau from
// h w = sqrt(2 tau), below h_min here): null. Implicit Euler damps every mode: capped.
BOOST_AUTO_TEST_CASE(unstable_and_unbounded_growth) {
  const ordo::Problem p = ordo::make_problem("harmonic", {{"k", "1e4"}});
  ordo::StabilityOptions o;
  o.measure.max_steps = 1000;  // h_min = 0.01: h w = 1
  const auto s = ordo::study_stability(p, {"euler", "implicit-euler"}, o);
  BOOST_TEST(!method(s, "euler").growth_h_max);
  BOOST_TEST(method(s, "implicit-euler").growth_capped);
}

// A flow that grows (Re lambda = +3) beside a stiff decay (-1e4): every state reports the
// physics growing, and the growth criterion allows exp(h lambda) (Euler's 1 + 3 h is below it),
// so the limit is the decaying mode's 2/1e4.
BOOST_AUTO_TEST_CASE(growing_flow_is_reported_and_allowed) {
  const ordo::Problem p = grow_decay(3, -1e4);
  const auto s = ordo::study_stability(p, {"euler"}, {});
  BOOST_REQUIRE_EQUAL(s.states.size(), 5u);
  for (const auto& state : s.states) {
    BOOST_TEST(state.physics_grows);
    // the dense J by central differences (no analytic Jacobian): error ~ sqrt(eps)
    BOOST_TEST(state.max_real_eigenvalue.real() == 3.0, tt::tolerance(1e-7));
  }
  BOOST_REQUIRE(s.methods[0].growth_h_max);
  BOOST_TEST(*s.methods[0].growth_h_max == 2e-4, tt::tolerance(2e-3));
}
