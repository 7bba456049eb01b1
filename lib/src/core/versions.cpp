// SPDX-License-Identifier: BSD-3-Clause
// Dependency versions from the version macros of their headers (the library is the one place
// that sees every dependency's include directories).
#include "ordo/core/versions.hpp"

#include <klu.h>
#include <sundials/sundials_config.h>
#include <toml++/impl/version.h>
#include <Eigen/Core>
#include <boost/version.hpp>

namespace ordo {
namespace {

std::string dotted(int major, int minor, int patch) {
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(patch);
}

}  // namespace

std::vector<std::pair<std::string, std::string>> dependency_versions() {
  return {
      {"sundials", SUNDIALS_VERSION},
      {"eigen", dotted(EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
      {"klu", dotted(KLU_MAIN_VERSION, KLU_SUB_VERSION, KLU_SUBSUB_VERSION)},
      {"tomlplusplus", dotted(TOML_LIB_MAJOR, TOML_LIB_MINOR, TOML_LIB_PATCH)},
      {"boost", dotted(BOOST_VERSION / 100000, BOOST_VERSION / 100 % 1000, BOOST_VERSION % 100)}};
}

}  // namespace ordo
