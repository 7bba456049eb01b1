// SPDX-License-Identifier: BSD-3-Clause
// Dense output and events at the method's order: for every hand-written fixed-step method on
// `harmonic` (x = cos t), the largest error over 97 interpolated output times, and the error of
// the located crossings of x = 0.3 (at t = +-acos(0.3) + 2 pi k), both shrink like h^min(p, q + 1),
// q = dense_output_order() (the Hermite interpolant's local error O(h^4) never dominates a
// method of order p <= 4). The SUNDIALS methods' event times follow their tolerance.
#define BOOST_TEST_MODULE event_orders
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "ordo/integrate/run.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"

using ordo::Real;
using ordo::Vector;

namespace {

constexpr Real level = 0.3;
/// Errors below this are too close to the accumulated round-off for an order measurement.
constexpr Real roundoff_floor = 5e-12;

/// Errors of one run: over the interpolated output times, and of the event times.
struct Errors {
  Real outputs = 0;
  Real events = 0;
  std::size_t event_count = 0;
};

/// Keeps the largest error against the exact solution at the observed times.
struct ErrorObserver final : ordo::Observer {
  const ordo::Problem* problem;
  Real worst = 0;
  bool observe(std::int64_t, Real t, const Vector& y) override {
    Vector exact(y.size());
    problem->exact->exact(t, exact);
    worst = std::max(worst, (y - exact).cwiseAbs().maxCoeff());
    return true;
  }
};

Errors run(const std::string& method, const ordo::IntegratorOptions& options) {
  const ordo::Problem p = ordo::make_problem("harmonic");
  ordo::Events zeros;
  // A level other than 0: a zero crossing of an oscillator sees only the phase error, which for
  // some methods is of higher order than p (Euler's is O(h^2)); a level sees amplitude too.
  zeros.specs = {{"x=0.3", 0, false, false}};
  zeros.values = [](Real, ordo::ConstVectorRef y, ordo::VectorRef g) { g[0] = y[0] - level; };
  ordo::RunOptions run;
  run.events = &zeros;
  // 97 times that no step of h = 0.02 / 2^k lands on (t_k = 0.0123 + k 0.1031)
  for (int k = 0; k < 97; ++k) run.output_times.push_back(0.0123 + 0.1031 * k);
  auto integrator = ordo::make_integrator(method, options);
  integrator->init(*p.system, p.t0, p.y0);
  ErrorObserver observer;
  observer.problem = &p;
  const ordo::RunResult r = ordo::run_to(*integrator, p.t_end, &observer, run);
  Errors e;
  e.outputs = observer.worst;
  e.event_count = r.events.size();
  const Real a = std::acos(level);
  for (const ordo::EventRecord& ev : r.events) {
    const Real up = a + 2 * M_PI * std::round((ev.t - a) / (2 * M_PI));
    const Real down = -a + 2 * M_PI * std::round((ev.t + a) / (2 * M_PI));
    e.events = std::max(e.events, std::min(std::abs(ev.t - up), std::abs(ev.t - down)));
  }
  return e;
}

Errors fixed(const std::string& method, Real h) {
  ordo::IntegratorOptions o;
  o.h = h;
  return run(method, o);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(event_orders)

BOOST_AUTO_TEST_CASE(interpolated_states_and_event_times_converge_at_the_method_order) {
  // h = 0.02, 0.01, 0.005: every method here is in its asymptotic range on harmonic (|h w|
  // <= 0.02; Euler's amplitude grows by (1 + h^2)^(n/2) ~ 1 + 10 h, still first order). The
  // observed exponent over the two halvings is within 0.15 of min(p, q + 1) = p. A method whose
  // errors at h = 0.005 are below roundoff_floor (2000 steps of round-off, ~2000 eps |y| =
  // 4e-13, would be more than 10 % of them) is measured at h = 0.08, 0.02 instead, still
  // |h w| <= 0.08.
  std::vector<std::string> names = ordo::stepper_names();
  for (const std::string& n : ordo::implicit_stepper_names()) names.push_back(n);
  for (const std::string& name : names) {
    const int p = ordo::method_info(name).order;
    ordo::IntegratorOptions o;
    o.h = 0.1;
    const int q = ordo::make_integrator(name, o)->dense_output_order();
    const int expected = std::min(p, q + 1);
    Errors coarse = fixed(name, 0.02), fine = fixed(name, 0.005);
    const bool coarser_pair = fine.events < roundoff_floor || fine.outputs < roundoff_floor;
    if (coarser_pair) {
      fine = coarse;  // the fifth- and sixth-order collocation methods: the pair 0.08, 0.02
      coarse = fixed(name, 0.08);
    }
    BOOST_TEST_CONTEXT(name << " (p " << p << ", q " << q << ")") {
      BOOST_TEST_REQUIRE(coarse.event_count == 3u);  // 1.266, 5.017, 7.549 in [0, 10]
      BOOST_TEST_REQUIRE(fine.event_count == 3u);
      const Real outputs = std::log2(coarse.outputs / fine.outputs) / 2;
      const Real events = std::log2(coarse.events / fine.events) / 2;
      BOOST_TEST_MESSAGE(name << ": expected " << expected << ", outputs " << outputs << ", events "
                              << events);
      BOOST_TEST(std::abs(outputs - expected) < 0.15, "outputs: observed "
                                                          << outputs << " (" << coarse.outputs
                                                          << " -> " << fine.outputs << ")");
      // On the coarser pair the event error is the interpolant's local error
      // C(theta) h^(q+1) at the event's position theta in its step, which moves with h: for the
      // three events that leaves +-0.3 in the exponent (measured 4.25 and 3.79 for radau5-fixed
      // and gauss6 at 0.08, 0.02), so 0.35 there, 0.15 elsewhere.
      const Real event_tolerance = coarser_pair ? 0.35 : 0.15;
      BOOST_TEST(
          std::abs(events - expected) < event_tolerance,
          "events: observed " << events << " (" << coarse.events << " -> " << fine.events << ")");
    }
  }
}

BOOST_AUTO_TEST_CASE(sundials_event_times_follow_the_tolerance) {
  // Root finding on SUNDIALS' interpolant: the event times' error falls with rtol. Over three
  // decades of rtol the error falls by more than a decade for each method (tolerance
  // proportionality of a global error is not exact, so no order is asserted), and at rtol
  // 1e-10 it is below 1e-7.
  for (const char* name : {"cvode-bdf", "cvode-adams", "arkode-erk", "arkode-dirk"}) {
    ordo::IntegratorOptions loose, tight;
    loose.rtol = 1e-7;
    loose.atol = 1e-9;
    tight.rtol = 1e-10;
    tight.atol = 1e-12;
    const Errors a = run(name, loose), b = run(name, tight);
    BOOST_TEST_CONTEXT(name) {
      BOOST_TEST_REQUIRE(a.event_count == 3u);
      BOOST_TEST_REQUIRE(b.event_count == 3u);
      BOOST_TEST(b.events < a.events / 10, a.events << " -> " << b.events);
      BOOST_TEST(b.events < 1e-7);
    }
  }
}

BOOST_AUTO_TEST_SUITE_END()
