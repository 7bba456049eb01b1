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
  // The estimate (truncation from the 4h/2h/h decay plus the round-off measured between two h
  // runs, docs/convergence.md): 4.2e-15 measured, positions of size 1; the issue asks for 1e-14
  // (CVODE's is 2.4e-10). The decay must be confirmed, not assumed.
  BOOST_TEST(r.reference_accuracy.position <= 1e-14);
  BOOST_TEST(r.reference_description.find("CHECK FAILED") == std::string::npos,
             r.reference_description);
  for (const auto& m : r.methods) {
    BOOST_TEST_CONTEXT(m.method) {
      BOOST_TEST(to_string(m.verdict) == "pass");
      if (m.method != "rk4") continue;
      BOOST_TEST(m.fitted_points >= 6);
      BOOST_TEST(std::abs(m.observed_order - 4) <= 0.15);
      for (const auto& p : m.points)
        BOOST_TEST((p.excluded.kind != ordo::Exclusion::reference_accuracy), p.excluded.detail);
    }
  }
}
