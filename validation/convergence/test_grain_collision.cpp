// SPDX-License-Identifier: BSD-3-Clause
// rk4 on grain-collision against its exact solution: the observed order at the contact, where the
// damping force jumps as the contact begins and ends (zeta > 0) or only the force's derivative
// jumps (zeta = 0); with the grid aligned to the contact's duration; restarted at the exact
// crossings; restarted by run_to at the located contact events; and with event-driven contact
// modes (order 4 again), beside dopri5 with and without them. Measured orders and their
// explanation: docs/grains.md.
#define BOOST_TEST_MODULE grain_collision
#include <algorithm>
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "ordo/core/format.hpp"
#include "ordo/integrate/run.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/scenes/grains.hpp"

using ordo::Real;
using ordo::Vector;

namespace {

ordo::Problem collision_problem(Real zeta) {
  return ordo::make_problem("grain-collision", {{"zeta", ordo::format_exact(zeta)}});
}

/// rk4 from (t0, y0) to t1 in n steps; events (may be null) answered by run_to.
Vector rk4_run(const ordo::OdeSystem& sys, Real t0, const Vector& y0, Real t1, ordo::Index n,
               const ordo::Events* events = nullptr) {
  ordo::IntegratorOptions o;
  o.h = (t1 - t0) / static_cast<Real>(n);
  auto rk4 = ordo::make_integrator("rk4", o);
  rk4->init(sys, t0, y0);
  ordo::RunOptions options;
  options.events = events;
  const ordo::RunResult r = ordo::run_to(*rk4, t1, nullptr, options);
  BOOST_REQUIRE(!r.diverged);
  if (events != nullptr) BOOST_REQUIRE_EQUAL(r.events.size(), 2u);  // contact begins and ends
  return rk4->state();
}

Real error_at_end(const ordo::Problem& p, const Vector& y) {
  Vector exact(p.y0.size());
  p.exact->exact(p.t_end, exact);
  return ordo::measure_error(p, y, exact);
}

/// Least-squares slope of log(error) against log(h).
Real fitted_order(const std::vector<Real>& h, const std::vector<Real>& errors) {
  Real sx = 0, sy = 0, sxx = 0, sxy = 0;
  const auto m = static_cast<Real>(h.size());
  for (std::size_t i = 0; i < h.size(); ++i) {
    const Real x = std::log(h[i]);
    const Real y = std::log(errors[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}

/// Errors below this are round-off: positions O(1), up to ~3e4 steps each rounding by eps
/// (n eps ~ 7e-12), so the fit leaves them out.
constexpr Real round_off_floor = 1e-11;

/// The order fitted to error(h) at h = scale / 2^k, k < levels (points above the round-off
/// floor), logged.
template <class Error>
Real order_of(const std::string& what, Real scale, int levels, const Error& error) {
  std::vector<Real> hs, errors;
  std::string line;
  for (int k = 0; k < levels; ++k) {
    const Real h = scale / std::pow(2.0, k);
    const Real e = error(h);
    line += " " + ordo::format_scientific(e, 2);
    if (e < round_off_floor) continue;
    hs.push_back(h);
    errors.push_back(e);
  }
  const Real order = fitted_order(hs, errors);
  BOOST_TEST_MESSAGE(what << ": order " << order << ", errors" << line);
  return order;
}

/// Steps of about h over [t0, t1] (at least one).
ordo::Index steps_of(Real t0, Real t1, Real h) {
  return std::max<ordo::Index>(1, static_cast<ordo::Index>(std::llround((t1 - t0) / h)));
}

}  // namespace

BOOST_AUTO_TEST_SUITE(grain_collision)

BOOST_AUTO_TEST_CASE(order_at_the_contact_on_a_generic_grid) {
  // h = t_end / n. The error of the step that straddles a crossing depends on where in the step
  // the crossing falls (offset theta), so each point is the largest error over five step counts
  // n .. n + 4 (theta moves by ~0.45 from one to the next): the envelope, whose slope is the
  // order. Measured (docs/grains.md): about 1 for zeta > 0 (rk4's stages integrate the jump of
  // the damping force c delta' like a quadrature of a step function: an O(h) velocity error in
  // that step; slopes 0.96 to 1.0, band +-0.3), about 3 for zeta = 0 (the force is continuous,
  // its derivative jumps: O(h^3)).
  for (const Real zeta : {0.0, 0.1, 0.3, 0.5}) {
    const ordo::Problem p = collision_problem(zeta);
    const Real order = order_of(
        "zeta " + ordo::format_number(zeta, 3) + ", generic grid", p.t_end / 400, 6, [&](Real h) {
          Real worst = 0;
          for (ordo::Index extra = 0; extra < 5; ++extra) {
            const ordo::Index n = steps_of(0, p.t_end, h) + extra;
            worst = std::max(worst, error_at_end(p, rk4_run(*p.system, 0, p.y0, p.t_end, n)));
          }
          return worst;
        });
    BOOST_TEST_CONTEXT("zeta " << zeta) {
      if (zeta == 0) {  // measured 3.4 (pairwise 3.5, 3.35, 3.3, towards 3)
        BOOST_TEST(order > 2.7);
        BOOST_TEST(order < 3.7);
      } else {
        BOOST_TEST(order > 0.7);
        BOOST_TEST(order < 1.3);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(order_with_the_grid_aligned_or_restarted_at_the_crossings) {
  const Real zeta = 0.3;
  const ordo::Problem p = collision_problem(zeta);
  const ordo::GrainCollision collision(ordo::ContactLaw::linear, 1e4, zeta, 1.0);
  const Real tau = collision.contact_duration();
  // h = tau / N: the contact ends at the same offset within a step as it began, and the O(h)
  // velocity errors of the two straddling steps cancel to leading order (the exit impulse error
  // is e times the entry one, with the opposite effect on the exit velocity). Measured: about 2.
  const Real aligned = order_of("zeta 0.3, h = contact time / N", tau / 25, 6, [&](Real h) {
    ordo::IntegratorOptions o;
    o.h = h;
    auto rk4 = ordo::make_integrator("rk4", o);
    rk4->init(*p.system, p.t0, p.y0);
    ordo::run_to(*rk4, p.t_end);
    return error_at_end(p, rk4->state());
  });
  BOOST_TEST(aligned > 1.7);
  BOOST_TEST(aligned < 2.3);
}

BOOST_AUTO_TEST_CASE(order_4_returns_when_the_grid_restarts_at_the_exact_crossings) {
  // zeta = 0: the grid restarted at the exact crossings t_b and t_e (known for the linear law):
  // each piece is smooth and rk4's order 4 returns. With zeta > 0 it does not: a
  // stage on the crossing sees delta = 0 +- round-off and so the damping force c delta' or 0 by
  // the sign of the round-off, an O(h) error (measured and logged below; docs/grains.md); a fix
  // needs the contact mode frozen per piece instead of read from the sign of delta.
  for (const Real zeta : {0.0, 0.3}) {
    const ordo::Problem p = collision_problem(zeta);
    const ordo::GrainCollision collision(ordo::ContactLaw::linear, 1e4, zeta, 1.0);
    const Real t_b = collision.contact_begin();
    const Real t_e = t_b + collision.contact_duration();
    const Real order =
        order_of("zeta " + ordo::format_number(zeta, 3) + ", restarted at the exact crossings",
                 collision.contact_duration() / 25, 6, [&](Real h) {
                   Vector y = rk4_run(*p.system, 0, p.y0, t_b, steps_of(0, t_b, h));
                   y = rk4_run(*p.system, t_b, y, t_e, steps_of(t_b, t_e, h));
                   y = rk4_run(*p.system, t_e, y, p.t_end, steps_of(t_e, p.t_end, h));
                   return error_at_end(p, y);
                 });
    if (zeta == 0) {  // measured 4.3: pairwise 4.45, 4.3, 4.15, towards 4 from above
      BOOST_TEST(order > 3.7);
      BOOST_TEST(order < 4.6);
    }
  }
}

BOOST_AUTO_TEST_CASE(run_to_restarts_at_the_located_contact_events) {
  // The contact's begin and end as events with an identity reset (grain_contact_events): run_to
  // locates each crossing on the dense output of the step that straddled it and restarts the
  // grid there from the interpolated state. The cubic Hermite interpolant of the velocity across
  // a jump of its derivative (the acceleration, zeta > 0) is O(h) off, across a jump of its
  // second derivative (zeta = 0) O(h^2): measured orders about 1 and 1.75 (bands about +-0.35).
  // Restoring order 4 needs a restart that re-integrates from the straddling step's start to the
  // crossing and a contact mode frozen per piece (docs/grains.md).
  for (const Real zeta : {0.0, 0.3}) {
    const ordo::Problem p = collision_problem(zeta);
    const auto& sys = dynamic_cast<const ordo::GrainSystem&>(*p.system);
    const ordo::Events events = ordo::grain_contact_events(sys.scene(), 0, 1);
    const Real order = order_of(
        "zeta " + ordo::format_number(zeta, 3) + ", run_to events", p.t_end / 400, 6, [&](Real h) {
          Real worst = 0;
          for (ordo::Index extra = 0; extra < 5; ++extra) {
            const ordo::Index n = steps_of(0, p.t_end, h) + extra;
            worst =
                std::max(worst, error_at_end(p, rk4_run(*p.system, 0, p.y0, p.t_end, n, &events)));
          }
          return worst;
        });
    BOOST_TEST_CONTEXT("zeta " << zeta) {
      BOOST_TEST(order > (zeta == 0 ? 1.4 : 0.6));
      BOOST_TEST(order < (zeta == 0 ? 2.1 : 1.3));
    }
  }
}

/// grain-collision with event-driven contact modes (modes=1): a fresh problem per run, so that
/// each run starts in the mode of y0 (the mode is state the events change).
ordo::Problem modes_problem(Real zeta) {
  return ordo::make_problem("grain-collision",
                            {{"zeta", ordo::format_exact(zeta)}, {"modes", "1"}});
}

BOOST_AUTO_TEST_CASE(order_4_returns_with_contact_modes_switched_by_events) {
  // The contact mode held between the located crossings (GrainSystem::set_contact_modes): every
  // step integrates a smooth ODE (free flight, or the damped oscillator extended to delta <= 0),
  // each crossing is located on the cubic Hermite dense output of that smooth solution (state
  // error O(h^4), event time O(h^4)), and run_to restarts there on the other law. The entry is
  // exact (free flight is linear, which rk4 and the interpolant reproduce); the exit carries the
  // interpolant's O(h^4) error, as does the contact's own global error: order 4 at every zeta,
  // on a generic grid (the envelope over five n as above). Measured in docs/grains.md.
  for (const Real zeta : {0.0, 0.3, 0.5}) {
    const Real t_end = modes_problem(zeta).t_end;
    const Real order = order_of(
        "zeta " + ordo::format_number(zeta, 3) + ", contact modes", t_end / 200, 6, [&](Real h) {
          Real worst = 0;
          for (ordo::Index extra = 0; extra < 5; ++extra) {
            const ordo::Problem p = modes_problem(zeta);
            const ordo::Index n = steps_of(0, p.t_end, h) + extra;
            const Vector y = rk4_run(*p.system, 0, p.y0, p.t_end, n, p.events.get());
            worst = std::max(worst, error_at_end(p, y));
          }
          return worst;
        });
    BOOST_TEST_CONTEXT("zeta " << zeta) {
      BOOST_TEST(order > 3.6);
      BOOST_TEST(order < 4.6);
    }
  }
}

/// dopri5 at rtol = atol = tol: the error at t_end and the steps (accepted, rejected).
struct AdaptiveRun {
  Real error;
  std::int64_t steps, rejected;
};
AdaptiveRun dopri5_run(const ordo::Problem& p, Real tol) {
  ordo::IntegratorOptions o;
  o.rtol = tol;
  o.atol = tol;
  auto dopri5 = ordo::make_integrator("dopri5", o);
  dopri5->init(*p.system, p.t0, p.y0);
  ordo::RunOptions options;
  options.events = p.events.get();
  const ordo::RunResult r = ordo::run_to(*dopri5, p.t_end, nullptr, options);
  BOOST_REQUIRE(!r.diverged);
  return {error_at_end(p, dopri5->state()), dopri5->stats().steps, dopri5->stats().failed_steps};
}

BOOST_AUTO_TEST_CASE(adaptive_dopri5_with_and_without_contact_modes) {
  // What small steps buy: dopri5's error control resolves a jump by shrinking the steps that
  // straddle it (rejections), the event-driven modes by never integrating across it.
  const Real zeta = 0.3;
  for (const Real tol : {1e-5, 1e-7, 1e-9}) {
    const AdaptiveRun plain = dopri5_run(collision_problem(zeta), tol);
    const AdaptiveRun modes = dopri5_run(modes_problem(zeta), tol);
    BOOST_TEST_MESSAGE("dopri5 tol "
                       << tol << ": plain error " << plain.error << " (" << plain.steps
                       << " steps, " << plain.rejected << " rejected), modes error " << modes.error
                       << " (" << modes.steps << " steps, " << modes.rejected << " rejected)");
    // Measured (docs/grains.md): with the modes the error is 0.05 to 0.1 tol and 1 to 2 steps
    // are rejected; without them the steps that straddle a jump fail the error test again and
    // again (8 to 43 rejections), the error is 26 to 39 tol at tol 1e-5, 1e-7 and 0.5 tol at
    // 1e-9, once the rejections have shrunk the straddling steps far enough: 11 to 370 times
    // the error with modes. Bands: within tol; a factor 5 between the two; fewer attempts.
    BOOST_TEST_CONTEXT("tol " << tol) {
      BOOST_TEST(modes.error < tol);
      BOOST_TEST(plain.error > 5 * modes.error);
      BOOST_TEST(modes.steps + modes.rejected < plain.steps + plain.rejected);
    }
  }
}

BOOST_AUTO_TEST_SUITE_END()
