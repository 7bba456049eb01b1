// SPDX-License-Identifier: BSD-3-Clause
// Jacobians whose pattern follows the state (OdeSystem::jacobian_pattern_varies()): every
// implicit path (ordo's NewtonSystem with dense, klu, reduced-klu, reduced-cg; SUNDIALS' dense,
// klu, reduced solvers and block-Jacobi GMRES) must rebuild its pattern and re-analyse when the
// key changes, count the changes, and reach the exact solution. The system is the smallest
// contact problem with a closed form: two unit masses on a line, radius 1/2 each, an undamped
// contact spring k (overlap d = 1 - (x1 - x0) > 0) whose coupling entries exist only in contact.
#define BOOST_TEST_MODULE varying_pattern
#include <Eigen/Dense>
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "ordo/core/errors.hpp"
#include "ordo/core/ode_system.hpp"
#include "ordo/integrate/run.hpp"
#include "ordo/linear/newton_system.hpp"
#include "ordo/methods/registry.hpp"

using ordo::Index;
using ordo::Real;
using ordo::Vector;

namespace {

constexpr Real k_contact = 400;  // omega = sqrt(2 k) = 28.3: a contact of pi/omega = 0.111 s

/// y = [x0, x1, v0, v1]; a0 = -k d, a1 = k d while d = 1 - (x1 - x0) > 0.
class TwoBallLine final : public ordo::SecondOrderSystem {
 public:
  Index dofs() const override { return 2; }
  std::string_view name() const override { return "two-ball-line"; }
  static Real overlap(ordo::ConstVectorRef y) { return 1 - (y[1] - y[0]); }
  static bool touching(ordo::ConstVectorRef y) { return overlap(y) > 0; }
  void acceleration(Real, ordo::ConstVectorRef x, ordo::ConstVectorRef,
                    ordo::VectorRef a) const override {
    const Real d = std::max<Real>(0, 1 - (x[1] - x[0]));
    a[0] = -k_contact * d;
    a[1] = k_contact * d;
  }
  bool acceleration_depends_on_velocity() const override { return false; }

  bool has_jacobian() const override { return true; }
  bool has_acceleration_jacobian() const override { return true; }
  bool jacobian_pattern_varies() const override { return true; }
  std::uint64_t jacobian_pattern_key(Real, ordo::ConstVectorRef y) const override {
    return touching(y) ? 1 : 0;
  }
  /// The pattern at rest (apart): dx/dt = v and K's diagonal.
  void jacobian_pattern(ordo::SparseMatrix& J) const override { full_pattern(false, J); }
  void jacobian_pattern_at(Real, ordo::ConstVectorRef y, ordo::SparseMatrix& J) const override {
    full_pattern(touching(y), J);
  }
  void jacobian(Real, ordo::ConstVectorRef y, ordo::SparseMatrix& J) const override {
    require(J, touching(y) ? 6 : 4);
    const Real s = touching(y) ? k_contact : 0;
    J.coeffRef(2, 0) = -s;
    J.coeffRef(3, 1) = -s;
    if (touching(y)) {
      J.coeffRef(3, 0) = s;
      J.coeffRef(2, 1) = s;
    }
  }
  void acceleration_jacobian_pattern(ordo::SparseMatrix& K, ordo::SparseMatrix& C) const override {
    blocks(false, K, C);
  }
  void acceleration_jacobian_pattern_at(Real, ordo::ConstVectorRef y, ordo::SparseMatrix& K,
                                        ordo::SparseMatrix& C) const override {
    blocks(touching(y), K, C);
  }
  void acceleration_jacobian(Real, ordo::ConstVectorRef y, ordo::SparseMatrix& K,
                             ordo::SparseMatrix& C) const override {
    require(K, touching(y) ? 4 : 2);
    const Real s = touching(y) ? k_contact : 0;
    K.coeffRef(0, 0) = -s;
    K.coeffRef(1, 1) = -s;
    if (touching(y)) {
      K.coeffRef(1, 0) = s;
      K.coeffRef(0, 1) = s;
    }
    (void)C;
  }

 private:
  static void require(const ordo::SparseMatrix& M, Index nnz) {
    if (M.nonZeros() != nnz) throw std::invalid_argument("two-ball-line: not the pattern at y");
  }
  using Entries = std::vector<std::pair<Index, Index>>;
  /// An n x n compressed pattern: ones at `ones` (dx/dt = v), zeros at `coupling`, and at
  /// `contact` too when in contact.
  static ordo::SparseMatrix pattern(Index n, const Entries& ones, const Entries& coupling,
                                    const Entries& contact, bool touching) {
    ordo::SparseMatrix P(n, n);
    for (const auto& [i, j] : ones) P.insert(i, j) = 1;
    for (const auto& [i, j] : coupling) P.insert(i, j) = 0;
    if (touching)
      for (const auto& [i, j] : contact) P.insert(i, j) = 0;
    P.makeCompressed();
    return P;
  }
  static void full_pattern(bool contact, ordo::SparseMatrix& J) {
    J = pattern(4, {{0, 2}, {1, 3}}, {{2, 0}, {3, 1}}, {{3, 0}, {2, 1}}, contact);
  }
  static void blocks(bool contact, ordo::SparseMatrix& K, ordo::SparseMatrix& C) {
    K = pattern(2, {}, {{0, 0}, {1, 1}}, {{1, 0}, {0, 1}}, contact);
    C = ordo::SparseMatrix(2, 2);
    C.makeCompressed();
  }
};

/// Start: x = (-1, 1), v = (1, -1); contact from t = 0.5 for pi/omega; the velocities swap.
Vector initial_state() { return Vector{{-1.0, 1.0, 1.0, -1.0}}; }

Vector exact_state(Real t) {
  const Real omega = std::sqrt(2 * k_contact);
  const Real t_contact = 0.5;
  const Real t_apart = t_contact + std::numbers::pi / omega;
  BOOST_REQUIRE(t > t_apart);
  const Real s = t - t_apart;  // the balls at distance 1 again, moving apart at speed 1 each
  return Vector{{-0.5 - s, 0.5 + s, -1.0, 1.0}};
}

}  // namespace

BOOST_AUTO_TEST_SUITE(varying_pattern)

// Every implicit method and linear solver that builds a pattern follows the contact: the final
// state matches the closed form within 1e-3 (measured: the first-order methods at h = 1e-5 are
// at 4.4e-4, the others at h = 1e-4 below 1e-6; the adaptive ones at rtol 1e-10 below 5e-7;
// radau5 was at 2.5e-4 here, and 1.2e-1 at rtol 1e-6, until its first Newton iteration stopped
// being accepted on a near-zero inherited contraction: docs/methods.md), and the pattern
// changed (contact begins, ends) where one is used. The same runs with the superset pattern
// fixed were bit-identical when this test was written.
BOOST_AUTO_TEST_CASE(every_implicit_path_follows_the_contact) {
  const TwoBallLine sys;
  const Real t_end = 1.0;
  const Vector expected = exact_state(t_end);
  int checked = 0;
  for (const ordo::MethodInfo& info : ordo::methods()) {
    if (info.linsols.empty() || !ordo::applies_to(info, sys)) continue;
    for (const ordo::LinearSolver linsol : info.linsols) {
      if (linsol == ordo::LinearSolver::band) continue;  // refused: checked below
      ordo::IntegratorOptions options;
      options.linsol = linsol;
      options.h = info.order == 1 ? 1e-5 : 1e-4;
      options.rtol = 1e-10;  // (radau5 alone: 8e-11 with rtol 1e-10, 3.9e-7 with 1e-6)
      options.atol = 1e-12;
      if (linsol == ordo::LinearSolver::gmres)
        options.sundials.preconditioner = ordo::Preconditioner::block_jacobi;
      const std::string what = info.name + " --linsol " + std::string(ordo::to_string(linsol));
      std::unique_ptr<ordo::Integrator> integrator;
      try {
        integrator = ordo::make_integrator(info.name, ordo::options_for(info, options));
      } catch (const ordo::OptionError&) {
        continue;  // a combination the method refuses (e.g. gmres without SUNDIALS)
      }
      integrator->init(sys, 0, initial_state());
      ordo::run_to(*integrator, t_end);
      const Real error = (integrator->state() - expected).cwiseAbs().maxCoeff();
      BOOST_TEST(error <= 1e-3, what << ": error " << error);
      const auto stats = integrator->stats();
      // Every run evaluates J in contact (the contact is stiff for its steps) and apart.
      BOOST_TEST(stats.pattern_changes >= 1, what << ": " << stats.pattern_changes);
      BOOST_TEST(stats.pattern_changes < stats.jac_evals, what);
      ++checked;
    }
  }
  BOOST_TEST(checked >= 10);  // SUNDIALS and hand-written methods, several solvers each
}

// NewtonSystem on its own: set up apart, then in contact; the solve matches a dense solve of
// I - gamma J at each state, and exactly one pattern change is counted.
BOOST_AUTO_TEST_CASE(newton_system_rebuilds_once_per_change) {
  const TwoBallLine sys;
  const Vector apart = initial_state();
  Vector touching = apart;
  touching[0] = -0.4;
  touching[1] = 0.4;  // overlap 0.2
  const Vector r{{0.3, -0.2, 0.5, 0.1}};
  for (const auto kind : {ordo::LinearSolver::dense, ordo::LinearSolver::klu,
                          ordo::LinearSolver::reduced_klu, ordo::LinearSolver::reduced_cg}) {
    ordo::NewtonSystem newton(sys, kind);
    for (const Vector* y : std::initializer_list<const Vector*>{&apart, &touching, &touching}) {
      const Real gamma = 0.01;
      BOOST_TEST(newton.setup(0, *y, gamma));
      Vector dy(4);
      BOOST_TEST(newton.solve(r, dy, gamma, 1e-14));
      ordo::SparseMatrix J;
      sys.jacobian_pattern_at(0, *y, J);
      sys.jacobian(0, *y, J);
      const Eigen::MatrixXd M = Eigen::MatrixXd::Identity(4, 4) - gamma * Eigen::MatrixXd(J);
      const Vector expected = M.partialPivLu().solve(r);
      BOOST_TEST((dy - expected).norm() <= 1e-12 * expected.norm(), ordo::to_string(kind));
    }
    BOOST_TEST(newton.stats().pattern_changes == 1, ordo::to_string(kind));
  }
}

BOOST_AUTO_TEST_CASE(band_is_refused_with_a_reason) {
  const TwoBallLine sys;
  ordo::IntegratorOptions options;
  options.linsol = ordo::LinearSolver::band;
  auto integrator = ordo::make_integrator("cvode-bdf", options);
  try {
    integrator->init(sys, 0, initial_state());
    BOOST_FAIL("band accepted a pattern that follows the state");
  } catch (const ordo::OptionError& e) {
    BOOST_TEST(std::string(e.what()).find("follows its state") != std::string::npos, e.what());
  }
}

BOOST_AUTO_TEST_SUITE_END()
