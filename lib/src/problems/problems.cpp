// SPDX-License-Identifier: BSD-3-Clause
// The registry of built-in problems: parameters with defaults and admissible values,
// make_problem(), problem_names() and measure_error().
#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <system_error>

#include "ordo/core/errors.hpp"
#include "ordo/problems/builtin.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/scenes/builders.hpp"
#include "ordo/scenes/grains.hpp"
#include "ordo/scenes/mass_spring.hpp"
#include "ordo/scenes/sph.hpp"
#include "problems/params.hpp"

namespace ordo {
namespace detail {
namespace {

constexpr Index max_sheet_n = 2048;      // 4.2 million particles
constexpr Index max_rope_n = 1'000'000;  // a million particles
constexpr Index max_softbody_n = 128;    // 2.1 million particles

ParamSpec count_param(const char* name, Index def, Index min, Index max) {
  return ParamSpec{name, static_cast<Real>(def), ParamKind::count, min, max};
}

Index as_index(Real value) { return static_cast<Index>(value); }

/// A Problem around a system that is also its exact solution.
template <class System>
Problem wrap(const std::string& name, std::shared_ptr<System> sys, Real t_end,
             const ResolvedParams& params) {
  Problem p;
  p.name = name;
  p.y0 = sys->initial_state();
  p.t0 = 0;
  p.t_end = t_end;
  p.exact = sys;
  p.system = std::move(sys);
  p.measure = ErrorMeasure::max_norm;
  p.params = params;
  return p;
}

Problem make_harmonic(const ResolvedParams& p) {
  return wrap("harmonic", std::make_shared<HarmonicOscillator>(p.at("m"), p.at("k")), 10.0, p);
}
Problem make_damped(const ResolvedParams& p) {
  return wrap("damped", std::make_shared<DampedOscillator>(p.at("m"), p.at("k"), p.at("c")), 10.0,
              p);
}
Problem make_projectile(const ResolvedParams& p) {
  Problem problem = wrap("projectile", std::make_shared<Projectile>(p.at("g")), 2.0, p);
  // Reported, not answered: the exact solution goes on below the ground (problems.md).
  Events ground;
  ground.specs = {{"ground", -1, false, false}};
  ground.values = [](Real, ConstVectorRef y, VectorRef g) { g[0] = y[2]; };
  problem.events = std::make_shared<const Events>(std::move(ground));
  return problem;
}
Problem make_bouncing_ball(const ResolvedParams& p) {
  auto ball = std::make_shared<BouncingBall>(p.at("g"), p.at("e"), p.at("h0"));
  // To the apex after the tenth bounce: ten impacts, none near the end of the run.
  const Real t_end = ball->bounce_time(10) +
                     std::pow(p.at("e"), 10) * std::sqrt(2 * p.at("g") * p.at("h0")) / p.at("g");
  Problem problem = wrap("bouncing-ball", ball, t_end, p);
  problem.events = std::make_shared<const Events>(ball->events());
  problem.component_names = {"z", "v"};
  return problem;
}
Problem make_kepler(const ResolvedParams& p) {
  Problem problem = wrap("kepler", std::make_shared<KeplerProblem>(p.at("e")), 2.5, p);
  // L = q1 p2 - q2 p1 = sqrt(1 - e^2): the force is central (problems.md).
  problem.invariants = {{"angular_momentum", 1, [](Real, ConstVectorRef y, VectorRef value) {
                           value[0] = KeplerProblem::angular_momentum(y);
                         }}};
  return problem;
}
Problem make_stiff_decay(const ResolvedParams& p) {
  return wrap("stiff-decay", std::make_shared<StiffDecay>(p.at("lambda")), 1.0, p);
}

Problem make_robertson(const ResolvedParams& p) {
  auto sys = std::make_shared<Robertson>();
  Problem problem;
  problem.name = "robertson";
  problem.y0 = sys->initial_state();
  problem.t0 = 0;
  problem.t_end = p.at("t_end");
  problem.system = std::move(sys);
  problem.measure = ErrorMeasure::max_norm;
  problem.params = p;
  problem.component_names = {"y1", "y2", "y3"};
  // y2 stays below 4e-5: an absolute tolerance that resolves it (problems.md).
  problem.default_atol = Vector{{1e-10, 1e-14, 1e-10}};
  problem.invariants = {{"mass", 1, [](Real, ConstVectorRef y, VectorRef value) {
                           value[0] = Robertson::total_mass(y);
                         }}};
  return problem;
}

Scene rope_scene(const ResolvedParams& p) {
  return make_rope(RopeParams{as_index(p.at("N")), p.at("k"), p.at("c"), p.at("drag")});
}
Scene cloth_scene(const ResolvedParams& p) {
  return make_cloth(
      ClothParams{as_index(p.at("N")), p.at("k"), p.at("c"), p.at("bend") != 0, p.at("drag")});
}
Scene membrane_scene(const ResolvedParams& p) {
  return make_membrane(
      MembraneParams{as_index(p.at("N")), p.at("k"), p.at("c"), p.at("tension"), p.at("drag")});
}
Scene softbody_scene(const ResolvedParams& p) {
  return make_softbody(SoftbodyParams{as_index(p.at("N")), p.at("k"), p.at("c"), p.at("drag")});
}

template <Scene (*Build)(const ResolvedParams&)>
Problem scene_problem(const char* name, const ResolvedParams& p) {
  Problem problem = make_scene_problem(name, Build(p), 1.0);
  problem.params = p;
  return problem;
}

Problem make_grain_collision(const ResolvedParams& p) {
  const ContactLaw law = p.at("law") != 0 ? ContactLaw::hertz : ContactLaw::linear;
  const bool modes = p.at("modes") != 0;
  if (modes && law == ContactLaw::hertz)
    throw OptionError("params.modes", "contact modes need the linear law (law=0)");
  auto collision =
      std::make_shared<GrainCollision>(law, p.at("k"), p.at("zeta"), p.at("v"), p.at("e"));
  Problem problem =
      make_grain_problem("grain-collision", collision->scene(), collision->t_end(), modes);
  if (law == ContactLaw::linear) problem.exact = collision;
  problem.params = p;
  return problem;
}
Problem make_grain_pile_problem(const ResolvedParams& p) {
  // 1.5 s: the lattice (8 layers of 25 at the defaults) lands by 0.3 s; docs/grains.md shows
  // the kinetic energy at t_end below 1e-6 of the initial potential energy drop.
  Problem problem = make_grain_problem(
      "grain-pile", make_grain_pile({as_index(p.at("N")), p.at("k"), p.at("zeta"), p.at("drag")}),
      1.5);
  problem.params = p;
  return problem;
}
Problem make_grain_column_problem(const ResolvedParams& p) {
  Problem problem = make_grain_problem(
      "grain-column",
      make_grain_column({as_index(p.at("columns")), p.at("aspect"), p.at("k"), p.at("zeta")}), 1.0);
  problem.params = p;
  return problem;
}

void add_grain_entries(std::vector<ProblemEntry>& e) {
  const ParamSpec zeta_grains{"zeta", 0.5, ParamKind::eccentricity};  // in [0, 1)
  const ParamSpec k_grains{"k", 1e4, ParamKind::positive};
  e.push_back({"grain-collision",
               "two equal grains head-on along x, linear or Hertz contact; exact solution (linear)",
               {{"zeta", 0.3, ParamKind::eccentricity},
                {"k", 1e4, ParamKind::positive},
                {"v", 1.0, ParamKind::positive},
                {"law", 0.0, ParamKind::flag},
                {"e", 0.5, ParamKind::restitution},
                {"modes", 0.0, ParamKind::flag}},
               make_grain_collision});
  e.push_back({"grain-pile",
               "N grains dropped into a box (ground and four walls) settle under gravity",
               {count_param("N", 200, 1, 1'000'000),
                k_grains,
                zeta_grains,
                {"drag", 0.0, ParamKind::non_negative}},
               make_grain_pile_problem});
  e.push_back({"grain-column",
               "a packed column of grains against a back wall collapses onto the ground",
               {count_param("columns", 8, 1, 1000),
                {"aspect", 2.0, ParamKind::positive},
                k_grains,
                zeta_grains},
               make_grain_column_problem});
}

// SPH fluids (docs/fluids.md): a column at rest, Martin & Moyce's dam break.
Problem make_sph_column_problem(const ResolvedParams& p) {
  const SphColumnParams c{p.at("W"), p.at("H"), as_index(p.at("n")), p.at("alpha"), p.at("c")};
  Problem problem = make_sph_problem("sph-column", make_sph_column(c), p.at("t_end"));
  problem.params = p;
  return problem;
}
Problem make_dam_break_problem(const ResolvedParams& p) {
  const DamBreakParams d{p.at("a"), as_index(p.at("n")), 5, p.at("alpha"), p.at("c")};
  // T = t sqrt(2 g / a): t_end = T_end sqrt(a / (2 g)).
  const Real t_end = p.at("T_end") * std::sqrt(d.a / (2 * 9.81));
  Problem problem = make_sph_problem("dam-break", make_dam_break(d), t_end);
  problem.params = p;
  return problem;
}
void add_sph_entries(std::vector<ProblemEntry>& e) {
  // c0 in units of sqrt(g H), H the fluid's height: 10 for a fluid at rest; 20 for the dam
  // break, 10 times its fastest speed (Ritter's front, 2 sqrt(g H)), docs/fluids.md.
  const ParamSpec c{"c", 10.0, ParamKind::positive};
  e.push_back({"sph-column",
               "WCSPH: a 2-D water column W x H at rest in a tank; bottom pressure rho0 g H",
               {{"W", 1.0, ParamKind::positive},
                {"H", 1.0, ParamKind::positive},
                count_param("n", 30, 4, 400),
                {"alpha", 0.1, ParamKind::non_negative},
                c,
                {"t_end", 2.0, ParamKind::positive}},
               make_sph_column_problem});
  e.push_back({"dam-break",
               "WCSPH: a 2-D column a x 2a released against a tank's left wall (Martin & Moyce)",
               {{"a", 0.05715, ParamKind::positive},
                count_param("n", 25, 4, 400),
                {"alpha", 0.02, ParamKind::non_negative},
                {"c", 20.0, ParamKind::positive},
                {"T_end", 2.5, ParamKind::positive}},
               make_dam_break_problem});
}

std::vector<ProblemEntry> build_entries() {
  const ParamSpec k{"k", 1e3, ParamKind::positive};
  const ParamSpec c{"c", 0.01, ParamKind::non_negative};
  const ParamSpec drag{"drag", 0.0, ParamKind::non_negative};
  std::vector<ProblemEntry> e;
  e.push_back({"harmonic",
               "x'' = -(k/m) x, x(0) = 1; exact solution cos(w t), energy",
               {{"m", 1.0, ParamKind::positive}, {"k", 1.0, ParamKind::positive}},
               make_harmonic});
  e.push_back({"damped",
               "m x'' = -k x - c x', x(0) = 1; exact solution in every damping regime",
               {{"m", 1.0, ParamKind::positive},
                {"k", 1.0, ParamKind::positive},
                {"c", 0.2, ParamKind::non_negative}},
               make_damped});
  e.push_back({"projectile",
               "x'' = (0, 0, g) in 3-D from (0, 0, 0) at (1, 0, 10); exact solution",
               {{"g", -9.81, ParamKind::real}},
               make_projectile});
  e.push_back({"bouncing-ball",
               "z'' = -g, dropped from h0 onto a floor that reflects v to -e v; exact impacts",
               {{"e", 0.9, ParamKind::restitution},
                {"g", 9.81, ParamKind::positive},
                {"h0", 1.0, ParamKind::positive}},
               make_bouncing_ball});
  e.push_back({"kepler",
               "q'' = -q/|q|^3, the two-body orbit of eccentricity e; exact solution",
               {{"e", 0.5, ParamKind::eccentricity}},
               make_kepler});
  e.push_back({"stiff-decay",
               "y' = lambda (y - cos t) - sin t, stiff for lambda << -1; IMEX split",
               {{"lambda", -1e4, ParamKind::non_positive}},
               make_stiff_decay});
  e.push_back({"robertson",
               "Robertson's stiff kinetics, y(0) = (1, 0, 0); invariant y1 + y2 + y3 = 1",
               {{"t_end", 1e5, ParamKind::positive}},
               make_robertson});
  e.push_back({"rope",
               "a rope of N particles pinned at one end, released horizontal (a scene)",
               {count_param("N", 20, 2, max_rope_n), k, c, drag},
               [](const ResolvedParams& p) { return scene_problem<rope_scene>("rope", p); },
               rope_scene});
  e.push_back({"cloth",
               "an N x N cloth hanging from two corners, at rest at t = 0 (a scene)",
               {count_param("N", 32, 2, max_sheet_n), k, c, {"bend", 0.0, ParamKind::flag}, drag},
               [](const ResolvedParams& p) { return scene_problem<cloth_scene>("cloth", p); },
               cloth_scene});
  e.push_back(
      {"membrane",
       "an N x N sheet pinned along its border, rest lengths times tension (a scene)",
       {count_param("N", 32, 3, max_sheet_n), k, c, {"tension", 1.0, ParamKind::positive}, drag},
       [](const ResolvedParams& p) { return scene_problem<membrane_scene>("membrane", p); },
       membrane_scene});
  e.push_back({"softbody",
               "an N x N x N soft block hanging from its pinned top face (a scene)",
               {count_param("N", 6, 2, max_softbody_n), k, c, drag},
               [](const ResolvedParams& p) { return scene_problem<softbody_scene>("softbody", p); },
               softbody_scene});
  add_grain_entries(e);
  add_sph_entries(e);
  return e;
}

}  // namespace

const std::vector<ProblemEntry>& problem_entries() {
  static const std::vector<ProblemEntry> entries = build_entries();
  return entries;
}

Problem make_from_entry(const ProblemEntry& entry, const ResolvedParams& params) {
  Problem problem = entry.make(params);
  // The entry lives in problem_entries() for the program's lifetime; the parameters are copied.
  problem.rebuild = [&entry, params] { return make_from_entry(entry, params); };
  return problem;
}

const ProblemEntry* find_problem_entry(std::string_view name) {
  for (const ProblemEntry& e : problem_entries()) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

}  // namespace detail

std::vector<std::string> problem_names() {
  std::vector<std::string> names;
  for (const detail::ProblemEntry& e : detail::problem_entries()) names.push_back(e.name);
  return names;
}

Problem make_problem(const std::string& name, const ParamMap& params) {
  const detail::ProblemEntry* entry = detail::find_problem_entry(name);
  if (entry == nullptr) {
    std::string known;
    for (const std::string& n : problem_names()) known += (known.empty() ? "" : ", ") + n;
    throw OptionError("problem", "unknown problem '" + name + "' (known: " + known + ")");
  }
  const ResolvedParams resolved = resolve_params(name, entry->params, params);
  return detail::make_from_entry(*entry, resolved);
}

Real measure_error(const Problem& problem, ConstVectorRef y, ConstVectorRef y_ref) {
  if (y.size() != y_ref.size() || (problem.system && y.size() != problem.system->size())) {
    throw std::invalid_argument("measure_error: the states have different sizes");
  }
  if (problem.measured_size > 0 && problem.measured_size < y.size()) {
    Problem own;
    own.measure = problem.measure;
    return measure_error(own, y.head(problem.measured_size), y_ref.head(problem.measured_size));
  }
  if (problem.measure == ErrorMeasure::max_norm) {
    return y.size() == 0 ? Real(0) : (y - y_ref).cwiseAbs().maxCoeff();
  }
  // particle_position: y = [x; v] with x = (x_0, ..., x_{n-1}) the 3-D free positions.
  if (y.size() % 6 != 0) {
    throw std::invalid_argument("measure_error: a particle state has 6 numbers per particle");
  }
  const Index n = y.size() / 6;
  Real worst = 0;
  for (Index i = 0; i < n; ++i) {
    worst = std::max(worst, (y.segment<3>(3 * i) - y_ref.segment<3>(3 * i)).norm());
  }
  return worst;
}

}  // namespace ordo
