// SPDX-License-Identifier: BSD-3-Clause
// Scene files: every kind of bad input gives one InputError line "file:line:column: reason"
// (written to a temporary directory and loaded), and a good file round-trips to the system that
// the same scene built by hand gives.
#define BOOST_TEST_MODULE scene_file
#include "ordo/scenes/scene_file.hpp"

#include <sys/stat.h>

#include <cstdio>
#include <string>

#include <boost/test/unit_test.hpp>

#include "ordo/core/errors.hpp"
#include "ordo/scenes/builders.hpp"
#include "ordo/scenes/mass_spring.hpp"
#include "scene_checks.hpp"

namespace {

using ordo::Index;
using ordo::Real;
using ordo::Vector;
using ordo::Vector3;

const ordo::test::ScratchDir& scratch() {
  static const ordo::test::ScratchDir dir;
  return dir;
}

/// The message of the InputError that loading `text` (as file `name`) throws.
std::string error_of(const std::string& text, const std::string& name = "scene.toml") {
  const std::string path = scratch().write(name, text);
  try {
    ordo::load_scene_file(path);
  } catch (const ordo::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

/// "path:line:column: " of the file `name` in the scratch directory.
std::string at(int line, int column, const std::string& name = "scene.toml") {
  return scratch().path(name) + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
}

bool one_line(const std::string& msg) { return msg.find('\n') == std::string::npos; }

const std::string particle = "[[particle]]\nposition = [0.0, 0.0, 0.0]\nmass = 1.0\n";
const std::string two_particles =
    particle + "[[particle]]\nposition = [1.0, 0.0, 0.0]\nmass = 1.0\n";

}  // namespace

BOOST_AUTO_TEST_SUITE(scene_file)

BOOST_AUTO_TEST_CASE(syntax_error_reports_its_position) {
  const std::string msg = error_of("t_end = 1.0\ndrag = = 2\n");
  BOOST_TEST(msg.rfind(scratch().path("scene.toml") + ":2:", 0) == 0, msg);
  BOOST_TEST(one_line(msg), msg);
}

BOOST_AUTO_TEST_CASE(binary_garbage_is_a_syntax_error_not_a_crash) {
  const std::string msg = error_of(std::string("\xff\xfe\x00\x01[[", 6) + "\x80");
  BOOST_TEST(msg.rfind(scratch().path("scene.toml") + ":1:", 0) == 0, msg);
}

BOOST_AUTO_TEST_CASE(missing_file_cannot_be_opened) {
  const std::string path = scratch().path("no-such-scene.toml");
  BOOST_CHECK_EXCEPTION(
      ordo::load_scene_file(path), ordo::InputError, [&](const ordo::InputError& e) {
        return std::string(e.what()) == path + ": cannot open (No such file or directory)";
      });
  const std::string dir = scratch().path("");
  BOOST_CHECK_EXCEPTION(
      ordo::load_scene_file(dir), ordo::InputError, [&](const ordo::InputError& e) {
        return std::string(e.what()) == dir + ": not a regular file (a directory)";
      });
}

BOOST_AUTO_TEST_CASE(a_fifo_is_rejected_without_blocking) {
  // Opening a FIFO for reading blocks until a writer comes: the reader must not open it.
  const std::string path = scratch().path("scene.fifo");
  std::remove(path.c_str());
  BOOST_REQUIRE(mkfifo(path.c_str(), 0600) == 0);
  BOOST_CHECK_EXCEPTION(ordo::load_scene_file(path), ordo::InputError,
                        [&](const ordo::InputError& e) {
                          return std::string(e.what()) == path + ": not a regular file";
                        });
  std::remove(path.c_str());
}

BOOST_AUTO_TEST_CASE(nesting_deeper_than_the_limit_is_one_line_not_a_stack_overflow) {
  // 50,000 levels (about 100 KB) overflowed the stack in toml++'s recursive parser. The scan
  // stops at the first level over 32 and gives its position.
  const std::string why =
      "nested deeper than 32 levels (arrays, inline tables and dotted keys together)";
  std::string dotted = "a";
  for (int i = 0; i < 50'000; ++i) dotted += ".a";
  BOOST_TEST(error_of(dotted + " = 1\n") == at(1, 64) + why);
  std::string header = "[a";
  for (int i = 0; i < 50'000; ++i) header += ".a";
  BOOST_TEST(error_of(header + "]\n") == at(1, 65) + why);
  const std::string arrays = "x = " + std::string(50'000, '[') + std::string(50'000, ']') + "\n";
  BOOST_TEST(error_of(arrays) == at(1, 37) + why);
  std::string inline_tables = "x = ";
  for (int i = 0; i < 50'000; ++i) inline_tables += "{a = ";
  BOOST_TEST(error_of(inline_tables + "1" + std::string(50'000, '}') + "\n") == at(1, 160) + why);
  // Depth within the limit, inside strings and comments, is not nesting.
  BOOST_TEST(error_of(particle + "# [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[\n") ==
             "(no error)");
  BOOST_TEST(error_of("name = \"" + std::string(100, '[') + "\"\n" + particle) == "(no error)");
}

BOOST_AUTO_TEST_CASE(an_oversized_scene_is_rejected_before_it_is_read) {
  const std::string big(ordo::SceneLimits{}.max_bytes + 1, '#');
  BOOST_TEST(error_of(big) == scratch().path("scene.toml") +
                                  ": the file is 67108865 bytes, more "
                                  "than the 67108864 a scene file may have");
}

BOOST_AUTO_TEST_CASE(builders_too_large_are_rejected_before_anything_is_built) {
  // 3 x cloth 2048 (12.6 million particles) took 41 s to be rejected: now it is predicted from N.
  const std::string cloth = "[[builder]]\ntype = \"cloth\"\nN = 2048\n";
  BOOST_TEST(error_of(cloth + cloth + cloth) ==
             at(7, 1) +
                 "too many particles: this cloth builder makes 4194304 on top of 8388608 "
                 "(at most 10000000 in a scene)");
}

BOOST_AUTO_TEST_CASE(huge_positions_are_reported_as_such) {
  // A position of 1e308 gave "spring 0: rest length must be >= 0" (its length overflowed).
  const std::string far = "[[particle]]\nposition = [1e308, 0.0, 0.0]\nmass = 1.0\n";
  const std::string spring = "[[spring]]\na = 0\nb = 1\nk = 1.0\n";
  BOOST_TEST(error_of(far + particle + spring) ==
             at(2, 13) +
                 "'position' components must have magnitude <= 1e+150 (squared distances "
                 "must stay finite), got 1e+308");
  BOOST_TEST(error_of(particle + "[[particle]]\nposition = [1.0, 0.0, 0.0]\nvelocity = [0, -1e200, "
                                 "0]\nmass = 1.0\n")
                 .find("'velocity' components must have magnitude <= 1e+150") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(long_and_control_text_is_cut_and_escaped) {
  // A 10 MB unknown key was echoed whole; control characters in a name were printed raw.
  const std::string msg = error_of(particle + std::string(10'000'000, 'q') + " = 1\n");
  BOOST_TEST(msg == at(4, 1) + "unknown key '" + std::string(64, 'q') +
                        "'... (10000000 bytes) in [[particle]] (known: position, velocity, "
                        "mass, pinned)");
  BOOST_TEST(error_of("name = \"a\\u0001b\\u001b[31m\\n\"\n" + particle) ==
             at(1, 8) + "'name' must not contain control characters, got 'a\\x01b\\x1b[31m\\n'");
  BOOST_TEST(error_of("[[builder]]\ntype = \"\\u0007x'\\\\\"\n") ==
             at(2, 8) +
                 "unknown builder type '\\x07x\\'\\\\' (known: rope, cloth, membrane, "
                 "softbody)");
}

BOOST_AUTO_TEST_CASE(unknown_top_level_key_is_reported_at_the_key) {
  BOOST_TEST(error_of(particle + "colour = 3\n") ==
             at(4, 1) +
                 "unknown key 'colour' in [[particle]] (known: position, velocity, mass, pinned)");
  BOOST_TEST(
      error_of("t_end = 1.0\n  colour = 3\n" + particle) ==
      at(2, 3) +
          "unknown key 'colour' (known: name, t_end, gravity, drag, ground, builder, particle, "
          "spring, grain, grain_lattice, plane, contact)");
}

BOOST_AUTO_TEST_CASE(unknown_key_in_spring_and_builder_is_reported_at_the_key) {
  BOOST_TEST(error_of(two_particles + "[[spring]]\na = 0\nb = 1\nk = 1.0\nstiffness = 2\n") ==
             at(11, 1) + "unknown key 'stiffness' in [[spring]] (known: a, b, k, rest, damping)");
  BOOST_TEST(error_of("[[builder]]\ntype = \"cloth\"\nN = 4\ntension = 0.9\n") ==
             at(4, 1) +
                 "unknown key 'tension' in [[builder]] of type 'cloth' (known: type, offset, N, k, "
                 "c, bend)");
  BOOST_TEST(error_of("[[builder]]\ntype = \"rope\"\ndrag = 0.1\n") ==
             at(3, 1) +
                 "unknown key 'drag' in [[builder]] of type 'rope' (known: type, offset, N, k, c)");
}

BOOST_AUTO_TEST_CASE(wrong_types_are_reported_at_the_value) {
  BOOST_TEST(error_of("[[particle]]\nposition = [0.0, 0.0, 0.0]\nmass = \"heavy\"\n") ==
             at(3, 8) + "'mass' must be a number, not a string");
  BOOST_TEST(error_of("[[particle]]\nposition = [0.0, 0.0]\nmass = 1.0\n") ==
             at(2, 12) + "'position' must be an array of 3 numbers, not an array of 2");
  BOOST_TEST(error_of("[[particle]]\nposition = [0.0, \"up\", 0.0]\nmass = 1.0\n") ==
             at(2, 18) + "'position' must be a number, not a string");
  BOOST_TEST(error_of(particle + "pinned = 1\n") ==
             at(4, 10) + "'pinned' must be a boolean, not an integer");
  BOOST_TEST(error_of("gravity = -9.81\n" + particle) ==
             at(1, 11) + "'gravity' must be an array of 3 numbers, not a floating-point number");
  BOOST_TEST(error_of("t_end = \"long\"\n" + particle) ==
             at(1, 9) + "'t_end' must be a number, not a string");
  BOOST_TEST(error_of("name = 3\n" + particle) == at(1, 8) + "'name' must be a non-empty string");
  BOOST_TEST(error_of(two_particles + "[[spring]]\na = 0\nb = 1.5\nk = 1.0\n") ==
             at(9, 5) + "'b' must be an integer particle index, not a floating-point number");
  BOOST_TEST(error_of("[particle]\nposition = [0.0, 0.0, 0.0]\nmass = 1.0\n") ==
             at(1, 1) + "'particle' must be an array of tables ([[particle]]), not a table");
}

BOOST_AUTO_TEST_CASE(non_positive_mass_is_rejected_at_the_value) {
  BOOST_TEST(error_of("[[particle]]\nposition = [0.0, 0.0, 0.0]\nmass = 0\n") ==
             at(3, 8) + "'mass' must be > 0, got 0");
  BOOST_TEST(error_of("[[particle]]\nposition = [0.0, 0.0, 0.0]\nmass = -2.5\n") ==
             at(3, 8) + "'mass' must be > 0, got -2.5");
  BOOST_TEST(error_of("[[particle]]\nposition = [0.0, 0.0, 0.0]\nmass = nan\n") ==
             at(3, 8) + "'mass' must be finite, got nan");
}

BOOST_AUTO_TEST_CASE(missing_required_keys_are_reported_at_the_table) {
  BOOST_TEST(error_of("drag = 0.0\n[[particle]]\nmass = 1.0\n") ==
             at(2, 1) + "[[particle]] needs 'position'");
  BOOST_TEST(error_of("[[particle]]\nposition = [0.0, 0.0, 0.0]\n") ==
             at(1, 1) + "[[particle]] needs 'mass'");
  BOOST_TEST(error_of(two_particles + "[[spring]]\na = 0\nb = 1\n") ==
             at(7, 1) + "[[spring]] needs 'k'");
  BOOST_TEST(error_of(two_particles + "[[spring]]\nb = 1\nk = 1.0\n") ==
             at(7, 1) + "[[spring]] needs 'a'");
  BOOST_TEST(error_of("[[builder]]\nN = 4\n") ==
             at(1, 1) + "[[builder]] needs 'type' (rope, cloth, membrane or softbody)");
}

BOOST_AUTO_TEST_CASE(spring_naming_a_missing_particle_is_rejected) {
  BOOST_TEST(error_of(two_particles + "[[spring]]\na = 0\nb = 5\nk = 1.0\n") ==
             at(9, 5) + "'b' names particle 5, but there are 2 particles (indices 0..1)");
  BOOST_TEST(error_of(two_particles + "[[spring]]\na = -1\nb = 1\nk = 1.0\n") ==
             at(8, 5) + "'a' names particle -1, but there are 2 particles (indices 0..1)");
}

BOOST_AUTO_TEST_CASE(spring_from_a_particle_to_itself_is_rejected) {
  BOOST_TEST(error_of(two_particles + "[[spring]]\na = 1\nb = 1\nk = 1.0\n") ==
             at(9, 5) + "the spring connects particle 1 to itself");
}

BOOST_AUTO_TEST_CASE(spring_with_coincident_ends_is_rejected) {
  const std::string text =
      particle + particle + "\n[[spring]]\na = 0\nb = 1\nk = 1.0\nrest = 0.1\n";
  BOOST_TEST(
      error_of(text) ==
      at(8, 1) +
          "the ends of the spring (particles 0 and 1) coincide, so its direction is undefined");
}

BOOST_AUTO_TEST_CASE(negative_spring_constants_are_rejected_at_the_value) {
  const std::string head = two_particles + "[[spring]]\na = 0\nb = 1\n";
  BOOST_TEST(error_of(head + "k = -1.0\n") == at(10, 5) + "'k' must be >= 0, got -1");
  BOOST_TEST(error_of(head + "k = 1.0\nrest = -0.5\n") ==
             at(11, 8) + "'rest' must be >= 0, got -0.5");
  BOOST_TEST(error_of(head + "k = 1.0\ndamping = -1e-3\n") ==
             at(11, 11) + "'damping' must be >= 0, got -0.001");
}

BOOST_AUTO_TEST_CASE(scene_without_free_particles_is_rejected) {
  BOOST_TEST(error_of("t_end = 1.0\n") ==
             at(1, 1) + "no free particle (the scene has no particles)");
  BOOST_TEST(error_of("") == at(1, 1) + "no free particle (the scene has no particles)");
  BOOST_TEST(error_of(particle + "pinned = true\n") ==
             at(1, 1) + "no free particle (every particle is pinned)");
}

BOOST_AUTO_TEST_CASE(pinned_particle_with_velocity_is_rejected) {
  BOOST_TEST(error_of(particle + "pinned = true\nvelocity = [0.0, 1.0, 0.0]\n" + particle) ==
             at(5, 12) + "a pinned particle has zero velocity");
}

BOOST_AUTO_TEST_CASE(bad_top_level_values_are_rejected_at_the_value) {
  BOOST_TEST(error_of("t_end = 0.0\n" + particle) == at(1, 9) + "'t_end' must be > 0, got 0");
  BOOST_TEST(error_of("drag = -1\n" + particle) == at(1, 8) + "'drag' must be >= 0, got -1");
  BOOST_TEST(error_of("gravity = [0.0, 0.0, inf]\n" + particle) ==
             at(1, 22) + "'gravity' must be finite, got inf");
}

BOOST_AUTO_TEST_CASE(bad_builders_are_rejected_at_the_value) {
  BOOST_TEST(error_of("[[builder]]\ntype = \"jelly\"\n") ==
             at(2, 8) + "unknown builder type 'jelly' (known: rope, cloth, membrane, softbody)");
  BOOST_TEST(error_of("[[builder]]\ntype = \"kepler\"\n") ==
             at(2, 8) + "unknown builder type 'kepler' (known: rope, cloth, membrane, softbody)");
  BOOST_TEST(error_of("[[builder]]\ntype = 3\n") ==
             at(2, 8) + "'type' must be a string, not an integer");
  BOOST_TEST(error_of("[[builder]]\ntype = \"cloth\"\nN = 1\n") ==
             at(3, 5) + "'N' of cloth: expected an integer in [2, 2048], got 1");
  BOOST_TEST(error_of("[[builder]]\ntype = \"membrane\"\nN = 8\ntension = 0\n") ==
             at(4, 11) + "'tension' of membrane: expected a number > 0, got 0");
  BOOST_TEST(error_of("[[builder]]\ntype = \"rope\"\nk = \"stiff\"\n") ==
             at(3, 5) + "'k' must be a number, not a string");
  BOOST_TEST(error_of("[[builder]]\ntype = \"cloth\"\nbend = 2\n") ==
             at(3, 8) + "'bend' of cloth: expected 0 or 1, got 2");
  BOOST_TEST(error_of("[[builder]]\ntype = \"rope\"\noffset = [1.0]\n") ==
             at(3, 10) + "'offset' must be an array of 3 numbers, not an array of 1");
}

BOOST_AUTO_TEST_CASE(good_file_round_trips_to_the_scene_built_by_hand) {
  const std::string text = R"(# a rope, a loose particle tied to its end, and an anchor
name = "rope-and-weight"
t_end = 0.5
gravity = [0.0, -1.0, -9.0]
drag = 0.05

[[builder]]                 # particles 0..2
type = "rope"
N = 3
k = 200.0
c = 0
offset = [0.0, 0.0, 1.0]

[[particle]]                # particle 3
position = [1.0, 0.0, 0.0]
velocity = [0.0, 0.5, 0.0]
mass = 0.25

[[particle]]                # particle 4
position = [2, 0, 1]
mass = 2
pinned = true

[[spring]]
a = 2
b = 3
k = 50.0                    # rest: the initial distance, 1

[[spring]]
a = 3
b = 4
k = 10
rest = 0.5
damping = 0.1
)";
  const std::string path = scratch().write("good.toml", text);
  const ordo::SceneFile file = ordo::read_scene_file(path);
  BOOST_TEST(file.name == "rope-and-weight");
  BOOST_TEST(file.t_end == 0.5);

  ordo::Scene expected = ordo::make_rope({3, 200.0, 0.0, 0.0});
  for (auto& p : expected.particles) p.position += Vector3(0.0, 0.0, 1.0);
  expected.gravity = Vector3(0.0, -1.0, -9.0);
  expected.drag = 0.05;
  expected.particles.push_back({Vector3(1.0, 0.0, 0.0), Vector3(0.0, 0.5, 0.0), 0.25, false});
  expected.particles.push_back({Vector3(2.0, 0.0, 1.0), Vector3::Zero(), 2.0, true});
  expected.springs.push_back({2, 3, 50.0, 1.0, 0.0});
  expected.springs.push_back({3, 4, 10.0, 0.5, 0.1});

  const ordo::Scene& got = file.scene;
  BOOST_TEST((got.gravity - expected.gravity).norm() == 0.0);
  BOOST_TEST(got.drag == expected.drag);
  BOOST_TEST_REQUIRE(got.particles.size() == expected.particles.size());
  for (std::size_t i = 0; i < got.particles.size(); ++i) {
    BOOST_TEST_CONTEXT("particle " << i) {
      BOOST_TEST((got.particles[i].position - expected.particles[i].position).norm() == 0.0);
      BOOST_TEST((got.particles[i].velocity - expected.particles[i].velocity).norm() == 0.0);
      BOOST_TEST(got.particles[i].mass == expected.particles[i].mass);
      BOOST_TEST(got.particles[i].pinned == expected.particles[i].pinned);
    }
  }
  BOOST_TEST_REQUIRE(got.springs.size() == expected.springs.size());
  for (std::size_t s = 0; s < got.springs.size(); ++s) {
    BOOST_TEST_CONTEXT("spring " << s) {
      BOOST_TEST(got.springs[s].a == expected.springs[s].a);
      BOOST_TEST(got.springs[s].b == expected.springs[s].b);
      BOOST_TEST(got.springs[s].k == expected.springs[s].k);
      BOOST_TEST(got.springs[s].rest == expected.springs[s].rest);
      BOOST_TEST(got.springs[s].damping == expected.springs[s].damping);
    }
  }

  // As a problem: the same ODE, bit for bit, as the hand-built scene.
  const ordo::Problem p = ordo::load_scene_file(path);
  const ordo::MassSpringSystem hand(expected);
  BOOST_TEST(p.name == "rope-and-weight");
  BOOST_TEST(p.t0 == 0.0);
  BOOST_TEST(p.t_end == 0.5);
  BOOST_TEST((p.measure == ordo::ErrorMeasure::particle_position));
  BOOST_TEST(p.params.at("drag") == 0.05);
  BOOST_TEST_REQUIRE(p.system->size() == 6 * 3);  // free: particles 1, 2, 3
  BOOST_TEST((p.y0 - hand.initial_state()).cwiseAbs().maxCoeff() == 0.0);
  Vector y = p.y0;
  y.setLinSpaced(0.1, 2.0);
  Vector f1(y.size()), f2(y.size());
  p.system->rhs(0, y, f1);
  hand.rhs(0, y, f2);
  BOOST_TEST((f1 - f2).cwiseAbs().maxCoeff() == 0.0);
}

BOOST_AUTO_TEST_CASE(name_defaults_to_the_file_stem_and_builders_may_be_combined) {
  const std::string text =
      "[[builder]]\ntype = \"cloth\"\nN = 3\n"
      "[[builder]]\ntype = \"softbody\"\nN = 2\noffset = [2.0, 0.0, 0.0]\n";
  const ordo::Problem p = ordo::load_scene_file(scratch().write("pair.toml", text));
  BOOST_TEST(p.name == "pair");
  BOOST_TEST(p.t_end == 1.0);
  const auto& sys = dynamic_cast<const ordo::MassSpringSystem&>(*p.system);
  BOOST_TEST(sys.scene().particles.size() == 9u + 8u);
  BOOST_TEST(sys.free_count() == (9 - 2) + (8 - 4));
  BOOST_TEST(sys.scene().springs.size() == static_cast<std::size_t>(12 + 8 + 12 + 12 + 4));
  BOOST_TEST((sys.scene().particles[9].position - Vector3(2.0, 0.0, 0.0)).norm() == 0.0);
  BOOST_TEST(sys.scene().springs[20].a == 9);  // first softbody spring, shifted by 9
}

BOOST_AUTO_TEST_SUITE_END()
