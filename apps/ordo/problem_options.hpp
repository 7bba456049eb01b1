// SPDX-License-Identifier: BSD-3-Clause
// The problem-selecting options shared by the commands that integrate something:
// --problem NAME [--param k=v ...], --scene FILE, or --system LIB.so [--problem NAME]
// [--param k=v ...], read into an ordo::ParamMap and turned into an ordo::Problem by the library
// (make_problem, the scene-file loader or the plugin loader).
#pragma once

#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "ordo/problems/problem.hpp"
#include "output_files.hpp"

namespace ordo::cli {

/// What the user asked for, validated but not yet built.
struct ProblemSpec {
  std::string problem;         ///< built-in problem or plugin system name; empty for a scene file
  std::string scene;           ///< scene file path; empty otherwise
  std::string system;          ///< plugin library path (--system); empty otherwise
  ParamMap params;             ///< --param overrides, key -> value text
  bool energy_ledger = false;  ///< --energy-ledger: with_energy_ledger() around the problem
};

/// @brief Names the problem's input files (--scene, --system) to the command's output plan, so
/// that no output may name them.
void add_problem_inputs(OutputPlan& plan, const ProblemSpec& spec);

/// Adds --problem, --param, --scene, --system and --energy-ledger to a command's options.
void add_problem_options(boost::program_options::options_description& options);

/// @brief Reads the options added by add_problem_options.
/// @throws InputError when none of --problem, --scene and --system is given, --scene is combined
///         with either, --sweep with --system, a --param lacks "=" or a key, or a key is given
///         twice.
ProblemSpec read_problem_spec(const boost::program_options::variables_map& vm);

/// @brief Builds the problem through the library, with its energy ledger when asked; its
/// InputErrors propagate.
Problem build_problem(const ProblemSpec& spec);

/// @brief CSV column names of the state: the problem's component_names when it has them (plugin
/// systems may declare them); x0,y0,z0,...,vx0,vy0,vz0,... for particle scenes (positions of the
/// free particles, then their velocities), and likewise for grains and SPH fluids (every
/// particle free); the energy ledger's dissipated_<mechanism> after the columns of its system;
/// y0,y1,... otherwise.
std::vector<std::string> state_columns(const Problem& problem);

}  // namespace ordo::cli
