// SPDX-License-Identifier: BSD-3-Clause
// Every hand-written fixed-step method of the table on `harmonic` (k = 1e4, w = 100): its
// measured stability limit against the one predicted from its declared stability model (R(z) or
// the oscillator's amplification matrix). A method added to the table joins this test.
#define BOOST_TEST_MODULE stability_every_method
#include <algorithm>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/studies/stability.hpp"

#include <Eigen/Eigenvalues>

using ordo::Real;
namespace bdata = boost::unit_test::data;
namespace tt = boost::test_tools;

namespace {

const ordo::Problem& harmonic() {
  static const ordo::Problem p = ordo::make_problem("harmonic", {{"k", "1e4"}});
  return p;
}

/// The hand-written fixed-step methods that run on harmonic and declare a stability model.
std::vector<std::string> methods_with_a_model() {
  std::vector<std::string> names;
  for (const ordo::MethodInfo& info : ordo::methods()) {
    if (info.provider != ordo::Provider::ordo || info.adaptive) continue;
    if (!ordo::applies_to(info, *harmonic().system)) continue;
    if (ordo::make_stepper(info.name)->stability_model() == ordo::Stepper::StabilityModel::none)
      continue;
    names.push_back(info.name);
  }
  return names;
}

/// The largest |eigenvalue| of one step on the undamped oscillator at h w = hw.
Real step_growth(const std::string& name, Real hw) {
  const auto stepper = ordo::make_stepper(name);
  if (stepper->stability_model() == ordo::Stepper::StabilityModel::oscillator)
    return stepper->amplification_matrix(hw, 0).eigenvalues().cwiseAbs().maxCoeff();
  return std::abs(stepper->stability_function({0, hw}));  // R(i h w): the mode e^{i w t}
}

}  // namespace

// growth_h_max, the step's own limit (the one-step amplification of the oscillator's mode), must
// agree with the declared model within 2%, for every method. The measured limit (energy grown
// 10x by t_end = 10) agrees within 2% too where the model's stable steps are one interval, as for
// rk4 and Verlet in stability_acceptance. Past the first boundary of a composition the model
// may have bands of instability and stable steps beyond them, which a bracketing search can step
// over; the test then asserts that the bands are real, and the tool prints its warning that
// measured_h_max exceeds growth_h_max (validation.stability_cli_finite_time_warning tests it).
// A method stable for every h (A-stable, or implicit and symplectic) has no predicted limit, and
// its measurement reaches the cap t_end - t0; one unstable for every h (Euler, midpoint) is
// predicted so, with no ratio.
BOOST_DATA_TEST_CASE(measured_limit_matches_the_declared_model, bdata::make(methods_with_a_model()),
                     name) {
  ordo::StabilityOptions options;
  options.measure.max_steps = 1'000'000;
  const auto r = ordo::study_stability(harmonic(), {name}, options);
  const ordo::MethodStability& m = r.methods.at(0);
  if (m.unstable_for_every_h) {
    BOOST_TEST(!m.predicted_h_max);
    BOOST_TEST(!m.ratio);
    return;
  }
  if (!m.predicted_h_max) {
    BOOST_TEST(m.measured_capped,
               name << ": no predicted limit, yet measured limit " << m.measured_h_max.value_or(0));
    return;
  }
  BOOST_TEST_REQUIRE(m.measured_h_max.has_value());
  BOOST_TEST_REQUIRE(m.growth_h_max.has_value());
  const Real w = 100, predicted = *m.predicted_h_max;
  BOOST_TEST_MESSAGE(name << ": h w measured " << *m.measured_h_max * w << ", growth "
                          << *m.growth_h_max * w << ", predicted " << predicted * w);
  // growth_h_max resolves an excess amplification of growth_tolerance (1e-7) per step: where
  // the model's |R| - 1 stays below that just past its boundary (tsit5-fixed: up to h w = 0.51
  // against a boundary of 0.478), it is compared with the first step whose excess exceeds it.
  Real resolvable = predicted * w;
  while (step_growth(name, resolvable) - 1 <= ordo::growth_tolerance &&
         resolvable < 1.5 * predicted * w)
    resolvable *= 1.0005;
  BOOST_TEST(*m.growth_h_max * w == resolvable, tt::tolerance(0.02));
  if (*m.measured_h_max <= 1.02 * predicted) {
    BOOST_TEST(*m.measured_h_max == predicted, tt::tolerance(0.02));
    return;
  }
  // Measured above the model's first boundary: the model must be unstable at steps between the
  // two (bands the search's 1.25 steps and bisection stepped over; yoshida6: up to 1.026x the
  // boundary, growth 9% per step; blanes-moan: scattered bands up to 2.3x), which growth_h_max,
  // measured on the step itself, sees.
  Real widest = 0, strongest = 0;
  for (Real hw = predicted * w * 1.0001; hw < *m.measured_h_max * w; hw *= 1.0001) {
    const Real excess = step_growth(name, hw) - 1;
    if (excess > 1e-12) widest = hw / (predicted * w);
    strongest = std::max(strongest, excess);
  }
  BOOST_TEST_MESSAGE(name << ": unstable band up to " << widest << " x predicted, growth "
                          << strongest << " per step");
  BOOST_TEST(widest > 1.0, name << ": the model has no instability below the measured limit");
}
