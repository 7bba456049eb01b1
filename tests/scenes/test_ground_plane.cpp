// SPDX-License-Identifier: BSD-3-Clause
// A scene file's ground plane: read with its checks, answered as events (bounce or stop).
#define BOOST_TEST_MODULE ground_plane
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <string>

#include "ordo/core/errors.hpp"
#include "ordo/integrate/run.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/scenes/mass_spring.hpp"
#include "ordo/scenes/scene_file.hpp"

using ordo::Real;

namespace {

/// Two unconnected particles dropped from heights 1 and 2 above a plane at z = -0.5.
std::string scene(const std::string& ground) {
  return "t_end = 1.5\n" + ground +
         "\n[[particle]]\nposition = [0, 0, 1]\nmass = 1\n"
         "[[particle]]\nposition = [1, 0, 2]\nmass = 2\n";
}

std::string error_of(const std::string& text) {
  try {
    ordo::parse_scene(text, "g.toml");
  } catch (const ordo::InputError& e) {
    return e.what();
  }
  return "";
}

ordo::RunResult run(const std::string& text, const char* method) {
  ordo::SceneFile file = ordo::parse_scene(text, "g.toml");
  const ordo::Problem p = ordo::make_scene_problem("g", std::move(file.scene), file.t_end);
  ordo::IntegratorOptions o;
  o.h = 1e-2;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  if (ordo::method_info(method).adaptive) o.h = 0;
  auto integrator = ordo::make_integrator(method, o);
  integrator->init(*p.system, p.t0, p.y0);
  ordo::RunOptions options;
  options.events = p.events.get();
  return ordo::run_to(*integrator, p.t_end, nullptr, options);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(ground_plane)

BOOST_AUTO_TEST_CASE(particles_bounce_at_the_free_fall_times) {
  // Free fall from a height d above the plane reaches it at t = sqrt(2 d / g): d = 1.5 and 2.5.
  // rk4 integrates the parabola exactly, so the hits are exact to round-off (1e-12);
  // cvode-bdf at rtol 1e-10 within 1e-7.
  const std::string text = scene("[ground]\nheight = -0.5\nrestitution = 0.5\n");
  for (const auto& [method, tol] :
       {std::pair<const char*, Real>{"rk4", 1e-12}, {"cvode-bdf", 1e-7}}) {
    const ordo::RunResult r = run(text, method);
    BOOST_TEST_CONTEXT(method) {
      BOOST_TEST_REQUIRE(r.events.size() >= 2u);
      BOOST_TEST(r.events[0].index == 0u);
      BOOST_TEST(std::abs(r.events[0].t - std::sqrt(2 * 1.5 / 9.81)) < tol);
      BOOST_TEST(r.events[1].index == 1u);
      BOOST_TEST(std::abs(r.events[1].t - std::sqrt(2 * 2.5 / 9.81)) < tol);
      BOOST_TEST(!r.stopped_by_event);
    }
  }
}

BOOST_AUTO_TEST_CASE(a_stop_contact_ends_the_run_at_the_first_hit) {
  const ordo::RunResult r = run(scene("[ground]\nheight = -0.5\ncontact = \"stop\"\n"), "rk4");
  BOOST_TEST_REQUIRE(r.events.size() == 1u);
  BOOST_TEST(r.stopped_by_event);
  BOOST_TEST(std::abs(r.t - std::sqrt(2 * 1.5 / 9.81)) < 1e-12);
}

BOOST_AUTO_TEST_CASE(bad_ground_tables_are_refused_with_their_position) {
  BOOST_TEST(error_of(scene("[ground]\nrestitution = 1.5\n")) ==
             "g.toml:3:15: 'restitution' must be in (0, 1], got 1.5");
  BOOST_TEST(error_of(scene("[ground]\ncontact = \"slide\"\n")) ==
             "g.toml:3:11: 'contact' must be \"bounce\" or \"stop\", got 'slide'");
  BOOST_TEST(error_of(scene("[ground]\nheight = 1.5\n"))
                 .find("particle 0 starts at z = 1, not above the ground at height 1.5") !=
             std::string::npos);
  BOOST_TEST(error_of(scene("[ground]\nfriction = 1\n")).find("unknown key 'friction'") !=
             std::string::npos);
  BOOST_TEST(error_of(scene("[ground]\ncontact = \"stop\"\nrestitution = 0.5\n"))
                 .find("'restitution' applies to contact = \"bounce\" only") != std::string::npos);
}

BOOST_AUTO_TEST_SUITE_END()
