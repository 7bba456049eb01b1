// SPDX-License-Identifier: BSD-3-Clause
// CVODE BDF on the built-in membrane scene (N = 12, 600 unknowns) with every linear solver:
// dense, band and gmres must reach the same end state as klu. N = 12 rather than 16 (1176
// unknowns) for CI's time: SUNDIALS' dense and band LU (Debian's unoptimised build) took 23 s of
// the 24 s at N = 16 and take 2.7 s here (Release); the sheet still has a 10 x 10 interior and
// the check is the same (measured here: dense and band 2.8e-12 from klu, gmres 4.9e-6). Each run
// controls its local error to rtol, so two runs whose Newton iterations differ (direct vs Krylov)
// may differ by a modest multiple of rtol times the state's scale; 100 x rtol is the bound the
// project promises.
#define BOOST_TEST_MODULE membrane_linear_solvers
#include "ordo/sundials/cvode_integrator.hpp"
#include "sundials_test_systems.hpp"

#include <boost/test/unit_test.hpp>

#include "ordo/problems/problem.hpp"

BOOST_AUTO_TEST_SUITE(membrane_linear_solvers)

BOOST_AUTO_TEST_CASE(every_linear_solver_reaches_the_klu_end_state) {
  const ordo::Problem p = ordo::make_problem("membrane", {{"N", "12"}});
  // A quarter of the interval: the sheet has sagged and swung (at N = 16 the full [0, 1] gave the
  // same agreement, measured 8e-10 dense and 1.3e-6 gmres, but dense LU took a minute there).
  const ordo::Real t_end = 0.25, rtol = 1e-6;
  auto run = [&](const std::string& linsol) {
    ordo::IntegratorOptions options;
    options.rtol = rtol;
    options.atol = 1e-9;
    options.linsol = ordo::sundials_test::linsol_of(linsol);
    ordo::CvodeIntegrator integrator(ordo::CvodeMethod::bdf, options);
    integrator.init(*p.system, p.t0, p.y0);
    integrator.advance_to(t_end);
    return ordo::Vector(integrator.state());
  };
  const ordo::Vector reference = run("klu");
  const ordo::Real scale = std::max(1.0, reference.lpNorm<Eigen::Infinity>());
  for (const char* linsol : {"dense", "band", "gmres"}) {
    const ordo::Real diff = (run(linsol) - reference).lpNorm<Eigen::Infinity>();
    BOOST_TEST(diff <= 100 * rtol * scale, linsol << ": max |y - y_klu| = " << diff);
  }
}

BOOST_AUTO_TEST_SUITE_END()
