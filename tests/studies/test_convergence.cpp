// SPDX-License-Identifier: BSD-3-Clause
// The convergence study: the fit (floors, pre-asymptotic range, actual steps), input checks,
// independence from --jobs, traces, and the step-doubling attempt callback it relies on.
#define BOOST_TEST_MODULE convergence
#include "ordo/studies/convergence.hpp"

#include <algorithm>
#include <boost/test/unit_test.hpp>
#include <cmath>

#include "ordo/core/errors.hpp"
#include "ordo/integrate/step_doubling_integrator.hpp"
#include "ordo/methods/registry.hpp"

using ordo::Real;
using ordo::Vector;
namespace tt = boost::test_tools;

namespace {
std::vector<Real> errors(const std::vector<Real>& h, Real c, Real p) {
  std::vector<Real> e;
  for (Real x : h) e.push_back(c * std::pow(x, p));
  return e;
}
}  // namespace

BOOST_AUTO_TEST_CASE(fit_recovers_the_order_from_any_steps) {
  const std::vector<Real> h = {0.1, 0.07, 0.03, 0.011, 0.004};  // no constant ratio
  const ordo::OrderFit fit = ordo::fit_order(h, errors(h, 3.0, 2.0), {}, 1e-13, 0, 1e3);
  BOOST_TEST(fit.used == 5);
  BOOST_TEST(fit.order == 2.0, tt::tolerance(1e-12));
  BOOST_TEST(fit.constant == 3.0, tt::tolerance(1e-10));
  BOOST_TEST(fit.local_slopes[2] == 2.0, tt::tolerance(1e-12));
  BOOST_TEST(std::isnan(fit.local_slopes[0]));
}

BOOST_AUTO_TEST_CASE(fit_leaves_out_round_off_and_pre_asymptotic_points) {
  const std::vector<Real> h = {0.2, 0.1, 0.05, 0.025, 0.0125, 0.00625};
  std::vector<Real> e = errors(h, 1e-3, 4.0);
  e[0] *= 30;    // pre-asymptotic: the coarsest local slope is far from 4
  e[5] = 1e-14;  // round-off
  const ordo::OrderFit fit = ordo::fit_order(h, e, {}, 2e-13, 0, 1e3);
  BOOST_TEST((fit.excluded[0].kind == ordo::Exclusion::pre_asymptotic));
  BOOST_TEST((fit.excluded[5].kind == ordo::Exclusion::round_off));
  for (int i = 1; i < 5; ++i) BOOST_TEST(!fit.excluded[i]);
  BOOST_TEST(fit.order == 4.0, tt::tolerance(1e-9));
  BOOST_TEST(fit.pre_asymptotic);
}

BOOST_AUTO_TEST_CASE(fit_detects_a_slope_falling_into_round_off) {
  const std::vector<Real> h = {0.1, 0.05, 0.025, 0.0125};
  std::vector<Real> e = errors(h, 1e-5, 4.0);  // 1e-9 ... 2.4e-13
  e[3] = 1.5e-12;                              // round-off stops the decrease
  const ordo::OrderFit fit = ordo::fit_order(h, e, {}, 2e-13, 0, 1e3);
  BOOST_TEST((fit.excluded[3].kind == ordo::Exclusion::approaching_floor));
  BOOST_TEST(fit.used == 3);
  BOOST_TEST(fit.order == 4.0, tt::tolerance(1e-9));
}

BOOST_AUTO_TEST_CASE(fit_marks_all_floor_unstable_and_reference_limited_points) {
  const std::vector<Real> h = {0.1, 0.05, 0.025};
  const ordo::OrderFit exact = ordo::fit_order(h, {1e-15, 0.0, 3e-16}, {}, 2e-13, 0, 1);
  BOOST_TEST(exact.all_at_floor);
  BOOST_TEST(exact.used == 0);
  const ordo::OrderFit mixed =
      ordo::fit_order(h, {5.0, 1e-6, 1e-9}, {{}, {}, {}}, 2e-13, 1e-8, 1.0);
  BOOST_TEST((mixed.excluded[0].kind == ordo::Exclusion::no_correct_digit));
  BOOST_TEST((mixed.excluded[2].kind == ordo::Exclusion::reference_accuracy));
  BOOST_TEST(mixed.used == 1);
  BOOST_TEST(std::isnan(mixed.order));
  const ordo::OrderFit pre = ordo::fit_order(
      h, {1e-2, 1e-3, 1e-4}, {{ordo::Exclusion::diverged, "unstable: x"}, {}, {}}, 2e-13, 0, 1.0);
  BOOST_TEST((pre.excluded[0].kind == ordo::Exclusion::diverged));
  BOOST_TEST(pre.excluded[0].detail == "unstable: x");  // kept as given
  BOOST_TEST(pre.used == 2);
}

BOOST_AUTO_TEST_CASE(study_on_harmonic_passes_and_does_not_depend_on_jobs) {
  const ordo::Problem p = ordo::make_problem("harmonic");
  ordo::ConvergenceOptions o;
  o.methods = {"euler", "midpoint", "verlet"};
  o.steps = {1e-2, 5e-3, 2.5e-3, 1.25e-3};
  const ordo::ConvergenceResult one = ordo::run_convergence_study(p, o);
  o.jobs = 3;
  std::size_t calls = 0;
  o.progress = [&](std::size_t done, std::size_t total) {
    ++calls;
    BOOST_TEST(done <= total);
  };
  const ordo::ConvergenceResult three = ordo::run_convergence_study(p, o);
  BOOST_TEST(calls == 12u);
  BOOST_TEST(one.methods.size() == 3u);
  for (std::size_t m = 0; m < 3; ++m) {
    BOOST_TEST((one.methods[m].verdict == ordo::Verdict::pass));
    BOOST_TEST(one.methods[m].observed_order == three.methods[m].observed_order);
    BOOST_TEST(one.methods[m].note == three.methods[m].note);
    for (std::size_t i = 0; i < 4; ++i) {
      const auto& a = one.methods[m].points[i];
      const auto& b = three.methods[m].points[i];
      BOOST_TEST(a.error == b.error);
      BOOST_TEST(a.errors.max_times == b.errors.max_times);
      BOOST_TEST(a.energy_drift == b.energy_drift);
      BOOST_TEST(a.rhs_evals == b.rhs_evals);
    }
  }
  // fixed steps land exactly: h = t_span / n
  BOOST_TEST(one.methods[0].points[0].steps == 1000);
  BOOST_TEST(one.methods[0].points[0].h == 10.0 / 1000);
  BOOST_TEST(one.methods[0].expected_order == 1);
}

BOOST_AUTO_TEST_CASE(local_errors_have_order_p_plus_1) {
  const ordo::Problem p = ordo::make_problem("kepler");
  ordo::ConvergenceOptions o;
  o.methods = {"euler", "midpoint", "rk4"};
  o.steps = {4e-2, 2e-2, 1e-2, 5e-3};
  o.error = ordo::ErrorKind::local;
  for (auto kind : {ordo::ReferenceKind::analytic, ordo::ReferenceKind::richardson}) {
    o.reference.kind = kind;
    const ordo::ConvergenceResult r = ordo::run_convergence_study(p, o);
    for (const auto& m : r.methods) {
      BOOST_TEST_CONTEXT(m.method << " " << ordo::to_string(kind)) {
        BOOST_TEST(m.expected_order == ordo::method_info(m.method).order + 1);
        BOOST_TEST((m.verdict == ordo::Verdict::pass));
        BOOST_TEST(m.points.front().steps == 1);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(trace_records_every_step_or_attempt) {
  const ordo::Problem p = ordo::make_problem("harmonic");
  ordo::ConvergenceOptions o;
  o.methods = {"rk4"};
  o.steps = {1e-1, 5e-2};
  o.trace_method = "rk4";
  ordo::ConvergenceResult r = ordo::run_convergence_study(p, o);
  BOOST_TEST(r.trace.size() == 200u);  // the finest level
  BOOST_TEST(r.trace[1].t == r.trace[0].t + r.trace[0].h, tt::tolerance(1e-14));
  BOOST_TEST(r.trace.back().t + r.trace.back().h == 10.0, tt::tolerance(1e-14));

  o.methods = {"rk4-adaptive"};
  o.steps.clear();
  o.tolerances = {1e-4, 1e-6};
  o.trace_method = "rk4-adaptive";
  o.trace_level = 0;
  r = ordo::run_convergence_study(p, o);
  const auto& pt = r.methods[0].points;
  const auto it =
      std::find_if(pt.begin(), pt.end(), [](const auto& x) { return x.tolerance == 1e-4; });
  BOOST_TEST(r.trace.size() == static_cast<std::size_t>(it->steps + it->failed_steps));
  for (const auto& rec : r.trace) BOOST_TEST((rec.error_estimate <= 1) == rec.accepted);
}

BOOST_AUTO_TEST_CASE(step_doubling_reports_every_attempt) {
  const ordo::Problem p = ordo::make_problem("kepler");
  ordo::IntegratorOptions opt;
  opt.rtol = 1e-6;
  ordo::StepDoublingIntegrator sd(ordo::make_stepper("midpoint"), opt);
  std::int64_t accepted = 0, rejected = 0;
  Real t_last = 0;
  sd.set_attempt_callback([&](Real t, Real h, Real err, bool ok) {
    BOOST_TEST(h > 0);
    BOOST_TEST(t >= t_last);
    (ok ? accepted : rejected) += 1;
    BOOST_TEST((err <= 1) == ok);
    if (ok) t_last = t + h;
  });
  sd.init(*p.system, p.t0, p.y0);
  sd.advance_to(p.t_end);
  BOOST_TEST(accepted == sd.stats().steps);
  BOOST_TEST(rejected == sd.stats().failed_steps);
}

BOOST_AUTO_TEST_CASE(bad_studies_are_input_errors_before_any_run) {
  const ordo::Problem p = ordo::make_problem("stiff-decay");
  ordo::ConvergenceOptions o;
  o.methods = {"verlet"};  // needs second-order structure
  o.steps = {1e-3, 5e-4};
  BOOST_CHECK_THROW(ordo::run_convergence_study(p, o), ordo::InputError);
  o.methods = {"rk4"};
  o.steps = {1e-3};  // one level
  BOOST_CHECK_THROW(ordo::run_convergence_study(p, o), ordo::InputError);
  o.steps = {1e-3, 5e-4};
  o.reference.kind = ordo::ReferenceKind::richardson;  // needs three
  BOOST_CHECK_THROW(ordo::run_convergence_study(p, o), ordo::InputError);
  o.reference.kind = ordo::ReferenceKind::analytic;
  o.methods = {"cvode-bdf"};
  o.tolerances = {1e-4, 1e-6};
  o.error = ordo::ErrorKind::local;  // adaptive methods have no local sweep
  BOOST_CHECK_THROW(ordo::run_convergence_study(p, o), ordo::InputError);
  o.error = ordo::ErrorKind::global;
  o.norm = ordo::ErrorNorm::position;  // not a scene
  BOOST_CHECK_THROW(ordo::run_convergence_study(p, o), ordo::InputError);
  const ordo::Problem rope = ordo::make_problem("rope", {{"N", "3"}});
  o.norm.reset();
  BOOST_CHECK_THROW(ordo::run_convergence_study(rope, o), ordo::InputError);  // no exact solution
}

BOOST_AUTO_TEST_CASE(fixed_selector_lists_the_hand_written_fixed_step_methods) {
  const auto names = ordo::fixed_step_method_names();
  for (const char* m : {"euler", "symplectic-euler", "const-accel", "midpoint", "rk4", "verlet"})
    BOOST_TEST((std::find(names.begin(), names.end(), m) != names.end()), m);
  for (const auto& n : names) {
    BOOST_TEST(!ordo::method_info(n).adaptive);
    BOOST_TEST((ordo::method_info(n).provider == ordo::Provider::ordo));
  }
}
