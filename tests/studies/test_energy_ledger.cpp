// SPDX-License-Identifier: BSD-3-Clause
// The energy ledger (ordo/problems/energy_ledger.hpp): the dissipated energies integrated beside
// the state make E + sum W a first integral, so its drift is the integrator's error alone and
// shrinks at the method's order, while E itself falls by the physics. On a damped rope with drag
// (both mechanisms), against the rates' definition and rk4's order.
#define BOOST_TEST_MODULE energy_ledger
#include "ordo/problems/energy_ledger.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <string>

#include "ordo/core/errors.hpp"
#include "ordo/problems/problem.hpp"

#include "ledger_run.hpp"

using ordo::Real;
using ordo::Vector;
using ordo::test::ledger_run;
using ordo::test::LedgerDrifts;

namespace {

ordo::Problem damped_rope() {
  return ordo::make_problem("rope", {{"N", "8"}, {"c", "0.5"}, {"drag", "0.05"}});
}

}  // namespace

BOOST_AUTO_TEST_SUITE(energy_ledger)

// dE/dt along the flow equals -(spring damping + drag). The derivative is a Richardson-
// extrapolated central difference of E along f (d = 1e-5 and d/2): its truncation error,
// d^4 w^5 E / 480 with w ~ 200 the fastest mode, is ~1e-9 relative, and its round-off,
// eps |E| / d ~ 4e-11, is 2e-8 of the power; a wrong rate is off by O(1).
BOOST_AUTO_TEST_CASE(rates_are_the_energy_loss) {
  const ordo::Problem p = damped_rope();
  const auto& sys = *p.system;
  Vector y = p.y0;
  for (ordo::Index i = 0; i < y.size(); ++i) y[i] += 0.02 * std::sin(1.3 * static_cast<Real>(i));
  Vector f(y.size());
  sys.rhs(0, y, f);
  const auto central = [&](Real d) {
    return (sys.energy(0, y + d * f) - sys.energy(0, y - d * f)) / (2 * d);
  };
  const Real dEdt = (4 * central(5e-6) - central(1e-5)) / 3;
  const auto names = sys.dissipation_mechanisms();
  BOOST_TEST_REQUIRE(names.size() == 2u);
  BOOST_TEST(names[0] == "spring_damping");
  BOOST_TEST(names[1] == "drag");
  Vector power(2);
  sys.dissipation_rates(0, y, power);
  BOOST_TEST(power[0] > 0);
  BOOST_TEST(power[1] > 0);
  BOOST_TEST(std::abs(dEdt + power.sum()) <= 1e-6 * power.sum(), dEdt << " vs " << -power.sum());
}

// rk4 at h = 4e-3 and 2e-3: the ledger's drift falls at least like h^4 and at most like h^6.3
// (ratio 16..80; rk4's energy error on an oscillatory mode is its amplitude error, (h w)^6 / 72
// per step, so O(h^5) over the run: measured 50 here), while the physical loss is the same at
// both h; at h = 1e-3 the drift is below 1e-8 of the loss (measured 4e-9 absolute on 1.6).
BOOST_AUTO_TEST_CASE(ledger_drift_is_numerical_error_at_the_order_of_the_method) {
  const ordo::Problem p = ordo::with_energy_ledger(damped_rope());
  BOOST_TEST(p.system->size() == damped_rope().system->size() + 2);
  BOOST_TEST(p.measured_size == damped_rope().system->size());
  ordo::IntegratorOptions o;
  o.h = 4e-3;
  const LedgerDrifts coarse = ledger_run(p, "rk4", o);
  o.h = 2e-3;
  const LedgerDrifts medium = ledger_run(p, "rk4", o);
  o.h = 1e-3;
  const LedgerDrifts fine = ledger_run(p, "rk4", o);
  BOOST_TEST(fine.physical < -1);  // the rope loses energy to its dampers and drag
  BOOST_TEST(std::abs(coarse.physical - fine.physical) <= 1e-3 * std::abs(fine.physical));
  const Real ratio = std::abs(coarse.ledger / medium.ledger);
  BOOST_TEST(ratio > 16);
  BOOST_TEST(ratio < 80);
  BOOST_TEST(std::abs(fine.ledger) < 1e-8 * std::abs(fine.physical));
  // The dissipated energies themselves: positive, and summing to the loss up to the drift.
  const ordo::Index n = p.measured_size;
  BOOST_TEST(fine.end[n] > 0);
  BOOST_TEST(fine.end[n + 1] > 0);
  BOOST_TEST(std::abs(fine.end.tail(2).sum() + fine.physical) <= std::abs(fine.ledger) * 1.0001);
}

// The implicit methods run the ledger through its Jacobian (the system's, W rows empty):
// cvode-bdf with klu agrees with rk4 to its tolerance.
BOOST_AUTO_TEST_CASE(implicit_methods_run_the_ledger) {
  const ordo::Problem p = ordo::with_energy_ledger(damped_rope());
  ordo::IntegratorOptions o;
  o.h = 2.5e-4;  // rk4's error well below cvode's at rtol 1e-9
  const LedgerDrifts explicit_run = ledger_run(p, "rk4", o);
  o.linsol = ordo::LinearSolver::klu;
  o.rtol = 1e-9;
  o.atol = 1e-11;
  const LedgerDrifts implicit_run = ledger_run(p, "cvode-bdf", o);
  BOOST_TEST((implicit_run.end - explicit_run.end).cwiseAbs().maxCoeff() <= 1e-6);
  BOOST_TEST(std::abs(implicit_run.ledger) <= 1e-6 * std::abs(implicit_run.physical) + 1e-9);
}

BOOST_AUTO_TEST_CASE(a_system_that_dissipates_nothing_is_refused) {
  for (const char* name : {"harmonic", "kepler"}) {
    try {
      (void)ordo::with_energy_ledger(ordo::make_problem(name));
      BOOST_FAIL(std::string(name) + ": accepted");
    } catch (const ordo::InputError& e) {
      BOOST_TEST(std::string(e.what()).find("dissipates nothing") != std::string::npos, e.what());
    }
  }
}

BOOST_AUTO_TEST_SUITE_END()
