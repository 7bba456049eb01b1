// SPDX-License-Identifier: BSD-3-Clause
// Acceptance point of issue 16: the pressure at the bottom of a fluid column at rest is rho0 g H
// within 2% (docs/fluids.md, "Hydrostatic column").
//
// Study: `sph-column` (W = H = 1 m, 30 particles across H, alpha = 0.1, c0 = 10 sqrt(g H)),
// symplectic Euler at h = 0.25 h_kernel / c0 (the fluid's speeds stay below 0.01 c0). The
// column starts near its hydrostatic state (sph_scenes.cpp) and then rings in its acoustic
// quarter-wave mode (period 4 H / c0 = 0.13 s, about +-5% of the bottom pressure), which the
// artificial viscosity damps only slowly; the settled pressure is the mean of the probe over
// t in [0.5, 1.5] s (7.8 periods, sampled every 2 ms: the ringing's residue in the mean is
// below 0.1%). Probe: Shepard-normalised SPH interpolation at the middle of the floor
// (x = W/2, z = 0), fluid and wall particles (sph_pressure_at()).
#define BOOST_TEST_MODULE sph_column
#include <boost/test/unit_test.hpp>
#include <cmath>

#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/scenes/sph.hpp"

using ordo::Real;

BOOST_AUTO_TEST_CASE(bottom_pressure_is_hydrostatic_within_2_percent) {
  const ordo::Problem p = ordo::make_problem("sph-column");
  const auto& sys = dynamic_cast<const ordo::SphSystem&>(*p.system);
  const Real H = p.params.at("H"), W = p.params.at("W"), g = 9.81;
  ordo::IntegratorOptions o;
  o.h = 0.25 * sys.scene().h / sys.scene().c0;
  auto integrator = ordo::make_integrator("symplectic-euler", o);
  integrator->init(sys, p.t0, p.y0);
  integrator->advance_to(0.5);
  Real sum = 0, v_max = 0;
  int samples = 0;
  for (int k = 1; k <= 500; ++k) {
    integrator->advance_to(0.5 + 2e-3 * k);
    const ordo::Vector& y = integrator->state();
    sum += ordo::sph_pressure_at(sys, y, ordo::Vector3(W / 2, 0, 0));
    v_max = std::max(v_max, y.tail(y.size() / 2).cwiseAbs().maxCoeff());
    ++samples;
  }
  const Real expected = sys.scene().rho0 * g * H;
  BOOST_TEST_MESSAGE("bottom pressure / (rho0 g H) = " << sum / samples / expected
                                                       << ", v_max = " << v_max);
  BOOST_TEST(sum / samples / expected == 1.0, boost::test_tools::tolerance(0.02));
  BOOST_TEST(v_max < 0.01 * sys.scene().c0);  // at rest: the step bound above holds
}
