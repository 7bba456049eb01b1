// SPDX-License-Identifier: BSD-3-Clause
// growth_h_max against a dense eigen-decomposition (issue 14, acceptance): at t0 and at the four
// states along the reference trajectory of rope, membrane, soft body and cloth, the linear limits
// of euler, midpoint and rk4 from every eigenvalue of the assembled dense J (Eigen::EigenSolver,
// the method's stability function per eigenvalue), and growth_h_max measured on the stepper.
// Label validation.
#define BOOST_TEST_MODULE growth_dense
#include "ordo/studies/stability.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"

using ordo::Real;

namespace {

constexpr Real inf = std::numeric_limits<Real>::infinity();

/// Every eigenvalue of the analytic Jacobian at (t, y), assembled dense.
Eigen::VectorXcd dense_eigenvalues(const ordo::OdeSystem& sys, Real t, const ordo::Vector& y) {
  ordo::SparseMatrix J;
  sys.jacobian_pattern(J);
  sys.jacobian(t, y, J);
  return Eigen::EigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(J), false).eigenvalues();
}

/// min over the eigenvalues (zero modes left out) of the limit along each one's ray, strict
/// (tolerance 0) or under the growth criterion's tau.
Real dense_limit(const ordo::Stepper& method, const Eigen::VectorXcd& ev, Real tolerance) {
  const Real lambda_max = ev.cwiseAbs().maxCoeff();
  Real best = inf;
  for (const auto& l : ev) {
    const Real a = std::abs(l);
    if (a <= ordo::zero_mode_floor * lambda_max || (tolerance == 0 && l.real() > 0)) continue;
    best = std::min(best, ordo::ray_limit(method, l, tolerance) / a);
  }
  return best;
}

struct Scene {
  const char* name;
  ordo::ParamMap params;
};

}  // namespace

// Where J has no eigenvalue with Re > 0, growth_h_max agrees with the dense minimum within 5%.
// The exception the finite-difference measurement cannot avoid: a mode so lightly damped that
// past its strict limit h* one step amplifies it by less than 1 + tau (Euler: |R| - 1 =
// 2 zeta^2 (h/h* - 1), below tau = 1e-7 at 5% for zeta < 1e-3, the transverse modes of a sagging
// sheet, the swinging rope's pendulum modes). There growth_h_max must lie between the strict
// limit and the criterion's linear theory (|R| = 1 + tau on the dense eigenvalues), each within
// 5%: not below the strict limit (no false alarm), not above the theory (no mode missed). It
// lies below the theory where the stepper's variational map on the moving state exceeds the
// flow's by more than tau (midpoint on the rope's undamped modes, 9-26%). The test says which
// states those are. Where J has an eigenvalue with Re > 0, the state must say the physics grows.
BOOST_AUTO_TEST_CASE(growth_limit_is_the_dense_minimum) {
  const Scene scenes[] = {{"rope", {}},
                          {"membrane", {{"N", "8"}}},
                          {"softbody", {{"N", "4"}}},
                          {"cloth", {{"N", "10"}}}};
  const std::vector<std::string> methods = {"euler", "midpoint", "rk4"};
  int strict_checks = 0, resolution_checks = 0, growing_states = 0;
  for (const Scene& scene : scenes) {
    const ordo::Problem p = ordo::make_problem(scene.name, scene.params);
    BOOST_REQUIRE(p.system->size() <= ordo::dense_eigen_limit);  // seeds from dense pairs
    const ordo::ProblemStability s = ordo::study_stability(p, methods, {});
    BOOST_REQUIRE_EQUAL(s.states.size(), 5u);
    for (std::size_t i = 0; i < s.states.size(); ++i) {
      const ordo::TrajectoryState& state = s.states[i];
      const Eigen::VectorXcd ev = dense_eigenvalues(*p.system, state.t, state.y);
      const Real lambda_max = ev.cwiseAbs().maxCoeff();
      const bool grows = ev.real().maxCoeff() > ordo::physics_growth_floor * lambda_max;
      BOOST_TEST_CONTEXT(scene.name << " t " << state.t) {
        BOOST_TEST(state.physics_grows == grows);
        if (grows) {
          ++growing_states;
          continue;
        }
        for (std::size_t m = 0; m < methods.size(); ++m) {
          const auto stepper = ordo::make_stepper(methods[m]);
          const Real strict = dense_limit(*stepper, ev, 0);
          const Real resolved = dense_limit(*stepper, ev, ordo::growth_tolerance);
          const auto& growth = s.methods[m].state_growth[i];
          BOOST_TEST_CONTEXT(methods[m] << " strict " << strict << " resolved " << resolved) {
            BOOST_REQUIRE(growth.has_value());
            ++resolution_checks;
            if (resolved <= 1.05 * strict) {
              BOOST_TEST(*growth == strict, boost::test_tools::tolerance(0.05));
              ++strict_checks;
            } else {
              BOOST_TEST(*growth >= 0.95 * strict);
              BOOST_TEST(*growth <= 1.05 * resolved);
              BOOST_TEST_MESSAGE(scene.name << " t " << state.t << " " << methods[m]
                                            << ": below resolution, strict limit " << strict
                                            << ", growth_h_max " << *growth);
            }
          }
        }
      }
    }
  }
  BOOST_TEST_MESSAGE("strict " << strict_checks << ", resolution " << resolution_checks
                               << ", growing states " << growing_states);
  BOOST_TEST(strict_checks >= resolution_checks / 2);  // the exception stays the exception
}
