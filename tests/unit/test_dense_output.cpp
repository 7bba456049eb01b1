// SPDX-License-Identifier: BSD-3-Clause
// Dense output: every method of the table interpolates within its last step at its declared
// order, and output times leave the step sequence as it is.
#define BOOST_TEST_MODULE dense_output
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

/// The interpolant's error at t0 + theta h after one step of size h from the exact state of
/// harmonic at t0 (the local error of the continuous extension).
Real local_interpolation_error(const std::string& method, Real h) {
  const ordo::Problem p = ordo::make_problem("harmonic");
  const Real t0 = 0.3, theta = 0.37;
  Vector y0(2), y(2), exact(2);
  p.exact->exact(t0, y0);
  ordo::IntegratorOptions options;
  options.h = h;
  auto integrator = ordo::make_integrator(method, options);
  integrator->init(*p.system, t0, y0);
  integrator->step(t0 + h);
  integrator->interpolate(t0 + theta * h, y);
  p.exact->exact(t0 + theta * h, exact);
  return (y - exact).cwiseAbs().maxCoeff();
}

/// Records every observed time and state.
struct Recorder final : ordo::Observer {
  std::vector<Real> times;
  std::vector<Vector> states;
  bool observe(std::int64_t, Real t, const Vector& y) override {
    times.push_back(t);
    states.push_back(y);
    return true;
  }
};

/// The largest error against the exact solution over the recorded states.
Real max_error(const ordo::Problem& p, const Recorder& r) {
  Vector exact(p.system->size());
  Real worst = 0;
  for (std::size_t k = 0; k < r.times.size(); ++k) {
    p.exact->exact(r.times[k], exact);
    worst = std::max(worst, (r.states[k] - exact).cwiseAbs().maxCoeff());
  }
  return worst;
}

std::vector<Real> uniform_times(Real t0, Real t1, int n) {
  std::vector<Real> t;
  for (int i = 0; i + 1 < n; ++i) t.push_back(t0 + i * (t1 - t0) / (n - 1));
  t.push_back(t1);
  return t;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(dense_output)

BOOST_AUTO_TEST_CASE(hand_written_methods_interpolate_at_their_declared_order) {
  // Local error of the cubic Hermite interpolant from a step of order p: O(h^{q+1}) with
  // q = min(p, 3); of a method's own continuous extension, q its declared order. Halving h twice,
  // the observed exponent is within 0.2 of q + 1 (harmonic is smooth; h = 0.04 is well inside the
  // asymptotic range of every method here).
  std::vector<std::string> names = ordo::stepper_names();
  for (const std::string& n : ordo::implicit_stepper_names()) names.push_back(n);
  for (const std::string& name : names) {
    const ordo::MethodInfo& info = ordo::method_info(name);
    ordo::IntegratorOptions options;
    options.h = 0.1;
    const int q = ordo::make_integrator(name, options)->dense_output_order();
    BOOST_TEST_CONTEXT(name) {
      const int own = ordo::make_stepper(name)->interpolant_order();  // dopri5, tsit5: 4
      BOOST_TEST(q == (own > 0 ? own : std::min(info.order, 3)));
      const Real e1 = local_interpolation_error(name, 0.04);
      const Real e2 = local_interpolation_error(name, 0.02);
      const Real e3 = local_interpolation_error(name, 0.01);
      const Real observed = std::log2(e1 / e3) / 2;
      BOOST_TEST(std::abs(observed - (q + 1)) < 0.2,
                 "observed " << observed << " (" << e1 << ", " << e2 << ", " << e3 << ")");
    }
  }
}

BOOST_AUTO_TEST_CASE(the_table_declares_each_integrators_dense_output_order) {
  // MethodInfo::dense_output_order is what an integrator made from the table reports: at most
  // the method's order, at least 1.
  for (const ordo::MethodInfo& info : ordo::methods()) {
    ordo::IntegratorOptions options;
    if (!info.adaptive) options.h = 0.1;
    BOOST_TEST_CONTEXT(info.name) {
      BOOST_TEST(info.dense_output_order ==
                 ordo::make_integrator(info.name, options)->dense_output_order());
      BOOST_TEST(info.dense_output_order >= 1);
      BOOST_TEST(info.dense_output_order <= info.order);
    }
  }
}

BOOST_AUTO_TEST_CASE(output_times_leave_the_steps_unchanged_rk4_kepler) {
  // The acceptance case: kepler, rk4, h = 1e-3, 101 times over [0, 2.5].
  const ordo::Problem p = ordo::make_problem("kepler");
  ordo::IntegratorOptions options;
  options.h = 1e-3;
  auto plain = ordo::make_integrator("rk4", options);
  plain->init(*p.system, p.t0, p.y0);
  Recorder steps;
  ordo::run_to(*plain, p.t_end, &steps);

  auto sampled = ordo::make_integrator("rk4", options);
  sampled->init(*p.system, p.t0, p.y0);
  ordo::RunOptions run;
  run.output_times = uniform_times(0, 2.5, 101);
  Recorder outputs;
  const ordo::RunResult r = ordo::run_to(*sampled, p.t_end, &outputs, run);
  BOOST_TEST(outputs.times.size() == 101u);
  BOOST_TEST(outputs.times == run.output_times, boost::test_tools::per_element());
  BOOST_TEST(r.outputs == 101);
  BOOST_TEST(sampled->stats().steps == plain->stats().steps);
  BOOST_TEST((sampled->state().array() == plain->state().array()).all());  // bit for bit
  // The interpolant's own error, h^4/384 |y''''| ~ 1e-14 here, is far below rk4's global
  // error (~1e-11 at h = 1e-3): the output times' error is the steps' error, within 2x.
  const Real at_steps = max_error(p, steps), at_outputs = max_error(p, outputs);
  BOOST_TEST(at_outputs <= 2 * at_steps, "outputs " << at_outputs << ", steps " << at_steps);
  BOOST_TEST(at_outputs > 0);
}

BOOST_AUTO_TEST_CASE(sundials_methods_interpolate_within_their_tolerance) {
  // CVODE's and ARKODE's interpolants are their own polynomials of the step: the error at
  // output times stays within a small factor of the error at the step ends (5x: the
  // interpolant's error constant is bounded by the same local error test), and the steps are
  // those of the plain run.
  const ordo::Problem p = ordo::make_problem("harmonic");
  for (const char* name : {"cvode-bdf", "cvode-adams", "arkode-erk", "arkode-dirk"}) {
    BOOST_TEST_CONTEXT(name) {
      ordo::IntegratorOptions options;
      options.rtol = 1e-8;
      options.atol = 1e-10;
      auto plain = ordo::make_integrator(name, options);
      plain->init(*p.system, p.t0, p.y0);
      Recorder steps;
      ordo::run_to(*plain, p.t_end, &steps);
      auto sampled = ordo::make_integrator(name, options);
      sampled->init(*p.system, p.t0, p.y0);
      ordo::RunOptions run;
      run.output_times = uniform_times(p.t0, p.t_end, 997);
      Recorder outputs;
      const ordo::RunResult r = ordo::run_to(*sampled, p.t_end, &outputs, run);
      BOOST_TEST(outputs.times.size() == 997u);
      BOOST_TEST(r.interpolated > 900);
      BOOST_TEST(sampled->stats().steps == plain->stats().steps);
      BOOST_TEST((sampled->state().array() == plain->state().array()).all());
      const Real at_steps = max_error(p, steps), at_outputs = max_error(p, outputs);
      BOOST_TEST(at_outputs <= 5 * at_steps, "outputs " << at_outputs << ", steps " << at_steps);
      BOOST_TEST(sampled->dense_output_order() >= 3);
    }
  }
}

BOOST_AUTO_TEST_CASE(interpolation_outside_the_last_step_is_refused) {
  const ordo::Problem p = ordo::make_problem("harmonic");
  for (const char* name : {"rk4", "cvode-bdf"}) {
    ordo::IntegratorOptions options;
    if (std::string(name) == "rk4") options.h = 0.1;
    auto integrator = ordo::make_integrator(name, options);
    integrator->init(*p.system, p.t0, p.y0);
    integrator->step(p.t_end);
    Vector y(2);
    BOOST_CHECK_THROW(integrator->interpolate(integrator->time() + 1, y), std::invalid_argument);
    BOOST_CHECK_THROW(integrator->interpolate(integrator->step_start() - 1, y),
                      std::invalid_argument);
  }
}

BOOST_AUTO_TEST_CASE(output_times_are_checked) {
  const ordo::Problem p = ordo::make_problem("harmonic");
  ordo::IntegratorOptions options;
  options.h = 0.1;
  auto integrator = ordo::make_integrator("rk4", options);
  integrator->init(*p.system, p.t0, p.y0);
  ordo::RunOptions run;
  run.output_times = {0.5, 0.4};
  BOOST_CHECK_THROW(ordo::run_to(*integrator, p.t_end, nullptr, run), std::invalid_argument);
  run.output_times = {0.5, p.t_end + 1};
  BOOST_CHECK_THROW(ordo::run_to(*integrator, p.t_end, nullptr, run), std::invalid_argument);
}

BOOST_AUTO_TEST_SUITE_END()
