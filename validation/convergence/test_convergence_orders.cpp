// SPDX-License-Identifier: BSD-3-Clause
// Observed orders of every hand-written fixed-step method on the standard problems
// (docs/problems.md), against analytic references where they exist, SUNDIALS references
// elsewhere, and Richardson self-convergence; local orders p + 1. Each sweep is chosen inside
// the method's asymptotic range on that problem (the stiff scenes need small steps for the
// methods that are unstable on undamped springs, euler and const-accel, and for the damping
// implicit Euler methods).
#define BOOST_TEST_MODULE convergence_orders
#include "ordo/studies/convergence.hpp"

#include <algorithm>
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "ordo/methods/registry.hpp"

using ordo::Real;

namespace {

struct Sweep {
  std::vector<std::string> methods;
  Real dt0;
  int levels;
};

std::vector<Real> steps(Real dt0, int levels) {
  std::vector<Real> h;
  for (int k = 0; k < levels; ++k) h.push_back(dt0 / std::pow(2.0, k));
  return h;
}

/// Runs one study and checks each method's verdict and order.
ordo::ConvergenceResult check(const std::string& problem, const ordo::ParamMap& params,
                              const Sweep& sweep, ordo::ReferenceKind reference,
                              ordo::ErrorKind error = ordo::ErrorKind::global,
                              const std::vector<std::string>& exact = {}) {
  ordo::ConvergenceOptions o;
  o.methods = sweep.methods;
  o.steps = steps(sweep.dt0, sweep.levels);
  o.reference.kind = reference;
  o.error = error;
  o.jobs = 2;
  const ordo::ConvergenceResult r =
      ordo::run_convergence_study(ordo::make_problem(problem, params), o);
  BOOST_TEST(!r.ill_conditioned);
  for (const auto& m : r.methods) {
    BOOST_TEST_CONTEXT(problem << " " << m.method << " " << ordo::to_string(reference) << " "
                               << ordo::to_string(error) << ": " << m.note) {
      const bool is_exact = std::find(exact.begin(), exact.end(), m.method) != exact.end();
      if (is_exact) {
        BOOST_TEST((m.verdict == ordo::Verdict::exact));
        continue;
      }
      BOOST_TEST((m.verdict == ordo::Verdict::pass));
      BOOST_TEST(m.fitted_points >= 2);
      BOOST_TEST(std::abs(m.observed_order - m.expected_order) <= 0.15);
      const int p = ordo::method_info(m.method).order;
      BOOST_TEST(m.expected_order == (error == ordo::ErrorKind::local ? p + 1 : p));
    }
  }
  return r;
}

const std::vector<std::string> all_fixed = {
    "euler",  "symplectic-euler", "const-accel",      "midpoint",         "rk4",
    "verlet", "implicit-euler",   "implicit-euler-1", "implicit-midpoint"};
constexpr auto analytic = ordo::ReferenceKind::analytic;
constexpr auto sundials = ordo::ReferenceKind::sundials;
constexpr auto richardson = ordo::ReferenceKind::richardson;

}  // namespace

BOOST_AUTO_TEST_CASE(small_problems_analytic_and_richardson) {
  for (const char* p : {"harmonic", "kepler", "damped"})
    for (auto ref : {analytic, richardson}) check(p, {}, {all_fixed, 1e-2, 5}, ref);
  // x'' = g: every method of order >= 2, and const-accel, integrates the parabola exactly
  const std::vector<std::string> exact = {"const-accel", "midpoint", "rk4", "verlet",
                                          "implicit-midpoint"};
  for (auto ref : {analytic, richardson})
    check("projectile", {}, {all_fixed, 1e-2, 4}, ref, ordo::ErrorKind::global, exact);
}

BOOST_AUTO_TEST_CASE(local_orders_are_p_plus_1) {
  for (const char* p : {"harmonic", "kepler"})
    for (auto ref : {analytic, richardson})
      check(p, {}, {all_fixed, 4e-2, 4}, ref, ordo::ErrorKind::local);
  check("rope", {},
        {{"symplectic-euler", "midpoint", "rk4", "verlet", "implicit-euler", "implicit-euler-1",
          "implicit-midpoint"},
         2e-3,
         4},
        sundials, ordo::ErrorKind::local);
}

BOOST_AUTO_TEST_CASE(rope) {
  for (auto ref : {sundials, richardson}) {
    check("rope", {}, {{"euler", "const-accel"}, 1.25e-4, 4}, ref);
    check("rope", {}, {{"symplectic-euler", "midpoint", "verlet"}, 1e-3, 5}, ref);
    check("rope", {}, {{"rk4"}, 1e-3, 4}, ref);
  }
}

BOOST_AUTO_TEST_CASE(cloth_n8) {
  const ordo::ParamMap n8 = {{"N", "8"}};
  for (auto ref : {sundials, richardson}) {
    check("cloth", n8, {{"euler", "const-accel"}, 4e-5, 4}, ref);
    check("cloth", n8, {{"symplectic-euler", "midpoint", "verlet"}, 1e-3, 4}, ref);
    check("cloth", n8, {{"rk4"}, 2e-3, 4}, ref);
  }
}

BOOST_AUTO_TEST_CASE(membrane_n16) {
  const ordo::ParamMap n16 = {{"N", "16"}};
  for (auto ref : {sundials, richardson}) {
    check("membrane", n16, {{"euler", "const-accel"}, 1.25e-5, 3}, ref);
    check("membrane", n16, {{"symplectic-euler", "midpoint"}, 2.5e-4, 3}, ref);
    check("membrane", n16, {{"verlet"}, 1e-3, 4}, ref);
  }
  // rk4 on the membrane approaches order 4 from above (4.18 at h = 1.25e-4): its asymptotic
  // range lies below errors of 1e-10, which a rtol 1e-12 reference cannot resolve (a rtol 1e-14
  // one takes 80 s). Checked by self-convergence only.
  check("membrane", n16, {{"rk4"}, 2e-4, 3}, richardson);
}

BOOST_AUTO_TEST_CASE(implicit_methods_on_stiff_problems) {
  // stiff-decay (lambda = -1e4, h lambda from -10 to -0.6): every explicit method is unstable at
  // the coarse end; the A-stable implicit ones have their order over the whole sweep (backward
  // Euler's error is h cos t / (2 |lambda|), the linearly implicit step's h sin t: both order 1).
  for (auto ref : {analytic, richardson})
    check("stiff-decay", {}, {{"implicit-euler", "implicit-euler-1", "implicit-midpoint"}, 1e-3, 5},
          ref);
  // The scenes: the midpoint rule does not damp, and is asymptotic where the explicit methods
  // are. The Euler methods damp a mode of frequency w by exp(-h w^2 t / 2), which is first order
  // in h only once h w^2 t << 1: on the rope (w_max ~ 280) that needs h <~ 1e-5 (at 1e-4 to
  // 2.5e-5 the local slopes are 0.98, 0.74, 0.89 while the stiff modes die out).
  for (auto ref : {sundials, richardson}) {
    check("rope", {}, {{"implicit-midpoint"}, 1e-3, 5}, ref);
    check("cloth", {{"N", "8"}}, {{"implicit-midpoint"}, 1e-3, 4}, ref);
  }
  check("rope", {}, {{"implicit-euler", "implicit-euler-1"}, 1.25e-5, 3}, sundials);
  check("membrane", {{"N", "16"}}, {{"implicit-midpoint"}, 1e-3, 3}, sundials);
}
