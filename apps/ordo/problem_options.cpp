// SPDX-License-Identifier: BSD-3-Clause
// --problem / --param / --scene / --system: parsing, validation and construction of the Problem.
#include "problem_options.hpp"

#include <string>
#include <string_view>

#include "cli.hpp"

#include "ordo/core/errors.hpp"
#include "ordo/problems/energy_ledger.hpp"
#include "ordo/problems/plugin_loader.hpp"
#include "ordo/scenes/grains.hpp"
#include "ordo/scenes/mass_spring.hpp"
#include "ordo/scenes/scene_file.hpp"
#include "ordo/scenes/sph.hpp"

namespace po = boost::program_options;

namespace ordo::cli {

void add_problem_options(po::options_description& options) {
  options.add_options()                                                              //
      ("problem", po::value<std::string>()->value_name("NAME"),                      //
       "built-in problem (see the list below)")                                      //
      ("param", po::value<std::vector<std::string>>()->value_name("KEY=VALUE"),      //
       "problem parameter, repeatable: --param N=16 --param k=2e3")                  //
      ("scene", po::value<std::string>()->value_name("FILE"),                        //
       "scene file (TOML) instead of --problem")                                     //
      ("system", po::value<std::string>()->value_name("LIB.so"),                     //
       "plugin library (docs/plugins.md); --problem then names one of its systems")  //
      ("energy-ledger",                                                              //
       "integrate the energy each dissipative mechanism takes out beside the state, so that "
       "energy_drift is numerical error only (docs/energy_ledger.md)");
}

ProblemSpec read_problem_spec(const po::variables_map& vm) {
  ProblemSpec spec;
  const bool has_problem = vm.count("problem") > 0;
  const bool has_scene = vm.count("scene") > 0;
  const bool has_system = vm.count("system") > 0;
  if (has_scene && has_system) throw InputError("--scene: cannot be combined with --system");
  if (has_problem && has_scene) throw InputError("--scene: cannot be combined with --problem");
  if (!has_problem && !has_scene && !has_system)
    throw InputError(
        "--problem: required (or --scene FILE, or --system LIB.so); see --help for the problems");
  if (has_system) {
    spec.system = vm["system"].as<std::string>();
    if (spec.system.empty()) throw InputError("--system: must not be empty");
    if (vm.count("sweep"))
      throw InputError("--sweep: only with a built-in --problem, not with --system");
  }
  if (has_problem) {
    spec.problem = vm["problem"].as<std::string>();
    if (spec.problem.empty()) throw InputError("--problem: must not be empty");
  } else if (has_scene) {
    spec.scene = vm["scene"].as<std::string>();
    if (spec.scene.empty()) throw InputError("--scene: must not be empty");
  }
  spec.energy_ledger = vm.count("energy-ledger") > 0;
  if (spec.energy_ledger && vm.count("sweep"))
    throw InputError(
        "--energy-ledger: not with --sweep (a grid point is built from its parameters)");
  if (vm.count("param")) {
    if (has_scene)
      throw InputError("--param: only with --problem (a scene file sets its own parameters)");
    for (const auto& kv : vm["param"].as<std::vector<std::string>>()) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos) reject("--param", "expected KEY=VALUE", kv);
      std::string key = kv.substr(0, eq);
      std::string value = kv.substr(eq + 1);
      if (key.empty()) reject("--param", "expected KEY=VALUE with a non-empty key", kv);
      if (value.empty()) reject("--param", "expected KEY=VALUE with a non-empty value", kv);
      if (const auto it = spec.params.find(key); it != spec.params.end())
        throw InputError("--param: duplicate key '" + key + "' (" + key + "=" + it->second +
                         " and " + kv + ")");
      spec.params.emplace(std::move(key), std::move(value));
    }
  }
  return spec;
}

void add_problem_inputs(OutputPlan& plan, const ProblemSpec& spec) {
  if (!spec.scene.empty()) plan.add_input("--scene", spec.scene);
  if (!spec.system.empty()) plan.add_input("--system", spec.system);
}

namespace {
Problem build_plain_problem(const ProblemSpec& spec) {
  if (!spec.scene.empty()) return load_scene_file(spec.scene);
  if (!spec.system.empty())
    return make_plugin_problem(load_plugin(spec.system).system(spec.problem), spec.params);
  return make_problem(spec.problem, spec.params);
}
}  // namespace

Problem build_problem(const ProblemSpec& spec) {
  Problem problem = build_plain_problem(spec);
  return spec.energy_ledger ? with_energy_ledger(problem) : problem;
}

namespace {
constexpr const char* xyz[3] = {"x", "y", "z"};
constexpr const char* vxyz[3] = {"vx", "vy", "vz"};

/// prefix + index, appended piecewise (GCC 12 warns falsely, -Wrestrict, on "y" + to_string(i)).
std::string column(std::string_view prefix, Index index) {
  std::string name(prefix);
  name += std::to_string(index);
  return name;
}
}  // namespace

namespace {
/// x0,y0,z0,...,vx0,... for particles with the given indices (positions, then velocities).
template <class Indices>
std::vector<std::string> particle_columns(const Indices& particles) {
  std::vector<std::string> columns;
  for (const char* const* axes : {xyz, vxyz})
    for (const Index p : particles)
      for (int a = 0; a < 3; ++a) columns.push_back(column(axes[a], p));
  return columns;
}

std::vector<std::string> system_columns(const OdeSystem& system) {
  // Particle scenes: y = [x; v], three coordinates per free particle, particle by particle;
  // columns carry the scene's particle index (pinned particles have none). Grains and SPH
  // fluids: every particle is free, indexed by its slot.
  if (const auto* scene = dynamic_cast<const MassSpringSystem*>(&system))
    return particle_columns(scene->free_particles());
  if (dynamic_cast<const GrainSystem*>(&system) || dynamic_cast<const SphSystem*>(&system)) {
    std::vector<Index> slots(static_cast<std::size_t>(system.size() / 6));
    for (std::size_t i = 0; i < slots.size(); ++i) slots[i] = static_cast<Index>(i);
    return particle_columns(slots);
  }
  if (const auto* ledger = dynamic_cast<const EnergyLedgerSystem*>(&system)) {
    std::vector<std::string> columns = system_columns(ledger->system());
    for (const std::string& mechanism : ledger->mechanism_names())
      columns.push_back("dissipated_" + mechanism);
    return columns;
  }
  std::vector<std::string> columns;
  for (Index i = 0; i < system.size(); ++i) columns.push_back(column("y", i));
  return columns;
}
}  // namespace

std::vector<std::string> state_columns(const Problem& problem) {
  if (!problem.component_names.empty()) return problem.component_names;
  return system_columns(*problem.system);
}

}  // namespace ordo::cli
