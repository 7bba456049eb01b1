// SPDX-License-Identifier: BSD-3-Clause
// The spectrum estimate against dense eigen-solves (Eigen) on small scenes and problems: each
// estimator route (diagonal modes, stiffness Arnoldi, Jacobian Arnoldi, difference quotients).
#define BOOST_TEST_MODULE spectrum
#include "ordo/studies/spectrum.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <complex>
#include <string>

#include <Eigen/Eigenvalues>

#include "ordo/problems/problem.hpp"
#include "ordo/scenes/mass_spring.hpp"
#include "test_systems.hpp"

using ordo::Real;
namespace tt = boost::test_tools;

namespace {

Eigen::VectorXcd dense_eigenvalues(const ordo::Problem& p) {
  ordo::SparseMatrix J;
  p.system->jacobian_pattern(J);
  p.system->jacobian(p.t0, p.y0, J);
  return Eigen::EigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(J), false).eigenvalues();
}

Real max_abs(const Eigen::VectorXcd& v) { return v.cwiseAbs().maxCoeff(); }

/// Every estimated eigenvalue lies within tol |lambda_max| of some dense eigenvalue.
void check_estimates_are_eigenvalues(const ordo::Spectrum& s, const Eigen::VectorXcd& dense,
                                     Real tol) {
  for (const auto& l : s.eigenvalues) {
    Real d = INFINITY;
    for (Eigen::Index i = 0; i < dense.size(); ++i) d = std::min(d, std::abs(dense[i] - l));
    BOOST_TEST(d <= tol * max_abs(dense), "estimate " << l << " is " << d << " from the spectrum");
  }
}

}  // namespace

BOOST_AUTO_TEST_CASE(arnoldi_is_exact_on_a_small_operator) {
  // Diagonal operator diag(1..6) in a rotated basis would do too; the spectrum is what matters.
  const Eigen::VectorXd d = (Eigen::VectorXd(6) << -7, -3, -1, 0.5, 2, 5).finished();
  const auto r =
      ordo::arnoldi([&d](const ordo::Vector& x, ordo::Vector& y) { y = d.cwiseProduct(x); }, 6);
  BOOST_TEST(r.values.size() == 6u);
  Real largest = 0;
  for (const auto& v : r.values) largest = std::max(largest, std::abs(v));
  BOOST_TEST(largest == 7.0, tt::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(mode_eigenvalues_are_the_roots) {
  for (const ordo::OscillatorMode m :
       {ordo::OscillatorMode{-1e4, -2.0}, ordo::OscillatorMode{-1.0, -5.0},
        ordo::OscillatorMode{4.0, 0.0}, ordo::OscillatorMode{-9.0, 0.0}}) {
    for (const auto& l : ordo::mode_eigenvalues(m)) {
      const std::complex<Real> residual = l * l - m.gamma * l - m.kappa;
      BOOST_TEST(std::abs(residual) <= 1e-12 * (std::abs(m.kappa) + std::abs(l * l)));
    }
  }
}

BOOST_AUTO_TEST_CASE(harmonic_is_read_off_exactly) {
  const auto p = ordo::make_problem("harmonic", {{"k", "1e4"}});
  const auto s = ordo::estimate_spectrum(*p.system, p.t0, p.y0);
  BOOST_TEST(s.estimator == "diagonal-modes");
  BOOST_TEST(s.lambda_max == 100.0, tt::tolerance(1e-14));
  BOOST_TEST(s.omega_max == 100.0, tt::tolerance(1e-14));
  for (const auto& l : s.eigenvalues) BOOST_TEST(l.real() == 0.0);
}

BOOST_AUTO_TEST_CASE(damped_and_stiff_decay_match_dense) {
  for (const char* name : {"damped", "stiff-decay", "kepler"}) {
    const auto p = ordo::make_problem(name);
    const auto s = ordo::estimate_spectrum(*p.system, p.t0, p.y0);
    const auto dense = dense_eigenvalues(p);
    BOOST_TEST_CONTEXT(name) {
      BOOST_TEST(s.lambda_max == max_abs(dense), tt::tolerance(1e-12));
      check_estimates_are_eigenvalues(s, dense, 1e-12);
    }
  }
}

// The scenes at rest have stiffness-proportional damping (C = (c/k) K): Arnoldi on K. The
// pre-stretched membrane has transverse tension stiffness k (1 - r/l) that C lacks: Arnoldi on J.
BOOST_AUTO_TEST_CASE(scenes_match_dense_eigen_solve) {
  struct Case {
    const char* name;
    ordo::ParamMap params;
    const char* estimator;
  };
  const Case cases[] = {
      {"cloth", {{"N", "5"}}, "stiffness-arnoldi"},
      {"cloth", {{"N", "6"}, {"k", "1e5"}, {"bend", "1"}}, "stiffness-arnoldi"},
      {"rope", {{"N", "8"}}, "stiffness-arnoldi"},
      {"softbody", {{"N", "3"}}, "stiffness-arnoldi"},
      {"cloth", {{"N", "4"}, {"drag", "0.3"}}, "stiffness-arnoldi"},  // C = alpha K + beta I
      {"membrane", {{"N", "6"}, {"tension", "0.9"}}, "jacobian-arnoldi"},
  };
  for (const auto& c : cases) {
    const auto p = ordo::make_problem(c.name, c.params);
    const auto s = ordo::estimate_spectrum(*p.system, p.t0, p.y0);
    const auto dense = dense_eigenvalues(p);
    BOOST_TEST_CONTEXT(c.name << " n = " << p.system->size()) {
      BOOST_TEST(s.estimator == c.estimator);
      // The largest Ritz pair is iterated to a relative residual of 1e-10.
      BOOST_TEST(s.lambda_max == max_abs(dense), tt::tolerance(1e-9));
      // All modes are underdamped, so |lambda| = w: omega_max is the largest |lambda|.
      BOOST_TEST(s.omega_max == max_abs(dense), tt::tolerance(1e-9));
      // Other estimates are kept at a relative residual <= 1e-6 (of lambda_max): for these
      // nearly normal operators their error is of that order.
      check_estimates_are_eigenvalues(s, dense, 1e-5);
    }
  }
}

// Cloth N = 16 (762 unknowns in K): restarted Lanczos against a dense symmetric solve of K.
BOOST_AUTO_TEST_CASE(cloth_16_omega_max_matches_dense) {
  const auto p = ordo::make_problem("cloth", {{"N", "16"}});
  ordo::SparseMatrix J;
  p.system->jacobian_pattern(J);
  p.system->jacobian(0, p.y0, J);
  const auto m = J.rows() / 2;
  const Eigen::MatrixXd K = Eigen::MatrixXd(J).block(m, 0, m, m);
  const Eigen::VectorXd kappa = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K).eigenvalues();
  const auto s = ordo::estimate_spectrum(*p.system, p.t0, p.y0);
  BOOST_TEST(s.omega_max == std::sqrt(-kappa.minCoeff()), tt::tolerance(1e-9));
  BOOST_TEST(s.residual <= 1e-9);
}

// Springs with different c/k: no proportional damping, so Arnoldi on the whole J.
BOOST_AUTO_TEST_CASE(non_proportional_scene_uses_jacobian_arnoldi) {
  ordo::Scene scene;
  scene.gravity = {0, 0, -9.81};
  for (int i = 0; i < 5; ++i) {
    ordo::Particle q;
    q.position = {0.2 * i, 0.05 * (i % 2), 0.0};
    q.mass = 0.1 + 0.05 * i;
    q.pinned = i == 0;
    scene.particles.push_back(q);
  }
  for (int i = 0; i + 1 < 5; ++i)
    scene.springs.push_back({i, i + 1, 100.0 * (i + 1), 0.18, 0.5 * (4 - i)});
  scene.springs.push_back({0, 2, 50.0, 0.4, 0.0});
  const auto p = ordo::make_scene_problem("chain", scene);
  const auto s = ordo::estimate_spectrum(*p.system, p.t0, p.y0);
  const auto dense = dense_eigenvalues(p);
  BOOST_TEST(s.estimator == "jacobian-arnoldi");
  BOOST_TEST(s.lambda_max == max_abs(dense), tt::tolerance(1e-9));
  check_estimates_are_eigenvalues(s, dense, 1e-8);
  BOOST_TEST(!s.modes.empty());
}

// Without an analytic Jacobian: difference quotients. y' = -y + sin t has lambda = -1.
BOOST_AUTO_TEST_CASE(difference_quotients_without_jacobian) {
  const ordo::test::ForcedDecay sys;
  const ordo::Vector y0 = ordo::Vector::Constant(1, 0.3);
  const auto s = ordo::estimate_spectrum(sys, 0.5, y0);
  BOOST_TEST(s.estimator == "jacobian-arnoldi");
  BOOST_TEST(s.lambda_max == 1.0, tt::tolerance(1e-6));
}

BOOST_AUTO_TEST_CASE(estimate_is_deterministic) {
  const auto p = ordo::make_problem("cloth", {{"N", "8"}});
  const auto a = ordo::estimate_spectrum(*p.system, p.t0, p.y0);
  const auto b = ordo::estimate_spectrum(*p.system, p.t0, p.y0);
  BOOST_TEST(a.lambda_max == b.lambda_max);
  BOOST_TEST(a.eigenvalues.size() == b.eigenvalues.size());
}
