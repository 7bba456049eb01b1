// SPDX-License-Identifier: BSD-3-Clause
// The integration loop: observers see every step, divergence stops the run with a message.
#define BOOST_TEST_MODULE run
#include "ordo/integrate/run.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>

#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"

using ordo::Real;
using ordo::Vector;

namespace {
struct FiniteWatcher final : ordo::Observer {
  std::int64_t calls = 0;
  bool all_finite = true;
  std::int64_t stop_after = -1;
  bool observe(std::int64_t step, Real, const Vector& y) override {
    ++calls;
    all_finite = all_finite && y.allFinite();
    return stop_after < 0 || step < stop_after;
  }
};
}  // namespace

BOOST_AUTO_TEST_SUITE(run)

BOOST_AUTO_TEST_CASE(explicit_euler_on_a_stiff_cloth_diverges_with_a_message) {
  // k/m = k N^2 = 1e5 * 64: omega ~ 2.5e3 rad/s, far past Euler's limit at h = 1e-2.
  const ordo::Problem p = ordo::make_problem("cloth", {{"N", "8"}, {"k", "1e5"}});
  ordo::IntegratorOptions options;
  options.h = 1e-2;
  auto integrator = ordo::make_integrator("euler", options);
  integrator->init(*p.system, p.t0, p.y0);
  FiniteWatcher watcher;
  const ordo::RunResult r = ordo::run_to(*integrator, p.t_end, &watcher);
  BOOST_TEST(r.diverged);
  BOOST_TEST(r.t < p.t_end);
  BOOST_TEST(r.message.find("diverged at t = ") == 0u, r.message);
  BOOST_TEST(r.message.find("step " + std::to_string(r.steps)) != std::string::npos, r.message);
  BOOST_TEST(watcher.all_finite);
  BOOST_TEST(watcher.calls == r.steps);  // step 0 plus every step but the diverged one
}

BOOST_AUTO_TEST_CASE(a_stable_run_reaches_t_end_and_observes_every_step) {
  const ordo::Problem p = ordo::make_problem("harmonic");
  ordo::IntegratorOptions options;
  options.h = 0.01;
  auto integrator = ordo::make_integrator("rk4", options);
  integrator->init(*p.system, p.t0, p.y0);
  FiniteWatcher watcher;
  const ordo::RunResult r = ordo::run_to(*integrator, p.t_end, &watcher);
  BOOST_TEST(!r.diverged);
  BOOST_TEST(r.t == p.t_end);
  BOOST_TEST(r.steps == 1000);
  BOOST_TEST(watcher.calls == 1001);
}

BOOST_AUTO_TEST_CASE(an_observer_can_stop_the_run) {
  const ordo::Problem p = ordo::make_problem("harmonic");
  ordo::IntegratorOptions options;
  options.h = 0.01;
  auto integrator = ordo::make_integrator("rk4", options);
  integrator->init(*p.system, p.t0, p.y0);
  FiniteWatcher watcher;
  watcher.stop_after = 10;
  const ordo::RunResult r = ordo::run_to(*integrator, p.t_end, &watcher);
  BOOST_TEST(r.stopped_by_observer);
  BOOST_TEST(r.steps == 10);
  BOOST_TEST(std::abs(r.t - 0.1) < 1e-15);
}

BOOST_AUTO_TEST_SUITE_END()
