// SPDX-License-Identifier: BSD-3-Clause
// The provenance block every result of `ordo run`, `converge`, `bench` and `stability` carries:
// what built the tool, the libraries, the machine, the command line and every resolved setting
// of every method. Keys: docs/cli.md, "Provenance".
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "ordo/integrate/options.hpp"
#include "ordo/problems/problem.hpp"

namespace ordo::cli {

/// A method's settings as (key, value) text: {"method": name, "settings": {key: value, ...}}.
nlohmann::json method_settings_json(const std::string& method,
                                    const std::vector<std::pair<std::string, std::string>>& s);

/// @brief The settings of every method of a study on problem (method_settings() of the
/// library, each made from options_for(info, shared)), in the given order.
nlohmann::json study_method_settings(const std::vector<std::string>& methods,
                                     const IntegratorOptions& shared, const Problem& problem);

/// @brief The provenance block: {"ordo": {version, git_describe}, "build": {compiler,
/// build_type, cxx_flags}, "libraries": {sundials, eigen, klu, tomlplusplus, boost,
/// nlohmann_json, vtk}, "machine": {cpu, cores, host}, "command_line", "argv", "created_utc",
/// "methods": methods}.
nlohmann::json provenance_json(const std::vector<std::string>& argv, nlohmann::json methods);

/// The compiler flags of the build type the tool was built with.
std::string cxx_flags();

/// The CPU's model name from /proc/cpuinfo ("unknown" when there is none).
std::string cpu_model();

/// The current time in UTC, "2026-12-22T01:23:45Z".
std::string utc_now();

}  // namespace ordo::cli
