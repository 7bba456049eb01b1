// SPDX-License-Identifier: BSD-3-Clause
// WCSPH (ordo/scenes/sph.hpp): kernels against their integrals and finite differences, the
// summation density of a lattice, momentum and the energy balance dE/dt = -P_visc, and the
// errors of unusable scenes. The hydrostatic column and the dam break are in validation/fluids.
#define BOOST_TEST_MODULE sph
#include "ordo/scenes/sph.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <numbers>
#include <string>

#include "ordo/core/errors.hpp"
#include "ordo/integrate/run.hpp"
#include "ordo/methods/registry.hpp"

using ordo::Index;
using ordo::Real;
using ordo::SphKernel;
using ordo::Vector;
using ordo::Vector3;

namespace {

/// A deterministic, irregular number in [-1, 1] (no random generator: reproducible anywhere).
Real wobble(Index i, Real salt) { return std::sin(12.9898 * static_cast<Real>(i) + salt); }

/// An nx x nz block of fluid on the lattice, positions jittered by 0.1 dx and velocities of
/// size ~0.5 in every direction of the plane (so that many pairs approach: viscosity acts).
ordo::SphScene free_blob(Index nx, Index nz, SphKernel kernel) {
  ordo::SphScene s;
  s.kernel = kernel;
  s.spacing = 0.1;
  s.h = 0.13;
  s.c0 = 10;
  s.alpha = 0.5;
  s.gravity.setZero();
  for (Index k = 0; k < nz; ++k) {
    for (Index i = 0; i < nx; ++i) {
      const Index id = k * nx + i;
      s.position.emplace_back(0.1 * (i + 0.1 * wobble(id, 1)), 0, 0.1 * (k + 0.1 * wobble(id, 2)));
      s.velocity.emplace_back(0.5 * wobble(id, 3), 0, 0.5 * wobble(id, 4));
    }
  }
  return s;
}

/// y' = f(y) at y.
Vector rhs_at(const ordo::OdeSystem& sys, const Vector& y) {
  Vector f(y.size());
  sys.rhs(0, y, f);
  return f;
}

std::string defect_with(void (*change)(ordo::SphScene&)) {
  ordo::SphScene s = free_blob(3, 3, SphKernel::wendland_c2);
  change(s);
  return ordo::sph_scene_defect(s);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(sph)

BOOST_AUTO_TEST_CASE(kernels_integrate_to_one_in_2d_and_3d) {
  // int W dV = 2 pi int_0^2h W r dr (2-D) or 4 pi int_0^2h W r^2 dr (3-D), by Simpson's rule on
  // 2000 intervals: W is a polynomial piece-wise (pieces meeting at the nodes), so the rule's
  // error is ~ (2h/2000)^4 W'''' ~ 1e-12; tolerance 1e-10.
  for (const SphKernel kind : {SphKernel::wendland_c2, SphKernel::cubic_spline}) {
    for (const int d : {2, 3}) {
      const ordo::SphKernelFunction w(kind, d, 0.7);
      const int n = 2000;
      const Real step = w.support() / n;
      Real sum = 0;
      for (int i = 0; i <= n; ++i) {
        const Real r = i * step;
        const Real weight = (i == 0 || i == n) ? 1 : (i % 2 == 1 ? 4 : 2);
        sum += weight * w.value(r) *
               (d == 2 ? 2 * std::numbers::pi * r : 4 * std::numbers::pi * r * r);
      }
      BOOST_TEST_CONTEXT("kernel " << static_cast<int>(kind) << ", d = " << d) {
        BOOST_TEST(sum * step / 3 == 1.0, boost::test_tools::tolerance(1e-10));
        BOOST_TEST(w.value(w.support()) == 0.0);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(kernel_derivative_matches_central_differences) {
  // (W(r + e) - W(r - e)) / 2e has error e^2 W'''/6 ~ 1e-10 relative for e = 1e-5 h (roughly
  // W''' ~ W/h^3); tolerance 1e-7 relative to max |W'|. Points on both spline pieces, none on a
  // piece boundary (q = 1, 2).
  for (const SphKernel kind : {SphKernel::wendland_c2, SphKernel::cubic_spline}) {
    const Real h = 0.5;
    const ordo::SphKernelFunction w(kind, 2, h);
    const Real e = 1e-5 * h, scale = std::abs(w.derivative(h));
    for (const Real q : {0.1, 0.5, 0.9, 1.2, 1.6, 1.95}) {
      const Real r = q * h;
      const Real fd = (w.value(r + e) - w.value(r - e)) / (2 * e);
      BOOST_TEST_CONTEXT("q = " << q) {
        BOOST_TEST(std::abs(w.derivative(r) - fd) <= 1e-7 * scale);
        BOOST_TEST(w.derivative(r) < 0.0);
      }
    }
    BOOST_TEST(w.derivative(0) == 0.0);
  }
}

BOOST_AUTO_TEST_CASE(summation_density_of_a_lattice_is_rho0) {
  // An interior particle of a lattice with the lattice mass sums to rho0 by construction (the
  // same sum in another order: round-off, 1e-12); with m = rho0 dx^d the 2-D Wendland sum at
  // h = 1.3 dx is 1.0105 rho0 (sph.hpp), which this computes independently of the kernel sum.
  for (const int d : {2, 3}) {
    ordo::SphScene s;
    s.dimension = d;
    s.spacing = 0.1;
    s.h = 0.13;
    s.gravity.setZero();
    const Index n = 9, nz = d == 3 ? n : 1;
    for (Index k = 0; k < nz; ++k)
      for (Index j = 0; j < n; ++j)
        for (Index i = 0; i < n; ++i) {
          s.position.emplace_back(0.1 * i, d == 3 ? 0.1 * j : 0.0, d == 3 ? 0.1 * k : 0.1 * j);
          s.velocity.emplace_back(Vector3::Zero());
        }
    const Index centre = d == 3 ? (4 * n + 4) * n + 4 : 4 * n + 4;
    s.mass = ordo::sph_lattice_mass(s.kernel, d, s.h, s.spacing, s.rho0);
    const ordo::SphSystem sys(s);
    sys.evaluate_density(sys.initial_state().head(sys.dofs()));
    BOOST_TEST_CONTEXT("d = " << d) {
      BOOST_TEST(sys.density()[centre] == s.rho0, boost::test_tools::tolerance(1e-12));
      BOOST_TEST(sys.pressure()[centre] == 0.0, boost::test_tools::tolerance(1e-6));
      // a corner sees itself and a quarter (2-D) or an eighth (3-D) of its neighbours: 0.62 rho0
      BOOST_TEST(sys.density()[0] < 0.7 * s.rho0);
    }
  }
  ordo::SphScene s = free_blob(9, 9, SphKernel::wendland_c2);
  for (Index i = 0; i < 81; ++i)
    s.position[static_cast<std::size_t>(i)] =
        Vector3(0.1 * static_cast<Real>(i % 9), 0, 0.1 * static_cast<Real>(i / 9));
  const ordo::SphSystem plain(s);
  plain.evaluate_density(plain.initial_state().head(plain.dofs()));
  BOOST_TEST(plain.density()[40] / s.rho0 == 1.0105, boost::test_tools::tolerance(1e-4));
}

BOOST_AUTO_TEST_CASE(momentum_is_conserved_to_round_off_without_gravity_or_walls) {
  // Pair forces are equal and opposite (pressure and viscosity), so sum_i m a_i = 0 up to the
  // round-off of the sums, eps times sum |a_i| (1e-13 relative allows 1000 eps); and over 50
  // rk4 steps the momentum moves by round-off only.
  for (const SphKernel kind : {SphKernel::wendland_c2, SphKernel::cubic_spline}) {
    const ordo::Problem p = ordo::make_sph_problem("blob", free_blob(8, 6, kind), 0.05);
    const Vector f = rhs_at(*p.system, p.y0);
    const Index n = p.y0.size() / 6;
    Vector3 total = Vector3::Zero();
    Real scale = 0;
    for (Index i = 0; i < n; ++i) {
      total += f.segment<3>(3 * (n + i));
      scale += f.segment<3>(3 * (n + i)).norm();
    }
    BOOST_TEST(scale > 1.0);  // the forces are not trivially zero
    BOOST_TEST(total.norm() <= 1e-13 * scale);
    BOOST_TEST_REQUIRE(p.invariants.size() == 1u);
    ordo::IntegratorOptions o;
    o.h = 1e-3;
    auto integrator = ordo::make_integrator("rk4", o);
    integrator->init(*p.system, p.t0, p.y0);
    integrator->advance_to(p.t_end);
    Vector m0(3), m1(3);
    p.invariants[0].value(0, p.y0, m0);
    p.invariants[0].value(p.t_end, integrator->state(), m1);
    const Real m = p.y0.tail(3 * n).cwiseAbs().sum() * free_blob(1, 1, kind).particle_mass();
    BOOST_TEST((m1 - m0).norm() <= 1e-13 * m);
  }
}

BOOST_AUTO_TEST_CASE(energy_falls_at_the_viscous_power_along_the_flow) {
  // dE/dt along y' = f(y) is E'(y) f(y) = (E(y + e f) - E(y - e f)) / (2 e) + O(e^2); the
  // energy is exact for summation density, so this equals -P_visc(y) up to the difference's
  // error. With e = 1e-6 / |f|_inf the truncation (~e^2 E''' f^3) and the cancellation
  // (eps |E| / e ~ 1e-10 |E| |f|) stay below 1e-6 of the scale of the terms (kinetic power
  // sum |m v . a|); tolerance 1e-5 of it. A walled column (wall particles' internal energy and
  // gravity included) with stirred fluid, and a free blob without the pressure clamp.
  ordo::SphScene column = ordo::make_sph_column({1.0, 0.5, 8, 0.5, 10});
  for (std::size_t i = 0; i < column.velocity.size(); ++i)
    column.velocity[i] =
        Vector3(wobble(static_cast<Index>(i), 5), 0, wobble(static_cast<Index>(i), 6));
  ordo::SphScene blob = free_blob(7, 7, SphKernel::cubic_spline);
  blob.clamp_negative_pressure = false;
  for (const ordo::SphScene& scene : {column, blob}) {
    const ordo::SphSystem sys(scene);
    const Vector y = sys.initial_state();
    const Vector f = rhs_at(sys, y);
    const Real e = 1e-6 / f.cwiseAbs().maxCoeff();
    const Real dedt = (sys.energy(0, y + e * f) - sys.energy(0, y - e * f)) / (2 * e);
    Vector power(1);
    sys.dissipation_rates(0, y, power);
    const Index n = sys.fluid_count();
    const Real m = scene.particle_mass();
    const Real scale = m * (y.tail(3 * n).cwiseProduct(f.tail(3 * n))).cwiseAbs().sum();
    BOOST_TEST_CONTEXT("walls " << sys.wall_count()) {
      BOOST_TEST(power[0] > 1e-3 * scale);  // the viscosity works
      BOOST_TEST(std::abs(dedt + power[0]) <= 1e-5 * scale);
    }
  }
}

BOOST_AUTO_TEST_CASE(unusable_scenes_are_refused_with_their_defect) {
  BOOST_TEST(defect_with([](ordo::SphScene&) {}) == "");
  BOOST_TEST(defect_with([](ordo::SphScene& s) { s.dimension = 4; }) ==
             "SPH scene: the dimension must be 2 or 3");
  BOOST_TEST(defect_with([](ordo::SphScene& s) { s.h = 0; }) ==
             "SPH scene: the smoothing length h must be finite and > 0");
  BOOST_TEST(defect_with([](ordo::SphScene& s) { s.gamma = 1; }) ==
             "SPH scene: gamma must be finite and > 1");
  BOOST_TEST(defect_with([](ordo::SphScene& s) { s.alpha = -1; }) ==
             "SPH scene: alpha must be finite and >= 0");
  BOOST_TEST(defect_with([](ordo::SphScene& s) { s.position.clear(); }) ==
             "SPH scene: there is no fluid particle");
  BOOST_TEST(defect_with([](ordo::SphScene& s) { s.velocity.pop_back(); }) ==
             "SPH scene: position and velocity have different sizes");
  BOOST_TEST(defect_with([](ordo::SphScene& s) { s.position[2].x() = NAN; }) ==
             "SPH scene: fluid particle 2 is not finite");
  BOOST_TEST(defect_with([](ordo::SphScene& s) { s.position[1].y() = 0.1; }) ==
             "SPH scene: fluid particle 1 has a y coordinate or velocity in 2-D");
  BOOST_TEST(defect_with([](ordo::SphScene& s) { s.boundary = {s.position[4]}; }) ==
             "SPH scene: particles 4 and 9 are at the same place (fluid 0..8, then walls)");
  BOOST_CHECK_THROW(ordo::SphSystem(ordo::SphScene{}), std::invalid_argument);
  BOOST_CHECK_THROW(ordo::make_problem("dam-break", {{"n", "2"}}), ordo::OptionError);
}

BOOST_AUTO_TEST_CASE(implicit_methods_refuse_it_and_explicit_ones_run_it) {
  // No analytic Jacobian (sph.hpp): the table's applicability check says so.
  const ordo::Problem p = ordo::make_problem("dam-break", {{"n", "6"}});
  std::string why;
  BOOST_TEST(!ordo::applies_to(ordo::method_info("implicit-euler"), *p.system, &why));
  BOOST_TEST(!why.empty());
  BOOST_TEST(ordo::applies_to(ordo::method_info("symplectic-euler"), *p.system));
  BOOST_TEST(ordo::applies_to(ordo::method_info("dopri5"), *p.system));
  BOOST_TEST(p.system->has_energy());
  BOOST_TEST(p.system->dissipation_mechanisms() == std::vector<std::string>{"viscosity"},
             boost::test_tools::per_element());
}

BOOST_AUTO_TEST_SUITE_END()
