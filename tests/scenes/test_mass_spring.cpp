// SPDX-License-Identifier: BSD-3-Clause
// MassSpringSystem: forces against the formula, the analytic Jacobian and the implicit Jacobian
// against central differences on perturbed damped scenes, the IMEX split, momentum and energy
// balances, terms that must be absent, and no allocation in the right-hand side.
#define BOOST_TEST_MODULE mass_spring
#include "ordo/scenes/mass_spring.hpp"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>

#include <boost/test/unit_test.hpp>

#include "ordo/scenes/builders.hpp"
#include "scene_checks.hpp"

// Counting global operator new: rhs() must not allocate (std::vector, std::string, ...). Eigen's
// fixed-size types never allocate and the library uses no dynamic Eigen temporaries in rhs().
namespace {
std::atomic<long> allocations{0};
}  // namespace
// GCC 12 at -O2 (the asan preset) inlines these into Boost.Test's code and reports their free()
// of memory from operator new as -Wmismatched-new-delete: a false positive, since this operator
// new allocates with malloc.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  ++allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace {

using ordo::Index;
using ordo::Real;
using ordo::Vector;
using ordo::Vector3;
constexpr Real eps = std::numeric_limits<Real>::epsilon();

/// The scene's state perturbed: positions by up to `dx` per coordinate, velocities set to up to
/// `dv`, from a fixed seed (the test is deterministic).
Vector perturbed_state(const ordo::MassSpringSystem& sys, Real dx, Real dv, unsigned seed = 42) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<Real> u(-1.0, 1.0);
  Vector y = sys.initial_state();
  const Index n3 = sys.dofs();
  for (Index i = 0; i < n3; ++i) y[i] += dx * u(gen);
  for (Index i = 0; i < n3; ++i) y[n3 + i] = dv * u(gen);
  return y;
}

/// Two free particles of masses 2 and 3 and one spring, no gravity.
ordo::Scene two_particles(Real k, Real rest, Real c) {
  ordo::Scene s;
  s.gravity = Vector3::Zero();
  s.particles.resize(2);
  s.particles[0].position = Vector3(0.0, 0.0, 0.0);
  s.particles[0].velocity = Vector3(0.1, -0.2, 0.3);
  s.particles[0].mass = 2;
  s.particles[1].position = Vector3(0.3, 0.4, 1.2);  // |d| = 1.3
  s.particles[1].velocity = Vector3(-0.5, 0.7, 0.2);
  s.particles[1].mass = 3;
  s.springs.push_back({0, 1, k, rest, c});
  return s;
}

/// A cloth with nothing pinned, no gravity, no drag: only internal forces.
ordo::Scene free_cloth(Index n, Real c) {
  ordo::Scene s = ordo::make_cloth({n, 1e3, c, true, 0.0});
  for (auto& p : s.particles) p.pinned = false;
  s.gravity = Vector3::Zero();
  return s;
}

void check_jacobians(const ordo::MassSpringSystem& sys, const Vector& y) {
  // Central differences with h = 1e-6 max(1, |y_j|): with k/m up to 1.6e4 (cloth, N = 4) and
  // |d| ~ L, the truncation h^2 |f'''|/6 and the round-off eps |f|/h are both below 1e-8 of
  // max |J|; a wrong 3x3 block, sign or missing entry shows as O(1).
  using ordo::test::Part;
  const auto J = ordo::test::analytic_jacobian(sys, 0.0, y);
  const auto fd = ordo::test::fd_jacobian(sys, 0.0, y, 1e-6);
  BOOST_TEST(ordo::test::relative_max_difference(J, fd) <= 1e-6);
  const auto Ji = ordo::test::analytic_jacobian(sys, 0.0, y, Part::implicit_part);
  const auto fdi = ordo::test::fd_jacobian(sys, 0.0, y, 1e-6, Part::implicit_part);
  BOOST_TEST(ordo::test::relative_max_difference(Ji, fdi) <= 1e-6);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(mass_spring)

BOOST_AUTO_TEST_CASE(spring_force_is_the_formula_of_problems_md) {
  // F_a = [k (|d| - r) + c (v_b - v_a).u] u with d = (0.3, 0.4, 1.2), |d| = 1.3.
  const Real k = 50, r = 1.0, c = 0.7;
  const ordo::MassSpringSystem sys(two_particles(k, r, c));
  const Vector y = sys.initial_state();
  Vector f(12);
  sys.rhs(0, y, f);
  const Vector3 d(0.3, 0.4, 1.2);
  const Vector3 u = d / 1.3;
  const Vector3 w = Vector3(-0.5, 0.7, 0.2) - Vector3(0.1, -0.2, 0.3);
  const Vector3 Fa = (k * (1.3 - r) + c * w.dot(u)) * u;
  BOOST_TEST((f.head<6>() - y.tail<6>()).cwiseAbs().maxCoeff() == 0.0);  // x' = v
  BOOST_TEST((f.segment<3>(6) - Fa / 2).cwiseAbs().maxCoeff() <= 16 * eps * Fa.norm());
  BOOST_TEST((f.segment<3>(9) + Fa / 3).cwiseAbs().maxCoeff() <= 16 * eps * Fa.norm());
}

BOOST_AUTO_TEST_CASE(gravity_and_drag_act_on_free_particles) {
  // A free particle on a spring at rest length to a pinned one: a = g - (c_drag/m) v exactly.
  ordo::Scene s;
  s.gravity = Vector3(0.5, -1.0, -9.81);
  s.drag = 0.3;
  s.particles.resize(2);
  s.particles[0].pinned = true;
  s.particles[0].mass = 7;
  s.particles[1].position = Vector3(0.0, 0.0, -2.0);
  s.particles[1].velocity = Vector3(1.0, 2.0, 3.0);
  s.particles[1].mass = 0.5;
  s.springs.push_back({0, 1, 100.0, 2.0, 0.0});
  const ordo::MassSpringSystem sys(s);
  BOOST_TEST(sys.free_count() == 1);
  BOOST_TEST(sys.size() == 6);
  BOOST_TEST(sys.slot(0) == -1);
  BOOST_TEST(sys.slot(1) == 0);
  Vector f(6);
  sys.rhs(0, sys.initial_state(), f);
  const Vector3 a = s.gravity - (0.3 / 0.5) * Vector3(1.0, 2.0, 3.0);
  BOOST_TEST((f.tail<3>() - a).cwiseAbs().maxCoeff() <= 4 * eps * 10);
}

BOOST_AUTO_TEST_CASE(jacobian_matches_central_differences_on_perturbed_damped_rope) {
  const ordo::MassSpringSystem sys(ordo::make_rope({6, 1e3, 0.5, 0.0}), "rope");
  check_jacobians(sys, perturbed_state(sys, 0.02, 0.5));
}

BOOST_AUTO_TEST_CASE(jacobian_matches_central_differences_on_perturbed_damped_rope_with_drag) {
  const ordo::MassSpringSystem sys(ordo::make_rope({5, 1e3, 0.5, 0.2}), "rope");
  check_jacobians(sys, perturbed_state(sys, 0.02, 0.5, 7));
}

BOOST_AUTO_TEST_CASE(jacobian_matches_central_differences_on_perturbed_damped_cloth) {
  // N = 4 with bend springs: free-free, free-pinned, shear and bend blocks, damping and drag.
  const ordo::MassSpringSystem sys(ordo::make_cloth({4, 1e3, 0.5, true, 0.1}), "cloth");
  check_jacobians(sys, perturbed_state(sys, 0.02, 0.5));
}

BOOST_AUTO_TEST_CASE(jacobian_matches_central_differences_on_undamped_membrane_and_softbody) {
  // Undamped (C pattern absent) and pre-stretched: membrane N = 4, tension 0.8; softbody N = 3.
  const ordo::MassSpringSystem membrane(ordo::make_membrane({4, 1e3, 0.0, 0.8, 0.0}), "membrane");
  check_jacobians(membrane, perturbed_state(membrane, 0.02, 0.5));
  const ordo::MassSpringSystem soft(ordo::make_softbody({3, 1e3, 0.2, 0.0}), "softbody");
  check_jacobians(soft, perturbed_state(soft, 0.02, 0.5));
}

BOOST_AUTO_TEST_CASE(jacobian_pattern_has_only_the_terms_the_scene_has) {
  // Rope N = 4: 3 free particles in a chain (slots 0-1-2), the first also tied to the pin.
  // K blocks: 3 self + 2 x 2 couplings = 7 blocks = 63 entries; identity 9.
  const auto rope = [](Real c, Real drag) {
    return ordo::MassSpringSystem(ordo::make_rope({4, 1e3, c, drag}));
  };
  ordo::SparseMatrix J;
  rope(0.0, 0.0).jacobian_pattern(J);
  BOOST_TEST(J.rows() == 18);
  BOOST_TEST(J.nonZeros() == 63 + 9);
  rope(0.0, 0.1).jacobian_pattern(J);
  BOOST_TEST(J.nonZeros() == 63 + 9 + 9);  // drag: C's diagonal
  rope(0.01, 0.0).jacobian_pattern(J);
  BOOST_TEST(J.nonZeros() == 63 + 9 + 63);  // damping: C blocks like K
  rope(0.01, 0.1).jacobian_pattern(J);
  BOOST_TEST(J.nonZeros() == 63 + 9 + 63);
}

BOOST_AUTO_TEST_CASE(jacobian_refill_keeps_the_pattern_and_rejects_another) {
  const ordo::MassSpringSystem sys(ordo::make_cloth({4, 1e3, 0.01, false, 0.0}));
  ordo::SparseMatrix J;
  sys.jacobian_pattern(J);
  const Index nnz = J.nonZeros();
  const Vector y = perturbed_state(sys, 0.01, 0.1);
  sys.jacobian(0, y, J);
  sys.implicit_jacobian(0, y, J);
  BOOST_TEST(J.nonZeros() == nnz);
  ordo::SparseMatrix other(sys.size(), sys.size());
  other.setIdentity();
  BOOST_CHECK_THROW(sys.jacobian(0, y, other), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(split_parts_sum_to_the_right_hand_side) {
  // f_E + f_I == f up to one rounding per component (the same terms, summed in another order).
  const ordo::MassSpringSystem sys(ordo::make_cloth({5, 1e3, 0.3, true, 0.2}));
  BOOST_TEST_REQUIRE(sys.has_split());
  const Vector y = perturbed_state(sys, 0.02, 0.5);
  Vector f(sys.size()), fe(sys.size()), fi(sys.size());
  sys.rhs(0, y, f);
  sys.rhs_explicit(0, y, fe);
  sys.rhs_implicit(0, y, fi);
  BOOST_TEST((fe.head(sys.dofs()).array() == 0).all());
  BOOST_TEST((fi.head(sys.dofs()) - y.tail(sys.dofs())).cwiseAbs().maxCoeff() == 0.0);
  BOOST_TEST((fe + fi - f).cwiseAbs().maxCoeff() <= 4 * eps * f.cwiseAbs().maxCoeff());
  // f_E has no spring force: with gravity and drag only it is the same for any positions.
  Vector y2 = y;
  y2.head(sys.dofs()).setRandom();
  Vector fe2(sys.size());
  sys.rhs_explicit(0, y2, fe2);
  BOOST_TEST((fe2 - fe).cwiseAbs().maxCoeff() == 0.0);
}

BOOST_AUTO_TEST_CASE(springs_conserve_momentum_without_gravity_pins_and_drag) {
  // sum_i m_i a_i = sum of F_a + F_b = 0 for every spring: zero up to the rounding of the
  // forces, eps times sum_i |m_i a_i| times a small factor.
  const ordo::MassSpringSystem sys(free_cloth(5, 0.4));
  const Vector y = perturbed_state(sys, 0.03, 0.5);
  Vector f(sys.size());
  sys.rhs(0, y, f);
  Vector3 total = Vector3::Zero();
  Real scale = 0;
  for (Index i = 0; i < sys.free_count(); ++i) {
    const Real m = sys.scene().particles[static_cast<std::size_t>(sys.free_particles()[i])].mass;
    const Vector3 ma = m * f.segment<3>(sys.dofs() + 3 * i);
    total += ma;
    scale += ma.norm();
  }
  BOOST_TEST(scale > 1.0);  // the perturbation does produce forces
  BOOST_TEST(total.norm() <= 16 * eps * scale);
}

BOOST_AUTO_TEST_CASE(acceleration_ignores_velocity_without_damping_and_drag) {
  const ordo::MassSpringSystem plain(ordo::make_cloth({4, 1e3, 0.0, false, 0.0}));
  BOOST_TEST(!plain.acceleration_depends_on_velocity());
  BOOST_TEST(ordo::MassSpringSystem(ordo::make_cloth({4, 1e3, 0.01, false, 0.0}))
                 .acceleration_depends_on_velocity());
  BOOST_TEST(ordo::MassSpringSystem(ordo::make_cloth({4, 1e3, 0.0, false, 0.1}))
                 .acceleration_depends_on_velocity());
  // A spring between two pinned particles does not make the system velocity dependent.
  ordo::Scene s = ordo::make_rope({3, 1e3, 0.0, 0.0});
  s.particles[1].pinned = true;
  s.particles.push_back(ordo::Particle{Vector3(5.0, 0.0, 0.0), Vector3::Zero(), 1.0, false});
  s.springs[0].damping = 0.5;  // 0-1, both pinned
  BOOST_TEST(!ordo::MassSpringSystem(s).acceleration_depends_on_velocity());

  // Bitwise the same accelerations for any velocities.
  const Vector y = perturbed_state(plain, 0.02, 0.0);
  Vector y2 = perturbed_state(plain, 0.02, 3.0);
  Vector a1(plain.dofs()), a2(plain.dofs());
  plain.acceleration(0, y.head(plain.dofs()), y.tail(plain.dofs()), a1);
  plain.acceleration(0, y2.head(plain.dofs()), y2.tail(plain.dofs()), a2);
  BOOST_TEST((a1 - a2).cwiseAbs().maxCoeff() == 0.0);
}

BOOST_AUTO_TEST_CASE(energy_is_conserved_by_the_flow_without_damping) {
  // dE/dt = grad E . f = 0 for springs and gravity: the central difference
  // (E(y + s f) - E(y - s f)) / (2 s) vanishes up to O(s^2) and round-off eps |E| / s.
  const ordo::MassSpringSystem sys(ordo::make_cloth({5, 1e3, 0.0, true, 0.0}));
  const Vector y = perturbed_state(sys, 0.02, 0.5);
  Vector f(sys.size());
  sys.rhs(0, y, f);
  const Real s = 1e-6;
  const Real dE = (sys.energy(0, y + s * f) - sys.energy(0, y - s * f)) / (2 * s);
  // Scale: the power of the individual forces, sum_i |F_i . v_i| ~ 1e2.
  BOOST_TEST(std::abs(dE) <= 1e-6 * f.squaredNorm() / f.size());
}

BOOST_AUTO_TEST_CASE(energy_dissipation_is_the_damping_and_drag_power) {
  // dE/dt = -sum_springs c ((v_b - v_a).u)^2 - c_drag sum_i |v_i|^2.
  const ordo::MassSpringSystem sys(ordo::make_rope({6, 1e3, 0.5, 0.2}));
  const Vector y = perturbed_state(sys, 0.02, 0.5);
  Vector f(sys.size());
  sys.rhs(0, y, f);
  const Real s = 1e-7;
  const Real dE = (sys.energy(0, y + s * f) - sys.energy(0, y - s * f)) / (2 * s);
  const auto X = sys.all_positions(y);
  Real power = 0;
  for (const auto& sp : sys.scene().springs) {
    const Vector3 d = X.col(sp.b) - X.col(sp.a);
    const auto vel = [&](Index p) -> Vector3 {
      const Index k = sys.slot(p);
      return k < 0 ? Vector3::Zero() : Vector3(y.segment<3>(sys.dofs() + 3 * k));
    };
    const Real w = (vel(sp.b) - vel(sp.a)).dot(d.normalized());
    power -= sp.damping * w * w;
  }
  power -= 0.2 * y.tail(sys.dofs()).squaredNorm();
  BOOST_TEST(power < -0.1);
  // Error O(s^2 |E'''|) + eps |E| / s, |E| ~ 1e1: about 1e-8 absolute.
  BOOST_TEST(std::abs(dE - power) <= 1e-6 * std::abs(power));
}

BOOST_AUTO_TEST_CASE(pinned_particles_are_not_in_the_state) {
  const ordo::MassSpringSystem sys(ordo::make_cloth({4, 1e3, 0.01, false, 0.0}));
  BOOST_TEST(sys.free_count() == 14);
  BOOST_TEST(sys.size() == 6 * 14);
  BOOST_TEST(sys.slot(12) == -1);  // (0, 3)
  BOOST_TEST(sys.slot(15) == -1);  // (3, 3)
  BOOST_TEST(sys.slot(13) == 12);
  const Vector y0 = sys.initial_state();
  const auto free = sys.free_positions(y0);
  const auto all = sys.all_positions(y0);
  BOOST_TEST(free.cols() == 14);
  BOOST_TEST(all.cols() == 16);
  for (Index p = 0; p < 16; ++p) {
    BOOST_TEST((all.col(p) - sys.scene().particles[static_cast<std::size_t>(p)].position).norm() ==
               0.0);
  }
  for (Index i = 0; i < 14; ++i) {
    BOOST_TEST((free.col(i) - all.col(sys.free_particles()[static_cast<std::size_t>(i)])).norm() ==
               0.0);
  }
  BOOST_TEST((y0.tail(sys.dofs()).array() == 0).all());
}

BOOST_AUTO_TEST_CASE(rhs_does_not_allocate) {
  const ordo::MassSpringSystem sys(ordo::make_cloth({6, 1e3, 0.01, true, 0.1}));
  const Vector y = perturbed_state(sys, 0.01, 0.1);
  Vector f(sys.size()), g(sys.size());
  ordo::SparseMatrix J;
  sys.jacobian_pattern(J);
  const long before = allocations.load();
  sys.rhs(0, y, f);
  sys.rhs_explicit(0, y, f);
  sys.rhs_implicit(0, y, g);
  sys.acceleration(0, y.head(sys.dofs()), y.tail(sys.dofs()), f.head(sys.dofs()));
  sys.jacobian(0, y, J);
  sys.implicit_jacobian(0, y, J);
  BOOST_TEST(allocations.load() - before == 0);
}

BOOST_AUTO_TEST_CASE(unusable_scenes_are_rejected) {
  ordo::Scene coincident = two_particles(1, 1, 0);
  coincident.particles[1].position = coincident.particles[0].position;
  BOOST_CHECK_THROW(ordo::MassSpringSystem{coincident}, std::invalid_argument);
  ordo::Scene out_of_range = two_particles(1, 1, 0);
  out_of_range.springs[0].b = 2;
  BOOST_CHECK_THROW(ordo::MassSpringSystem{out_of_range}, std::invalid_argument);
  ordo::Scene all_pinned = two_particles(1, 1, 0);
  for (auto& p : all_pinned.particles) p.pinned = true;
  BOOST_CHECK_THROW(ordo::MassSpringSystem{all_pinned}, std::invalid_argument);
  BOOST_TEST(ordo::scene_defect(all_pinned) == "no free particle");
  ordo::Scene massless = two_particles(1, 1, 0);
  massless.particles[0].mass = 0;
  BOOST_TEST(ordo::scene_defect(massless) == "particle 0: mass must be > 0");
}

BOOST_AUTO_TEST_SUITE_END()
