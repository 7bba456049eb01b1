// SPDX-License-Identifier: BSD-3-Clause
// Plugin systems, the host side: the loader (dlopen, entry point, version checks; libraries are
// never closed once loaded) and the checked construction of a plugin's problem.
#include <dlfcn.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <set>

#include "ordo/core/errors.hpp"
#include "ordo/problems/plugin_loader.hpp"
#include "problems/plain_name.hpp"

namespace ordo {
namespace {

using detail::in_quotes;
using detail::is_plain_name;

std::string names_of(const std::vector<PluginSystem>& systems) {
  std::string out;
  for (const PluginSystem& s : systems) out += (out.empty() ? "" : ", ") + s.name;
  return out;
}

[[noreturn]] void fail_system(const std::string& message) { throw OptionError("system", message); }

void check_component_names(const std::vector<std::string>& names, Index n,
                           const std::string& where) {
  if (names.empty()) return;
  if (static_cast<Index>(names.size()) != n)
    fail_system(where + ": " + std::to_string(names.size()) + " component names for " +
                std::to_string(n) + " components");
  std::set<std::string_view> seen;
  for (const std::string& name : names) {
    if (!is_plain_name(name) || name == "t")
      fail_system(where + ": component name " + in_quotes(name) +
                  " is not usable as a CSV column (letters, digits, - _ . only, not 't')");
    if (!seen.insert(name).second)
      fail_system(where + ": component name " + in_quotes(name) + " is given twice");
  }
}

/// The factory's problem is used by every command: check what they rely on.
void check_problem(const Problem& p, const std::string& where) {
  if (!p.system) fail_system(where + ": the factory returned no system");
  const Index n = p.system->size();
  if (n < 1) fail_system(where + ": the system has no unknowns");
  if (p.y0.size() != n)
    fail_system(where + ": y0 has " + std::to_string(p.y0.size()) + " components, the system " +
                std::to_string(n));
  if (!p.y0.allFinite()) fail_system(where + ": y0 is not finite");
  if (!std::isfinite(p.t0) || !std::isfinite(p.t_end) || !(p.t_end > p.t0))
    fail_system(where + ": the interval needs finite t0 < t_end");
  if (p.default_atol.size() != 0) {
    if (p.default_atol.size() != n)
      fail_system(where + ": default_atol has " + std::to_string(p.default_atol.size()) +
                  " components, the system " + std::to_string(n));
    if (!p.default_atol.allFinite() || (p.default_atol.array() <= 0).any())
      fail_system(where + ": default_atol must be finite and > 0");
  }
  if (p.measure == ErrorMeasure::particle_position && n % 6 != 0)
    fail_system(where + ": the particle-position error measure needs 6 numbers per particle");
  check_component_names(p.component_names, n, where);
  if (p.events) {
    try {
      p.events->validate();
    } catch (const std::invalid_argument& e) {
      fail_system(where + ": " + e.what());
    }
  }
  if (const std::string defect = invariants_defect(p); !defect.empty())
    fail_system(where + ": " + defect);
}

Problem build_checked(const std::shared_ptr<const PluginSystem>& system,
                      const ResolvedParams& params) {
  const std::string where = "system " + in_quotes(system->name);
  Problem p;
  try {
    p = system->make(params);
  } catch (const InputError&) {
    throw;  // the plugin's own one-line message (an OptionError names its field)
  } catch (const std::exception& e) {
    fail_system(where + ": " + e.what());
  }
  check_problem(p, where);
  p.name = system->name;
  p.params = params;
  p.rebuild = [system, params] { return build_checked(system, params); };
  return p;
}

using EntryPoint = const OrdoPluginEntry* (*)();

/// dlerror() without the path it starts with (the message names the path already).
std::string loader_message(const std::string& canonical) {
  const char* raw = dlerror();
  std::string text = raw != nullptr ? raw : "unknown error";
  if (text.rfind(canonical + ": ", 0) == 0) text.erase(0, canonical.size() + 2);
  return text;
}

/// Opens the library and checks its entry point; the handle is closed again on every error.
void* open_checked(const std::string& path, const std::string& canonical,
                   const OrdoPluginEntry*& entry) {
  void* handle = dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr)
    fail_system(in_quotes(path) + " is not a shared library that can be loaded (" +
                loader_message(canonical) + ")");
  const auto symbol = reinterpret_cast<EntryPoint>(dlsym(handle, ORDO_PLUGIN_ENTRY_SYMBOL));
  entry = symbol != nullptr ? symbol() : nullptr;
  if (entry == nullptr) {
    dlclose(handle);
    fail_system(in_quotes(path) + " has no ordo plugin entry point (" ORDO_PLUGIN_ENTRY_SYMBOL
                                  "; define it with ORDO_PLUGIN from <ordo/problems/plugin.hpp>)");
  }
  const std::string theirs = entry->ordo_version != nullptr ? entry->ordo_version : "unknown";
  if (entry->abi_version != plugin_abi_version || theirs != ORDO_VERSION_STRING) {
    const std::string message = in_quotes(path) + " was built against ordo " + theirs +
                                " (plugin ABI " + std::to_string(entry->abi_version) +
                                "); this is ordo " ORDO_VERSION_STRING " (plugin ABI " +
                                std::to_string(plugin_abi_version) + "): rebuild it";
    dlclose(handle);
    fail_system(message);
  }
  return handle;
}

std::unique_ptr<PluginLibrary> open_library(const std::string& path, const std::string& canonical) {
  const OrdoPluginEntry* entry = nullptr;
  void* handle = open_checked(path, canonical, entry);
  std::string error;
  {
    PluginRegistry registry;
    try {
      entry->register_systems(&registry);
      if (registry.systems().empty()) error = in_quotes(path) + " registers no systems";
    } catch (const std::exception& e) {
      error = in_quotes(path) + ": registering its systems failed: " + e.what();
    }
    if (error.empty()) return std::make_unique<PluginLibrary>(path, registry.systems());
  }  // the registry (with functions from the library) is gone before the library closes
  dlclose(handle);
  fail_system(error);
}

}  // namespace

const PluginSystem& PluginLibrary::system(std::string_view name) const {
  if (name.empty()) {
    if (systems_.size() == 1) return systems_.front();
    throw OptionError("problem", "required: " + in_quotes(path_) + " holds " +
                                     std::to_string(systems_.size()) + " systems (" +
                                     names_of(systems_) + ")");
  }
  for (const PluginSystem& s : systems_)
    if (s.name == name) return s;
  throw OptionError("problem", "unknown system " + in_quotes(name) + " in " + in_quotes(path_) +
                                   " (known: " + names_of(systems_) + ")");
}

std::vector<ProblemDeclaration> PluginLibrary::declarations() const {
  std::vector<ProblemDeclaration> out;
  for (const PluginSystem& s : systems_) out.push_back({s.name, s.description, s.params});
  return out;
}

const PluginLibrary& load_plugin(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) fail_system("must not be empty");
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    fail_system(in_quotes(path) + ": " + ec.message());  // e.g. a directory without search rights
  if (!fs::exists(status)) fail_system(in_quotes(path) + ": no such file");
  if (fs::is_directory(status)) fail_system(in_quotes(path) + " is a directory, not a library");
  // An absolute path: dlopen would search the library path for a name without a slash.
  const std::string canonical = fs::canonical(path, ec).string();
  if (ec) fail_system(in_quotes(path) + ": " + ec.message());

  static std::mutex mutex;
  // Never destroyed: the libraries stay loaded to the end, and so do their systems.
  static auto* const loaded = new std::map<std::string, std::unique_ptr<PluginLibrary>>();
  const std::lock_guard lock(mutex);
  auto& slot = (*loaded)[canonical];
  if (!slot) slot = open_library(path, canonical);
  return *slot;
}

Problem make_plugin_problem(const PluginSystem& system, const ParamMap& params) {
  const ResolvedParams resolved = resolve_params(system.name, system.params, params);
  return build_checked(std::make_shared<const PluginSystem>(system), resolved);
}

}  // namespace ordo
