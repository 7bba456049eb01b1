// SPDX-License-Identifier: BSD-3-Clause
// Events: located on the dense output (hand-written methods) or by SUNDIALS' root finding,
// reported, answered (terminal, reset), and checked against exact event times.
#define BOOST_TEST_MODULE events
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "ordo/core/errors.hpp"
#include "ordo/integrate/run.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/builtin.hpp"
#include "ordo/problems/problem.hpp"

using ordo::Real;
using ordo::Vector;

namespace {

ordo::IntegratorOptions options_for(const std::string& method, Real h, Real rtol) {
  ordo::IntegratorOptions o;
  if (ordo::method_info(method).adaptive) {
    o.rtol = rtol;
    o.atol = rtol * 1e-2;
  } else {
    o.h = h;
  }
  return o;
}

/// A run of method over [t0, t_end] with the events ev (and the limit max_events).
struct EventRun {
  std::unique_ptr<ordo::Integrator> integrator;
  ordo::RunResult result;
};
EventRun run_events(const ordo::Problem& p, const ordo::Events& ev, const std::string& method,
                    Real h, Real rtol, Real t_end,
                    std::int64_t max_events = ordo::RunOptions{}.max_events) {
  EventRun r{ordo::make_integrator(method, options_for(method, h, rtol)), {}};
  r.integrator->init(*p.system, p.t0, p.y0);
  ordo::RunOptions run;
  run.events = &ev;
  run.max_events = max_events;
  r.result = ordo::run_to(*r.integrator, t_end, nullptr, run);
  return r;
}

ordo::RunResult run_with_events(const ordo::Problem& p, const std::string& method, Real h,
                                Real rtol, Real t_end) {
  return run_events(p, *p.events, method, h, rtol, t_end).result;
}

/// An event at x = 0 of harmonic (x = cos t): falling at pi/2, rising at 3 pi/2, ...
ordo::Events zero_crossings(bool terminal) {
  ordo::Events ev;
  ev.specs = {{"x=0", 0, terminal, false}};
  ev.values = [](Real, ordo::ConstVectorRef y, ordo::VectorRef g) { g[0] = y[0]; };
  return ev;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(events)

BOOST_AUTO_TEST_CASE(projectile_reports_its_ground_hit) {
  // Acceptance: t = 2 v0z / |g| = 20 / 9.81. rk4 and Verlet integrate the parabola exactly and
  // the cubic Hermite interpolant reproduces it, so the hit is found to round-off; cvode-bdf at
  // rtol 1e-10 is within 1e-8 (z's error ~ rtol |z| ~ 1e-9 m, over |z'| = 10 m/s).
  const ordo::Problem p = ordo::make_problem("projectile");
  const Real exact = 20.0 / 9.81;
  for (const auto& [method, rtol] : {std::pair<std::string, Real>{"rk4", 0},
                                     {"verlet", 0},
                                     {"cvode-bdf", 1e-10},
                                     {"arkode-erk", 1e-10},
                                     {"rk4-adaptive", 1e-10}}) {
    BOOST_TEST_CONTEXT(method) {
      const ordo::RunResult r = run_with_events(p, method, 1e-2, rtol, 3.0);
      BOOST_TEST_REQUIRE(r.events.size() == 1u);
      BOOST_TEST(r.events[0].direction == -1);
      BOOST_TEST(std::abs(r.events[0].t - exact) < 1e-8, "t = " << r.events[0].t);
      BOOST_TEST(std::abs(r.events[0].y[2]) < 1e-7);  // the state at the hit is on the ground
      BOOST_TEST(r.t == 3.0);                         // reported only: the run goes on
      const bool sundials = ordo::method_info(method).provider == ordo::Provider::sundials;
      BOOST_TEST(r.events[0].native == sundials);
    }
  }
}

BOOST_AUTO_TEST_CASE(bouncing_ball_bounces_at_the_exact_times) {
  // e = 0.9: the first ten impacts t_k. rk4 and Verlet are exact on the parabolas, so every
  // impact is exact to round-off, which grows with k through the resets (1e-12 allows 1e3 ulp
  // of t ~ 5); cvode-bdf at rtol 1e-9 locates each impact on its interpolant to about
  // rtol * v / g per flight, accumulated over ten flights: 1e-6 is a bound with a margin of 10.
  const ordo::Problem p = ordo::make_problem("bouncing-ball", {{"e", "0.9"}});
  const auto& ball = dynamic_cast<const ordo::BouncingBall&>(*p.system);
  for (const auto& [method, tol] :
       {std::pair<std::string, Real>{"rk4", 1e-12}, {"verlet", 1e-12}, {"cvode-bdf", 1e-6}}) {
    BOOST_TEST_CONTEXT(method) {
      const ordo::RunResult r = run_with_events(p, method, 1e-2, 1e-9, p.t_end);
      BOOST_TEST_REQUIRE(r.events.size() == 10u);
      for (int k = 1; k <= 10; ++k) {
        const Real err = std::abs(r.events[k - 1].t - ball.bounce_time(k));
        BOOST_TEST(err < tol, "bounce " << k << ": error " << err);
      }
      Vector exact(2);
      p.exact->exact(p.t_end, exact);
      BOOST_TEST(r.t == p.t_end);
    }
  }
}

BOOST_AUTO_TEST_CASE(a_terminal_event_stops_the_run_there) {
  const ordo::Problem p = ordo::make_problem("harmonic");
  const ordo::Events ev = zero_crossings(true);
  for (const char* method : {"rk4", "cvode-bdf"}) {
    const EventRun run = run_events(p, ev, method, 1e-3, 1e-10, p.t_end);
    const ordo::RunResult& r = run.result;
    const ordo::Integrator* integrator = run.integrator.get();
    BOOST_TEST_CONTEXT(method) {
      BOOST_TEST_REQUIRE(r.events.size() == 1u);
      BOOST_TEST(r.stopped_by_event);
      BOOST_TEST(std::abs(r.t - M_PI / 2) < 1e-8);
      BOOST_TEST(integrator->time() == r.t);
      BOOST_TEST(std::abs(integrator->state()[0]) < 1e-8);
    }
  }
}

BOOST_AUTO_TEST_CASE(directions_filter_the_crossings) {
  // x = cos t on [0, 10]: zeros at pi/2 (falling), 3pi/2 (rising), 5pi/2 (falling).
  const ordo::Problem p = ordo::make_problem("harmonic");
  for (int direction : {-1, 0, 1}) {
    ordo::Events ev = zero_crossings(false);
    ev.specs[0].direction = direction;
    for (const char* method : {"rk4", "cvode-adams"}) {
      const ordo::RunResult r = run_events(p, ev, method, 1e-2, 1e-9, p.t_end).result;
      const std::size_t expected = direction == 0 ? 3 : (direction < 0 ? 2 : 1);
      BOOST_TEST_CONTEXT(method << ", direction " << direction) {
        BOOST_TEST_REQUIRE(r.events.size() == expected);
        for (const ordo::EventRecord& e : r.events) {
          if (direction != 0) BOOST_TEST(e.direction == direction);
          const Real k = (e.t - M_PI / 2) / M_PI;  // a zero of cos: k a whole number
          BOOST_TEST(std::abs(k - std::round(k)) < 1e-7);
        }
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(more_events_than_the_limit_stop_the_run_with_an_error) {
  // A Zeno sequence of bounces would never end; the limit stops any run with too many events.
  // harmonic has 3 zero crossings on [0, 10]: a limit of 2 is exceeded at the third.
  const ordo::Problem p = ordo::make_problem("harmonic");
  const ordo::Events ev = zero_crossings(false);
  for (const char* method : {"rk4", "cvode-bdf"})
    BOOST_CHECK_THROW(run_events(p, ev, method, 1e-2, 1e-8, p.t_end, 2), ordo::SolverError);
}

BOOST_AUTO_TEST_CASE(an_event_function_that_is_not_finite_stops_the_run) {
  // A NaN has no sign: read as zero it would be a root at every step. Both paths refuse it.
  const ordo::Problem p = ordo::make_problem("harmonic");
  ordo::Events ev = zero_crossings(false);
  ev.values = [](Real t, ordo::ConstVectorRef y, ordo::VectorRef g) {
    g[0] = t > 1 ? std::nan("") : y[0];
  };
  for (const char* method : {"rk4", "cvode-bdf"}) {
    BOOST_CHECK_EXCEPTION(run_events(p, ev, method, 1e-2, 1e-8, p.t_end), ordo::SolverError,
                          [](const ordo::SolverError& e) {
                            return std::string(e.what()).find("event 'x=0'") != std::string::npos;
                          });
  }
}

BOOST_AUTO_TEST_SUITE_END()
