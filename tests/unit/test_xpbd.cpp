// SPDX-License-Identifier: BSD-3-Clause
// XPBD with substeps: a substep on one spring is backward Euler (the declared oscillator model is
// the stepper's one-step map), frequency and amplitude converge in h / substeps at the orders of
// that map, the rope's energy only decays, a very stiff rope is inextensible, large steps stay
// stable, converge on the rope observes order 1, and the method applies only to scenes.
#define BOOST_TEST_MODULE xpbd
#include "ordo/steppers/xpbd.hpp"

#include <Eigen/Eigenvalues>
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>

#include "ordo/core/errors.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/scenes/builders.hpp"
#include "ordo/scenes/mass_spring.hpp"
#include "ordo/studies/convergence.hpp"

using ordo::Real;
using ordo::Vector;

namespace {

/// One spring along x from a pin at the origin to a free particle of mass m at rest length r;
/// no gravity. Its motion along x is the oscillator x'' = -w^2 (x - r) - 2 zeta w x',
/// w = sqrt(k/m), zeta = c / (2 sqrt(k m)), exactly linear while x > 0 (|d| = x).
ordo::MassSpringSystem one_spring(Real k, Real c, Real m = 0.5, Real r = 1) {
  ordo::Scene scene;
  scene.gravity.setZero();
  scene.particles.push_back({.position = {0, 0, 0}, .mass = 1, .pinned = true});
  scene.particles.push_back({.position = {r, 0, 0}, .mass = m});
  scene.springs.push_back({.a = 0, .b = 1, .k = k, .rest = r, .damping = c});
  return ordo::MassSpringSystem(scene, "one-spring");
}

/// The stepper's one-step map on (X, V) = (x - r, v / w), measured by stepping from the two
/// unit states (x = r + 1 or v = w: |X1| <= 1 keeps x > 0).
Eigen::Matrix2d measured_map(ordo::Xpbd& xpbd, const ordo::MassSpringSystem& sys, Real w, Real h,
                             Real r = 1) {
  xpbd.init(sys);
  Eigen::Matrix2d m;
  for (int col = 0; col < 2; ++col) {
    const Real eps = 1;
    Vector y = Vector::Zero(6), y1(6);
    y[0] = r + (col == 0 ? eps : 0);
    y[3] = col == 1 ? eps * w : 0;
    xpbd.step(sys, 0, h, y, y1);
    m(0, col) = (y1[0] - r) / eps;
    m(1, col) = y1[3] / w / eps;
  }
  return m;
}

/// An eigenvalue of a 2x2 map (the two are conjugate or both real).
std::complex<Real> eigenvalue(const Eigen::Matrix2d& m) {
  return Eigen::EigenSolver<Eigen::Matrix2d>(m, false).eigenvalues()(0);
}
Real spectral_radius(const Eigen::Matrix2d& m) {
  return Eigen::EigenSolver<Eigen::Matrix2d>(m, false).eigenvalues().cwiseAbs().maxCoeff();
}

/// Largest |(|x_a - x_b| - rest) / rest| over the springs of a scene system at y.
Real largest_strain(const ordo::MassSpringSystem& sys, const Vector& y) {
  const Eigen::Matrix3Xd x = sys.all_positions(y);
  Real worst = 0;
  for (const ordo::Spring& s : sys.scene().springs) {
    const Real len = (x.col(s.a) - x.col(s.b)).norm();
    worst = std::max(worst, std::abs(len - s.rest) / s.rest);
  }
  return worst;
}

/// The energy without the springs' potential: kinetic plus gravitational, E - sum k (|d| - r)^2/2.
Real energy_without_springs(const ordo::MassSpringSystem& sys, const Vector& y) {
  const Eigen::Matrix3Xd x = sys.all_positions(y);
  Real spring = 0;
  for (const ordo::Spring& s : sys.scene().springs) {
    const Real stretch = (x.col(s.a) - x.col(s.b)).norm() - s.rest;
    spring += s.k * stretch * stretch / 2;
  }
  return sys.energy(0, y) - spring;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(xpbd)

BOOST_AUTO_TEST_CASE(one_spring_step_is_the_declared_oscillator_map) {
  // On one linear spring each substep is backward Euler, so the measured map is
  // amplification_matrix(h w, zeta). Both are computed in double from the same formulas in a
  // different order; the stepper predicts x + dt v, of size 1 + h w / n, and projects it back,
  // so its round-off is a few eps (1 + h w): tolerance 1e-13 (1 + h w).
  for (const Real zeta : {0.0, 0.05, 1.0}) {
    for (const Real hw : {0.3, 2.0, 50.0, 1e4}) {
      for (const int n : {1, 7}) {
        const Real k = 400, m = 0.5, w = std::sqrt(k / m);
        const auto sys = one_spring(k, 2 * zeta * std::sqrt(k * m), m);
        ordo::Xpbd xpbd(n);
        const Eigen::Matrix2d got = measured_map(xpbd, sys, w, hw / w);
        const Eigen::Matrix2d want = xpbd.amplification_matrix(hw, zeta);
        BOOST_TEST((got - want).cwiseAbs().maxCoeff() < 1e-13 * (1 + hw),
                   "zeta " << zeta << " hw " << hw << " n " << n << "\n"
                           << got << "\nvs\n"
                           << want);
        BOOST_TEST(xpbd.rhs_evals() == 2 * n);  // one per substep, two steps
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(one_spring_is_unconditionally_stable) {
  // Backward Euler per substep: eigenvalue moduli (1 + 2 zeta s + s^2)^(-n/2) < 1 for every
  // s = h w / n > 0. The model's spectral radius, then a run of 1000 steps at h = 100 / w (the
  // explicit methods' limit is h w = 2): the amplitude never grows.
  ordo::Xpbd xpbd(10);
  for (const Real zeta : {0.0, 0.1, 1.0, 5.0})
    for (Real hw = 1e-3; hw < 1e6; hw *= 3) {
      const Eigen::Matrix2d m = xpbd.amplification_matrix(hw, zeta);
      const Real rho = spectral_radius(m);
      BOOST_TEST(rho < 1, "zeta " << zeta << " hw " << hw << ": rho " << rho);
    }
  const Real k = 1e6, m = 0.01, w = std::sqrt(k / m);
  const auto sys = one_spring(k, 0, m);
  Vector y = Vector::Zero(6), y1(6);
  y[0] = 1.1;
  xpbd.init(sys);
  Real largest = 0;
  for (int i = 0; i < 1000; ++i) {
    xpbd.step(sys, i * 100 / w, 100 / w, y, y1);
    y.swap(y1);
    largest = std::max(largest, std::abs(y[0] - 1) + std::abs(y[3]) / w);
  }
  BOOST_TEST(std::isfinite(largest));
  BOOST_TEST(largest <= 0.1);
}

BOOST_AUTO_TEST_CASE(frequency_and_amplitude_converge_in_h_over_substeps) {
  // The measured one-step map of the undamped spring has eigenvalues rho e^{+-i theta}: the
  // numerical frequency theta / h and decay rate -ln(rho) / h. With s = h w / n, backward Euler
  // gives theta = n atan(s) and rho = (1 + s^2)^(-n/2): the frequency error w - theta / h =
  // w s^2 / 3 + O(s^4) is second order in h / n, the decay rate n ln(1 + s^2) / (2 h) =
  // w s / 2 + O(s^3) first order, which makes the method first order. Doubling n at fixed
  // h: error ratios 4 and 2, within 1 % at s <= 0.05 (the next terms are O(s^2) relative).
  const Real k = 100, m = 1, w = std::sqrt(k / m), h = 0.01;
  const auto sys = one_spring(k, 0, m);
  Real previous_freq = 0, previous_decay = 0;
  for (const int n : {20, 40, 80, 160}) {
    ordo::Xpbd xpbd(n);
    const Eigen::Matrix2d map = measured_map(xpbd, sys, w, h);
    const std::complex<Real> lambda = eigenvalue(map);
    const Real s = h * w / n;
    const Real theta = std::abs(std::arg(lambda)), rho = std::abs(lambda);
    // The closed form as an independent oracle of the measured map (round-off: a few eps per
    // substep, n 1e-13; at n = 160 that is 1e-3 of the smallest error in theta, h w s^2 / 3 =
    // 1.3e-8, so the ratios below are not disturbed).
    BOOST_TEST(std::abs(theta - n * std::atan(s)) < n * 1e-13);
    BOOST_TEST(std::abs(rho - std::pow(1 + s * s, -n / 2.0)) < n * 1e-13);
    const Real freq_error = w - theta / h, decay = -std::log(rho) / h;
    BOOST_TEST(freq_error > 0);
    if (previous_freq > 0) {
      BOOST_TEST(std::abs(previous_freq / freq_error / 4 - 1) < 0.01, "n " << n);
      BOOST_TEST(std::abs(previous_decay / decay / 2 - 1) < 0.01, "n " << n);
    }
    previous_freq = freq_error;
    previous_decay = decay;
  }
}

BOOST_AUTO_TEST_CASE(rope_energy_only_decays_and_less_with_more_substeps) {
  // Undamped rope (c = 0, no drag): the exact energy is constant. XPBD's backward-Euler-like
  // substeps dissipate: the energy never rises above E0 by more than round-off (1e-12 of the
  // energy scale, here |E0| ~ 0.5 J of gravity), and the loss at t = 0.5 is first order in
  // h / n: doubling n halves it within 10 % (measured ratios in the comment below).
  ordo::RopeParams params;
  params.n = 10;
  params.c = 0;
  const ordo::Problem p = ordo::make_scene_problem("rope", ordo::make_rope(params), 0.5);
  const ordo::OdeSystem& sys = *p.system;
  const Real e0 = sys.energy(0, p.y0);
  Real previous_loss = 0;
  for (const int n : {10, 20, 40}) {
    ordo::Xpbd xpbd(n);
    xpbd.init(sys);
    Vector y = p.y0, y1(y.size());
    const Real h = 1e-3;
    Real highest = -1e300;
    for (int i = 0; i < 500; ++i) {
      xpbd.step(sys, i * h, h, y, y1);
      y.swap(y1);
      highest = std::max(highest, sys.energy((i + 1) * h, y));
    }
    const Real loss = e0 - sys.energy(0.5, y);
    BOOST_TEST_MESSAGE("n " << n << ": energy loss " << loss << ", highest - E0 " << highest - e0);
    BOOST_TEST(highest - e0 <= 1e-12 * std::abs(e0), "n " << n);
    BOOST_TEST(loss > 0);
    if (previous_loss > 0) BOOST_TEST(std::abs(previous_loss / loss / 2 - 1) < 0.1, "n " << n);
    previous_loss = loss;
  }
}

/// Steps xpbd (n substeps, step h) to t_end; returns the largest strain and the largest rise of
/// the energy without the springs' potential above E(0) over the steps.
std::pair<Real, Real> strain_and_rise(const ordo::MassSpringSystem& sys, const Vector& y0,
                                      Real t_end, Real h, int n) {
  ordo::Xpbd xpbd(n);
  xpbd.init(sys);
  const Real e0 = sys.energy(0, y0);
  Vector y = y0, y1(y0.size());
  Real strain = 0, rise = -1e300;
  const auto steps = static_cast<int>(std::lround(t_end / h));
  for (int i = 0; i < steps; ++i) {
    xpbd.step(sys, i * h, h, y, y1);
    y.swap(y1);
    if (!y.allFinite()) return {1e300, 1e300};
    strain = std::max(strain, largest_strain(sys, y));
    rise = std::max(rise, energy_without_springs(sys, y) - e0);
  }
  return {strain, rise};
}

BOOST_AUTO_TEST_CASE(a_very_stiff_rope_is_inextensible_at_large_steps) {
  // k = 1e12 on a 10-particle undamped rope (w_max = sqrt(4 k / m) = 6.3e6: explicit methods
  // need h < 3e-7), XPBD at h = 1e-2 over 1 s of falling. The compliance alpha = 1e-12 makes
  // each constraint nearly rigid; what is left is the one Gauss-Seidel sweep's residual, which
  // the chain carries: the largest strain over the run falls as (h/n)^2 (measured 2.0e-2,
  // 5.4e-3, 1.3e-3, 3.3e-4 for n = 5 ... 40 with the coloured sweep: ratios 3.8, 4.0, 4.1;
  // asserted within 10 %), and is below 1e-3 at n = 40. The spring energy k (|d| - r)^2 / 2 of that
  // residual is large at this k (hundreds of J at n = 10); the rest of the energy (kinetic plus
  // gravity) never rises above E0.
  ordo::RopeParams params;
  params.n = 10;
  params.k = 1e12;
  params.c = 0;
  const ordo::Problem p = ordo::make_scene_problem("rope", ordo::make_rope(params), 1);
  const auto& sys = dynamic_cast<const ordo::MassSpringSystem&>(*p.system);
  Real previous = 0;
  for (int n : {5, 10, 20, 40}) {
    const auto [strain, rise] = strain_and_rise(sys, p.y0, 1, 1e-2, n);
    BOOST_TEST_MESSAGE("n " << n << ": largest strain " << strain << ", rise " << rise);
    BOOST_TEST(rise <= 0, "n " << n);
    if (n >= 40) BOOST_TEST(strain < 1e-3, "n " << n);
    if (previous > 0) BOOST_TEST(std::abs(previous / strain / 4 - 1) < 0.1, "n " << n);
    previous = strain;
  }
}

BOOST_AUTO_TEST_CASE(stable_far_beyond_the_explicit_limit_on_a_stiff_rope) {
  // The rope (N = 40, k = 1e7, c = 1): w_max ~ sqrt(4 k / m) = 4e4, explicit limit
  // h ~ 5e-5; XPBD at h = 1e-2, 200 times that: finite, kinetic plus gravitational energy never
  // above E0. Inaccurate though: one sweep per substep does not carry the pin's support down 39
  // links, the largest strain is 11 % at n = 10 and 0.8 % at n = 40 (the exact static strain
  // is m_rope g / k per link / L ~ 4e-5); asserted below 20 % and 2 %.
  const ordo::Problem p = ordo::make_problem("rope", {{"N", "40"}, {"k", "1e7"}, {"c", "1"}});
  const auto& sys = dynamic_cast<const ordo::MassSpringSystem&>(*p.system);
  for (int n : {10, 40}) {
    const auto [strain, rise] = strain_and_rise(sys, p.y0, 1, 1e-2, n);
    BOOST_TEST_MESSAGE("n " << n << ": largest strain " << strain << ", rise " << rise);
    BOOST_TEST(rise <= 0, "n " << n);
    BOOST_TEST(strain < (n == 40 ? 0.02 : 0.2), "n " << n);
  }
}

BOOST_AUTO_TEST_CASE(converge_on_the_rope_observes_order_one) {
  // The convergence study on a soft rope (N = 8, k = 100: w_max ~ 57) against the precise
  // reference: the Euler-like damping exp(-dt w^2 t / 2) is in its asymptotic range once
  // dt w^2 t << 1, i.e. dt = h / 10 <= 1e-5 here. Order 1 within the study's 0.15.
  const ordo::Problem p = ordo::make_problem("rope", {{"N", "8"}, {"k", "100"}});
  ordo::ConvergenceOptions o;
  o.methods = {"xpbd"};
  o.steps = {4e-4, 2e-4, 1e-4, 5e-5};
  o.reference.kind = ordo::ReferenceKind::precise;
  const ordo::ConvergenceResult r = ordo::run_convergence_study(p, o);
  BOOST_REQUIRE(r.methods.size() == 1u);
  const ordo::MethodConvergence& m = r.methods.front();
  BOOST_TEST_MESSAGE(m.brief_report());
  BOOST_TEST(std::abs(m.observed_order - 1) < 0.15, m.brief_report());
  BOOST_TEST((m.verdict == ordo::Verdict::pass), m.brief_report());
}

BOOST_AUTO_TEST_CASE(applies_only_to_systems_with_springs) {
  const ordo::MethodInfo& info = ordo::method_info("xpbd");
  BOOST_TEST(info.needs_distance_constraints);
  BOOST_TEST(info.needs_second_order);
  BOOST_TEST(info.takes_substeps);
  BOOST_TEST(info.order == 1);
  BOOST_TEST(info.stages == ordo::Xpbd::default_substeps);
  const ordo::Problem kepler = ordo::make_problem("kepler");
  std::string why;
  BOOST_TEST(!ordo::applies_to(info, *kepler.system, &why));
  BOOST_TEST(why == "xpbd needs a mass-spring scene (springs as constraints); kepler has none");
  BOOST_CHECK_THROW(ordo::Xpbd().init(*kepler.system), std::invalid_argument);
  for (const char* scene : {"rope", "cloth", "membrane"}) {
    const ordo::Problem p = ordo::make_problem(scene, {{"N", "4"}});
    BOOST_TEST(ordo::applies_to(info, *p.system), scene);
  }
  // Not among the names every fixed-step test runs on built-in problems.
  for (const std::string& name : ordo::stepper_names()) BOOST_TEST(name != "xpbd");
}

BOOST_AUTO_TEST_CASE(substeps_option) {
  ordo::IntegratorOptions options;
  options.h = 1e-3;
  options.substeps = 25;
  const auto stepper = ordo::make_stepper("xpbd", options);
  BOOST_TEST(stepper->stages() == 25);
  BOOST_TEST(stepper->settings().front().second == "25");
  const auto field_of = [](auto&& f) {
    try {
      f();
    } catch (const ordo::OptionError& e) {
      return e.field();
    }
    return std::string("none");
  };
  BOOST_TEST(field_of([&] { ordo::make_integrator("rk4", options); }) == "substeps");
  options.substeps = -1;
  BOOST_TEST(field_of([&] { options.validate(); }) == "substeps");
  BOOST_TEST(field_of([&] { ordo::Xpbd(-1); }) == "substeps");
  // A study of methods none of which takes substeps refuses the option.
  options.substeps = 5;
  const ordo::Problem rope = ordo::make_problem("rope", {{"N", "4"}});
  BOOST_TEST(field_of([&] { ordo::study_methods({"rk4"}, *rope.system, options); }) == "substeps");
  BOOST_TEST(ordo::study_methods({"rk4", "xpbd"}, *rope.system, options).size() == 2u);
}

BOOST_AUTO_TEST_SUITE_END()
