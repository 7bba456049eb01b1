// SPDX-License-Identifier: BSD-3-Clause
// The README's main job (`bash scripts/dev.sh demo`) with its default reference: the precise
// reference's estimated error is at round-off and rk4's curve is fitted down to rk4's own
// round-off, not cut at the reference's accuracy (issue 14).
#define BOOST_TEST_MODULE main_job_reference
#include "ordo/studies/convergence.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>

BOOST_AUTO_TEST_CASE(main_job_fits_rk4_over_six_points_against_the_precise_reference) {
  ordo::ConvergenceOptions o;
  o.methods = {"euler", "symplectic-euler", "const-accel",      "midpoint",
               "rk4",   "verlet",           "implicit-midpoint"};
  for (int l = 0; l < 8; ++l) o.steps.push_back(1e-3 / std::pow(2.0, l));
  o.reference.kind = ordo::ReferenceKind::precise;
  o.jobs = 2;
  const ordo::Problem rope = ordo::make_problem("rope", {{"k", "1e3"}});
  const ordo::ConvergenceResult r = ordo::run_convergence_study(rope, o);
  // The estimate: 3e-14 measured (positions of size 1). 1e-13 is the bound: the rope amplifies
  // the ulp-level rounding of f to 1e-14..5e-14 whatever the step (docs/convergence.md); the
  // issue's 1e-14 is not reachable with f in double on this scene, and CVODE's is 2.4e-10.
  BOOST_TEST(r.reference_accuracy.position <= 1e-13);
  BOOST_TEST(r.reference_description.find("at round-off") != std::string::npos,
             r.reference_description);
  for (const auto& m : r.methods) {
    BOOST_TEST_CONTEXT(m.method) {
      BOOST_TEST(to_string(m.verdict) == "pass");
      if (m.method != "rk4") continue;
      BOOST_TEST(m.fitted_points >= 6);
      BOOST_TEST(std::abs(m.observed_order - 4) <= 0.15);
      for (const auto& p : m.points)
        BOOST_TEST(p.excluded.find("reference's accuracy") == std::string::npos, p.excluded);
    }
  }
}
