// SPDX-License-Identifier: BSD-3-Clause
// Invariants beyond the energy and errors at many times: which problems declare momenta, their
// conservation by rk4 and verlet on a free scene, the energy drift over the output times as the
// accuracy axis of the work-precision study (at the methods' orders on kepler), and adaptive
// runs that take their output times from the dense output without changing their steps.
#define BOOST_TEST_MODULE invariants
#include "ordo/problems/problem.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ordo/core/errors.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/builtin.hpp"
#include "ordo/scenes/mass_spring.hpp"
#include "ordo/studies/convergence.hpp"
#include "ordo/studies/work_precision.hpp"

using ordo::Real;
using ordo::Vector;
using ordo::Vector3;
namespace tt = boost::test_tools;

namespace {

constexpr Real eps = std::numeric_limits<Real>::epsilon();

/// Four particles of unequal masses, joined by six springs stretched or compressed from rest,
/// moving off with a net momentum and spin: nothing but the springs acts (no pin, gravity, drag).
ordo::Scene free_tetrahedron(Real damping) {
  ordo::Scene scene;
  scene.gravity = Vector3::Zero();
  const Vector3 x[4] = {{0, 0, 0}, {1, 0, 0}, {0.2, 0.9, 0}, {0.3, 0.3, 0.8}};
  const Vector3 v[4] = {{0.5, 0, 0}, {0, 0.3, -0.2}, {-0.1, 0, 0.4}, {0.2, -0.6, 0}};
  const Real m[4] = {1.0, 0.5, 2.0, 0.7};
  for (int i = 0; i < 4; ++i) scene.particles.push_back({x[i], v[i], m[i], false});
  for (ordo::Index a = 0; a < 4; ++a)
    for (ordo::Index b = a + 1; b < 4; ++b) {
      const Real rest = 0.8 * (x[b] - x[a]).norm() + 0.05 * static_cast<Real>(a + b);
      scene.springs.push_back({a, b, 50.0, rest, damping});
    }
  return scene;
}

const ordo::Invariant& invariant(const ordo::Problem& p, const std::string& name) {
  const ordo::Index i = ordo::find_invariant(p, name);
  BOOST_TEST_REQUIRE(i >= 0);
  return p.invariants[static_cast<std::size_t>(i)];
}

/// Least-squares slope of log(y) over log(x).
Real log_slope(const std::vector<Real>& x, const std::vector<Real>& y) {
  Real mx = 0, my = 0;
  const auto n = static_cast<Real>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += std::log(x[i]) / n;
    my += std::log(y[i]) / n;
  }
  Real sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (std::log(x[i]) - mx) * (std::log(y[i]) - my);
    sxx += (std::log(x[i]) - mx) * (std::log(x[i]) - mx);
  }
  return sxy / sxx;
}

}  // namespace

BOOST_AUTO_TEST_CASE(kepler_declares_its_angular_momentum) {
  const ordo::Problem p = ordo::make_problem("kepler", {{"e", "0.6"}});
  BOOST_TEST_REQUIRE(p.invariants.size() == 1u);
  const ordo::Invariant& L = invariant(p, "angular_momentum");
  BOOST_TEST(L.size == 1);
  Vector value(1);
  L.value(p.t0, p.y0, value);
  // L = sqrt(1 - e^2) on the orbit of eccentricity e (docs/problems.md).
  BOOST_TEST(value[0] == std::sqrt(1 - 0.36), tt::tolerance(1e-14));
  BOOST_TEST(ordo::invariants_defect(p).empty());
}

BOOST_AUTO_TEST_CASE(only_free_scenes_declare_their_momenta) {
  for (const char* name : {"rope", "cloth", "membrane", "softbody"})
    BOOST_TEST(ordo::make_problem(name, {{"N", "3"}}).invariants.empty(), name);

  const ordo::Scene scene = free_tetrahedron(0.1);
  const ordo::Problem p = ordo::make_scene_problem("tetra", scene);
  BOOST_TEST_REQUIRE(p.invariants.size() == 2u);
  Vector P(3), L(3);
  invariant(p, "momentum").value(p.t0, p.y0, P);
  invariant(p, "angular_momentum").value(p.t0, p.y0, L);
  Vector3 P_hand = Vector3::Zero(), L_hand = Vector3::Zero();
  for (const ordo::Particle& q : scene.particles) {
    P_hand += q.mass * q.velocity;
    L_hand += q.mass * q.position.cross(q.velocity);
  }
  BOOST_TEST((P - P_hand).norm() == 0.0, tt::tolerance(1e-15));
  BOOST_TEST((L - L_hand).norm() <= 1e-15);
  BOOST_TEST(P_hand.norm() > 0.5);  // a net motion and spin: the drifts are not of zeros
  BOOST_TEST(L_hand.norm() > 0.3);

  ordo::Scene pinned = scene, heavy = scene, dragged = scene;
  pinned.particles[0].pinned = true;
  pinned.particles[0].velocity = Vector3::Zero();
  heavy.gravity = Vector3(0, 0, -9.81);
  dragged.drag = 0.1;
  for (const ordo::Scene* s : {&pinned, &heavy, &dragged})
    BOOST_TEST(ordo::make_scene_problem("tetra", *s).invariants.empty());
  BOOST_TEST(p.rebuild().invariants.size() == 2u);  // a worker's instance has them too
}

// Momentum is linear in y and the spring forces are equal and opposite (damping included), so
// every Runge-Kutta method conserves it exactly; velocity Verlet also conserves the angular
// momentum exactly (a symplectic method, a potential invariant under rotations). What is left
// is round-off: each step adds a few roundings of the size eps sum m |v| to each sum, over at
// most 640 steps: 1e4 eps times the size of the invariant bounds it (a random walk would stay
// near 1e2 eps). rk4's angular momentum drifts at O(h^4) instead, far above that.
BOOST_AUTO_TEST_CASE(free_scene_momentum_is_conserved_to_round_off_by_rk4_and_verlet) {
  for (const Real damping : {0.0, 0.2}) {
    const ordo::Problem p = ordo::make_scene_problem("tetra", free_tetrahedron(damping), 2.0);
    ordo::ConvergenceOptions o;
    o.methods =
        damping > 0 ? std::vector<std::string>{"rk4"} : std::vector<std::string>{"rk4", "verlet"};
    o.steps = {0.0125, 0.00625, 0.003125};
    o.reference.kind = ordo::ReferenceKind::richardson;  // the drifts need no reference
    const ordo::ConvergenceResult r = ordo::run_convergence_study(p, o);
    BOOST_TEST_REQUIRE(r.invariants == (std::vector<std::string>{"momentum", "angular_momentum"}),
                       tt::per_element());
    Vector P0(3), L0(3);
    p.invariants[0].value(p.t0, p.y0, P0);
    p.invariants[1].value(p.t0, p.y0, L0);
    for (const auto& m : r.methods)
      for (const auto& point : m.points) {
        BOOST_TEST_REQUIRE(point.invariant_drift_max.size() == 2u);
        BOOST_TEST(point.invariant_drift_max[0] <= 1e4 * eps * P0.norm(), m.method);
        if (m.method == "verlet")
          BOOST_TEST(point.invariant_drift_max[1] <= 1e4 * eps * L0.norm());
        else
          BOOST_TEST(point.invariant_drift_max[1] > 1e4 * eps * L0.norm());
      }
  }
}

// On kepler the energy error of verlet is C h^2 and of rk4 C h^4 (global errors of the orders
// 2 and 4). The steps are in the asymptotic range (rk4's drift 1e-7 ... 2e-11, far above
// round-off): the slope of the largest drift over the output times is the order within the
// convergence study's own order tolerance of 0.15.
BOOST_AUTO_TEST_CASE(energy_drift_is_an_accuracy_axis_at_the_methods_orders) {
  const ordo::Problem p = ordo::make_problem("kepler");
  ordo::WorkPrecisionOptions o;
  o.methods = {"verlet", "rk4"};
  o.steps = {2e-2, 1e-2, 5e-3, 2.5e-3};
  o.accuracy = ordo::AccuracyAxis::parse("energy");
  o.repeat = 1;
  o.warmup = 0;
  o.isolate = false;
  const ordo::WorkPrecisionResult r = ordo::run_work_precision(p, o);
  BOOST_TEST(ordo::to_string(r.accuracy) == "energy");
  BOOST_TEST(r.output_times == 10);

  ordo::ConvergenceOptions c;
  c.methods = o.methods;
  c.steps = o.steps;
  const ordo::ConvergenceResult cr = ordo::run_convergence_study(p, c);
  for (std::size_t mi = 0; mi < 2; ++mi) {
    const auto& m = r.methods[mi];
    BOOST_TEST_REQUIRE(m.points.size() == 4u);
    std::vector<Real> h, drift;
    for (std::size_t k = 0; k < m.points.size(); ++k) {
      const auto& q = m.points[k];
      BOOST_TEST(q.accuracy == q.energy_drift_max);
      h.push_back(q.h);
      drift.push_back(q.accuracy);
      // With 250, 500, 1000 steps the 10 output times are step ends, where the convergence
      // study records too: the same states (to an interpolation an ulp away from a step end).
      if (q.steps % 10 == 0)
        BOOST_TEST(q.energy_drift_max == cr.methods[mi].points[k].energy_drift_max,
                   tt::tolerance(1e-9));
    }
    const Real order = mi == 0 ? 2.0 : 4.0;
    BOOST_TEST(std::abs(log_slope(h, drift) - order) <= 0.15, m.method);
  }
  for (const auto& ref : r.cheapest) BOOST_TEST(r.at(ref).accuracy <= r.target_error);
}

BOOST_AUTO_TEST_CASE(an_accuracy_axis_the_problem_lacks_is_refused_before_any_run) {
  ordo::WorkPrecisionOptions o;
  o.methods = {"rk4"};
  o.steps = {1e-2, 5e-3};
  o.isolate = false;
  const auto field_is = [](const char* field) {
    return [field](const ordo::OptionError& e) { return e.field() == field; };
  };
  o.accuracy = ordo::AccuracyAxis::parse("invariant:momentum");
  BOOST_CHECK_EXCEPTION(ordo::run_work_precision(ordo::make_problem("kepler"), o),
                        ordo::OptionError, field_is("accuracy"));
  o.accuracy = ordo::AccuracyAxis::parse("energy");
  BOOST_CHECK_EXCEPTION(ordo::run_work_precision(ordo::make_problem("stiff-decay"), o),
                        ordo::OptionError, field_is("accuracy"));
  BOOST_CHECK_EXCEPTION(ordo::AccuracyAxis::parse("invariant:"), ordo::OptionError,
                        field_is("accuracy"));
  BOOST_CHECK_EXCEPTION(ordo::AccuracyAxis::parse("drift"), ordo::OptionError,
                        field_is("accuracy"));
  o.accuracy = ordo::AccuracyAxis::parse("invariant:angular_momentum");
  const ordo::WorkPrecisionResult r = ordo::run_work_precision(ordo::make_problem("kepler"), o);
  for (const auto& q : r.methods[0].points) BOOST_TEST(q.accuracy == q.invariant_drift_max[0]);
}

// Interpolating keeps the steps of a plain run. The max-times errors of the two ways are global
// errors of runs meeting the same tolerance on different step sequences (stopping restarts the
// step-size choice at every output time): measured, their ratio lies in 0.48 ... 1.6 for these
// methods at rtol 1e-6 ... 1e-8 on kepler. The interpolant itself adds at most about one step's
// local error (dense order >= 3), below the accumulated global error. A factor 3 either way
// holds that spread; an interpolation in the wrong step or at the wrong time would be off by
// O(h |y'|) ~ 1e-2, 1e3 times more.
BOOST_AUTO_TEST_CASE(interpolated_output_times_keep_the_steps_and_the_errors) {
  const ordo::Problem p = ordo::make_problem("kepler");
  ordo::ConvergenceOptions o;
  o.methods = {"rk4-adaptive", "cvode-bdf", "arkode-erk"};
  o.tolerances = {1e-6, 1e-7, 1e-8};
  o.norm = ordo::ErrorNorm::max_times;
  o.output_at = ordo::OutputAt::interpolate;
  const ordo::ConvergenceResult interpolated = ordo::run_convergence_study(p, o);
  o.output_at = ordo::OutputAt::stop;
  const ordo::ConvergenceResult stopped = ordo::run_convergence_study(p, o);
  for (std::size_t mi = 0; mi < o.methods.size(); ++mi) {
    const auto& mi_interp = interpolated.methods[mi];
    const auto& mi_stop = stopped.methods[mi];
    BOOST_TEST(ordo::to_string(mi_interp.output_source) == "interpolation");
    BOOST_TEST(ordo::to_string(mi_stop.output_source) == "stopping");
    for (std::size_t k = 0; k < mi_interp.points.size(); ++k) {
      const auto& a = mi_interp.points[k];
      const auto& b = mi_stop.points[k];
      ordo::IntegratorOptions io =
          ordo::options_for(ordo::method_info(mi_interp.method), ordo::IntegratorOptions{});
      io.rtol = io.atol = a.tolerance;
      const auto plain = ordo::make_integrator(mi_interp.method, io);
      plain->init(*p.system, p.t0, p.y0);
      plain->advance_to(p.t_end);
      BOOST_TEST(a.steps == plain->stats().steps, mi_interp.method);
      BOOST_TEST(a.error / b.error <= 3.0, mi_interp.method);
      BOOST_TEST(a.error / b.error >= 1 / 3.0, mi_interp.method);
    }
  }
  ordo::ConvergenceOptions fixed;
  fixed.methods = {"rk4"};
  fixed.steps = {1e-2, 5e-3};
  BOOST_TEST(ordo::to_string(ordo::run_convergence_study(p, fixed).methods[0].output_source) ==
             "step-ends");
}
