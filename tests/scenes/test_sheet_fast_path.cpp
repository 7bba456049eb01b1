// SPDX-License-Identifier: BSD-3-Clause
// The stencil-run force path of MassSpringSystem against the general spring-list path: the same
// rhs, acceleration and implicit part to round-off on every built-in scene (damped or not, with
// or without drag, bend springs, pre-stretched membranes), on sheets whose springs come in any
// order with either end first (as a scene file may list them), and on irregular scenes that
// must fall back to the general loop.
#define BOOST_TEST_MODULE sheet_fast_path
#include "ordo/scenes/mass_spring.hpp"

#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <random>
#include <string>
#include <utility>

#include "ordo/scenes/builders.hpp"

namespace {

using namespace ordo;

/// A state near y0 with every position and velocity perturbed (so that springs are stretched,
/// compressed and moving in every direction).
Vector perturbed_state(const MassSpringSystem& sys, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<Real> u(-1.0, 1.0);
  Vector y = sys.initial_state();
  const Index n3 = sys.dofs();
  const Real spacing = 1.0 / std::max<Real>(1.0, std::sqrt(static_cast<Real>(sys.free_count())));
  for (Index i = 0; i < n3; ++i) {
    y[i] += 0.2 * spacing * u(rng);
    y[n3 + i] = u(rng);
  }
  return y;
}

/// max |a - b| relative to the largest |b| (forces reach k |stretch| / m).
Real relative_difference(const Vector& a, const Vector& b) {
  return (a - b).lpNorm<Eigen::Infinity>() / std::max(1.0, b.lpNorm<Eigen::Infinity>());
}

/// Both paths on one scene: rhs, acceleration and rhs_implicit agree to round-off.
/// @return the fraction of free-free springs the fast path evaluates as stencil runs.
Real check_paths_agree(const Scene& scene, const std::string& what) {
  const MassSpringSystem fast(scene, "fast", ForcePath::automatic);
  const MassSpringSystem general(scene, "general", ForcePath::general);
  BOOST_TEST(general.stencil_springs() == 0);
  const Vector y = perturbed_state(fast, 7);
  const Index n = fast.size();
  Vector f1(n), f2(n);
  fast.rhs(0.0, y, f1);
  general.rhs(0.0, y, f2);
  BOOST_TEST(relative_difference(f1, f2) <= 1e-13, what << " rhs: " << relative_difference(f1, f2));
  fast.rhs_implicit(0.0, y, f1);
  general.rhs_implicit(0.0, y, f2);
  BOOST_TEST(relative_difference(f1, f2) <= 1e-13, what << " rhs_implicit");
  const Index n3 = fast.dofs();
  Vector a1(n3), a2(n3);
  fast.acceleration(0.0, y.head(n3), y.tail(n3), a1);
  general.acceleration(0.0, y.head(n3), y.tail(n3), a2);
  BOOST_TEST(relative_difference(a1, a2) <= 1e-13, what << " acceleration");
  BOOST_TEST(fast.energy(0.0, y) == general.energy(0.0, y));

  Index free_free = 0;
  for (const Spring& s : scene.springs) {
    free_free += (fast.slot(s.a) >= 0 && fast.slot(s.b) >= 0) ? 1 : 0;
  }
  return free_free > 0 ? static_cast<Real>(fast.stencil_springs()) / static_cast<Real>(free_free)
                       : 1.0;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(sheet_fast_path)

BOOST_AUTO_TEST_CASE(membrane_paths_agree_and_almost_all_springs_are_stencils) {
  for (const Index n : {3, 4, 7, 16, 33}) {
    for (const Real c : {0.0, 0.01}) {
      for (const Real drag : {0.0, 0.3}) {
        MembraneParams p;
        p.n = n;
        p.c = c;
        p.drag = drag;
        p.tension = 0.9;
        const std::string what = "membrane N=" + std::to_string(n) + " c=" + std::to_string(c) +
                                 " drag=" + std::to_string(drag);
        const Real fraction = check_paths_agree(make_membrane(p), what);
        if (n >= 16) BOOST_TEST(fraction >= 0.99, what << ": stencil fraction " << fraction);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(cloth_paths_agree_with_and_without_bend_springs) {
  for (const Index n : {2, 5, 16, 32}) {
    for (const bool bend : {false, true}) {
      for (const Real c : {0.0, 0.02}) {
        ClothParams p;
        p.n = n;
        p.bend = bend;
        p.c = c;
        p.drag = c > 0 ? 0.1 : 0.0;
        const std::string what = "cloth N=" + std::to_string(n) + (bend ? " bend" : "");
        const Real fraction = check_paths_agree(make_cloth(p), what);
        if (n >= 16) BOOST_TEST(fraction >= 0.95, what << ": stencil fraction " << fraction);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(rope_and_softbody_paths_agree) {
  check_paths_agree(make_rope({50, 1e3, 0.01, 0.0}), "rope");
  check_paths_agree(make_softbody({5, 1e3, 0.01, 0.2}), "softbody");
}

BOOST_AUTO_TEST_CASE(shuffled_and_flipped_springs_still_form_runs) {
  // A scene file may list the springs in any order and either end first.
  Scene scene = make_cloth({24, 1e3, 0.01, true, 0.0});
  std::mt19937 rng(3);
  std::shuffle(scene.springs.begin(), scene.springs.end(), rng);
  for (std::size_t s = 0; s < scene.springs.size(); s += 2) {
    std::swap(scene.springs[s].a, scene.springs[s].b);
  }
  const Real fraction = check_paths_agree(scene, "shuffled cloth");
  BOOST_TEST(fraction >= 0.95);
}

BOOST_AUTO_TEST_CASE(irregular_scenes_use_the_general_loop) {
  // Every spring with its own stiffness: no two springs share a family, no run.
  Scene scene = make_membrane({12, 1e3, 0.01, 1.0, 0.0});
  for (std::size_t s = 0; s < scene.springs.size(); ++s) {
    scene.springs[s].k = 1e3 + static_cast<Real>(s);
  }
  const Real fraction = check_paths_agree(scene, "irregular membrane");
  BOOST_TEST(fraction == 0.0);
  // Mixed: one row of the sheet with other stiffness splits runs but stays correct.
  Scene mixed = make_cloth({10, 1e3, 0.01, false, 0.0});
  for (Spring& s : mixed.springs) {
    if (s.a % 10 == 4) s.k = 2e3;
  }
  check_paths_agree(mixed, "mixed cloth");
}

BOOST_AUTO_TEST_CASE(the_fast_path_matches_the_jacobian) {
  // The Jacobian is built from the spring lists, not the runs: it must still be the Jacobian of
  // the fast rhs (checked on one column against a central difference).
  const MassSpringSystem sys(make_membrane({6, 1e3, 0.01, 0.9, 0.2}));
  const Vector y = perturbed_state(sys, 11);
  SparseMatrix J;
  sys.jacobian_pattern(J);
  sys.jacobian(0.0, y, J);
  const Index n = sys.size();
  Vector fp(n), fm(n);
  for (const Index j : {Index(0), n / 2 + 1}) {
    Vector yp = y, ym = y;
    const Real h = 1e-6;
    yp[j] += h;
    ym[j] -= h;
    sys.rhs(0.0, yp, fp);
    sys.rhs(0.0, ym, fm);
    const Vector fd = (fp - fm) / (2 * h);
    const Vector col = Eigen::MatrixXd(J).col(j);
    BOOST_TEST(relative_difference(fd, col) <= 1e-5, "column " << j);
  }
}

BOOST_AUTO_TEST_SUITE_END()
