// SPDX-License-Identifier: BSD-3-Clause
// The hand-written one-step methods: one step against the method's formula written out by hand,
// agreement with the tableau-driven ERK, and the global order p on problems with exact solutions.
#define BOOST_TEST_MODULE steppers
#include "ordo/methods/registry.hpp"

#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>
#include <cmath>

#include "ordo/integrate/fixed_step_integrator.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/steppers/composition.hpp"
#include "ordo/steppers/explicit_rk.hpp"
#include "test_systems.hpp"

namespace bdata = boost::unit_test::data;
using ordo::Real;
using ordo::Vector;

namespace {

// The formula of each method for one step on a second-order system written as y = [x; v],
// spelled out with the system's acceleration a(t, x, v) and f(t, y) = [v; a]. An empty vector
// for a method written out nowhere here.
Vector formula_step(const std::string& method, const ordo::OdeSystem& sys, Real t, Real h,
                    const Vector& y) {
  const ordo::Index n = y.size() / 2;
  auto f = [&](Real s, const Vector& z) {
    Vector dz(z.size());
    sys.rhs(s, z, dz);
    return dz;
  };
  auto acc = [&](Real s, const Vector& x, const Vector& v) {
    Vector a(n);
    sys.acceleration(s, x, v, a);
    return a;
  };
  const Vector x = y.head(n), v = y.tail(n);
  Vector out(y.size());
  if (method == "euler") return y + h * f(t, y);
  if (method == "midpoint") return y + h * f(t + h / 2, y + h / 2 * f(t, y));
  if (method == "ralston") {
    const Vector k1 = f(t, y), k2 = f(t + 2 * h / 3, y + 2 * h / 3 * k1);
    return y + h * (k1 / 4 + 3 * k2 / 4);
  }
  if (method == "ssprk3") {  // the Shu-Osher form: convex combinations of Euler steps
    const Vector u1 = y + h * f(t, y);
    const Vector u2 = 3 * y / 4 + (u1 + h * f(t + h, u1)) / 4;
    return y / 3 + 2 * (u2 + h * f(t + h / 2, u2)) / 3;
  }
  if (method == "rk4") {
    const Vector k1 = f(t, y), k2 = f(t + h / 2, y + h / 2 * k1), k3 = f(t + h / 2, y + h / 2 * k2),
                 k4 = f(t + h, y + h * k3);
    return y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const Vector a = acc(t, x, v);
  if (method == "symplectic-euler") {
    const Vector v1 = v + h * a;
    out << x + h * v1, v1;
  } else if (method == "const-accel") {
    out << x + h * v + h * h / 2 * a, v + h * a;
  } else if (method == "verlet") {
    const Vector x1 = x + h * v + h * h / 2 * a;
    out << x1, v + h / 2 * (a + acc(t + h, x1, v + h * a));
  } else if (method == "rkn4") {  // Nystrom's RKN4 (HNW I, II.14), Kutta's stage velocities
    const Vector k2 = acc(t + h / 2, x + h / 2 * v + h * h / 8 * a, v + h / 2 * a);
    const Vector k3 = acc(t + h, x + h * v + h * h / 2 * k2, v + h * (2 * k2 - a));
    out << x + h * v + h * h / 6 * (a + 2 * k2), v + h / 6 * (a + 4 * k2 + k3);
  } else if (method == "yoshida4") {
    // Verlet substeps g1 h, g0 h, g1 h with the half kicks between them merged; with damping the
    // middle kicks evaluate a at their predicted midpoint velocity, the last at the predicted end.
    const Real g1 = 1 / (2 - std::cbrt(2.0)), g0 = 1 - 2 * g1;
    const Real b1 = (g1 + g0) / 2;  // the merged kicks
    const Vector v1 = v + g1 / 2 * h * a, x1 = x + g1 * h * v1;
    const Vector a1 = acc(t + g1 * h, x1, v1 + b1 / 2 * h * a);
    const Vector v2 = v1 + b1 * h * a1, x2 = x1 + g0 * h * v2;
    const Vector a2 = acc(t + (g1 + g0) * h, x2, v2 + b1 / 2 * h * a1);
    const Vector v3 = v2 + b1 * h * a2, x3 = x2 + g1 * h * v3;
    out << x3, v3 + g1 / 2 * h * acc(t + h, x3, v3 + g1 / 2 * h * a2);
  } else {
    return Vector();
  }
  return out;
}

Vector one_step(ordo::Stepper& stepper, const ordo::OdeSystem& sys, Real t, Real h,
                const Vector& y) {
  stepper.init(sys);
  Vector y_next(y.size());
  stepper.step(sys, t, h, y, y_next);
  return y_next;
}

// Global error at t_end of a fixed-step run with n steps, under the problem's measure.
Real global_error(const std::string& method, const ordo::Problem& p, std::int64_t n) {
  ordo::FixedStepIntegrator integrator(ordo::make_stepper(method), (p.t_end - p.t0) / n);
  integrator.init(*p.system, p.t0, p.y0);
  integrator.advance_to(p.t_end);
  Vector exact(p.y0.size());
  p.exact->exact(p.t_end, exact);
  return ordo::measure_error(p, integrator.state(), exact);
}

/// The explicit methods that run on a first-order system (all but those needing y = [x; v]).
std::vector<std::string> first_order_capable() {
  std::vector<std::string> names;
  for (const auto& name : ordo::stepper_names())
    if (!ordo::method_info(name).needs_second_order) names.push_back(name);
  return names;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(steppers)

BOOST_DATA_TEST_CASE(one_step_matches_the_formula, bdata::make(ordo::stepper_names()), method) {
  // Nonlinear, damped (velocity-dependent) and non-trivial state: every term of the formula
  // matters. The two sides evaluate the same expressions in a different order: agreement to a
  // few ulps of the state (|y| ~ 1).
  for (Real gamma : {0.0, 0.1}) {
    const ordo::test::Pendulums sys(gamma);
    Vector y(4);
    y << 0.7, -0.4, 0.3, 1.1;
    auto stepper = ordo::make_stepper(method);
    const Vector got = one_step(*stepper, sys, 0.25, 0.1, y);
    const Vector want = formula_step(method, sys, 0.25, 0.1, y);
    if (want.size() == 0) {
      // A method run by the generic tableau stepper is its tableau (checked by validate(),
      // ARKODE's order check and unit.method_table), one on the generic splitting stepper its
      // coefficient list (the stepper is checked by yoshida4's formula above); a hand-written
      // class needs its formula here.
      BOOST_TEST((dynamic_cast<const ordo::ExplicitRk*>(stepper.get()) != nullptr ||
                  dynamic_cast<const ordo::CompositionStepper*>(stepper.get()) != nullptr),
                 method << ": a hand-written stepper without its formula in formula_step()");
      continue;
    }
    BOOST_TEST((got - want).lpNorm<Eigen::Infinity>() < 1e-15, method << " gamma " << gamma);
    BOOST_TEST(stepper->rhs_evals() <= stepper->stages());
  }
}

BOOST_AUTO_TEST_CASE(hand_written_equal_tableau_version) {
  // Same method, different summation order: round-off level differences only.
  const ordo::test::ForcedDecay decay;
  const ordo::test::Pendulums pend(0.1);
  const std::pair<const char*, const ordo::ButcherTableau*> pairs[] = {
      {"euler", &ordo::euler_1_1()},
      {"midpoint", &ordo::midpoint_2_2()},
      {"rk4", &ordo::rk4_4_4()}};
  for (const auto& [name, tableau] : pairs) {
    for (const ordo::OdeSystem* sys : {static_cast<const ordo::OdeSystem*>(&decay),
                                       static_cast<const ordo::OdeSystem*>(&pend)}) {
      Vector y = Vector::LinSpaced(sys->size(), 0.3, 0.9);
      auto hand = ordo::make_stepper(name);
      ordo::ExplicitRk generic(*tableau);
      for (int i = 0; i < 10; ++i) {  // ten steps, compared at each
        const Real t = 0.1 * i;
        const Vector a = one_step(*hand, *sys, t, 0.1, y);
        const Vector b = one_step(generic, *sys, t, 0.1, y);
        BOOST_TEST((a - b).lpNorm<Eigen::Infinity>() < 1e-14, name << " on " << sys->name());
        y = a;
      }
    }
  }
}

BOOST_DATA_TEST_CASE(stage_times_are_used, bdata::make(first_order_capable()), name) {
  // y' = -y + sin t is non-autonomous: a method that evaluated f at the wrong stage times would
  // lose its order. Error ratio on halving h is 2^p within 10 % (rk4's error constant at t = 2 is
  // small, so its asymptotic range starts later: ratios 9.8, 13.5, 14.9, 15.5 from n = 20 up).
  const ordo::test::ForcedDecay sys;
  auto error = [&](int n) {
    ordo::FixedStepIntegrator integrator(ordo::make_stepper(name), 2.0 / n);
    Vector y0(1);
    y0 << 1.0;
    integrator.init(sys, 0.0, y0);
    integrator.advance_to(2.0);
    return std::abs(integrator.state()[0] - ordo::test::ForcedDecay::exact(2.0, 1.0));
  };
  const int p = ordo::make_stepper(name)->order();
  // The tableau pairs of order 5 and up reach round-off before their asymptotic range here
  // (dopri5's ratio falls 50.9, 41.9, 37.1, 34.6, 33.5 from n = 10 to 160, tsit5's 57 to 35.5,
  // then round-off): their c_i are checked exactly by validate() (the bushy trees) and the
  // stage-time code is ExplicitRk's, tested here on ralston and ssprk3.
  if (p >= 5 && dynamic_cast<const ordo::ExplicitRk*>(ordo::make_stepper(name).get())) return;
  const int n = p == 4 ? 160 : 40;
  const Real ratio = error(n) / error(2 * n);
  BOOST_TEST(std::abs(ratio / std::pow(2.0, p) - 1) < 0.1, name << " ratio " << ratio);
}

BOOST_DATA_TEST_CASE(error_shrinks_by_two_to_the_p_on_harmonic_and_kepler,
                     bdata::make(ordo::stepper_names()), method) {
  // The global error is C h^p + O(h^{p+1}); once h is small enough that the second term is under
  // 5 % of the first, e(h) / e(h/2) = 2^p within 10 %. The step counts were chosen in that range
  // for each order (rk4 coarser so that its error stays far above round-off: ~1e-9 on kepler).
  const int p = ordo::make_stepper(method)->order();
  // The tableau pairs of order 5 and up: on kepler over [0, 2.5] their measurable range is
  // pre-asymptotic up to round-off (slope above p); test_embedded_pairs.cpp measures them on
  // chosen intervals and steps.
  if (p >= 5 && dynamic_cast<const ordo::ExplicitRk*>(ordo::make_stepper(method).get())) return;
  const std::int64_t n_harmonic = p == 6 ? 100 : p == 4 ? 200 : 2000;
  const std::int64_t n_kepler = p == 6 ? 200 : p == 4 ? 400 : 4000;
  for (const auto& [name, n] :
       {std::pair<std::string, std::int64_t>{"harmonic", n_harmonic}, {"kepler", n_kepler}}) {
    const ordo::Problem problem = ordo::make_problem(name);
    const Real e1 = global_error(method, problem, n), e2 = global_error(method, problem, 2 * n);
    const Real ratio = e1 / e2;
    BOOST_TEST(std::abs(ratio / std::pow(2.0, p) - 1) < 0.1,
               method << " on " << name << ": e(h)/e(h/2) = " << ratio << ", want " << (1 << p));
  }
}

BOOST_AUTO_TEST_CASE(second_order_methods_reject_first_order_systems) {
  const ordo::test::ForcedDecay sys;
  for (const char* name : {"symplectic-euler", "const-accel", "verlet"})
    BOOST_CHECK_THROW(ordo::make_stepper(name)->init(sys), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(verlet_reuses_the_end_acceleration_without_damping) {
  // Velocity-independent forces: one evaluation per step after the first (FSAL); with damping
  // two per step.
  for (Real gamma : {0.0, 0.1}) {
    const ordo::test::Pendulums sys(gamma);
    ordo::FixedStepIntegrator integrator(ordo::make_stepper("verlet"), 0.01);
    Vector y0(4);
    y0 << 0.5, 0.1, 0.0, 0.0;
    integrator.init(sys, 0.0, y0);
    integrator.advance_to(1.0);
    BOOST_TEST(integrator.stats().steps == 100);
    BOOST_TEST(integrator.stats().rhs_evals == (gamma == 0 ? 101 : 200));
  }
}

BOOST_AUTO_TEST_SUITE_END()
