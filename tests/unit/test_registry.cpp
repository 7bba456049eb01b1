// SPDX-License-Identifier: BSD-3-Clause
// The method registry: the methods the issue names with their theoretical orders, construction
// of every one of them, and clear errors for bad names and options.
#define BOOST_TEST_MODULE registry
#include "ordo/methods/registry.hpp"

#include <boost/test/unit_test.hpp>
#include <map>

#include "ordo/core/errors.hpp"
#include "ordo/problems/problem.hpp"

BOOST_AUTO_TEST_SUITE(registry)

BOOST_AUTO_TEST_CASE(lists_the_methods_with_their_orders) {
  const std::map<std::string, int> expected = {
      {"euler", 1},        {"symplectic-euler", 1}, {"const-accel", 1},    {"midpoint", 2},
      {"rk4", 4},          {"verlet", 2},           {"euler-adaptive", 1}, {"midpoint-adaptive", 2},
      {"rk4-adaptive", 4}, {"cvode-bdf", 5},        {"cvode-adams", 12},   {"arkode-erk", 4},
      {"arkode-dirk", 4},  {"arkode-imex", 4}};
  BOOST_TEST(ordo::methods().size() >= expected.size());
  for (const auto& [name, order] : expected)
    BOOST_TEST(ordo::method_info(name).order == order, name);
}

BOOST_AUTO_TEST_CASE(every_method_integrates_stiff_decay_or_harmonic) {
  // Each method on a problem it applies to (second-order methods need harmonic; the IMEX method
  // needs a split, which stiff-decay has), to the problem's end: the error must be small.
  for (const auto& info : ordo::methods()) {
    const bool second = info.needs_second_order;
    ordo::ParamMap params;
    if (!second) params["lambda"] = "-10";  // mildly stiff: explicit fixed steps stay stable
    const ordo::Problem p = ordo::make_problem(second ? "harmonic" : "stiff-decay", params);
    ordo::IntegratorOptions options;
    options.h = 1e-3;
    options.rtol = 1e-8;
    options.atol = 1e-10;
    auto integrator = ordo::make_integrator(info.name, options);
    BOOST_TEST(integrator->name() == info.name);
    integrator->init(*p.system, p.t0, p.y0);
    integrator->advance_to(p.t_end);
    ordo::Vector exact(p.y0.size());
    p.exact->exact(p.t_end, exact);
    const double error = ordo::measure_error(p, integrator->state(), exact);
    // first-order fixed steps with h = 1e-3 over [0, 10]: error ~ 1e-2; others far below
    BOOST_TEST(error < (info.order == 1 && !info.adaptive ? 5e-2 : 1e-4),
               info.name << " " << error);
    BOOST_TEST(integrator->stats().steps > 0);
  }
}

BOOST_AUTO_TEST_CASE(unknown_method_names_the_known_ones) {
  try {
    ordo::method_info("rk5");
    BOOST_FAIL("no exception");
  } catch (const ordo::InputError& e) {
    const std::string what = e.what();
    BOOST_TEST(what.find("unknown method 'rk5'") != std::string::npos);
    BOOST_TEST(what.find("rk4") != std::string::npos);
  }
}

BOOST_AUTO_TEST_CASE(bad_options_are_input_errors) {
  ordo::IntegratorOptions options;  // h = 0
  BOOST_CHECK_THROW(ordo::make_integrator("rk4", options), ordo::InputError);
  options.h = 0.1;
  options.linsol = "klu";
  BOOST_CHECK_THROW(ordo::make_integrator("rk4", options), ordo::InputError);
  options.linsol = "superlu";
  BOOST_CHECK_THROW(ordo::make_integrator("cvode-bdf", options), ordo::InputError);
  options.linsol.clear();
  options.rtol = -1;
  BOOST_CHECK_THROW(ordo::make_integrator("cvode-bdf", options), ordo::InputError);
}

BOOST_AUTO_TEST_SUITE_END()
