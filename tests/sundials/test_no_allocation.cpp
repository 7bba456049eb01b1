// SPDX-License-Identifier: BSD-3-Clause
// No heap allocation per step in the SUNDIALS adapters once the solver is warm: neither in ordo's
// trampolines and Jacobian copies nor in SUNDIALS itself. Counts calls to malloc by interposing
// it (tests/support/malloc_counter.hpp).
#define BOOST_TEST_MODULE no_allocation
#include "ordo/sundials/arkode_integrator.hpp"
#include "ordo/sundials/cvode_integrator.hpp"

#include <boost/test/unit_test.hpp>

#include "ordo/linear/newton_system.hpp"
#include "ordo/problems/problem.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "sundials_test_systems.hpp"

#include "malloc_counter.hpp"

namespace {

using namespace ordo;

struct Counts {
  long allocations = 0;
  std::int64_t jacobians = 0;  ///< Jacobian evaluations in the counted interval
};

/// Allocations while integrating from t_warm to t_end, after a warm-up from 0 to t_warm (the
/// first steps allocate: KLU's symbolic analysis, SUNDIALS' lazily created workspaces).
Counts count_after_warm_up(Integrator& integrator, const OdeSystem& sys, const Vector& y0,
                           Real t_warm, Real t_end) {
  integrator.init(sys, 0.0, y0);
  integrator.advance_to(t_warm);
  const auto jacobians_before = integrator.stats().jac_evals;
  ordo::test::malloc_calls = 0;
  ordo::test::malloc_counting = true;
  integrator.advance_to(t_end);
  ordo::test::malloc_counting = false;
  return {ordo::test::malloc_calls, integrator.stats().jac_evals - jacobians_before};
}

}  // namespace

BOOST_AUTO_TEST_SUITE(no_allocation)

BOOST_AUTO_TEST_CASE(the_malloc_counter_works) {
  ordo::test::malloc_calls = 0;
  ordo::test::malloc_counting = true;
  auto probe = std::make_unique<Vector>(Vector::Ones(100));
  ordo::test::malloc_counting = false;
  BOOST_TEST(ordo::test::malloc_calls >= 2);
  BOOST_TEST(probe->sum() == 100.0);
}

BOOST_AUTO_TEST_CASE(steps_do_not_allocate_for_any_method_and_linear_solver) {
  const sundials_test::Heat heat;
  const sundials_test::WithoutJacobian heat_dq(heat);
  for (const auto& linsol : sundials_test::sundials_linsol_names()) {
    if (sundials_test::is_reduced_linsol(linsol))
      continue;  // first-order heat: below, on a membrane
    for (const bool bdf : {true, false}) {
      IntegratorOptions options;
      options.linsol = ordo::sundials_test::linsol_of(linsol);
      CvodeIntegrator integrator(bdf ? CvodeMethod::bdf : CvodeMethod::adams, options);
      const long n = count_after_warm_up(integrator, heat, heat.y0(), 0.01, 0.1).allocations;
      BOOST_TEST(n == 0, integrator.name() << " " << linsol << ": " << n << " allocations");
    }
    for (const ArkodeMethod method : {ArkodeMethod::dirk, ArkodeMethod::imex}) {
      IntegratorOptions options;
      options.linsol = ordo::sundials_test::linsol_of(linsol);
      ArkodeIntegrator integrator(method, options);
      const long n = count_after_warm_up(integrator, heat, heat.y0(), 0.01, 0.1).allocations;
      BOOST_TEST(n == 0, integrator.name() << " " << linsol << ": " << n << " allocations");
    }
  }
  // The reduced solvers on a second-order system: K, C and the reduced matrix are refilled in
  // place, KLU refactorises on its fixed pattern, CG works in preallocated vectors.
  const ordo::Problem membrane = ordo::make_problem("membrane", {{"N", "6"}, {"c", "1"}});
  for (const std::string linsol : {"reduced-klu", "reduced-cg"}) {
    IntegratorOptions options;
    options.linsol = ordo::sundials_test::linsol_of(linsol);
    CvodeIntegrator cvode(CvodeMethod::bdf, options);
    ArkodeIntegrator dirk(ArkodeMethod::dirk, options);
    ArkodeIntegrator imex(ArkodeMethod::imex, options);
    for (Integrator* integrator :
         {static_cast<Integrator*>(&cvode), static_cast<Integrator*>(&dirk),
          static_cast<Integrator*>(&imex)}) {
      const long n =
          count_after_warm_up(*integrator, *membrane.system, membrane.y0, 0.01, 0.05).allocations;
      BOOST_TEST(n == 0, integrator->name() << " " << linsol << ": " << n << " allocations");
    }
  }
  // Difference-quotient Jacobians: SUNDIALS' dense DQ routines (cvLsDenseDQJac, arkLsDenseDQJac)
  // wrap each column in an N_VCloneEmpty, 3 mallocs (vector, ops, content) per Jacobian: in
  // SUNDIALS, per Jacobian evaluation, not per step. The band DQ routines allocate nothing.
  for (const auto& linsol : {std::string("dense"), std::string("band")}) {
    IntegratorOptions options;
    options.linsol = ordo::sundials_test::linsol_of(linsol);
    const long per_jacobian = linsol == "dense" ? 3 : 0;
    CvodeIntegrator cvode(CvodeMethod::bdf, options);
    ArkodeIntegrator dirk(ArkodeMethod::dirk, options);
    for (Integrator* integrator :
         {static_cast<Integrator*>(&cvode), static_cast<Integrator*>(&dirk)}) {
      const auto [n, jacobians] = count_after_warm_up(*integrator, heat_dq, heat.y0(), 0.01, 0.1);
      BOOST_TEST(n == per_jacobian * jacobians, integrator->name() << " " << linsol << " DQ: " << n
                                                                   << " allocations, " << jacobians
                                                                   << " Jacobians");
    }
  }
  // arkode-erk, with the default table and with one that needs the FSAL workaround (a reset)
  for (const std::string table : {"", "ARKODE_VERNER_8_5_6"}) {
    IntegratorOptions options;
    options.table = table;
    ArkodeIntegrator erk(ArkodeMethod::erk, options);
    const long n = count_after_warm_up(erk, heat, heat.y0(), 0.01, 0.1).allocations;
    BOOST_TEST(n == 0, "arkode-erk " << erk.table() << ": " << n << " allocations");
  }
}

BOOST_AUTO_TEST_SUITE_END()
