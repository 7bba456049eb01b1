// SPDX-License-Identifier: BSD-3-Clause
// Plugin systems: a shared library built against the installed ordo registers one or more
// systems, which every command then takes (`ordo run|converge|bench|stability --system LIB.so
// [--problem NAME] [--param k=v ...]`, `ordo problems --system LIB.so`). Guide: docs/plugins.md.
//
//   #include <ordo/problems/plugin.hpp>
//   ORDO_PLUGIN(registry) {
//     registry.add({.name = "robertson", .description = "...", .params = {...},
//                   .make = [](const ordo::ResolvedParams& p) { ...; return problem; }});
//   }
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ordo/problems/params.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/version.hpp"

namespace ordo {

/// @brief One system of a plugin: what a built-in problem declares, and its factory.
///
/// make(params) receives every declared parameter, each admissible (defaults filled in) and
/// returns the problem: system (its capabilities say whether it has a sparse or dense Jacobian, a
/// split, second-order structure, an energy), y0, t0, t_end, and optionally exact,
/// default_atol (one value per component, > 0) and component_names (CSV columns). name, params
/// and rebuild are set by ordo: rebuild calls make again with the same parameters.
///
/// Concurrency contract: make may be called from several threads at once and must return an
/// independent problem each time (no system object shared between two calls). A study gives
/// each worker thread its own problem from rebuild, so a system may keep `mutable` workspace
/// and need not be thread-safe itself.
struct PluginSystem {
  // Default member initialisers: a designated initialiser may leave any field out, warning-free.
  std::string name{};         ///< the --problem NAME: letters, digits, - _ .; unique in the library
  std::string description{};  ///< one line, for `ordo problems`
  std::vector<ParamSpec> params{};
  std::function<Problem(const ResolvedParams&)> make{};
};

/// @brief What a plugin's registration function fills.
class PluginRegistry {
 public:
  /// @brief Adds a system.
  /// @throws std::invalid_argument when the name is empty, contains a blank, a comma or a
  ///         control character, or is taken; when make is empty; when a parameter name is
  ///         empty or repeated, or its default is not admissible
  void add(PluginSystem system);
  const std::vector<PluginSystem>& systems() const { return systems_; }

 private:
  std::vector<PluginSystem> systems_;
};

/// The plugin interface's version: raised whenever PluginSystem, PluginRegistry, Problem,
/// ParamSpec or OdeSystem change in a way that an already built plugin would misread.
inline constexpr std::uint32_t plugin_abi_version = 2;  // 2: Problem::events

}  // namespace ordo

extern "C" {
/// @brief What a plugin's entry point returns. The first two fields keep their place in every
/// ABI, so a loader can always read them; register_systems is called only when both match.
struct OrdoPluginEntry {
  std::uint32_t abi_version;  ///< ordo::plugin_abi_version of the headers compiled with
  const char* ordo_version;   ///< ORDO_VERSION_STRING of the headers compiled with
  void (*register_systems)(void* registry);  ///< receives an ordo::PluginRegistry*
};
}

/// The name of the entry point, `const OrdoPluginEntry* ordo_plugin_entry(void)`.
#define ORDO_PLUGIN_ENTRY_SYMBOL "ordo_plugin_entry"

/// @brief Defines the plugin's entry point; the braced body that follows registers its systems
/// into the ordo::PluginRegistry& named by the argument. Once per shared library.
#define ORDO_PLUGIN(registry)                                                           \
  static void ordo_plugin_register_systems(::ordo::PluginRegistry& registry);           \
  static void ordo_plugin_register_erased(void* r) {                                    \
    ordo_plugin_register_systems(*static_cast<::ordo::PluginRegistry*>(r));             \
  }                                                                                     \
  extern "C" __attribute__((visibility("default"))) const OrdoPluginEntry*              \
  ordo_plugin_entry() noexcept {                                                        \
    static const OrdoPluginEntry entry{::ordo::plugin_abi_version, ORDO_VERSION_STRING, \
                                       &ordo_plugin_register_erased};                   \
    return &entry;                                                                      \
  }                                                                                     \
  static void ordo_plugin_register_systems(::ordo::PluginRegistry& registry)
