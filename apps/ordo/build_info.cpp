// SPDX-License-Identifier: BSD-3-Clause
// Build information from compile definitions set in apps/ordo/CMakeLists.txt and from Eigen's
// version macros.
#include "build_info.hpp"

#include <Eigen/Core>

#ifndef ORDO_VERSION
#error "ORDO_VERSION must be defined by the build (apps/ordo/CMakeLists.txt)"
#endif
#ifndef ORDO_GIT_DESCRIBE
#define ORDO_GIT_DESCRIBE "unknown"
#endif
#ifndef ORDO_BUILD_TYPE
#define ORDO_BUILD_TYPE ""
#endif
#ifndef ORDO_SUNDIALS_VERSION
#define ORDO_SUNDIALS_VERSION "unknown"
#endif

namespace ordo::cli {
namespace {

std::string compiler() {
#if defined(__clang__)
  return __VERSION__;  // "Clang 14.0.6 ..." already names the compiler
#elif defined(__GNUC__)
  return "GCC " __VERSION__;
#elif defined(_MSC_VER)
  return "MSVC " + std::to_string(_MSC_FULL_VER);
#else
  return "unknown";
#endif
}

}  // namespace

std::string version() { return ORDO_VERSION; }

nlohmann::json build_info() {
  const std::string build_type = ORDO_BUILD_TYPE;
  return {{"ordo_version", version()},
          {"git_describe", ORDO_GIT_DESCRIBE},
          {"compiler", compiler()},
          {"build_type", build_type.empty() ? "none" : build_type},
          {"sundials_version", ORDO_SUNDIALS_VERSION},
          {"eigen_version", std::to_string(EIGEN_WORLD_VERSION) + "." +
                                std::to_string(EIGEN_MAJOR_VERSION) + "." +
                                std::to_string(EIGEN_MINOR_VERSION)}};
}

}  // namespace ordo::cli
