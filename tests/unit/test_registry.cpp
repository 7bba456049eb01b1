// SPDX-License-Identifier: BSD-3-Clause
// The method registry: the methods the issue names with their theoretical orders, construction
// of every one of them, the options that reach the hand-written implicit methods, and clear
// errors for bad names and options.
#define BOOST_TEST_MODULE registry
#include "ordo/methods/registry.hpp"

#include <algorithm>
#include <boost/test/unit_test.hpp>
#include <map>
#include <string>
#include <vector>

#include "ordo/core/errors.hpp"
#include "ordo/integrate/fixed_step_integrator.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/steppers/implicit_steppers.hpp"

BOOST_AUTO_TEST_SUITE(registry)

BOOST_AUTO_TEST_CASE(lists_the_methods_with_their_orders) {
  const std::map<std::string, int> expected = {{"euler", 1},
                                               {"symplectic-euler", 1},
                                               {"const-accel", 1},
                                               {"midpoint", 2},
                                               {"ralston", 2},
                                               {"ssprk3", 3},
                                               {"rk4", 4},
                                               {"verlet", 2},
                                               {"euler-adaptive", 1},
                                               {"midpoint-adaptive", 2},
                                               {"rk4-adaptive", 4},
                                               {"cvode-bdf", 5},
                                               {"cvode-adams", 12},
                                               {"arkode-erk", 4},
                                               {"arkode-dirk", 4},
                                               {"arkode-imex", 4},
                                               {"implicit-euler", 1},
                                               {"implicit-euler-1", 1},
                                               {"implicit-midpoint", 2},
                                               {"trbdf2", 2},
                                               {"yoshida4", 4},
                                               {"yoshida6", 6},
                                               {"blanes-moan", 4},
                                               {"rkn4", 4}};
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

/// The field an OptionError names, or "" when f does not throw one.
template <class F>
std::string field_of(F&& f) {
  try {
    f();
  } catch (const ordo::OptionError& e) {
    return e.field();
  }
  return "";
}

BOOST_AUTO_TEST_CASE(bad_options_name_their_field) {
  using ordo::LinearSolver;
  ordo::IntegratorOptions options;  // h = 0
  BOOST_TEST(field_of([&] { ordo::make_integrator("rk4", options); }) == "h");
  options.h = 0.1;
  options.linsol = LinearSolver::klu;
  BOOST_TEST(field_of([&] { ordo::make_integrator("rk4", options); }) == "linsol");
  BOOST_TEST(field_of([] { ordo::parse_linear_solver("superlu"); }) == "linsol");
  options.linsol = LinearSolver::automatic;
  options.rtol = -1;
  BOOST_TEST(field_of([&] { ordo::make_integrator("cvode-bdf", options); }) == "rtol");
  options.rtol = 1e-6;
  options.table = "ARKODE_HEUN_EULER_2_1_2";
  BOOST_TEST(field_of([&] { ordo::make_integrator("cvode-bdf", options); }) == "table");
  options.table.clear();
  options.newton.max_iterations = 3;
  BOOST_TEST(field_of([&] { ordo::make_integrator("cvode-bdf", options); }) ==
             "newton.max_iterations");
  options.newton = {};
  options.max_order = 3;
  BOOST_TEST(field_of([&] { ordo::make_integrator("arkode-dirk", options); }) == "max_order");
  options.max_order = 6;
  BOOST_TEST(field_of([&] { ordo::make_integrator("cvode-bdf", options); }) == "max_order");
  BOOST_TEST(field_of([] { ordo::method_info("rk5"); }) == "method");
}

BOOST_AUTO_TEST_CASE(a_study_checks_the_shared_options_against_all_its_methods) {
  const ordo::Problem p = ordo::make_problem("harmonic");
  ordo::IntegratorOptions shared;
  shared.linsol = ordo::LinearSolver::gmres;  // cvode-bdf takes it, rk4 ignores it
  BOOST_TEST(ordo::study_methods({"rk4", "cvode-bdf"}, *p.system, shared).size() == 2u);
  BOOST_TEST(field_of([&] {
               ordo::study_methods({"rk4", "verlet"}, *p.system, shared);
             }) == "linsol");  // no method takes it
  BOOST_TEST(field_of([&] {
               ordo::study_methods({"rk4", "implicit-euler"}, *p.system, shared);
             }) == "linsol");                   // the one that could take it rejects it
  shared.ordering = ordo::KluOrdering::colamd;  // gmres has no KLU to order
  BOOST_TEST(field_of([&] { ordo::study_methods({"cvode-bdf"}, *p.system, shared); }) ==
             "ordering");
  shared.ordering.reset();
  const ordo::Problem decay = ordo::make_problem("stiff-decay");
  BOOST_TEST(field_of([&] { ordo::study_methods({"verlet"}, *decay.system, {}); }) == "methods");
  // each method gets the fields it takes
  shared.newton.tol = 1e-9;
  shared.linsol = ordo::LinearSolver::klu;
  const auto for_rk4 = ordo::options_for(ordo::method_info("rk4"), shared);
  BOOST_TEST((for_rk4.linsol == ordo::LinearSolver::automatic));
  BOOST_TEST(for_rk4.newton.tol == ordo::NewtonOptions{}.tol);
  const auto for_ie = ordo::options_for(ordo::method_info("implicit-euler"), shared);
  BOOST_TEST((for_ie.linsol == ordo::LinearSolver::klu));
  BOOST_TEST(for_ie.newton.tol == 1e-9);
}

BOOST_AUTO_TEST_CASE(implicit_hand_written_methods_are_fixed_step_with_newton_linsols) {
  using ordo::LinearSolver;
  const std::vector<LinearSolver> newton_linsols = {
      LinearSolver::dense, LinearSolver::klu, LinearSolver::reduced_klu, LinearSolver::reduced_cg};
  for (const char* name : {"implicit-euler", "implicit-euler-1", "implicit-midpoint"}) {
    const ordo::MethodInfo& info = ordo::method_info(name);
    BOOST_TEST((info.provider == ordo::Provider::ordo));
    BOOST_TEST((info.kind == ordo::MethodKind::implicit_method));
    BOOST_TEST(!info.adaptive);
    BOOST_TEST((info.linsols == newton_linsols));
  }
  for (const char* name : {"cvode-bdf", "cvode-adams", "arkode-dirk", "arkode-imex"}) {
    const auto& l = ordo::method_info(name).linsols;
    for (const LinearSolver reduced : {LinearSolver::reduced_klu, LinearSolver::reduced_cg})
      BOOST_TEST((std::find(l.begin(), l.end(), reduced) != l.end()), name);
  }
}

BOOST_AUTO_TEST_CASE(make_integrator_passes_the_newton_options_through) {
  // linsol, ordering and newton_tol reach the stepper; the run then uses that linear solver.
  const ordo::Problem p = ordo::make_problem("harmonic");
  ordo::IntegratorOptions options;
  options.h = 1e-2;
  options.linsol = ordo::parse_linear_solver("reduced-cg");
  options.ordering = ordo::parse_klu_ordering("colamd");
  options.newton.tol = 1e-10;
  auto integrator = ordo::make_integrator("implicit-midpoint", options);
  const auto& fixed = dynamic_cast<const ordo::FixedStepIntegrator&>(*integrator);
  const auto& stepper = dynamic_cast<const ordo::NewtonStepper&>(fixed.stepper());
  BOOST_TEST(stepper.newton_options().tol == 1e-10);
  const auto settings = stepper.settings();
  BOOST_TEST(settings[0].second == "reduced-cg");  // linsol as requested before init()
  BOOST_TEST(settings[1].first == "newton_tol");   // reduced-cg reports no KLU ordering
  integrator->init(*p.system, p.t0, p.y0);
  integrator->advance_to(1.0);
  BOOST_TEST(ordo::to_string(stepper.linsol()) == "reduced-cg");
  const ordo::IntegrationStats s = integrator->stats();
  BOOST_TEST(s.steps == 100);
  BOOST_TEST(s.jac_evals >= 100);
  BOOST_TEST(s.lin_setups >= 100);
  BOOST_TEST(s.lin_solves == s.rhs_evals);
  BOOST_TEST(s.lin_iters > 0);
  // the defaults (docs/linear_solvers.md): dense LU up to n = 16, reduced-klu above on a
  // second-order system
  options.linsol = ordo::LinearSolver::automatic;
  options.ordering.reset();
  for (const auto& [problem, linsol] : {std::pair<std::string, std::string>{"stiff-decay", "dense"},
                                        {"harmonic", "dense"},
                                        {"membrane", "reduced-klu"}}) {
    const ordo::Problem q = ordo::make_problem(
        problem, problem == "membrane" ? ordo::ParamMap{{"N", "4"}} : ordo::ParamMap{});
    auto i = ordo::make_integrator("implicit-euler", options);
    i->init(*q.system, q.t0, q.y0);
    const auto& st = dynamic_cast<const ordo::FixedStepIntegrator&>(*i).stepper();
    BOOST_TEST(ordo::to_string(dynamic_cast<const ordo::NewtonStepper&>(st).linsol()) == linsol);
  }
}

BOOST_AUTO_TEST_CASE(linsol_and_ordering_are_checked_for_the_implicit_methods) {
  using ordo::LinearSolver;
  ordo::IntegratorOptions options;
  options.h = 0.1;
  for (const LinearSolver linsol : {LinearSolver::band, LinearSolver::gmres}) {
    options.linsol = linsol;
    BOOST_TEST(field_of([&] { ordo::make_integrator("implicit-euler", options); }) == "linsol");
  }
  for (const LinearSolver linsol : {LinearSolver::dense, LinearSolver::klu,
                                    LinearSolver::reduced_klu, LinearSolver::reduced_cg}) {
    options.linsol = linsol;
    BOOST_CHECK_NO_THROW(ordo::make_integrator("implicit-euler-1", options));
  }
  options.linsol = LinearSolver::automatic;
  options.ordering = ordo::KluOrdering::colamd;
  BOOST_CHECK_NO_THROW(ordo::make_integrator("implicit-euler", options));
  BOOST_TEST(field_of([&] { ordo::make_integrator("rk4", options); }) == "ordering");
  options.ordering = ordo::KluOrdering::amd;
  options.linsol = LinearSolver::gmres;
  BOOST_TEST(field_of([&] { ordo::make_integrator("cvode-bdf", options); }) == "ordering");
  options = {};
  options.h = 0.1;
  options.newton.tol = 0;
  BOOST_TEST(field_of([&] { ordo::make_integrator("implicit-midpoint", options); }) ==
             "newton.tol");
  options.newton = {};
  options.newton.max_contraction = 1;
  BOOST_TEST(field_of([&] { ordo::make_integrator("implicit-midpoint", options); }) ==
             "newton.max_contraction");
}

// The provenance of a study records the settings a method really runs with: the linear solver
// resolved for the system (reduced-klu on a second-order scene with a Jacobian, dense for the
// one-component stiff-decay), an explicitly chosen one as given, nothing for explicit methods,
// and never the swept h, rtol or atol.
BOOST_AUTO_TEST_CASE(method_settings_report_the_resolved_linear_solver) {
  const ordo::Problem rope = ordo::make_problem("rope", {{"N", "4"}});
  const ordo::Problem decay = ordo::make_problem("stiff-decay");
  const auto settings = [](const std::string& method, const ordo::Problem& p,
                           const ordo::IntegratorOptions& shared = {}) {
    std::map<std::string, std::string> out;
    for (auto& [k, v] :
         ordo::method_settings(ordo::method_info(method), shared, *p.system, p.t0, p.y0))
      out[k] = v;
    return out;
  };
  BOOST_TEST(settings("cvode-bdf", rope).at("linsol") == "reduced-klu");
  BOOST_TEST(settings("implicit-euler", rope).at("linsol") == "reduced-klu");
  BOOST_TEST(settings("cvode-bdf", decay).at("linsol") == "dense");
  ordo::IntegratorOptions dense;
  dense.linsol = ordo::LinearSolver::dense;
  BOOST_TEST(settings("arkode-dirk", rope, dense).at("linsol") == "dense");
  const auto rk4 = settings("rk4", rope);
  BOOST_TEST(rk4.count("linsol") == 0u);
  BOOST_TEST(rk4.at("method") == "rk4");
  for (const auto& method : {"rk4", "cvode-bdf", "implicit-euler"})
    for (const char* swept : {"h", "rtol", "atol"})
      BOOST_TEST(settings(method, rope).count(swept) == 0u, method << " reports " << swept);
}

BOOST_AUTO_TEST_SUITE_END()
