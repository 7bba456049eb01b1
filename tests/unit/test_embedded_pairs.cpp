// SPDX-License-Identifier: BSD-3-Clause
// The embedded pairs (Dormand-Prince 5(4), Tsitouras 5(4), Verner 6(5) and 8(7)): their order
// conditions, observed orders at fixed step on two problems, their continuous extensions'
// orders, and the ARKODE tables run on ordo's own steppers.
#define BOOST_TEST_MODULE embedded_pairs
#include "ordo/steppers/butcher_tableau.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <string>

#include "ordo/core/errors.hpp"
#include "ordo/integrate/fixed_step_integrator.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/steppers/explicit_rk.hpp"
#include "ordo/sundials/arkode_tables.hpp"

using ordo::Real;
using ordo::Vector;

namespace {

/// The problem `name` over [0, t_end] (t_end 0: the problem's own interval).
ordo::Problem problem(const std::string& name, Real t_end = 0, ordo::ParamMap params = {}) {
  ordo::Problem p = ordo::make_problem(name, params);
  if (t_end > 0) p.t_end = t_end;
  return p;
}

/// Global error at t_end of n fixed steps of the generic explicit RK on the tableau, under the
/// problem's measure.
Real global_error(const ordo::ButcherTableau& tableau, const ordo::Problem& p, std::int64_t n) {
  ordo::FixedStepIntegrator integrator(std::make_unique<ordo::ExplicitRk>(tableau),
                                       (p.t_end - p.t0) / Real(n));
  integrator.init(*p.system, p.t0, p.y0);
  integrator.advance_to(p.t_end);
  Vector exact(p.y0.size());
  p.exact->exact(p.t_end, exact);
  return ordo::measure_error(p, integrator.state(), exact);
}

/// The observed order between n and 2n steps, log(e(h) / e(h/2)) / log 2 (the steps are exactly
/// span / n and span / 2n).
Real observed_order(const ordo::ButcherTableau& tableau, const ordo::Problem& p, std::int64_t n) {
  return std::log(global_error(tableau, p, n) / global_error(tableau, p, 2 * n)) / std::log(2.0);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(embedded_pairs)

BOOST_AUTO_TEST_CASE(every_pair_satisfies_its_order_conditions) {
  // validate() checks every rooted tree up to the order of the method, of its embedding and of
  // its continuous extension (200 trees for vern8's order 8).
  for (const auto* t : ordo::embedded_tableaux()) {
    std::string why;
    BOOST_TEST(t->validate(&why), t->name << ": " << why);
    BOOST_TEST(t->has_embedding(), t->name);
  }
}

BOOST_AUTO_TEST_CASE(validate_rejects_an_overclaimed_order_of_each_part) {
  // One order more than each part has: the conditions of that order fail (a check that passes
  // everything would pass these too).
  for (const auto* pair : ordo::embedded_tableaux()) {
    ordo::ButcherTableau t = *pair;
    std::string why;
    t.order += 1;
    if (t.order <= 8) BOOST_TEST(!t.validate(&why), t.name << " claimed order " << t.order);
    t = *pair;
    t.embedded_order += 1;
    BOOST_TEST(!t.validate(&why), t.name << " claimed embedded order " << t.embedded_order);
    BOOST_TEST(why.find("embedded method") != std::string::npos, why);
    if (t.dense_order > 0) {
      t = *pair;
      t.dense_order += 1;
      BOOST_TEST(!t.validate(&why), t.name << " claimed dense order " << t.dense_order);
      BOOST_TEST(why.find("continuous extension") != std::string::npos, why);
    }
  }
}

BOOST_AUTO_TEST_CASE(the_five_four_pairs_show_order_5_on_kepler_and_harmonic) {
  // Kepler (e = 0.5) over two periods, t in [0, 4 pi], and the harmonic oscillator (t in
  // [0, 10]): between 1600 and 3200 steps on kepler (errors 1.6e-9 and 5e-11, far above the
  // round-off floor of ~1e-14; on [0, 2.5] the range between pre-asymptotic slopes and round-off
  // is too narrow), 200 and 400 on harmonic (1e-10 and 4e-12), the slope is within 0.15 of 5
  // (measured 5.06 and 5.07 on kepler, 5.04 and 5.1 on harmonic).
  const Real pi = std::acos(-1.0);
  for (const ordo::ButcherTableau* t : {&ordo::dopri5_7_5(), &ordo::tsit5_7_5()}) {
    const Real on_kepler = observed_order(*t, problem("kepler", 4 * pi), 1600);
    const Real on_harmonic = observed_order(*t, problem("harmonic"), 200);
    BOOST_TEST(std::abs(on_kepler - 5) < 0.15, t->name << " on kepler: " << on_kepler);
    BOOST_TEST(std::abs(on_harmonic - 5) < 0.15, t->name << " on harmonic: " << on_harmonic);
  }
}

BOOST_AUTO_TEST_CASE(verners_pairs_converge_at_least_at_their_order) {
  // Verner's pairs are built with principal error coefficients far below the next order's
  // (vern6 on y' = lambda y: R(z) - e^z = 3.7e-7 z^7 + 5.8e-6 z^8 + ...; vern8: 7.2e-9 z^9 -
  // 3.6e-9 z^10 ...): the order-p term dominates only at steps whose errors are under the
  // round-off floor, so in the measurable range the observed slope lies between p and p + 1.5
  // (vern6: 7.0 on kepler, 7.4 on harmonic; vern8: 8.8 on kepler over five periods). That order
  // p holds exactly and p + 1 does not is validate()'s proof (every_pair_satisfies_its_order_
  // conditions, validate_rejects_an_overclaimed_order_of_each_part).
  const ordo::ButcherTableau& v6 = ordo::vern6_9_6();
  const ordo::ButcherTableau& v8 = ordo::vern8_13_8();
  const Real pi = std::acos(-1.0);
  const Real orders[] = {observed_order(v6, problem("kepler"), 50),
                         observed_order(v6, problem("harmonic"), 50),
                         observed_order(v8, problem("kepler", 10 * pi), 200),
                         observed_order(v8, problem("harmonic", 100), 100)};
  const int expected[] = {6, 6, 8, 8};
  for (int i = 0; i < 4; ++i)
    BOOST_TEST((orders[i] > expected[i] - 0.15 && orders[i] < expected[i] + 1.5),
               "case " << i << ": observed " << orders[i] << ", order " << expected[i]);
}

BOOST_AUTO_TEST_CASE(every_arkode_erk_table_shows_its_order_on_ordos_stepper) {
  // Each ARKODE ERK table converted (arkode_tableau()) and run by ordo's ExplicitRk on kepler:
  // e(h)/e(h/2) between n and 2n steps, n per order where the errors are 1e-4 .. 1e-12 (above
  // the round-off floor, in the asymptotic range), is 2^q within 0.15 in the exponent, q the
  // order ARKODE declares.
  // Order 5 over two periods ([0, 4 pi], 1600 and 3200 steps, as for dopri5 above).
  const ordo::Problem kepler = problem("kepler");
  const ordo::Problem two_periods = problem("kepler", 4 * std::acos(-1.0));
  for (const std::string& name : ordo::table_names(ordo::TableKind::explicit_table)) {
    if (name.rfind("ARKODE_", 0) != 0) continue;
    const auto tableau = ordo::arkode_tableau(name);
    BOOST_TEST_REQUIRE(tableau.has_value(), name);
    const int q = tableau->order;
    const std::int64_t n = q <= 3 ? 800 : q == 4 ? 400 : q == 5 ? 1600 : q == 6 ? 200 : 50;
    const Real observed = observed_order(*tableau, q == 5 ? two_periods : kepler, n);
    BOOST_TEST(std::abs(observed - q) < 0.15, name << ": observed " << observed << ", order " << q);
    std::string why;
    BOOST_TEST(tableau->validate(&why), why);
  }
}

BOOST_AUTO_TEST_CASE(the_continuous_extensions_have_order_4) {
  // One step from t = 0.3 on kepler, y(theta) = y + h sum_i b_i(theta) k_i against the exact
  // solution at t + theta h: local error O(h^5), so halving h divides its largest value over the
  // step by 2^5 = 32 (within 0.2 in the exponent, at h = 0.1 and 0.05 where the errors are
  // 1e-8 .. 1e-10). (b_i(1) = b_i, so theta = 1 is the step: validate() checks it.)
  const ordo::Problem p = problem("kepler");
  const auto interpolation_error = [&](const ordo::ButcherTableau& t, Real h, Real theta) {
    const Real t0 = 0.3;
    const auto s = t.stages();
    Vector y(p.y0.size()), stage(p.y0.size());
    p.exact->exact(t0, y);
    Eigen::MatrixXd k(y.size(), s);
    for (int i = 0; i < s; ++i) {
      stage = y;
      for (int j = 0; j < i; ++j) stage += h * t.A(i, j) * k.col(j);
      p.system->rhs(t0 + t.c(i) * h, stage, k.col(i));
    }
    Vector weights = Vector::Zero(s);
    for (Eigen::Index m = 0; m < t.dense.cols(); ++m)
      weights += std::pow(theta, Real(m + 1)) * t.dense.col(m);
    Vector exact(y.size());
    p.exact->exact(t0 + theta * h, exact);
    return (y + h * k * weights - exact).lpNorm<Eigen::Infinity>();
  };
  const auto largest_error = [&](const ordo::ButcherTableau& t, Real h) {
    Real e = 0;  // the sup over theta in the step: robust to a zero of the error at one theta
    for (int m = 1; m < 10; ++m) e = std::max(e, interpolation_error(t, h, m / 10.0));
    return e;
  };
  for (const ordo::ButcherTableau* t : {&ordo::dopri5_7_5(), &ordo::tsit5_7_5()}) {
    BOOST_TEST(t->dense_order == 4);
    const Real slope = std::log2(largest_error(*t, 0.1) / largest_error(*t, 0.05));
    BOOST_TEST(std::abs(slope - 5) < 0.2, t->name << ": slope " << slope);
  }
}

BOOST_AUTO_TEST_CASE(adaptive_errors_are_proportional_to_the_tolerance) {
  // With the embedded error per step controlled and the order-p solution kept, h ~ tol^(1/p)
  // and the global error ~ h^p ~ tol: on kepler (atol = rtol) the slope of log error over
  // log rtol, from rtol 1e-6 to 1e-10, is within 0.2 of 1, and error / rtol stays within
  // 1e-3 .. 1e2 (a calibrated estimate; vern8 is the most accurate, 4e-3 rtol at 1e-6).
  const ordo::Problem p = problem("kepler");
  const auto error_at = [&](const std::string& method, Real rtol) {
    ordo::IntegratorOptions o;
    o.rtol = rtol;
    o.atol = rtol;
    const auto integrator = ordo::make_integrator(method, o);
    integrator->init(*p.system, p.t0, p.y0);
    integrator->advance_to(p.t_end);
    Vector exact(p.y0.size());
    p.exact->exact(p.t_end, exact);
    return ordo::measure_error(p, integrator->state(), exact);
  };
  for (const char* method : {"dopri5", "tsit5", "vern6", "vern8"}) {
    const Real loose = error_at(method, 1e-6), tight = error_at(method, 1e-10);
    const Real slope = std::log(loose / tight) / std::log(1e4);
    BOOST_TEST(std::abs(slope - 1) < 0.2, method << ": slope " << slope);
    for (const auto& [e, rtol] : {std::pair{loose, 1e-6}, std::pair{tight, 1e-10}})
      BOOST_TEST((e / rtol > 1e-3 && e / rtol < 1e2), method << ": error " << e << " at " << rtol);
  }
}

BOOST_AUTO_TEST_CASE(erk_and_dirk_take_any_table_and_report_its_order) {
  // ordo methods shows the default tables' orders (ARKODE_ZONNEVELD_5_3_4 and
  // ARKODE_SDIRK_5_3_4: 4); with --table the study's order is the table's.
  const ordo::MethodInfo& erk = ordo::method_info("erk");
  const ordo::MethodInfo& dirk = ordo::method_info("dirk");
  BOOST_TEST(erk.takes_table);
  BOOST_TEST(dirk.takes_table);
  BOOST_TEST(erk.order == 4);
  BOOST_TEST(dirk.order == 4);
  ordo::IntegratorOptions o;
  o.table = "vern8_13_8";
  BOOST_TEST(ordo::method_order(erk, o) == 8);
  o.table = "ARKODE_KVAERNO_7_4_5";
  BOOST_TEST(ordo::method_order(dirk, o) == 5);
  o.table = "ARKODE_FEHLBERG_13_7_8";
  BOOST_TEST(ordo::method_order(ordo::method_info("arkode-erk"), o) == 8);
  // An unknown table, and a DIRK table for erk: one OptionError on "table" listing the valid
  // names, when the options are checked (before any work).
  for (const char* bad : {"NO_SUCH_TABLE", "ARKODE_SDIRK_5_3_4"}) {
    o.table = bad;
    try {
      ordo::check_options(erk, o);
      BOOST_FAIL("no error for table " << bad);
    } catch (const ordo::OptionError& e) {
      BOOST_TEST(e.field() == "table");
      BOOST_TEST(e.message().find("valid: ") != std::string::npos, e.message());
      BOOST_TEST(e.message().find("ARKODE_DORMAND_PRINCE_7_4_5") != std::string::npos);
    }
  }
}

BOOST_AUTO_TEST_SUITE_END()
