// SPDX-License-Identifier: BSD-3-Clause
// GrainSystem: the two-grain collision's restitution against the exact value for rk4 and
// cvode-bdf, momentum to round-off, the analytic Jacobian against central differences (pair and
// plane contacts, both laws), the pattern key following the contacts, the energy balance
// dE/dt = -sum P, the exact solution against a fine rk4 run, the settling pile, scene files.
#define BOOST_TEST_MODULE grains
#include "ordo/scenes/grains.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <boost/test/unit_test.hpp>

#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"
#include "ordo/integrate/run.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/scenes/scene_file.hpp"
#include "scene_checks.hpp"

using ordo::Real;
using ordo::Vector;

namespace {

constexpr Real eps = std::numeric_limits<Real>::epsilon();

/// Integrates p from t0 to t_end with a method; h for fixed-step methods, tolerances otherwise
/// (the implicit ones with KLU on the analytic Jacobian, whose pattern follows the contacts:
/// at least two pattern changes, the contact beginning and ending, are required).
Vector integrate(const ordo::Problem& p, const char* method, Real h, Real rtol = 1e-10,
                 Real atol = 1e-12) {
  ordo::IntegratorOptions o;
  const bool adaptive = ordo::method_info(method).adaptive;
  if (adaptive) {
    o.rtol = rtol;
    o.atol = atol;
    o.linsol = ordo::LinearSolver::klu;
  } else {
    o.h = h;
  }
  auto integrator = ordo::make_integrator(method, o);
  integrator->init(*p.system, p.t0, p.y0);
  const ordo::RunResult r = ordo::run_to(*integrator, p.t_end);
  BOOST_REQUIRE(!r.diverged);
  if (adaptive) BOOST_TEST(integrator->stats().pattern_changes >= 2);
  return integrator->state();
}

/// -(relative velocity after) / (before) along x of grains 0 and 1 (state of 2 grains).
Real measured_restitution(const Vector& y, Real approach_speed) {
  return (y[9] - y[6]) / approach_speed;
}

/// A state of three grains with gravity and drag: 0 and 1 overlap (obliquely, both moving),
/// 2 presses on the ground plane z = 0 and a tilted wall.
ordo::GrainScene contact_scene(ordo::ContactLaw law) {
  ordo::GrainScene s;
  s.grains = {{{0.0, 0.0, 2.0}, {0.3, -0.1, 0.2}, 0.5, 1.0},
              {{0.7, 0.4, 2.3}, {-0.4, 0.2, -0.1}, 0.4, 2.0},
              {{3.0, 0.0, 0.55}, {0.1, 0.2, -0.3}, 0.6, 1.5}};
  s.planes = {{{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}},
              {{3.5, 0.0, 0.0}, Eigen::Vector3d(-1.0, 0.0, 0.2).normalized()}};
  s.contact.law = law;
  s.contact.stiffness = law == ordo::ContactLaw::linear ? 100.0 : 300.0;
  s.contact.damping_ratio = 0.3;
  s.contact.restitution = 0.6;
  s.drag = 0.2;
  return s;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(grains)

BOOST_AUTO_TEST_CASE(restitution_is_exact_for_rk4_and_cvode_bdf) {
  // Acceptance: the measured restitution within 1e-3 of exp(-pi zeta / sqrt(1 - zeta^2)).
  // rk4 takes two steps from the contact time tau = pi / omega_d. (1) h = tau / 200, which
  // divides tau: the contact ends at the offset within a step where it began, the O(h) velocity
  // errors of the two straddling steps (rk4's stages sample the damping force's jump) cancel to
  // leading order and the error is O(h^2) (validation/convergence/test_grain_collision.cpp):
  // measured at most 1.5e-6. (2) A generic step, t_end / n with n the step count of about
  // tau / 1000 plus 3, where the O(h) error stays (about 0.2 zeta-dependent times h / tau at
  // worst, validation): measured at most 2e-4, a fifth of the bound. cvode-bdf at rtol 1e-10
  // (KLU on the analytic Jacobian, its pattern following the contact) resolves the jumps by its
  // error control: measured at most 2e-8.
  for (const Real zeta : {0.05, 0.1, 0.2, 0.3, 0.4, 0.5}) {
    const ordo::Problem p = ordo::make_problem("grain-collision", {{"zeta", std::to_string(zeta)}});
    const ordo::GrainCollision collision(ordo::ContactLaw::linear, 1e4, zeta, 1.0);
    const Real exact = ordo::GrainCollision::restitution(zeta);
    const Real tau = collision.contact_duration();
    const Real generic = p.t_end / (std::ceil(1000 * p.t_end / tau) + 3);
    for (const auto& [method, h] :
         {std::pair<const char*, Real>{"rk4", tau / 200}, {"rk4", generic}, {"cvode-bdf", 0.0}}) {
      const Real e = measured_restitution(integrate(p, method, h), 1.0);
      BOOST_TEST_MESSAGE("zeta " << zeta << ", " << method << " h " << h << ": error "
                                 << e - exact);
      BOOST_TEST_CONTEXT("zeta " << zeta << ", " << method << ", h " << h) {
        BOOST_TEST(std::abs(e - exact) < 1e-3);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(restitution_with_contact_modes_is_exact_to_order_4) {
  // The same acceptance with the event-driven contact modes (modes=1, docs/grains.md): rk4 at
  // generic steps of about tau / 100 and tau / 1000 (+3 steps, as above), events answered by
  // run_to. Order 4 (validation): the error falls by about 10^4 between the two; measured at
  // most 1.1e-8 and 1.1e-12 (against 2e-4 without the modes at tau / 1000). Bands: 1e-7, and
  // 1e-10 for the fine step, whose 10^4 steps put round-off (n eps ~ 2e-12) near the error.
  for (const Real zeta : {0.05, 0.3, 0.5}) {
    const ordo::ParamMap params{{"zeta", ordo::format_exact(zeta)}, {"modes", "1"}};
    const ordo::GrainCollision collision(ordo::ContactLaw::linear, 1e4, zeta, 1.0);
    const Real exact = ordo::GrainCollision::restitution(zeta);
    const Real tau = collision.contact_duration();
    for (const Real per_contact : {100.0, 1000.0}) {
      const ordo::Problem p = ordo::make_problem("grain-collision", params);
      ordo::IntegratorOptions o;
      o.h = p.t_end / (std::ceil(per_contact * p.t_end / tau) + 3);
      auto rk4 = ordo::make_integrator("rk4", o);
      rk4->init(*p.system, p.t0, p.y0);
      ordo::RunOptions options;
      options.events = p.events.get();
      const ordo::RunResult r = ordo::run_to(*rk4, p.t_end, nullptr, options);
      BOOST_REQUIRE_EQUAL(r.events.size(), 2u);
      const Real e = measured_restitution(rk4->state(), 1.0);
      BOOST_TEST_MESSAGE("zeta " << zeta << ", modes, h " << o.h << ": error " << e - exact);
      BOOST_TEST_CONTEXT("zeta " << zeta << ", h " << o.h) {
        BOOST_TEST(std::abs(e - exact) < (per_contact == 100 ? 1e-7 : 1e-10));
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(hertz_restitution_follows_alpha_of_e_at_any_speed) {
  // The Tsuji damping c_h delta^(1/4) makes the restitution independent of the impact speed,
  // and alpha(e) (hertz_damping_factor) gives back e: measured within 1e-5 for e in 0.3..0.9 and
  // v in 0.1..10 at 2e5 rk4 steps (docs/grains.md). The Hertz force vanishes with delta at
  // both ends of the contact (no jump), so rk4 at 5e4 steps is well inside 1e-4, and a wrong
  // alpha (the linear law's 2 beta, say) is off by 1e-2 or more.
  for (const char* e : {"0.3", "0.9"}) {
    for (const char* v : {"0.1", "10"}) {
      const ordo::Problem p =
          ordo::make_problem("grain-collision", {{"law", "1"}, {"k", "1e6"}, {"e", e}, {"v", v}});
      BOOST_TEST(!p.exact);
      const Real measured =
          measured_restitution(integrate(p, "rk4", p.t_end / 50000), std::stod(v));
      BOOST_TEST_CONTEXT("e " << e << ", v " << v) {
        BOOST_TEST(std::abs(measured - std::stod(e)) < 1e-4);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(momentum_is_conserved_to_round_off) {
  // An oblique collision of unequal grains (masses 1 and 3, off-centre by a quarter of the
  // contact distance, total momentum not zero). The contact forces on the two grains are +f n
  // and -f n of one computed f, so the momentum changes only by the rounding of the velocity
  // updates: rk4 rounds each velocity component about 5 times a step (stages and sum), each by
  // at most eps times the momentum scale P = sum m |v|, over the steps in contact (~200;
  // outside, the accelerations are exactly 0): |p(t_end) - p(0)| <= 5 * 200 * eps * P.
  const ordo::GrainCollision collision(ordo::ContactLaw::linear, 1e4, 0.3, 1.0);
  ordo::GrainScene scene = collision.scene();
  scene.grains[1].mass = 3;
  scene.grains[1].position.y() += 0.25;
  scene.grains[1].velocity = {-0.7, 0.1, 0.05};
  const Real h = collision.contact_duration() / 200;
  const ordo::Problem p = ordo::make_grain_problem("oblique", scene, 0.3);
  BOOST_REQUIRE_EQUAL(p.invariants.size(), 1u);
  const Vector y = integrate(p, "rk4", h);
  const auto& sys = dynamic_cast<const ordo::GrainSystem&>(*p.system);
  BOOST_REQUIRE(sys.contact_pairs(y).empty());
  BOOST_REQUIRE(std::abs(y[6] - p.y0[6]) > 0.1);  // grain 0 was struck
  Vector p0(3), p1(3);
  p.invariants[0].value(0, p.y0, p0);
  p.invariants[0].value(p.t_end, y, p1);
  Real scale = 0;
  for (ordo::Index i = 0; i < 2; ++i)
    scale +=
        sys.scene().grains[static_cast<std::size_t>(i)].mass * p.y0.segment<3>(6 + 3 * i).norm();
  BOOST_TEST((p1 - p0).norm() <= 5 * 200 * eps * scale);
  BOOST_TEST_MESSAGE("momentum drift " << (p1 - p0).norm() / (eps * scale) << " eps P");
}

BOOST_AUTO_TEST_CASE(jacobian_matches_central_differences) {
  // Central differences with h = 1e-6: truncation h^2 |f'''| ~ 1e-12 * 1e3, round-off
  // eps |f| / h ~ 1e-10 * 1e2; relative to max |J| ~ 70, 1e-6 is far above both (measured 6e-11
  // linear, 1.5e-7 Hertz, whose delta^(-3/4) terms have large third derivatives) and far below
  // any wrong entry (O(1) relative). The perturbations keep the contact set.
  for (const auto law : {ordo::ContactLaw::linear, ordo::ContactLaw::hertz}) {
    const ordo::GrainSystem sys(contact_scene(law));
    const Vector y = sys.initial_state();
    const auto pairs = sys.contact_pairs(y);
    BOOST_REQUIRE_EQUAL(pairs.size(), 1u);
    ordo::SparseMatrix J;
    sys.jacobian_pattern_at(0, y, J);
    sys.jacobian(0, y, J);
    const Eigen::MatrixXd fd = ordo::test::fd_jacobian(sys, 0, y, 1e-6);
    BOOST_TEST(ordo::test::relative_max_difference(fd, Eigen::MatrixXd(J)) < 1e-6);
    // K and C are the lower blocks of J.
    ordo::SparseMatrix K, C;
    sys.acceleration_jacobian_pattern_at(0, y, K, C);
    sys.acceleration_jacobian(0, y, K, C);
    const ordo::Index half = sys.dofs();
    BOOST_TEST(ordo::test::relative_max_difference(fd.bottomLeftCorner(half, half),
                                                   Eigen::MatrixXd(K)) < 1e-6);
    BOOST_TEST(ordo::test::relative_max_difference(fd.bottomRightCorner(half, half),
                                                   Eigen::MatrixXd(C)) < 1e-6);
    // The plane contacts put entries in grain 2's diagonal blocks of K.
    const Real plane_block = Eigen::MatrixXd(K).block(6, 6, 3, 3).norm();
    BOOST_TEST(plane_block > 1.0);
  }
}

BOOST_AUTO_TEST_CASE(jacobian_refuses_a_matrix_without_the_contact_blocks) {
  const ordo::GrainSystem sys(contact_scene(ordo::ContactLaw::linear));
  Vector y = sys.initial_state();
  y.segment<3>(3) += Eigen::Vector3d(5, 0, 0);  // grains 0 and 1 apart: no pair contact
  ordo::SparseMatrix J;
  sys.jacobian_pattern_at(0, y, J);
  BOOST_CHECK_THROW(sys.jacobian(0, sys.initial_state(), J), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(pattern_key_changes_exactly_when_the_contact_set_does) {
  // Along an rk4 run of the collision, the key changes at the step where the contact begins and
  // the one where it ends, and only there; its value before and after the contact is the same
  // (no pair), and the pattern has the pair blocks exactly while the key says so.
  const ordo::Problem p = ordo::make_problem("grain-collision");
  const auto& sys = dynamic_cast<const ordo::GrainSystem&>(*p.system);
  ordo::IntegratorOptions o;
  o.h = 1e-4;
  auto rk4 = ordo::make_integrator("rk4", o);
  rk4->init(sys, p.t0, p.y0);
  const std::uint64_t key0 = sys.jacobian_pattern_key(0, p.y0);
  std::uint64_t last = key0;
  auto last_pairs = sys.contact_pairs(p.y0);
  int changes = 0;
  for (int k = 1; k * 1e-4 <= p.t_end; ++k) {
    rk4->advance_to(k * 1e-4);
    const Vector& y = rk4->state();
    const std::uint64_t key = sys.jacobian_pattern_key(k * 1e-4, y);
    const auto pairs = sys.contact_pairs(y);
    BOOST_TEST((key != last) == (pairs != last_pairs));
    changes += key != last ? 1 : 0;
    ordo::SparseMatrix J;
    sys.jacobian_pattern_at(0, y, J);
    BOOST_TEST(J.nonZeros() == 6 + 2 * 2 * 9 + (pairs.empty() ? 0 : 2 * 2 * 9));
    last = key;
    last_pairs = pairs;
  }
  BOOST_TEST(changes == 2);
  BOOST_TEST(last == key0);
}

BOOST_AUTO_TEST_CASE(contact_modes_hold_the_law_until_an_event_switches_it) {
  // Modes set at a state act like the overlap gating there, bit for bit (same contacts, same
  // order, same arithmetic).
  auto sys = std::make_shared<ordo::GrainSystem>(contact_scene(ordo::ContactLaw::linear));
  const ordo::GrainSystem plain(contact_scene(ordo::ContactLaw::linear));
  const Vector y0 = sys->initial_state();
  sys->set_contact_modes(y0);
  Vector with_modes(y0.size()), without(y0.size());
  sys->rhs(0, y0, with_modes);
  plain.rhs(0, y0, without);
  BOOST_TEST((with_modes.array() == without.array()).all());
  BOOST_TEST(sys->contact_pairs(y0) == plain.contact_pairs(y0));
  BOOST_TEST(sys->active_plane_contacts().size() == 2u);  // grain 2 on the ground and the wall
  BOOST_TEST(sys->jacobian_pattern_key(0, y0) == plain.jacobian_pattern_key(0, y0));

  // The collision at its start (gap 0.1, delta' = v = 1) with the contact made active: the
  // linear law acts at delta = -0.1, f = k delta + c delta' = -1000 + 2 zeta sqrt(k / 2) on
  // grain 1 (mass 1), attractive; the key names the mode; the Jacobian is the law's (central
  // differences as in jacobian_matches_central_differences).
  const ordo::Problem p = ordo::make_problem("grain-collision", {{"modes", "1"}});
  auto collision = std::make_shared<ordo::GrainSystem>(
      dynamic_cast<const ordo::GrainSystem&>(*p.system).scene());
  collision->set_contact_modes(p.y0);
  const std::uint64_t key_apart = collision->jacobian_pattern_key(0, p.y0);
  ordo::Events events = ordo::grain_contact_mode_events(collision);
  BOOST_REQUIRE_EQUAL(events.size(), 2u);
  BOOST_TEST(events.specs[0].name == "contact 0 1 begin");
  BOOST_TEST(events.specs[1].direction == +1);
  Vector y = p.y0;
  events.reset(0, 0, y);  // begin: the pair is active, the state unchanged
  BOOST_TEST((y.array() == p.y0.array()).all());
  BOOST_TEST(collision->contact_pairs(y).size() == 1u);
  BOOST_TEST(collision->jacobian_pattern_key(0, y) != key_apart);
  Vector ydot(y.size());
  collision->rhs(0, y, ydot);
  const Real f = -1e4 * 0.1 + 2 * 0.3 * std::sqrt(1e4 / 2);
  BOOST_TEST(ydot[9] == f, boost::test_tools::tolerance(1e-13));  // a_x of grain 1
  BOOST_TEST(ydot[6] == -f, boost::test_tools::tolerance(1e-13));
  ordo::SparseMatrix J;
  collision->jacobian_pattern_at(0, y, J);
  collision->jacobian(0, y, J);
  const Eigen::MatrixXd fd = ordo::test::fd_jacobian(*collision, 0, y, 1e-6);
  BOOST_TEST(ordo::test::relative_max_difference(fd, Eigen::MatrixXd(J)) < 1e-6);
  events.reset(1, 0, y);  // end: inactive again, no force
  collision->rhs(0, y, ydot);
  BOOST_TEST(ydot.tail(6).isZero(0));
  BOOST_TEST(collision->jacobian_pattern_key(0, y) == key_apart);
}

BOOST_AUTO_TEST_CASE(contact_modes_refuse_what_they_cannot_do) {
  ordo::GrainSystem hertz(contact_scene(ordo::ContactLaw::hertz));
  BOOST_CHECK_THROW(hertz.set_contact_modes(hertz.initial_state()), std::invalid_argument);
  auto off = std::make_shared<ordo::GrainSystem>(contact_scene(ordo::ContactLaw::linear));
  BOOST_CHECK_THROW(off->set_pair_contact(0, 1, true), std::logic_error);
  BOOST_CHECK_THROW(ordo::grain_contact_mode_events(off), std::invalid_argument);
  off->set_contact_modes(off->initial_state());
  BOOST_CHECK_THROW(off->set_pair_contact(0, 0, true), std::invalid_argument);
  BOOST_CHECK_THROW(off->set_plane_contact(2, 0, true), std::invalid_argument);
  BOOST_CHECK_THROW(ordo::make_problem("grain-collision", {{"law", "1"}, {"modes", "1"}}),
                    ordo::OptionError);
}

BOOST_AUTO_TEST_CASE(energy_balance_is_exact) {
  // dE/dt along the flow, as the central difference (E(y + s f) - E(y - s f)) / (2 s), equals
  // -sum_m P_m. With s = 1e-6 (f ~ 1..10): truncation s^2 E''' ~ 1e-12 * 1e3, round-off
  // eps E / s ~ 1e-10 * 10; relative to sum P ~ 10, 1e-8 covers both.
  for (const auto law : {ordo::ContactLaw::linear, ordo::ContactLaw::hertz}) {
    const ordo::GrainSystem sys(contact_scene(law));
    const Vector y = sys.initial_state();
    Vector f(sys.size());
    sys.rhs(0, y, f);
    const Real s = 1e-6;
    const Real dE = (sys.energy(0, y + s * f) - sys.energy(0, y - s * f)) / (2 * s);
    BOOST_REQUIRE_EQUAL(sys.dissipation_mechanisms().size(), 2u);
    Vector power(2);
    sys.dissipation_rates(0, y, power);
    BOOST_TEST(power[0] > 0);
    BOOST_TEST(power[1] > 0);
    BOOST_TEST(std::abs(dE + power.sum()) <= 1e-8 * power.sum());
  }
}

BOOST_AUTO_TEST_CASE(exact_solution_agrees_with_a_fine_rk4_run) {
  // rk4 at 1/4000 of the contact time: the error is O(h^2) from the jumps (O(h^3) for zeta 0),
  // measured 1.3e-10 in position and 1.3e-9 in velocity (zeta 0.3); 1e-8 and 1e-7 bound it, and a
  // wrong exact solution (a phase or a restitution off by 1e-3) would be off by 1e-4 or more.
  for (const Real zeta : {0.0, 0.3}) {
    const ordo::Problem p = ordo::make_problem("grain-collision", {{"zeta", std::to_string(zeta)}});
    const ordo::GrainCollision collision(ordo::ContactLaw::linear, 1e4, zeta, 1.0);
    const Vector y = integrate(p, "rk4", collision.contact_duration() / 4000);
    Vector exact(y.size());
    p.exact->exact(p.t_end, exact);
    BOOST_TEST_CONTEXT("zeta " << zeta) {
      BOOST_TEST(ordo::measure_error(p, y, exact) < 1e-8);
      BOOST_TEST((y.tail(6) - exact.tail(6)).cwiseAbs().maxCoeff() < 1e-7);
    }
  }
}

BOOST_AUTO_TEST_CASE(pile_settles_in_the_box) {
  // 100 grains (the default's half: the test's time budget) at h = 1e-4 s (omega h < 0.2 for the
  // stiffest contact, omega = sqrt(k/m*) ~ 1.7e3 /s). Settled: the kinetic energy at t_end below
  // 1e-4 of the potential energy the pile lost; no grain through the ground by more than 5% of
  // its radius (the static overlap under the pile's weight is about 1%).
  const ordo::Problem p = ordo::make_problem("grain-pile", {{"N", "100"}});
  const auto& sys = dynamic_cast<const ordo::GrainSystem&>(*p.system);
  const Vector y = integrate(p, "rk4", 1e-4);
  const ordo::Index n = sys.grain_count();
  Real kinetic = 0;
  Real lost = 0;
  Real worst = 1;
  for (ordo::Index i = 0; i < n; ++i) {
    const ordo::Grain& g = sys.scene().grains[static_cast<std::size_t>(i)];
    kinetic += g.mass * y.segment<3>(3 * (n + i)).squaredNorm() / 2;
    lost += g.mass * 9.81 * (p.y0[3 * i + 2] - y[3 * i + 2]);
    worst = std::min(worst, y[3 * i + 2] / g.radius);
  }
  BOOST_TEST(lost > 0);
  BOOST_TEST(kinetic < 1e-4 * lost);
  BOOST_TEST(worst > 0.95);
}

BOOST_AUTO_TEST_CASE(defects_are_reported) {
  ordo::GrainScene s = contact_scene(ordo::ContactLaw::linear);
  s.grains[1].radius = -1;
  BOOST_TEST(ordo::grain_scene_defect(s) == "grain 1: radius must be > 0, got -1");
  s = contact_scene(ordo::ContactLaw::linear);
  s.planes[0].normal = {0, 0, 2};
  BOOST_TEST(ordo::grain_scene_defect(s) == "plane 0: normal must be a unit vector");
  s = contact_scene(ordo::ContactLaw::linear);
  s.contact.damping_ratio = 1;
  BOOST_TEST(ordo::grain_scene_defect(s).find("zeta must be in [0, 1)") != std::string::npos);
  BOOST_CHECK_THROW(ordo::GrainSystem{ordo::GrainScene{}}, std::invalid_argument);
}

/// The message of the InputError that parsing `text` as "g.toml" throws.
std::string scene_error(const std::string& text) {
  try {
    ordo::parse_scene(text, "g.toml");
  } catch (const ordo::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

const std::string one_grain = "[[grain]]\nposition = [0, 0, 1]\nradius = 0.5\nmass = 2\n";

BOOST_AUTO_TEST_CASE(scene_file_gives_a_grain_problem) {
  const ordo::SceneFile file = ordo::parse_scene(
      "t_end = 2\ndrag = 0.1\n[contact]\nlaw = \"hertz\"\nstiffness = 1e5\nrestitution = 0.7\n" +
          one_grain + "velocity = [1, 0, 0]\n[[plane]]\npoint = [0, 0, 0]\nnormal = [0, 0, 3]\n",
      "g.toml");
  BOOST_REQUIRE(file.grains.has_value());
  const ordo::GrainScene& s = *file.grains;
  BOOST_TEST(file.t_end == 2.0);
  BOOST_TEST(s.drag == 0.1);
  BOOST_TEST((s.contact.law == ordo::ContactLaw::hertz));
  BOOST_TEST(s.contact.stiffness == 1e5);
  BOOST_TEST(s.contact.restitution == 0.7);
  BOOST_REQUIRE_EQUAL(s.grains.size(), 1u);
  BOOST_TEST(s.grains[0].velocity.x() == 1.0);
  BOOST_TEST(s.grains[0].radius == 0.5);
  BOOST_TEST(s.grains[0].mass == 2.0);
  BOOST_REQUIRE_EQUAL(s.planes.size(), 1u);
  BOOST_TEST(s.planes[0].normal.z() == 1.0);  // normalised
}

BOOST_AUTO_TEST_CASE(grain_lattice_fills_a_block_before_the_single_grains) {
  const ordo::SceneFile file = ordo::parse_scene(
      "[[grain_lattice]]\norigin = [1, 2, 3]\ncounts = [3, 2, 4]\nspacing = 0.5\nradius = 0.2\n"
      "mass = 0.1\nvelocity = [0, 0, -1]\n" +
          one_grain,
      "g.toml");
  BOOST_REQUIRE(file.grains.has_value());
  const auto& grains = file.grains->grains;
  BOOST_REQUIRE_EQUAL(grains.size(), 3u * 2u * 4u + 1u);
  // x fastest, then y, then z; the [[grain]] entry after the lattice.
  BOOST_TEST(grains[1].position.x() == 1.5);
  BOOST_TEST(grains[3].position.y() == 2.5);
  BOOST_TEST(grains[23].position.z() == 4.5);
  BOOST_TEST(grains[23].velocity.z() == -1.0);
  BOOST_TEST(grains[24].radius == 0.5);
}

BOOST_AUTO_TEST_CASE(sample_grain_scene_loads_and_settles_against_the_wall) {
  const ordo::Problem p =
      ordo::load_scene_file(std::string(ORDO_SOURCE_DIR) + "/apps/ordo/samples/grain_stack.toml");
  BOOST_TEST(p.name == "grain-stack");
  BOOST_TEST(p.params.at("drag") == 0.0);
  const auto& sys = dynamic_cast<const ordo::GrainSystem&>(*p.system);
  BOOST_TEST(sys.grain_count() == 3);
  BOOST_TEST(sys.dissipation_mechanisms() == std::vector<std::string>{"contact_damping"});
}

BOOST_AUTO_TEST_CASE(scene_file_errors_name_line_and_column) {
  const std::string lattice =
      "[[grain_lattice]]\norigin = [0, 0, 1]\nspacing = 1\nradius = 0.4\n"
      "mass = 1\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {one_grain + "colour = 1\n",
       "g.toml:5:1: unknown key 'colour' in [[grain]] (known: position, velocity, radius, "
       "mass)"},
      {"[[grain]]\nposition = [0, 0, 1]\nmass = 1\n", "g.toml:1:1: [[grain]] needs 'radius'"},
      {"[[grain]]\nposition = [0, 0, 1]\nradius = -1\nmass = 1\n",
       "g.toml:3:10: 'radius' must be > 0, got -1"},
      {"[[grain]]\nposition = [0, 0, 1]\nradius = 1e300\nmass = 1\n",
       "g.toml:3:10: 'radius' must be <= 1e+150, got 1e+300"},
      {one_grain + "[contact]\nlaw = \"soft\"\n",
       "g.toml:6:7: 'law' must be \"linear\" or \"hertz\", got 'soft'"},
      {one_grain + "[contact]\nlaw = \"hertz\"\nzeta = 0.2\n",
       "g.toml:7:8: 'zeta' applies to law = \"linear\" only"},
      {one_grain + "[contact]\nzeta = 1.0\n", "g.toml:6:8: 'zeta' must be in [0, 1), got 1"},
      {one_grain + "[[plane]]\npoint = [0, 0, 0]\nnormal = [0, 0, 0]\n",
       "g.toml:7:10: 'normal' must not be the zero vector"},
      {one_grain + "[[particle]]\nposition = [0, 0, 0]\nmass = 1\n",
       "g.toml:5:1: 'particle' cannot be used with grains ([[grain]], [[grain_lattice]], "
       "[[plane]], [contact]): a scene file holds particles and springs, or grains"},
      {"[contact]\nstiffness = 5\n",
       "g.toml:1:1: no grain (a grain scene needs [[grain]] or [[grain_lattice]] entries)"},
      {lattice + "counts = [2, 0, 1]\n", "g.toml:6:14: 'counts' must hold integers >= 1, got 0"},
      {lattice + "counts = [2, 2]\n", "g.toml:6:10: 'counts' must be an array of 3 integers"},
      {lattice + "counts = [3000, 3000, 3000]\n",
       "g.toml:1:1: too many grains: this lattice makes 2.7e+10 (at most 10000000 in a "
       "scene)"}};
  for (const auto& [text, message] : cases) BOOST_TEST(scene_error(text) == message);
}

BOOST_AUTO_TEST_SUITE_END()
