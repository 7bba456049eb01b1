// SPDX-License-Identifier: BSD-3-Clause
// The provenance block of every result: build information, library versions, the machine, the
// command line and the methods' resolved settings.
#include "provenance.hpp"

#include <unistd.h>

#include <array>
#include <ctime>
#include <fstream>
#include <thread>

#include "build_info.hpp"
#include "cli.hpp"
#include "ordo/core/versions.hpp"
#include "ordo/methods/registry.hpp"
#include "vtk_series.hpp"

#ifndef ORDO_CXX_FLAGS
#define ORDO_CXX_FLAGS "unknown"
#endif

namespace ordo::cli {
namespace {

std::string host_name() {
  std::array<char, 256> name{};
  if (gethostname(name.data(), name.size() - 1) != 0) return "unknown";
  return name.data();
}

}  // namespace

std::string cxx_flags() { return ORDO_CXX_FLAGS; }

std::string cpu_model() {
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);)
    if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos)
      return line.substr(line.find(':') + 2);
  return "unknown";
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  char buf[32] = "";
  if (gmtime_r(&now, &tm)) std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

nlohmann::json method_settings_json(const std::string& method,
                                    const std::vector<std::pair<std::string, std::string>>& s) {
  nlohmann::json settings = nlohmann::json::object();
  for (const auto& [key, value] : s) settings[key] = value;
  return {{"method", method}, {"settings", std::move(settings)}};
}

nlohmann::json study_method_settings(const std::vector<std::string>& methods,
                                     const IntegratorOptions& shared, const Problem& problem) {
  nlohmann::json out = nlohmann::json::array();
  for (const std::string& name : methods)
    out.push_back(method_settings_json(
        name, method_settings(method_info(name), shared, *problem.system, problem.t0, problem.y0)));
  return out;
}

nlohmann::json provenance_json(const std::vector<std::string>& argv, nlohmann::json methods) {
  const nlohmann::json build = build_info();
  nlohmann::json libraries = nlohmann::json::object();
  for (const auto& [name, v] : dependency_versions()) libraries[name] = v;
  libraries["nlohmann_json"] = std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                               std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                               std::to_string(NLOHMANN_JSON_VERSION_PATCH);
  libraries["vtk"] = built_with_vtk() ? nlohmann::json(vtk_version()) : nlohmann::json(nullptr);
  return {{"ordo", {{"version", build["ordo_version"]}, {"git_describe", build["git_describe"]}}},
          {"build",
           {{"compiler", build["compiler"]},
            {"build_type", build["build_type"]},
            {"cxx_flags", cxx_flags()}}},
          {"libraries", std::move(libraries)},
          {"machine",
           {{"cpu", cpu_model()},
            {"cores", std::thread::hardware_concurrency()},
            {"host", host_name()}}},
          {"command_line", shell_join(argv)},
          {"argv", argv},
          {"created_utc", utc_now()},
          {"methods", std::move(methods)}};
}

}  // namespace ordo::cli
