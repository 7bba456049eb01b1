// SPDX-License-Identifier: BSD-3-Clause
// The geometric integrators: the splitting stepper (yoshida4, yoshida6, blanes-moan) and Nystrom's
// RKN (rkn4). Observed orders on kepler (e = 0.5), harmonic and a forced problem whose force
// depends on t only (the kicks' times), the order left with damping, the stability limits on the
// harmonic oscillator against closed forms written here from the substeps' textbook matrices,
// the study's measured limit, and a bounded energy error over 200 Kepler periods.
#define BOOST_TEST_MODULE composition_steppers
#include "ordo/steppers/composition.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "ordo/integrate/fixed_step_integrator.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/steppers/rkn.hpp"
#include "ordo/steppers/velocity_verlet.hpp"
#include "ordo/studies/stability.hpp"

using ordo::Real;
using ordo::Vector;
namespace tt = boost::test_tools;

namespace {

/// x'' = cos t (one dof), x(0) = 0, v(0) = 0: x = 1 - cos t, v = sin t. The force depends on t
/// alone, so a kick evaluated at the wrong time shows as an order-1 or order-2 error.
class TimeForced final : public ordo::SecondOrderSystem, public ordo::ExactSolution {
 public:
  ordo::Index dofs() const override { return 1; }
  std::string_view name() const override { return "time-forced"; }
  void acceleration(Real t, ordo::ConstVectorRef, ordo::ConstVectorRef,
                    ordo::VectorRef a) const override {
    a[0] = std::cos(t);
  }
  bool acceleration_depends_on_velocity() const override { return false; }
  void exact(Real t, ordo::VectorRef y) const override { y << 1 - std::cos(t), std::sin(t); }
};

/// Global error (2-norm) at t_end of n fixed steps of `method` on the problem.
Real global_error(const std::string& method, const ordo::OdeSystem& sys,
                  const ordo::ExactSolution& exact, ordo::ConstVectorRef y0, Real t_end,
                  std::int64_t n) {
  ordo::FixedStepIntegrator integrator(ordo::make_stepper(method), t_end / static_cast<Real>(n));
  integrator.init(sys, 0, y0);
  integrator.advance_to(t_end);
  Vector y(y0.size());
  exact.exact(t_end, y);
  return (integrator.state() - y).norm();
}

/// @brief The observed order log(e_n / e_2n) / log 2 of the finest pair n, 2n (n = 8 ... 4096)
/// whose errors are both above `floor`: the pair nearest the asymptotic range that round-off
/// (~1e-14 after a few thousand steps) does not reach. nullopt when none qualifies.
std::optional<Real> observed_order(const std::string& method, const ordo::OdeSystem& sys,
                                   const ordo::ExactSolution& exact, ordo::ConstVectorRef y0,
                                   Real t_end, Real floor) {
  std::optional<Real> order;
  Real previous = global_error(method, sys, exact, y0, t_end, 8);
  for (std::int64_t n = 16; n <= 8192; n *= 2) {
    const Real e = global_error(method, sys, exact, y0, t_end, n);
    if (previous > floor && e > floor) order = std::log(previous / e) / std::log(2.0);
    previous = e;
  }
  return order;
}

std::optional<Real> observed_order(const std::string& method, const ordo::Problem& p, Real floor) {
  return observed_order(method, *p.system, *p.exact, p.y0, p.t_end, floor);
}

struct Expected {
  const char* method;
  int order;
};
const Expected geometric[] = {{"yoshida4", 4}, {"yoshida6", 6}, {"blanes-moan", 4}, {"rkn4", 4}};

/// Acceptance: within 0.15 of the order (issue 17).
constexpr Real order_tolerance = 0.15;
/// Errors above 1e-10 (kepler's and harmonic's |y| ~ 1) are over 1e4 times the round-off of the
/// finest grids, which then moves an observed order by < 0.01.
constexpr Real error_floor = 1e-10;

}  // namespace

BOOST_AUTO_TEST_CASE(coefficients_are_consistent) {
  for (const auto* c : {&ordo::yoshida4_coefficients(), &ordo::yoshida6_coefficients(),
                        &ordo::blanes_moan_coefficients()}) {
    std::string why;
    BOOST_TEST(c->validate(&why), why);
    // Palindromic lists: the methods are time-reversible.
    for (std::size_t i = 0; i < c->drifts.size(); ++i)
      BOOST_TEST(c->drifts[i] == c->drifts[c->drifts.size() - 1 - i]);
    for (std::size_t i = 0; i < c->kicks.size(); ++i)
      BOOST_TEST(c->kicks[i] == c->kicks[c->kicks.size() - 1 - i]);
  }
  // The triple jump's weights (HLW II.4, eq. 4.4): 2 g1 + g0 = 1 and 2 g1^3 + g0^3 = 0.
  const auto& y4 = ordo::yoshida4_coefficients();
  BOOST_TEST(2 * std::pow(y4.drifts[0], 3) + std::pow(y4.drifts[1], 3) == 0.0,
             tt::tolerance(1e-14));
  // Yoshida 6, solution A: the order-6 condition sum w^5 = 0 of the 7 weights holds to the 15
  // printed digits of Yoshida's table (HLW V.3.2: sum w^3 = 0 and sum w^5 = 0 for symmetric
  // compositions of a symmetric second-order method).
  Real cubes = 0, fifths = 0;
  for (Real w : ordo::yoshida6_coefficients().drifts) {
    cubes += std::pow(w, 3);
    fifths += std::pow(w, 5);
  }
  BOOST_TEST(std::abs(cubes) < 1e-13);
  BOOST_TEST(std::abs(fifths) < 1e-13);
  ordo::SplittingCoefficients bad = y4;
  bad.kicks.pop_back();
  BOOST_TEST(!bad.validate());
  bad = y4;
  bad.drifts[0] += 1e-6;
  BOOST_TEST(!bad.validate());
  BOOST_CHECK_THROW(ordo::CompositionStepper{bad}, std::invalid_argument);
}

// One Verlet substep of weight 1 is velocity Verlet: the same step to round-off, with and without
// damping (the predictor of velocity-dependent forces).
BOOST_AUTO_TEST_CASE(a_single_substep_is_velocity_verlet) {
  ordo::CompositionStepper one(ordo::verlet_composition("verlet-1", 2, {1.0}));
  ordo::VelocityVerlet verlet;
  for (const char* name : {"kepler", "damped"}) {
    const ordo::Problem p = ordo::make_problem(name);
    one.init(*p.system);
    verlet.init(*p.system);
    Vector a(p.y0.size()), b(p.y0.size());
    one.step(*p.system, 0.1, 0.05, p.y0, a);
    verlet.step(*p.system, 0.1, 0.05, p.y0, b);
    BOOST_TEST_CONTEXT(name) { BOOST_TEST((a - b).norm() <= 1e-15 * b.norm()); }
  }
}

BOOST_AUTO_TEST_CASE(orders_on_kepler_harmonic_and_a_time_forced_problem) {
  const ordo::Problem kepler = ordo::make_problem("kepler", {{"e", "0.5"}});
  const ordo::Problem harmonic = ordo::make_problem("harmonic");
  const TimeForced forced;
  Vector y0 = Vector::Zero(2);
  for (const auto& [method, order] : geometric) {
    BOOST_TEST_CONTEXT(method) {
      for (const auto* p : {&kepler, &harmonic}) {
        const auto q = observed_order(method, *p, error_floor);
        BOOST_TEST_CONTEXT(p->name) {
          BOOST_REQUIRE(q.has_value());
          BOOST_TEST_MESSAGE(method << " on " << p->name << ": observed order " << *q);
          BOOST_TEST(std::abs(*q - order) <= order_tolerance, "observed " << *q);
        }
      }
      // Over [0, 10]: ~1.6 periods of the force.
      const auto q = observed_order(method, forced, forced, y0, 10.0, error_floor);
      BOOST_REQUIRE(q.has_value());
      BOOST_TEST_MESSAGE(method << " on time-forced: observed order " << *q);
      BOOST_TEST(std::abs(*q - order) <= order_tolerance, "time-forced: observed " << *q);
    }
  }
}

// With a velocity-dependent force (damped, c = 0.2) the compositions' kicks use velocity Verlet's
// predictor: the triple jump's error cancellation needs a symmetric substep, which the predictor
// form is not, so order 2 is what is left (the documented behaviour); rkn4's stage velocities are
// Kutta's third-order rule: order 3.
BOOST_AUTO_TEST_CASE(orders_with_damping) {
  const ordo::Problem damped = ordo::make_problem("damped");
  const Expected expected[] = {{"yoshida4", 2}, {"yoshida6", 2}, {"blanes-moan", 2}, {"rkn4", 3}};
  for (const auto& [method, order] : expected) {
    const auto q = observed_order(method, damped, error_floor);
    BOOST_TEST_CONTEXT(method) {
      BOOST_REQUIRE(q.has_value());
      BOOST_TEST_MESSAGE(method << " on damped: observed order " << *q);
      BOOST_TEST(std::abs(*q - order) <= order_tolerance, "observed " << *q);
    }
  }
}

namespace {

using Matrix2 = Eigen::Matrix2d;
/// Velocity Verlet on x'' = -x with step s, in (x, v) (HLW I.1.4; docs/stability.md).
Matrix2 verlet_matrix(Real s) {
  Matrix2 m;
  m << 1 - s * s / 2, s, -s + s * s * s / 4, 1 - s * s / 2;
  return m;
}
/// The first s (scanning by 1e-4, then bisecting) where |tr M(s)| > 2 for a product of
/// determinant-1 matrices: the stability limit of a symplectic method on the harmonic oscillator.
template <class M>
Real trace_limit(const M& matrix) {
  const auto unstable = [&](Real s) { return std::abs(matrix(s).trace()) > 2; };
  Real s = 1e-4;
  while (!unstable(s)) s += 1e-4;
  Real lo = s - 1e-4, hi = s;
  for (int i = 0; i < 60; ++i) (unstable((lo + hi) / 2) ? hi : lo) = (lo + hi) / 2;
  return lo;
}

Matrix2 verlet_product(const std::vector<Real>& weights, Real s) {
  Matrix2 m = Matrix2::Identity();
  for (Real w : weights) m = verlet_matrix(w * s) * m;
  return m;
}

}  // namespace

// The limits h w on x'' = -w^2 x, from products of the substeps' textbook matrices (not from the
// stepper's increments): yoshida4 1.5734019474 (tr M = 2), yoshida6 2.26906..., blanes-moan
// 3.1328..; rkn4 from its stability polynomial. The study's bisection works on E = M - I: near
// the triple jump's limit M is I + O(1e-5), so E's entries there carry the round-off of the
// intermediate substeps (entries ~1): the boundary is resolved to ~1e-9 relative, hence 1e-8.
BOOST_AUTO_TEST_CASE(stability_limits_against_closed_forms) {
  const Real g1 = 1 / (2 - std::cbrt(2.0)), g0 = 1 - 2 * g1;
  const Real yoshida4 = trace_limit([&](Real s) { return verlet_product({g1, g0, g1}, s); });
  BOOST_TEST(yoshida4 == 1.57340194743454, tt::tolerance(1e-12));  // mpmath, 30 digits
  BOOST_TEST(ordo::oscillator_limit(*ordo::make_stepper("yoshida4"), 0) == yoshida4,
             tt::tolerance(1e-8));

  const auto& w = ordo::yoshida6_coefficients().drifts;
  const Real yoshida6 = trace_limit([&](Real s) { return verlet_product(w, s); });
  BOOST_TEST(ordo::oscillator_limit(*ordo::make_stepper("yoshida6"), 0) == yoshida6,
             tt::tolerance(1e-8));

  const auto& bm = ordo::blanes_moan_coefficients();
  const Real blanes_moan = trace_limit([&](Real s) {
    Matrix2 m = Matrix2::Identity();
    for (std::size_t i = 0; i < bm.drifts.size(); ++i) {
      Matrix2 kick, drift;
      kick << 1, 0, -bm.kicks[i] * s, 1;
      drift << 1, bm.drifts[i] * s, 0, 1;
      m = drift * kick * m;
    }
    return m;
  });
  BOOST_TEST(ordo::oscillator_limit(*ordo::make_stepper("blanes-moan"), 0) == blanes_moan,
             tt::tolerance(1e-8));

  // rkn4 on x'' = -x, from its formula (sympy): x1 = (1 - s^2/2 + s^4/24) x + (s - s^3/6) v,
  // v1 = (-s + s^3/6 - s^5/96) x + (1 - s^2/2 + s^4/24) v.
  const Real rkn4 = ordo::oscillator_limit(*ordo::make_stepper("rkn4"), 0);
  const auto rkn_matrix = [](Real s) {
    Matrix2 m;
    const Real s2 = s * s;
    m << 1 - s2 / 2 + s2 * s2 / 24, s - s2 * s / 6,  //
        -s + s2 * s / 6 - s2 * s2 * s / 96, 1 - s2 / 2 + s2 * s2 / 24;
    return m;
  };
  // Not symplectic: the limit is where the spectral radius passes 1 (det M < 1 below it).
  Real lo = 1, hi = 4;
  for (int i = 0; i < 60; ++i) {
    const Real mid = (lo + hi) / 2;
    const auto ev = Eigen::EigenSolver<Matrix2>(rkn_matrix(mid)).eigenvalues();
    (ev.cwiseAbs().maxCoeff() > 1 ? hi : lo) = mid;
  }
  BOOST_TEST(rkn4 == lo, tt::tolerance(1e-8));
}

// `ordo stability` on harmonic (k = 1e4, w = 100): the predicted limit is the closed form, the
// measured one (finite-time runs, factor 10 growth bound, docs/stability.md) within 2%, as the
// study's own test allows for verlet.
BOOST_AUTO_TEST_CASE(study_on_harmonic) {
  const auto p = ordo::make_problem("harmonic", {{"k", "1e4"}});
  const auto r = ordo::study_stability(p, {"yoshida4"}, ordo::StabilityOptions{});
  const auto& m = r.methods.front();
  BOOST_REQUIRE(m.predicted_h_max.has_value());
  BOOST_REQUIRE(m.measured_h_max.has_value());
  BOOST_TEST(*m.predicted_h_max * 100 == 1.57340194743454, tt::tolerance(1e-8));
  BOOST_TEST(*m.measured_h_max * 100 == 1.57340194743454, tt::tolerance(0.02));
}

// Kepler, e = 0.5, 200 periods at 200 steps per period: the symplectic methods' energy error
// oscillates with the orbit and does not grow; its largest value over the last 50 periods is
// within a factor 2 of that over the first 50 (a linear drift would give a ratio of ~7).
BOOST_AUTO_TEST_CASE(energy_error_stays_bounded) {
  const ordo::Problem p = ordo::make_problem("kepler", {{"e", "0.5"}});
  const Real period = 2 * std::numbers::pi;  // a = 1
  const int periods = 200, steps_per_period = 200;
  for (const char* method : {"yoshida4", "yoshida6", "blanes-moan"}) {
    ordo::FixedStepIntegrator integrator(ordo::make_stepper(method), period / steps_per_period);
    integrator.init(*p.system, 0, p.y0);
    const Real e0 = p.system->energy(0, p.y0);
    Real first = 0, last = 0;
    for (int k = 1; k <= periods * 10; ++k) {  // ten samples per period
      const Real t = k * period / 10;
      integrator.advance_to(t);
      const Real drift = std::abs(p.system->energy(t, integrator.state()) - e0);
      if (k <= 50 * 10) first = std::max(first, drift);
      if (k > (periods - 50) * 10) last = std::max(last, drift);
    }
    BOOST_TEST_CONTEXT(method) {
      BOOST_TEST(first > 0);
      BOOST_TEST(last < 2 * first, "first 50 periods " << first << ", last 50 " << last);
    }
  }
}
