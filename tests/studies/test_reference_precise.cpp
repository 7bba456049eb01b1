// SPDX-License-Identifier: BSD-3-Clause
// The precise reference (extrapolation in extended precision, checked at 2x and 4x its step)
// against exact solutions and a tight CVODE run, and file references with an error estimate.
#define BOOST_TEST_MODULE reference_precise
#include "ordo/studies/reference_solution.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <limits>

#include "ordo/studies/convergence.hpp"

using ordo::Real;
using ordo::Vector;

namespace {

constexpr Real eps = std::numeric_limits<Real>::epsilon();

ordo::ReferenceOptions precise_options() {
  ordo::ReferenceOptions o;
  o.kind = ordo::ReferenceKind::precise;
  return o;
}

std::vector<Real> ten_times(const ordo::Problem& p) {
  std::vector<Real> times;
  for (int i = 1; i <= 10; ++i) times.push_back(p.t0 + (p.t_end - p.t0) * i / 10);
  return times;
}

}  // namespace

// Exact solutions: the reference's largest error over ten times is at most 1e-14 of the
// solution's size, and its estimate (truncation from the 2h-h difference, plus the round-off as
// the difference of two h runs, one from a perturbed y0) is neither below the true error by more
// than a factor 10 nor far above it. Why 10: at round-off the two h runs carry independent
// random-walk errors of the same size, so their difference is of the order of each; a factor 10
// leaves room for the walk's spread without letting an estimate that misses a real error pass.
BOOST_AUTO_TEST_CASE(precise_reference_meets_exact_solutions_to_round_off) {
  for (const char* name : {"harmonic", "kepler", "damped"}) {
    BOOST_TEST_CONTEXT(name) {
      const ordo::Problem p = ordo::make_problem(name);
      const ordo::ReferenceSolution r = ordo::precise_reference(p, precise_options(), ten_times(p));
      BOOST_TEST(to_string(r.kind()) == "precise");
      BOOST_TEST(r.description().find("CHECK FAILED") == std::string::npos, r.description());
      Real error = 0, scale = 0;
      Vector y(p.system->size()), exact(p.system->size());
      for (Real t : ten_times(p)) {
        BOOST_TEST_REQUIRE(r.state(t, y));
        p.exact->exact(t, exact);
        error = std::max(error, ordo::measure_error(p, y, exact));
        scale = std::max(scale, exact.cwiseAbs().maxCoeff());
      }
      const Real estimate = r.accuracy().max_times;
      BOOST_TEST(error <= 1e-14 * scale);
      BOOST_TEST(estimate >= error / 10);
      BOOST_TEST(estimate <= 10 * std::max(error, eps * scale));
    }
  }
}

// On the stiff rope (no exact solution) the precise reference agrees with CVODE at rtol 1e-12
// within CVODE's own estimated error (its difference to the rtol 1e-11 run, itself about 10x
// CVODE's real error); its own estimate is below 1e-14 (4.2e-15 measured: the round-off between
// two h runs, the truncation part 4e-18), with f's rounding of the state corrected by J.
BOOST_AUTO_TEST_CASE(precise_reference_agrees_with_tight_cvode_on_the_rope) {
  const ordo::Problem p = ordo::make_problem("rope", {{"k", "1e3"}});
  const ordo::ReferenceSolution precise =
      ordo::precise_reference(p, precise_options(), ten_times(p), true);
  ordo::ReferenceOptions s;
  s.kind = ordo::ReferenceKind::sundials;
  const ordo::ReferenceSolution cvode = ordo::sundials_reference(p, s, ten_times(p), true);
  const Real difference = ordo::measure_error(p, precise.states().back(), cvode.states().back());
  BOOST_TEST(difference <= cvode.accuracy().position);
  BOOST_TEST(precise.accuracy().position <= 1e-14);
  BOOST_TEST(precise.accuracy().position < cvode.accuracy().position / 1000);
  BOOST_TEST(precise.description().find("CHECK FAILED") == std::string::npos);
  // the same on one thread, bit for bit
  const ordo::ReferenceSolution serial =
      ordo::precise_reference(p, precise_options(), ten_times(p), false);
  BOOST_TEST(serial.states().back() == precise.states().back());
  BOOST_TEST(serial.accuracy().position == precise.accuracy().position);
}

// A file from an rtol 1e-11 CVODE run carries no error; ordo estimates it with its precise
// reference. The fit then treats the file like any reference: rk4's fine points, whose errors
// are the file's own, are excluded as at the reference's accuracy, the coarse ones are kept and
// no point is called pre-asymptotic (which would advise a smaller --dt0).
BOOST_AUTO_TEST_CASE(a_file_reference_gets_an_estimate_and_the_fit_keeps_the_coarse_points) {
  const ordo::Problem p = ordo::make_problem("rope", {{"k", "1e3"}});
  ordo::ConvergenceOptions o;
  o.methods = {"rk4"};
  for (int l = 0; l < 8; ++l) o.steps.push_back(1e-3 / std::pow(2.0, l));
  ordo::ReferenceOptions loose;
  loose.kind = ordo::ReferenceKind::sundials;
  loose.rtol = 1e-11;
  std::vector<Real> times;  // the study's output times (ten, on every level's grid)
  for (int i = 1; i <= 10; ++i) times.push_back(i / 10.0);
  const ordo::ReferenceSolution cvode = ordo::sundials_reference(p, loose, times);
  const ordo::ReferenceSolution file = ordo::ReferenceSolution::from_states(
      ordo::ReferenceKind::file, "file test", cvode.times(), cvode.states());
  BOOST_TEST(std::isnan(file.accuracy().position));  // nothing known until the study estimates it

  o.reference.kind = ordo::ReferenceKind::file;
  const ordo::ConvergenceResult r = ordo::run_convergence_study(p, o, &file);
  BOOST_TEST_REQUIRE(r.methods.size() == 1u);
  const ordo::MethodConvergence& m = r.methods.front();
  const Real estimate = r.reference_accuracy.position;
  BOOST_TEST(estimate > 1e-12);  // the file's real error is some 1e-10
  BOOST_TEST(estimate < 1e-8);
  BOOST_TEST(to_string(m.verdict) == "pass");
  using ordo::Exclusion;
  for (std::size_t i = 0; i < 3; ++i) BOOST_TEST(!m.points[i].excluded, i);
  bool fine_cut = false;
  for (const auto& point : m.points) {
    BOOST_TEST((point.excluded.kind != Exclusion::pre_asymptotic), point.excluded.detail);
    fine_cut = fine_cut || point.excluded.kind == Exclusion::reference_accuracy;
  }
  BOOST_TEST(fine_cut);
  BOOST_TEST((m.points.back().excluded.kind == Exclusion::reference_accuracy));

  // a given --reference-error is used as it is
  o.reference.file_error = 2e-10;
  const ordo::ConvergenceResult given = ordo::run_convergence_study(p, o, &file);
  BOOST_TEST(given.reference_accuracy.position == 2e-10);
  BOOST_TEST(given.reference_accuracy.max == 2e-10);
}

// Where the explicit runs would cost more than the budget (stiff-decay at lambda = -1e9: some
// 3e9 steps of 37 evaluations), the SUNDIALS reference is used and the description says so.
BOOST_AUTO_TEST_CASE(a_very_stiff_scene_falls_back_to_sundials_and_says_so) {
  const ordo::Problem p = ordo::make_problem("stiff-decay", {{"lambda", "-1e9"}});
  const ordo::ReferenceSolution r = ordo::precise_reference(p, precise_options(), {p.t_end});
  BOOST_TEST(r.description().rfind("sundials (the precise reference would need", 0) == 0,
             r.description());
  BOOST_TEST(to_string(r.kind()) == "sundials");
  Vector exact(1);  // and it is CVODE's rtol 1e-12 answer: well within 1e-9 of the truth
  p.exact->exact(p.t_end, exact);
  BOOST_TEST(std::abs(r.states().back()[0] - exact[0]) <= 1e-9);
}
