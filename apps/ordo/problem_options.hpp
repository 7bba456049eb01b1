// SPDX-License-Identifier: BSD-3-Clause
// The problem-selecting options shared by the commands that integrate something:
// --problem NAME [--param k=v ...] or --scene FILE, read into an ordo::ParamMap and turned into an
// ordo::Problem by the library (make_problem or the scene-file loader).
#pragma once

#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "ordo/problems/problem.hpp"

namespace ordo::cli {

/// What the user asked for, validated but not yet built.
struct ProblemSpec {
  std::string problem;  ///< built-in problem name; empty when a scene file is given
  std::string scene;    ///< scene file path; empty when a built-in problem is given
  ParamMap params;      ///< --param overrides, key -> value text
};

/// Adds --problem, --param and --scene to a command's options.
void add_problem_options(boost::program_options::options_description& options);

/// @brief Reads the options added by add_problem_options.
/// @throws InputError when neither or both of --problem and --scene are given, a --param lacks
///         "=" or a key, or a key is given twice.
ProblemSpec read_problem_spec(const boost::program_options::variables_map& vm);

/// @brief Builds the problem through the library; its InputErrors propagate.
Problem build_problem(const ProblemSpec& spec);

/// @brief CSV column names of the state: x0,y0,z0,...,vx0,vy0,vz0,... for particle scenes
/// (positions of the free particles, then their velocities), y0,y1,... otherwise.
std::vector<std::string> state_columns(const Problem& problem);

}  // namespace ordo::cli
