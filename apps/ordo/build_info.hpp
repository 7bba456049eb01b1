// SPDX-License-Identifier: BSD-3-Clause
// What the `ordo` binary was built from and with: version, git description, compiler, build type,
// SUNDIALS and Eigen versions. Recorded in every metadata sidecar and printed by --version.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace ordo::cli {

/// "0.1.0": the project version the tool was configured with.
std::string version();

/// @brief {"ordo_version", "git_describe", "compiler", "build_type", "sundials_version",
/// "eigen_version"}; git_describe is taken when CMake configured the build tree.
nlohmann::json build_info();

}  // namespace ordo::cli
