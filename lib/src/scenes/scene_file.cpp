// SPDX-License-Identifier: BSD-3-Clause
// Scene files in TOML (toml++): reading, checking every key, type and value with its source
// position, and assembling builders, particles and springs into a Scene (format in
// docs/scenes.md).
#include "ordo/scenes/scene_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <toml++/toml.h>

#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"
#include "ordo/core/message_text.hpp"
#include "ordo/scenes/mass_spring.hpp"
#include "problems/params.hpp"
#include "scenes/toml_nesting.hpp"

namespace ordo {
namespace {

/// The particles a builder will make, from its N (docs/problems.md): rope N, cloth and membrane
/// N^2, softbody N^3; known before anything is allocated.
Real predicted_particles(const std::string& type, const detail::ResolvedParams& params) {
  const Real n = params.at("N");
  if (type == "rope") return n;
  if (type == "softbody") return n * n * n;
  return n * n;
}

std::string type_name(toml::node_type type) {
  switch (type) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

/// 'key' (built by appending: GCC 12 warns falsely on "'" + std::string).
std::string quote_key(std::string_view key) {
  std::string out;
  out.reserve(key.size() + 2);
  out += '\'';
  out += key;
  out += '\'';
  return out;
}

std::string one_line(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

/// Reads one document, failing with "source:line:column: message".
class SceneReader {
 public:
  SceneReader(std::string source, const SceneLimits& limits)
      : source_(std::move(source)), limits_(limits) {}

  SceneFile read(std::string_view text);

 private:
  [[noreturn]] void fail(const toml::source_region& where, const std::string& message) const {
    fail_at(where.begin.line, where.begin.column, message);
  }
  [[noreturn]] void fail_at(std::uint32_t line, std::uint32_t column,
                            const std::string& message) const {
    throw InputError(source_ + ":" + std::to_string(line == 0 ? 1 : line) + ":" +
                     std::to_string(column == 0 ? 1 : column) + ": " + message);
  }

  void check_keys(const toml::table& table, const std::vector<std::string>& known,
                  const std::string& where) const;
  std::vector<const toml::table*> tables(const toml::table& root, std::string_view key) const;
  Real number(const toml::node& node, std::string_view key) const;
  Real non_negative(const toml::node& node, std::string_view key) const;
  Vector3 vec3(const toml::node& node, std::string_view key) const;
  Vector3 coordinates(const toml::node& node, std::string_view key) const;
  Index index(const toml::node& node, std::string_view key) const;

  const detail::ProblemEntry& builder_entry(const toml::table& table) const;
  detail::ResolvedParams builder_params(const toml::table& table,
                                        const detail::ProblemEntry& entry) const;
  struct PlannedBuilder {
    const toml::table* table;
    const detail::ProblemEntry* entry;
    detail::ResolvedParams params;
  };
  std::vector<PlannedBuilder> plan_builders(const toml::table& root) const;
  void read_builder(const PlannedBuilder& plan, Scene& scene) const;
  void read_particle(const toml::table& table, Scene& scene) const;
  void read_spring(const toml::table& table, Scene& scene) const;
  void read_ground(const toml::node& node, Scene& scene) const;
  /// A grain file's [[grain]], [[plane]] and [contact] (no mass-spring key may be present).
  GrainScene read_grain_scene(const toml::table& root) const;
  void read_grain(const toml::table& table, GrainScene& scene) const;
  void read_grain_lattice(const toml::table& table, GrainScene& scene) const;
  void read_plane(const toml::table& table, GrainScene& scene) const;
  void read_contact(const toml::node& node, GrainScene& scene) const;
  const toml::node& required(const toml::table& table, const char* key, const char* where) const;
  Real positive(const toml::node& node, std::string_view key) const;
  /// A radius > 0 and at most max_coordinate (the cell side and squared reach stay finite).
  Real grain_radius(const toml::node& node) const;

  std::string source_;
  SceneLimits limits_;
};

void SceneReader::check_keys(const toml::table& table, const std::vector<std::string>& known,
                             const std::string& where) const {
  for (auto&& [key, node] : table) {
    bool ok = false;
    for (const std::string& k : known) ok = ok || key.str() == k;
    if (!ok) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      fail(key.source(),
           "unknown key " + quote_for_message(key.str()) + where + " (known: " + list + ")");
    }
  }
}

std::vector<const toml::table*> SceneReader::tables(const toml::table& root,
                                                    std::string_view key) const {
  std::vector<const toml::table*> out;
  const toml::node* node = root.get(key);
  if (node == nullptr) return out;
  const toml::array* array = node->as_array();
  if (array == nullptr || !array->is_array_of_tables()) {
    fail(node->source(), quote_key(key) + " must be an array of tables ([[" + std::string(key) +
                             "]]), not " + type_name(node->type()));
  }
  for (const toml::node& entry : *array) out.push_back(entry.as_table());
  return out;
}

Real SceneReader::number(const toml::node& node, std::string_view key) const {
  Real value = 0;
  if (const auto* i = node.as_integer()) {
    value = static_cast<Real>(i->get());
  } else if (const auto* f = node.as_floating_point()) {
    value = f->get();
  } else {
    fail(node.source(), quote_key(key) + " must be a number, not " + type_name(node.type()));
  }
  if (!std::isfinite(value)) {
    fail(node.source(), quote_key(key) + " must be finite, got " + setting_text(value));
  }
  return value;
}

Real SceneReader::non_negative(const toml::node& node, std::string_view key) const {
  const Real value = number(node, key);
  if (value < 0) {
    fail(node.source(), quote_key(key) + " must be >= 0, got " + setting_text(value));
  }
  return value;
}

Vector3 SceneReader::vec3(const toml::node& node, std::string_view key) const {
  const toml::array* array = node.as_array();
  if (array == nullptr || array->size() != 3) {
    fail(node.source(),
         quote_key(key) + " must be an array of 3 numbers, not " +
             (array ? "an array of " + std::to_string(array->size()) : type_name(node.type())));
  }
  Vector3 v;
  for (int c = 0; c < 3; ++c) v[c] = number(*array->get(static_cast<std::size_t>(c)), key);
  return v;
}

Vector3 SceneReader::coordinates(const toml::node& node, std::string_view key) const {
  const Vector3 v = vec3(node, key);
  for (int c = 0; c < 3; ++c) {
    if (std::abs(v[c]) > limits_.max_coordinate) {
      fail(node.as_array()->get(static_cast<std::size_t>(c))->source(),
           quote_key(key) +
               " components must have magnitude <= " + setting_text(limits_.max_coordinate) +
               " (squared distances must stay " + "finite), got " + setting_text(v[c]));
    }
  }
  return v;
}

Index SceneReader::index(const toml::node& node, std::string_view key) const {
  const auto* i = node.as_integer();
  if (i == nullptr) {
    fail(node.source(),
         quote_key(key) + " must be an integer particle index, not " + type_name(node.type()));
  }
  return static_cast<Index>(i->get());
}

const detail::ProblemEntry& SceneReader::builder_entry(const toml::table& table) const {
  const toml::node* type_node = table.get("type");
  if (type_node == nullptr) {
    fail(table.source(), "[[builder]] needs 'type' (rope, cloth, membrane or softbody)");
  }
  const auto* type = type_node->as_string();
  if (type == nullptr) {
    fail(type_node->source(), "'type' must be a string, not " + type_name(type_node->type()));
  }
  const detail::ProblemEntry* entry = detail::find_problem_entry(type->get());
  if (entry == nullptr || entry->make_scene == nullptr) {
    fail(type_node->source(), "unknown builder type " + quote_for_message(type->get()) +
                                  " (known: rope, cloth, membrane, softbody)");
  }
  return *entry;
}

detail::ResolvedParams SceneReader::builder_params(const toml::table& table,
                                                   const detail::ProblemEntry& entry) const {
  std::vector<std::string> known{"type", "offset"};
  for (const detail::ParamSpec& spec : entry.params) {
    if (spec.name != "drag") known.push_back(spec.name);
  }
  check_keys(table, known, " in [[builder]] of type '" + entry.name + "'");

  detail::ResolvedParams params;
  for (const detail::ParamSpec& spec : entry.params) {
    params[spec.name] = spec.default_value;
    if (spec.name == "drag") continue;  // the scene's drag, set at the top level
    const toml::node* node = table.get(spec.name);
    if (node == nullptr) continue;
    Real value = 0;
    std::string shown;
    if (const auto* b = node->as_boolean(); b != nullptr && spec.kind == detail::ParamKind::flag) {
      value = b->get() ? 1 : 0;
      shown = b->get() ? "true" : "false";
    } else {
      value = number(*node, spec.name);
      shown = setting_text(value);
    }
    if (!detail::accepts(spec, value)) {
      fail(node->source(), quote_key(spec.name) + " of " + entry.name + ": expected " +
                               detail::requirement(spec) + ", got " + shown);
    }
    params[spec.name] = value;
  }
  return params;
}

std::vector<SceneReader::PlannedBuilder> SceneReader::plan_builders(const toml::table& root) const {
  // Every builder's particles are predicted from its N before any is built, so that a scene
  // too large is rejected at once, not after building the builders before the one that overflows.
  std::vector<PlannedBuilder> plans;
  Real total = 0;
  for (const toml::table* t : tables(root, "builder")) {
    const detail::ProblemEntry& entry = builder_entry(*t);
    PlannedBuilder plan{t, &entry, builder_params(*t, entry)};
    const Real predicted = predicted_particles(entry.name, plan.params);
    if (total + predicted > static_cast<Real>(limits_.max_particles)) {
      fail(t->source(), "too many particles: this " + entry.name + " builder makes " +
                            setting_text(predicted) + " on top of " + setting_text(total) +
                            " (at most " + std::to_string(limits_.max_particles) + " in a scene)");
    }
    total += predicted;
    plans.push_back(std::move(plan));
  }
  return plans;
}

void SceneReader::read_builder(const PlannedBuilder& plan, Scene& scene) const {
  const toml::table& table = *plan.table;
  const detail::ProblemEntry& entry = *plan.entry;
  const Vector3 offset =
      table.get("offset") ? coordinates(*table.get("offset"), "offset") : Vector3(Vector3::Zero());
  const auto first = static_cast<Index>(scene.particles.size());
  Scene part;
  try {
    part = entry.make_scene(plan.params);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    fail(table.source(), one_line(e.what()));
  }
  const auto springs = static_cast<Index>(scene.springs.size() + part.springs.size());
  if (springs > limits_.max_springs) {
    fail(table.source(), "too many springs: " + std::to_string(springs) + " (at most " +
                             std::to_string(limits_.max_springs) + " in a scene)");
  }
  for (Particle& p : part.particles) {
    p.position += offset;
    scene.particles.push_back(p);
  }
  for (Spring s : part.springs) {
    s.a += first;
    s.b += first;
    scene.springs.push_back(s);
  }
}

void SceneReader::read_particle(const toml::table& table, Scene& scene) const {
  check_keys(table, {"position", "velocity", "mass", "pinned"}, " in [[particle]]");
  Particle p;
  const toml::node* position = table.get("position");
  if (position == nullptr) fail(table.source(), "[[particle]] needs 'position'");
  p.position = coordinates(*position, "position");
  const toml::node* mass = table.get("mass");
  if (mass == nullptr) fail(table.source(), "[[particle]] needs 'mass'");
  p.mass = number(*mass, "mass");
  if (!(p.mass > 0)) {
    fail(mass->source(), "'mass' must be > 0, got " + setting_text(p.mass));
  }
  if (const toml::node* pinned = table.get("pinned")) {
    const auto* b = pinned->as_boolean();
    if (b == nullptr) {
      fail(pinned->source(), "'pinned' must be a boolean, not " + type_name(pinned->type()));
    }
    p.pinned = b->get();
  }
  if (const toml::node* velocity = table.get("velocity")) {
    p.velocity = coordinates(*velocity, "velocity");
    if (p.pinned && !p.velocity.isZero(0)) {
      fail(velocity->source(), "a pinned particle has zero velocity");
    }
  }
  if (static_cast<Index>(scene.particles.size()) >= limits_.max_particles) {
    fail(table.source(),
         "too many particles (at most " + std::to_string(limits_.max_particles) + " in a scene)");
  }
  scene.particles.push_back(p);
}

void SceneReader::read_spring(const toml::table& table, Scene& scene) const {
  check_keys(table, {"a", "b", "k", "rest", "damping"}, " in [[spring]]");
  const auto n = static_cast<Index>(scene.particles.size());
  Spring s;
  Index* ends[2] = {&s.a, &s.b};
  const char* names[2] = {"a", "b"};
  for (int e = 0; e < 2; ++e) {
    const toml::node* node = table.get(names[e]);
    if (node == nullptr) fail(table.source(), std::string("[[spring]] needs '") + names[e] + "'");
    *ends[e] = index(*node, names[e]);
    if (*ends[e] < 0 || *ends[e] >= n) {
      fail(node->source(), quote_key(names[e]) + " names particle " + std::to_string(*ends[e]) +
                               ", but there are " + std::to_string(n) + " particles (indices 0.." +
                               std::to_string(n - 1) + ")");
    }
  }
  if (s.a == s.b) {
    fail(table.get("b")->source(),
         "the spring connects particle " + std::to_string(s.a) + " to itself");
  }
  const Real distance = (scene.particles[static_cast<std::size_t>(s.b)].position -
                         scene.particles[static_cast<std::size_t>(s.a)].position)
                            .norm();
  if (!(distance > 0)) {
    fail(table.source(), "the ends of the spring (particles " + std::to_string(s.a) + " and " +
                             std::to_string(s.b) + ") coincide, so its direction is undefined");
  }
  const toml::node* k = table.get("k");
  if (k == nullptr) fail(table.source(), "[[spring]] needs 'k'");
  s.k = non_negative(*k, "k");
  const toml::node* rest = table.get("rest");
  s.rest = rest ? non_negative(*rest, "rest") : distance;
  const toml::node* damping = table.get("damping");
  s.damping = damping ? non_negative(*damping, "damping") : 0;
  if (static_cast<Index>(scene.springs.size()) >= limits_.max_springs) {
    fail(table.source(),
         "too many springs (at most " + std::to_string(limits_.max_springs) + " in a scene)");
  }
  scene.springs.push_back(s);
}

void SceneReader::read_ground(const toml::node& node, Scene& scene) const {
  const toml::table* table = node.as_table();
  if (table == nullptr)
    fail(node.source(), "'ground' must be a table ([ground]), not " + type_name(node.type()));
  check_keys(*table, {"height", "contact", "restitution"}, " in [ground]");
  GroundPlane g;
  if (const toml::node* height = table->get("height")) g.height = number(*height, "height");
  if (const toml::node* contact = table->get("contact")) {
    const auto* text = contact->as_string();
    if (text == nullptr || (text->get() != "bounce" && text->get() != "stop")) {
      fail(contact->source(),
           "'contact' must be \"bounce\" or \"stop\", got " +
               (text ? quote_for_message(text->get()) : type_name(contact->type())));
    }
    g.contact = text->get() == "stop" ? GroundPlane::Contact::stop : GroundPlane::Contact::bounce;
  }
  if (const toml::node* restitution = table->get("restitution")) {
    if (g.contact == GroundPlane::Contact::stop)
      fail(restitution->source(), "'restitution' applies to contact = \"bounce\" only");
    g.restitution = number(*restitution, "restitution");
    if (!(g.restitution > 0 && g.restitution <= 1)) {
      fail(restitution->source(),
           "'restitution' must be in (0, 1], got " + setting_text(g.restitution));
    }
  }
  for (std::size_t i = 0; i < scene.particles.size(); ++i) {
    const Particle& p = scene.particles[i];
    if (p.pinned || p.position.z() > g.height) continue;
    fail(node.source(), "particle " + std::to_string(i) +
                            " starts at z = " + setting_text(p.position.z()) +
                            ", not above the ground at height " + setting_text(g.height));
  }
  scene.ground = g;
}

const toml::node& SceneReader::required(const toml::table& table, const char* key,
                                        const char* where) const {
  const toml::node* node = table.get(key);
  if (node == nullptr) fail(table.source(), std::string(where) + " needs '" + key + "'");
  return *node;
}

Real SceneReader::positive(const toml::node& node, std::string_view key) const {
  const Real value = number(node, key);
  if (!(value > 0))
    fail(node.source(), quote_key(key) + " must be > 0, got " + setting_text(value));
  return value;
}

Real SceneReader::grain_radius(const toml::node& node) const {
  const Real r = positive(node, "radius");
  if (r > limits_.max_coordinate) {
    fail(node.source(), "'radius' must be <= " + setting_text(limits_.max_coordinate) + ", got " +
                            setting_text(r));
  }
  return r;
}

void SceneReader::read_grain(const toml::table& table, GrainScene& scene) const {
  check_keys(table, {"position", "velocity", "radius", "mass"}, " in [[grain]]");
  Grain g;
  g.position = coordinates(required(table, "position", "[[grain]]"), "position");
  if (const toml::node* velocity = table.get("velocity"))
    g.velocity = coordinates(*velocity, "velocity");
  g.radius = grain_radius(required(table, "radius", "[[grain]]"));
  g.mass = positive(required(table, "mass", "[[grain]]"), "mass");
  if (static_cast<Index>(scene.grains.size()) >= limits_.max_particles) {
    fail(table.source(),
         "too many grains (at most " + std::to_string(limits_.max_particles) + " in a scene)");
  }
  scene.grains.push_back(g);
}

void SceneReader::read_grain_lattice(const toml::table& table, GrainScene& scene) const {
  check_keys(table, {"origin", "counts", "spacing", "radius", "mass", "velocity"},
             " in [[grain_lattice]]");
  const Vector3 origin = coordinates(required(table, "origin", "[[grain_lattice]]"), "origin");
  const toml::node& counts_node = required(table, "counts", "[[grain_lattice]]");
  const toml::array* counts = counts_node.as_array();
  if (counts == nullptr || counts->size() != 3)
    fail(counts_node.source(), "'counts' must be an array of 3 integers");
  Index count[3] = {};
  Real total = 1;
  for (std::size_t d = 0; d < 3; ++d) {
    const toml::node& c = *counts->get(d);
    const auto* i = c.as_integer();
    if (i == nullptr || i->get() < 1)
      fail(c.source(), "'counts' must hold integers >= 1, got " +
                           (i ? std::to_string(i->get()) : type_name(c.type())));
    count[d] = static_cast<Index>(i->get());
    total *= static_cast<Real>(count[d]);
  }
  if (static_cast<Real>(scene.grains.size()) + total > static_cast<Real>(limits_.max_particles)) {
    fail(table.source(), "too many grains: this lattice makes " + setting_text(total) +
                             " (at most " + std::to_string(limits_.max_particles) + " in a scene)");
  }
  const Real spacing = positive(required(table, "spacing", "[[grain_lattice]]"), "spacing");
  Grain g;
  g.radius = grain_radius(required(table, "radius", "[[grain_lattice]]"));
  g.mass = positive(required(table, "mass", "[[grain_lattice]]"), "mass");
  if (const toml::node* velocity = table.get("velocity"))
    g.velocity = coordinates(*velocity, "velocity");
  for (Index k = 0; k < count[2]; ++k)
    for (Index j = 0; j < count[1]; ++j)
      for (Index i = 0; i < count[0]; ++i) {
        g.position = origin + spacing * Vector3(static_cast<Real>(i), static_cast<Real>(j),
                                                static_cast<Real>(k));
        scene.grains.push_back(g);
      }
}

void SceneReader::read_plane(const toml::table& table, GrainScene& scene) const {
  check_keys(table, {"point", "normal"}, " in [[plane]]");
  ContactPlane p;
  p.point = coordinates(required(table, "point", "[[plane]]"), "point");
  const toml::node& normal = required(table, "normal", "[[plane]]");
  const Vector3 n = coordinates(normal, "normal");
  // The squared norm of a huge normal overflows: scale by the largest component first.
  const Real largest = n.cwiseAbs().maxCoeff();
  if (!(largest > 0)) fail(normal.source(), "'normal' must not be the zero vector");
  p.normal = (n / largest).normalized();
  scene.planes.push_back(p);
}

void SceneReader::read_contact(const toml::node& node, GrainScene& scene) const {
  const toml::table* table = node.as_table();
  if (table == nullptr)
    fail(node.source(), "'contact' must be a table ([contact]), not " + type_name(node.type()));
  check_keys(*table, {"law", "stiffness", "zeta", "restitution"}, " in [contact]");
  ContactModel& c = scene.contact;
  if (const toml::node* law = table->get("law")) {
    const auto* text = law->as_string();
    if (text == nullptr || (text->get() != "linear" && text->get() != "hertz")) {
      fail(law->source(), "'law' must be \"linear\" or \"hertz\", got " +
                              (text ? quote_for_message(text->get()) : type_name(law->type())));
    }
    c.law = text->get() == "hertz" ? ContactLaw::hertz : ContactLaw::linear;
  }
  if (const toml::node* k = table->get("stiffness")) c.stiffness = positive(*k, "stiffness");
  if (const toml::node* zeta = table->get("zeta")) {
    if (c.law != ContactLaw::linear)
      fail(zeta->source(), "'zeta' applies to law = \"linear\" only");
    c.damping_ratio = number(*zeta, "zeta");
    if (!(c.damping_ratio >= 0 && c.damping_ratio < 1))
      fail(zeta->source(), "'zeta' must be in [0, 1), got " + setting_text(c.damping_ratio));
  }
  if (const toml::node* e = table->get("restitution")) {
    if (c.law != ContactLaw::hertz)
      fail(e->source(), "'restitution' applies to law = \"hertz\" only");
    c.restitution = number(*e, "restitution");
    if (!(c.restitution > 0 && c.restitution <= 1))
      fail(e->source(), "'restitution' must be in (0, 1], got " + setting_text(c.restitution));
  }
}

GrainScene SceneReader::read_grain_scene(const toml::table& root) const {
  for (const char* key : {"builder", "particle", "spring", "ground"}) {
    if (const toml::node* node = root.get(key)) {
      fail(node->source(), quote_key(key) +
                               " cannot be used with grains ([[grain]], [[grain_lattice]], "
                               "[[plane]], [contact]): "
                               "a scene file holds particles and springs, or grains");
    }
  }
  GrainScene scene;
  if (const toml::node* gravity = root.get("gravity")) scene.gravity = vec3(*gravity, "gravity");
  if (const toml::node* drag = root.get("drag")) scene.drag = non_negative(*drag, "drag");
  if (const toml::node* contact = root.get("contact")) read_contact(*contact, scene);
  for (const toml::table* t : tables(root, "grain_lattice")) read_grain_lattice(*t, scene);
  for (const toml::table* t : tables(root, "grain")) read_grain(*t, scene);
  for (const toml::table* t : tables(root, "plane")) read_plane(*t, scene);
  if (scene.grains.empty())
    fail_at(1, 1, "no grain (a grain scene needs [[grain]] or [[grain_lattice]] entries)");
  // Every value was checked with its position above; this is a safety net.
  if (const std::string defect = grain_scene_defect(scene); !defect.empty()) fail_at(1, 1, defect);
  return scene;
}

SceneFile SceneReader::read(std::string_view text) {
  if (text.size() > limits_.max_bytes) {
    fail_at(1, 1,
            "the scene is " + std::to_string(text.size()) + " bytes, more than the " +
                std::to_string(limits_.max_bytes) + " a scene file may have");
  }
  if (const auto deep = detail::find_excess_nesting(text, limits_.max_depth)) {
    fail_at(deep->line, deep->column,
            "nested deeper than " + std::to_string(limits_.max_depth) +
                " levels (arrays, inline tables and dotted keys together)");
  }
  toml::table root;
  try {
    root = toml::parse(text, source_);
  } catch (const toml::parse_error& e) {
    fail(e.source(), one_line(e.description()));
  }
  check_keys(root,
             {"name", "t_end", "gravity", "drag", "ground", "builder", "particle", "spring",
              "grain", "grain_lattice", "plane", "contact"},
             "");

  SceneFile out;
  out.name = std::filesystem::path(source_).stem().string();
  if (const toml::node* name = root.get("name")) {
    const auto* s = name->as_string();
    if (s == nullptr || s->get().empty()) {
      fail(name->source(), "'name' must be a non-empty string");
    }
    if (has_control_character(s->get())) {
      fail(name->source(),
           "'name' must not contain control characters, got " + quote_for_message(s->get()));
    }
    out.name = s->get();
  }
  if (const toml::node* t_end = root.get("t_end")) {
    out.t_end = number(*t_end, "t_end");
    if (!(out.t_end > 0)) {
      fail(t_end->source(), "'t_end' must be > 0, got " + setting_text(out.t_end));
    }
  }
  if (root.get("grain") || root.get("grain_lattice") || root.get("plane") || root.get("contact")) {
    out.grains = read_grain_scene(root);
    return out;
  }
  Scene& scene = out.scene;
  if (const toml::node* gravity = root.get("gravity")) scene.gravity = vec3(*gravity, "gravity");
  if (const toml::node* drag = root.get("drag")) scene.drag = non_negative(*drag, "drag");

  for (const PlannedBuilder& plan : plan_builders(root)) read_builder(plan, scene);
  for (const toml::table* t : tables(root, "particle")) read_particle(*t, scene);
  for (const toml::table* t : tables(root, "spring")) read_spring(*t, scene);
  if (const toml::node* ground = root.get("ground")) read_ground(*ground, scene);

  if (scene.free_count() == 0) {
    fail_at(1, 1,
            scene.particles.empty() ? "no free particle (the scene has no particles)"
                                    : "no free particle (every particle is pinned)");
  }
  // Everything scene_defect() checks has been reported with its position above; this is a
  // safety net so that MassSpringSystem never sees an unusable scene.
  if (const std::string defect = scene_defect(scene); !defect.empty()) fail_at(1, 1, defect);
  return out;
}

/// p with params, which its rebuild (and theirs) keeps too.
Problem with_params(Problem p, const std::map<std::string, Real>& params) {
  p.params = params;
  p.rebuild = [scene_rebuild = p.rebuild, params] { return with_params(scene_rebuild(), params); };
  return p;
}

}  // namespace

SceneFile parse_scene(std::string_view text, const std::string& source_name,
                      const SceneLimits& limits) {
  return SceneReader(source_name, limits).read(text);
}

SceneFile read_scene_file(const std::string& path, const SceneLimits& limits) {
  // stat first: opening a FIFO blocks until a writer comes, and a directory "opens" on Linux.
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    throw InputError(path + ": cannot open (" + std::strerror(errno) + ")");
  }
  if (!S_ISREG(info.st_mode)) {
    throw InputError(path + ": not a regular file" +
                     (S_ISDIR(info.st_mode) ? std::string(" (a directory)") : std::string()));
  }
  if (static_cast<std::uintmax_t>(info.st_size) > limits.max_bytes) {
    throw InputError(path + ": the file is " + std::to_string(info.st_size) +
                     " bytes, more than the " + std::to_string(limits.max_bytes) +
                     " a scene file may have");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read");
  return parse_scene(text.str(), path, limits);
}

Problem load_scene_file(const std::string& path) {
  SceneFile file = read_scene_file(path);
  if (file.grains) {
    const Real drag = file.grains->drag;
    Problem p = make_grain_problem(file.name, std::move(*file.grains), file.t_end);
    return with_params(std::move(p), {{"drag", drag}});
  }
  const Real drag = file.scene.drag;
  Problem p = make_scene_problem(file.name, std::move(file.scene), file.t_end);
  return with_params(std::move(p), {{"drag", drag}});
}

}  // namespace ordo
