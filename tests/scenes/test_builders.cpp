// SPDX-License-Identifier: BSD-3-Clause
// The built-in scenes: particle, spring and pin counts, masses and rest lengths exactly as
// docs/problems.md (and docs/scenes.md for softbody) define them, and their --param handling.
#define BOOST_TEST_MODULE builders
#include "ordo/scenes/builders.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <string>

#include <boost/test/unit_test.hpp>

#include "ordo/core/errors.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/scenes/mass_spring.hpp"

namespace {

using ordo::Index;
using ordo::Real;
using ordo::Vector;
using ordo::Vector3;
constexpr Real eps = std::numeric_limits<Real>::epsilon();

Real length(const ordo::Scene& s, const ordo::Spring& sp) {
  return (s.particles[static_cast<std::size_t>(sp.b)].position -
          s.particles[static_cast<std::size_t>(sp.a)].position)
      .norm();
}

/// Number of springs whose rest length is `rest` (to a few ulps).
Index springs_with_rest(const ordo::Scene& s, Real rest) {
  Index n = 0;
  for (const auto& sp : s.springs) n += std::abs(sp.rest - rest) <= 4 * eps * rest ? 1 : 0;
  return n;
}

/// max over springs of |rest - scale * initial length| / rest.
Real rest_mismatch(const ordo::Scene& s, Real scale) {
  Real worst = 0;
  for (const auto& sp : s.springs) {
    worst = std::max(worst, std::abs(sp.rest - scale * length(s, sp)) / sp.rest);
  }
  return worst;
}

bool all_springs_have(const ordo::Scene& s, Real k, Real c) {
  for (const auto& sp : s.springs) {
    if (sp.k != k || sp.damping != c) return false;
  }
  return true;
}

std::string input_error_of(const std::string& name, const ordo::ParamMap& params) {
  try {
    ordo::make_problem(name, params);
  } catch (const ordo::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

/// max over free particles of |a - g| at the initial state (springs at rest length).
Real deviation_from_free_fall(const ordo::Scene& scene) {
  const ordo::MassSpringSystem sys(scene);
  Vector f(sys.size());
  sys.rhs(0, sys.initial_state(), f);
  Real worst = 0;
  for (Index i = 0; i < sys.free_count(); ++i) {
    worst = std::max(worst, (f.segment<3>(sys.dofs() + 3 * i) - scene.gravity).norm());
  }
  return worst;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(builders)

BOOST_AUTO_TEST_CASE(cloth_has_the_particles_springs_and_pins_of_problems_md) {
  for (const Index n : {2, 3, 5, 8}) {
    for (const bool bend : {false, true}) {
      const ordo::Scene s = ordo::make_cloth({n, 200.0, 0.03, bend, 0.0});
      const Real L = 1.0 / static_cast<Real>(n - 1);
      BOOST_TEST_CONTEXT("N = " << n << ", bend = " << bend) {
        BOOST_TEST(s.particles.size() == static_cast<std::size_t>(n * n));
        BOOST_TEST(s.pinned_count() == 2);
        BOOST_TEST(s.particles[static_cast<std::size_t>((n - 1) * n)].pinned);  // (0, N-1)
        BOOST_TEST(s.particles[static_cast<std::size_t>(n * n - 1)].pinned);    // (N-1, N-1)
        BOOST_TEST(
            (s.particles[static_cast<std::size_t>((n - 1) * n)].position - Vector3(0.0, 1.0, 0.0))
                .norm() == 0.0);
        BOOST_TEST(
            (s.particles[static_cast<std::size_t>(n * n - 1)].position - Vector3(1.0, 1.0, 0.0))
                .norm() == 0.0);
        const Index structural = 2 * n * (n - 1);
        const Index shear = 2 * (n - 1) * (n - 1);
        const Index bending = bend ? 2 * n * (n - 2) : 0;
        BOOST_TEST(static_cast<Index>(s.springs.size()) == structural + shear + bending);
        BOOST_TEST(springs_with_rest(s, L) == structural);
        BOOST_TEST(springs_with_rest(s, L * std::sqrt(2.0)) == shear);
        BOOST_TEST(springs_with_rest(s, 2 * L) == bending);
        BOOST_TEST(rest_mismatch(s, 1.0) <= 4 * eps);
        BOOST_TEST(all_springs_have(s, 200.0, 0.03));
        for (const auto& p : s.particles) {
          BOOST_TEST(p.mass == 1.0 / static_cast<Real>(n * n));
          BOOST_TEST(p.position[2] == 0.0);
          BOOST_TEST(p.velocity.norm() == 0.0);
        }
        BOOST_TEST((s.gravity - Vector3(0.0, 0.0, -9.81)).norm() == 0.0);
        BOOST_TEST(s.drag == 0.0);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(cloth_particle_index_is_j_n_plus_i) {
  const Index n = 4;
  const ordo::Scene s = ordo::make_cloth({n, 1e3, 0.01, false, 0.0});
  const Real L = 1.0 / 3.0;
  for (Index j = 0; j < n; ++j) {
    for (Index i = 0; i < n; ++i) {
      const Vector3 x = s.particles[static_cast<std::size_t>(j * n + i)].position;
      BOOST_TEST((x - Vector3(static_cast<Real>(i) * L, static_cast<Real>(j) * L, 0.0)).norm() ==
                 0.0);
    }
  }
}

BOOST_AUTO_TEST_CASE(membrane_pins_its_boundary_and_scales_rest_lengths_by_tension) {
  for (const Index n : {3, 4, 7}) {
    for (const Real tension : {1.0, 0.9, 1.2}) {
      const ordo::Scene s = ordo::make_membrane({n, 500.0, 0.02, tension, 0.0});
      BOOST_TEST_CONTEXT("N = " << n << ", tension = " << tension) {
        BOOST_TEST(s.particles.size() == static_cast<std::size_t>(n * n));
        BOOST_TEST(s.pinned_count() == 4 * (n - 1));
        for (Index j = 0; j < n; ++j) {
          for (Index i = 0; i < n; ++i) {
            const bool boundary = i == 0 || j == 0 || i == n - 1 || j == n - 1;
            BOOST_TEST(s.particles[static_cast<std::size_t>(j * n + i)].pinned == boundary);
          }
        }
        BOOST_TEST(static_cast<Index>(s.springs.size()) == 2 * n * (n - 1) + 2 * (n - 1) * (n - 1));
        BOOST_TEST(rest_mismatch(s, tension) <= 4 * eps);
        BOOST_TEST(all_springs_have(s, 500.0, 0.02));
        for (const auto& p : s.particles) BOOST_TEST(p.mass == 1.0 / static_cast<Real>(n * n));
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(rope_has_n_particles_one_pin_and_neighbour_springs) {
  for (const Index n : {2, 5, 20}) {
    const ordo::Scene s = ordo::make_rope({n, 300.0, 0.05, 0.0});
    const Real L = 1.0 / static_cast<Real>(n - 1);
    BOOST_TEST_CONTEXT("N = " << n) {
      BOOST_TEST(s.particles.size() == static_cast<std::size_t>(n));
      BOOST_TEST(s.pinned_count() == 1);
      BOOST_TEST(s.particles[0].pinned);
      BOOST_TEST(s.springs.size() == static_cast<std::size_t>(n - 1));
      for (Index i = 0; i < n; ++i) {
        const auto& p = s.particles[static_cast<std::size_t>(i)];
        BOOST_TEST((p.position - Vector3(static_cast<Real>(i) * L, 0.0, 0.0)).norm() == 0.0);
        BOOST_TEST(p.mass == 1.0 / static_cast<Real>(n));
      }
      for (Index i = 0; i + 1 < n; ++i) {
        const auto& sp = s.springs[static_cast<std::size_t>(i)];
        BOOST_TEST(sp.a == i);
        BOOST_TEST(sp.b == i + 1);
        BOOST_TEST(sp.rest == L);
      }
      BOOST_TEST(all_springs_have(s, 300.0, 0.05));
    }
  }
}

BOOST_AUTO_TEST_CASE(softbody_has_the_lattice_springs_of_scenes_md) {
  for (const Index n : {2, 3, 4}) {
    const ordo::Scene s = ordo::make_softbody({n, 700.0, 0.04, 0.0});
    const Real L = 1.0 / static_cast<Real>(n - 1);
    BOOST_TEST_CONTEXT("N = " << n) {
      BOOST_TEST(s.particles.size() == static_cast<std::size_t>(n * n * n));
      BOOST_TEST(s.pinned_count() == n * n);
      for (const auto& p : s.particles) {
        BOOST_TEST(p.pinned == (p.position[2] == 1.0));
        BOOST_TEST(p.mass == 1.0 / static_cast<Real>(n * n * n));
      }
      const Index structural = 3 * n * n * (n - 1);
      const Index face = 6 * n * (n - 1) * (n - 1);
      const Index body = 4 * (n - 1) * (n - 1) * (n - 1);
      BOOST_TEST(static_cast<Index>(s.springs.size()) == structural + face + body);
      BOOST_TEST(springs_with_rest(s, L) == structural);
      BOOST_TEST(springs_with_rest(s, L * std::sqrt(2.0)) == face);
      BOOST_TEST(springs_with_rest(s, L * std::sqrt(3.0)) == body);
      BOOST_TEST(rest_mismatch(s, 1.0) <= 4 * eps);
      BOOST_TEST(all_springs_have(s, 700.0, 0.04));
    }
  }
}

BOOST_AUTO_TEST_CASE(scenes_at_rest_feel_only_gravity) {
  // Every spring starts at its rest length, so a = g up to the rounding of |d| - r: each spring
  // adds at most k * 4 eps L / m, below 1e-8 here.
  BOOST_TEST(deviation_from_free_fall(ordo::make_cloth({6, 1e3, 0.01, true, 0.0})) <= 1e-8);
  BOOST_TEST(deviation_from_free_fall(ordo::make_rope({20, 1e3, 0.01, 0.0})) <= 1e-8);
  BOOST_TEST(deviation_from_free_fall(ordo::make_membrane({6, 1e3, 0.01, 1.0, 0.0})) <= 1e-8);
  BOOST_TEST(deviation_from_free_fall(ordo::make_softbody({4, 1e3, 0.01, 0.0})) <= 1e-8);
}

BOOST_AUTO_TEST_CASE(prestretched_membrane_is_in_plane_equilibrium_with_transverse_stiffness) {
  // Tension 0.8: every spring is stretched by the same factor, so the in-plane pulls cancel at
  // every free particle (a = g). Lifting the centre (2, 2) of N = 5 by delta, its 8 springs
  // (4 structural, 4 shear, rest r = 0.8 l0) pull back with k (l - r) delta / l each, to first
  // order k (1 - 0.8) delta: F_z = -8 k 0.2 delta, relative error O(delta^2 / L^2) = 2e-7.
  const Real k = 1e3;
  const Real delta = 1e-4;
  const ordo::Scene s = ordo::make_membrane({5, k, 0.0, 0.8, 0.0});
  const ordo::MassSpringSystem sys(s);
  BOOST_TEST(deviation_from_free_fall(s) <= 1e-9);
  Vector y = sys.initial_state();
  const Index centre = sys.slot(2 * 5 + 2);
  y[3 * centre + 2] = delta;
  Vector f(sys.size());
  sys.rhs(0, y, f);
  const Real m = 1.0 / 25;
  const Real az = f[sys.dofs() + 3 * centre + 2] - s.gravity[2];
  BOOST_TEST(std::abs(az - (-8 * k * 0.2 * delta / m)) <= 1e-5 * std::abs(az));
  // At tension 1 the first-order stiffness vanishes: the force is O(delta^3).
  const ordo::MassSpringSystem slack(ordo::make_membrane({5, k, 0.0, 1.0, 0.0}));
  slack.rhs(0, y, f);
  BOOST_TEST(std::abs(f[slack.dofs() + 3 * centre + 2] - s.gravity[2]) <= 1e-4 * std::abs(az));
}

BOOST_AUTO_TEST_CASE(scene_problems_have_the_defaults_of_problems_md) {
  using Params = std::map<std::string, Real>;
  const auto cloth = ordo::make_problem("cloth");
  BOOST_TEST(
      (cloth.params == Params{{"N", 32}, {"k", 1e3}, {"c", 0.01}, {"bend", 0}, {"drag", 0}}));
  BOOST_TEST(cloth.y0.size() == 6 * (32 * 32 - 2));
  BOOST_TEST((cloth.measure == ordo::ErrorMeasure::particle_position));
  BOOST_TEST(cloth.t0 == 0.0);
  BOOST_TEST(cloth.t_end == 1.0);
  BOOST_TEST((cloth.exact == nullptr));
  BOOST_TEST(std::string(cloth.system->name()) == "cloth");
  const auto membrane = ordo::make_problem("membrane");
  BOOST_TEST(
      (membrane.params == Params{{"N", 32}, {"k", 1e3}, {"c", 0.01}, {"tension", 1}, {"drag", 0}}));
  BOOST_TEST(membrane.y0.size() == 6 * 30 * 30);
  const auto rope = ordo::make_problem("rope");
  BOOST_TEST((rope.params == Params{{"N", 20}, {"k", 1e3}, {"c", 0.01}, {"drag", 0}}));
  BOOST_TEST(rope.y0.size() == 6 * 19);
  const auto soft = ordo::make_problem("softbody");
  BOOST_TEST((soft.params == Params{{"N", 6}, {"k", 1e3}, {"c", 0.01}, {"drag", 0}}));
  BOOST_TEST(soft.y0.size() == 6 * 6 * 6 * 5);
  for (const auto* p : {&cloth, &membrane, &rope, &soft}) {
    BOOST_TEST(p->system->has_jacobian());
    BOOST_TEST(p->system->has_split());
    BOOST_TEST(p->system->is_second_order());
    BOOST_TEST(p->system->acceleration_depends_on_velocity());  // c = 0.01 > 0
  }
}

BOOST_AUTO_TEST_CASE(scene_parameters_reach_the_scene) {
  const auto p = ordo::make_problem(
      "cloth", {{"N", "4"}, {"k", "250"}, {"c", "0"}, {"bend", "1"}, {"drag", "0.5"}});
  const auto& sys = dynamic_cast<const ordo::MassSpringSystem&>(*p.system);
  BOOST_TEST(sys.scene().particles.size() == 16u);
  BOOST_TEST(sys.scene().springs.size() == static_cast<std::size_t>(24 + 18 + 16));
  BOOST_TEST(all_springs_have(sys.scene(), 250.0, 0.0));
  BOOST_TEST(sys.scene().drag == 0.5);
  const auto m = ordo::make_problem("membrane", {{"N", "3"}, {"tension", "0.5"}, {"c", "0"}});
  BOOST_TEST(m.y0.size() == 6);  // one free particle
  BOOST_TEST(!m.system->acceleration_depends_on_velocity());
}

BOOST_AUTO_TEST_CASE(bad_scene_parameters_are_input_errors_naming_the_flag) {
  BOOST_TEST(input_error_of("cloth", {{"N", "1"}}) ==
             "params.N: expected an integer in [2, 2048], got '1'");
  BOOST_TEST(input_error_of("cloth", {{"N", "2.5"}}) ==
             "params.N: expected an integer in [2, 2048], got '2.5'");
  BOOST_TEST(input_error_of("cloth", {{"N", "many"}}) ==
             "params.N: expected an integer in [2, 2048], got 'many'");
  BOOST_TEST(input_error_of("membrane", {{"N", "2"}}) ==
             "params.N: expected an integer in [3, 2048], got '2'");
  BOOST_TEST(input_error_of("softbody", {{"N", "129"}}) ==
             "params.N: expected an integer in [2, 128], got '129'");
  BOOST_TEST(input_error_of("rope", {{"N", "0"}}) ==
             "params.N: expected an integer in [2, 1000000], got '0'");
  BOOST_TEST(input_error_of("rope", {{"k", "0"}}) == "params.k: expected a number > 0, got '0'");
  BOOST_TEST(input_error_of("softbody", {{"c", "-1"}}) ==
             "params.c: expected a number >= 0, got '-1'");
  BOOST_TEST(input_error_of("cloth", {{"bend", "2"}}) == "params.bend: expected 0 or 1, got '2'");
  BOOST_TEST(input_error_of("membrane", {{"tension", "0"}}) ==
             "params.tension: expected a number > 0, got '0'");
  BOOST_TEST(input_error_of("rope", {{"drag", "-0.1"}}) ==
             "params.drag: expected a number >= 0, got '-0.1'");
  BOOST_TEST(
      input_error_of("membrane", {{"bend", "1"}}) ==
      "params.bend: unknown parameter of problem 'membrane' (known: N, k, c, tension, drag)");
  BOOST_TEST(input_error_of("rope", {{"n", "5"}}) ==
             "params.n: unknown parameter of problem 'rope' (known: N, k, c, drag)");
}

BOOST_AUTO_TEST_CASE(builders_reject_parameters_out_of_range) {
  BOOST_CHECK_THROW(ordo::make_cloth({1, 1e3, 0.01, false, 0.0}), std::invalid_argument);
  BOOST_CHECK_THROW(ordo::make_membrane({2, 1e3, 0.01, 1.0, 0.0}), std::invalid_argument);
  BOOST_CHECK_THROW(ordo::make_membrane({4, 1e3, 0.01, 0.0, 0.0}), std::invalid_argument);
  BOOST_CHECK_THROW(ordo::make_rope({5, -1.0, 0.01, 0.0}), std::invalid_argument);
  BOOST_CHECK_THROW(ordo::make_softbody({3, 1e3, -0.01, 0.0}), std::invalid_argument);
  BOOST_CHECK_THROW(ordo::make_softbody({3, 1e3, 0.01, -1.0}), std::invalid_argument);
}

BOOST_AUTO_TEST_SUITE_END()
