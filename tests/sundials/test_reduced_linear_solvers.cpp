// SPDX-License-Identifier: BSD-3-Clause
// The reduced Newton solvers (--linsol reduced-klu, reduced-cg) inside CVODE and ARKODE on the
// built-in membrane: the same end state as the full-matrix KLU path within 100 x rtol (each run
// controls its local error to rtol; the project's promise for two linear solvers), fewer
// nonzeros in the matrix factored and in its LU factors, and the counters the solvers report.
#define BOOST_TEST_MODULE reduced_linear_solvers
#include <boost/test/unit_test.hpp>

#include "ordo/core/errors.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/sundials/arkode_integrator.hpp"
#include "ordo/sundials/cvode_integrator.hpp"
#include "sundials_test_systems.hpp"

namespace {

struct Run {
  ordo::Vector y;
  ordo::IntegrationStats stats;
};

template <class Integrator, class Method>
Run run(Method method, const ordo::Problem& p, const std::string& linsol, ordo::Real t_end,
        ordo::Real rtol, const std::string& ordering = "") {
  ordo::IntegratorOptions options;
  options.rtol = rtol;
  options.atol = rtol * 1e-3;
  options.linsol = ordo::sundials_test::linsol_of(linsol);
  options.ordering = ordo::sundials_test::ordering_of(ordering);
  Integrator integrator(method, options);
  integrator.init(*p.system, p.t0, p.y0);
  integrator.advance_to(t_end);
  return {integrator.state(), integrator.stats()};
}

ordo::Real max_diff(const ordo::Vector& a, const ordo::Vector& b) {
  return (a - b).lpNorm<Eigen::Infinity>();
}

}  // namespace

BOOST_AUTO_TEST_SUITE(reduced_linear_solvers)

BOOST_AUTO_TEST_CASE(cvode_bdf_reduced_solvers_reach_the_klu_end_state) {
  const ordo::Problem p = ordo::make_problem("membrane", {{"N", "16"}, {"k", "1e5"}});
  const ordo::Real rtol = 1e-6, t_end = 0.25;
  const Run klu = run<ordo::CvodeIntegrator>(ordo::CvodeMethod::bdf, p, "klu", t_end, rtol);
  const ordo::Real scale = std::max(1.0, klu.y.lpNorm<Eigen::Infinity>());
  for (const char* linsol : {"reduced-klu", "reduced-cg"}) {
    const Run r = run<ordo::CvodeIntegrator>(ordo::CvodeMethod::bdf, p, linsol, t_end, rtol);
    BOOST_TEST_MESSAGE(linsol << ": " << r.stats.brief_report());
    BOOST_TEST(max_diff(r.y, klu.y) <= 100 * rtol * scale, linsol);
    BOOST_TEST(r.stats.jac_evals > 0);
    BOOST_TEST(r.stats.jac_evals <= r.stats.lin_setups);  // Jacobian reuse across setups
    BOOST_TEST(r.stats.matrix_nonzeros < klu.stats.matrix_nonzeros);
  }
  const Run reduced =
      run<ordo::CvodeIntegrator>(ordo::CvodeMethod::bdf, p, "reduced-klu", t_end, rtol);
  BOOST_TEST(reduced.stats.factorizations >= reduced.stats.lin_setups);
  BOOST_TEST(reduced.stats.factor_nonzeros > 0);
  BOOST_TEST(reduced.stats.factor_nonzeros < klu.stats.factor_nonzeros);
  const Run cg = run<ordo::CvodeIntegrator>(ordo::CvodeMethod::bdf, p, "reduced-cg", t_end, rtol);
  BOOST_TEST(cg.stats.lin_iters > 0);
}

BOOST_AUTO_TEST_CASE(arkode_dirk_and_imex_reduced_solvers_reach_the_klu_end_state) {
  const ordo::Problem p = ordo::make_problem("membrane", {{"N", "8"}, {"k", "1e4"}, {"c", "1"}});
  const ordo::Real rtol = 1e-6, t_end = 0.2;
  for (const auto method : {ordo::ArkodeMethod::dirk, ordo::ArkodeMethod::imex}) {
    const Run klu = run<ordo::ArkodeIntegrator>(method, p, "klu", t_end, rtol);
    const ordo::Real scale = std::max(1.0, klu.y.lpNorm<Eigen::Infinity>());
    for (const char* linsol : {"reduced-klu", "reduced-cg"}) {
      const Run r = run<ordo::ArkodeIntegrator>(method, p, linsol, t_end, rtol);
      BOOST_TEST(max_diff(r.y, klu.y) <= 100 * rtol * scale, linsol);
    }
  }
}

BOOST_AUTO_TEST_CASE(orderings_give_the_same_solution) {
  const ordo::Problem p = ordo::make_problem("membrane", {{"N", "8"}, {"k", "1e4"}});
  const ordo::Real rtol = 1e-6, t_end = 0.1;
  const Run amd =
      run<ordo::CvodeIntegrator>(ordo::CvodeMethod::bdf, p, "reduced-klu", t_end, rtol, "amd");
  const Run colamd =
      run<ordo::CvodeIntegrator>(ordo::CvodeMethod::bdf, p, "reduced-klu", t_end, rtol, "colamd");
  // The same steps; only the round-off of the factorisations differs.
  BOOST_TEST(amd.stats.steps == colamd.stats.steps);
  BOOST_TEST(max_diff(amd.y, colamd.y) <= 1e-9);
  BOOST_CHECK_THROW(
      run<ordo::CvodeIntegrator>(ordo::CvodeMethod::bdf, p, "reduced-klu", t_end, rtol, "metis"),
      ordo::InputError);
}

BOOST_AUTO_TEST_CASE(reduced_solvers_need_second_order_structure) {
  const ordo::Problem p = ordo::make_problem("stiff-decay", {});
  BOOST_CHECK_THROW(run<ordo::CvodeIntegrator>(ordo::CvodeMethod::bdf, p, "reduced-klu", 0.1, 1e-6),
                    ordo::InputError);
}

BOOST_AUTO_TEST_SUITE_END()
