// SPDX-License-Identifier: BSD-3-Clause
// The acceptance points of `ordo stability` (issue 5), through the library with the tool's
// defaults (growth 10, rel-tol 1e-3, the problems' t_end): harmonic k = 1e4, stiff-decay, and the
// cloth N = 16 stiffness sweep k = 1e2..1e5, plus the spectrum estimate against a dense solve.
#define BOOST_TEST_MODULE stability_acceptance
#include "ordo/studies/stability.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "ordo/problems/problem.hpp"

using ordo::Real;
namespace tt = boost::test_tools;

namespace {
ordo::StabilityOptions tool_defaults() {
  ordo::StabilityOptions o;
  o.measure.max_steps = 1'000'000;
  return o;
}
}  // namespace

// h_max w within 2% of 2 sqrt 2 (rk4), 2 (symplectic Euler, Verlet); predictions exact.
BOOST_AUTO_TEST_CASE(harmonic_k_1e4) {
  const auto p = ordo::make_problem("harmonic", {{"k", "1e4"}});
  const auto r = ordo::study_stability(
      p, {"rk4", "symplectic-euler", "verlet", "euler", "midpoint"}, tool_defaults());
  const Real w = 100;
  BOOST_TEST(r.spectrum.omega_max == w, tt::tolerance(1e-14));
  const Real theory[] = {2 * std::sqrt(2.0), 2, 2};
  for (int i = 0; i < 3; ++i) {
    const auto& m = r.methods[static_cast<std::size_t>(i)];
    BOOST_TEST_CONTEXT(m.method) {
      BOOST_TEST(*m.measured_h_max * w == theory[i], tt::tolerance(0.02));
      BOOST_TEST(*m.predicted_h_max * w == theory[i], tt::tolerance(1e-12));
      BOOST_TEST(*m.ratio == 1.0, tt::tolerance(0.02));
    }
  }
  for (int i = 3; i < 5; ++i) {  // euler, midpoint: unstable on the imaginary axis for every h
    const auto& m = r.methods[static_cast<std::size_t>(i)];
    BOOST_TEST(m.unstable_for_every_h);
    BOOST_TEST(!m.predicted_h_max);
    BOOST_TEST(!m.ratio);
  }
}

// lambda = -1e4: euler and midpoint near 2/|lambda|, rk4 near 2.785/|lambda|. Past the limit
// |R| - 1 grows like 2 delta (euler) and the error mode must grow by ~1e8 over 1/h = 5000 steps,
// so the measured limit lies within ~0.2% above the boundary: 1% is asserted.
BOOST_AUTO_TEST_CASE(stiff_decay) {
  const auto p = ordo::make_problem("stiff-decay");
  const auto r = ordo::study_stability(p, {"euler", "midpoint", "rk4"}, tool_defaults());
  const Real theory[] = {2e-4, 2e-4, 2.785293563405282e-4};
  for (int i = 0; i < 3; ++i) {
    const auto& m = r.methods[static_cast<std::size_t>(i)];
    BOOST_TEST_CONTEXT(m.method) {
      BOOST_TEST(*m.measured_h_max == theory[i], tt::tolerance(0.01));
      BOOST_TEST(*m.predicted_h_max == theory[i], tt::tolerance(1e-12));
    }
  }
}

// cloth N = 16, k = 1e2, 1e3, 1e4, 1e5: rk4's measured h_max within 25% of the prediction from
// the rest-state spectrum, and falling like 1/sqrt(k): the least-squares slope of log h_max
// against log k within 0.05 of -1/2 (the sheet's sag at k = 1e2 changes its stiffness a little).
BOOST_AUTO_TEST_CASE(cloth_16_stiffness_sweep) {
  const auto sweep = ordo::parse_sweep("k=1e2:1e5:4");
  std::vector<Real> lx, ly;
  for (const Real k : sweep.values()) {
    const auto p = ordo::make_problem("cloth", {{"N", "16"}, {"k", ordo::format_param_value(k)}});
    const auto r = ordo::study_stability(p, {"rk4", "verlet"}, tool_defaults());
    BOOST_TEST_CONTEXT("k = " << k) {
      BOOST_TEST(r.spectrum.estimator == "stiffness-arnoldi");
      const auto& rk4 = r.methods[0];
      BOOST_TEST(*rk4.ratio == 1.0, tt::tolerance(0.25));
      BOOST_TEST(*r.methods[1].ratio == 1.0, tt::tolerance(0.25));
      lx.push_back(std::log(k));
      ly.push_back(std::log(*rk4.measured_h_max));
    }
  }
  const Eigen::Map<const Eigen::VectorXd> x(lx.data(), 4), y(ly.data(), 4);
  const Real xm = x.mean(), ym = y.mean();
  const Real slope = ((x.array() - xm) * (y.array() - ym)).sum() / (x.array() - xm).square().sum();
  BOOST_TEST(slope == -0.5, tt::tolerance(0.1));  // relative: |slope + 0.5| <= 0.05
}

// The estimate against a dense eigen-solve: cloth N = 8 at rest, all of J.
BOOST_AUTO_TEST_CASE(spectrum_against_dense) {
  const auto p = ordo::make_problem("cloth", {{"N", "8"}});
  ordo::SparseMatrix J;
  p.system->jacobian_pattern(J);
  p.system->jacobian(0, p.y0, J);
  const Eigen::VectorXcd dense =
      Eigen::EigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(J), false).eigenvalues();
  const auto s = ordo::estimate_spectrum(*p.system, p.t0, p.y0);
  BOOST_TEST(s.lambda_max == dense.cwiseAbs().maxCoeff(), tt::tolerance(1e-9));
  BOOST_TEST(s.omega_max == dense.cwiseAbs().maxCoeff(), tt::tolerance(1e-9));
}
