// SPDX-License-Identifier: BSD-3-Clause
// The settings tables of the SUNDIALS adapters: every solver setting is declared once, as one
// entry with its settings() key, its value and the SUNDIALS call that sets it (the idea of
// SUNDIALS' own .def tables). The same entry sets it on the solver memory (apply()), reports it
// (append()) and gives its row of the tables in docs/methods.md, "SUNDIALS solver settings"
// (setting_rows(), compared with the file by tests/sundials/test_settings_docs.cpp).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <sundials/sundials_types.h>

#include "core/fixed_string.hpp"
#include "ordo/core/format.hpp"
#include "ordo/core/types.hpp"
#include "ordo/integrate/options.hpp"

namespace ordo::sundials_detail {

/// A report's settings: (key, value) text.
using Settings = std::vector<std::pair<std::string, std::string>>;

/// A SUNDIALS function with its name, for check() and the docs (F: the function's type).
template <class F>
struct Call {
  F* fn = nullptr;
  const char* name = "";
};
/// A SUNDIALS function and its name, written once: `{ORDO_SUNDIALS_CALL(f)}` initialises a Call,
/// `<ORDO_SUNDIALS_CALL(f), ...>` passes both as template arguments (see Function).
#define ORDO_SUNDIALS_CALL(f) f, #f

/// A string literal as a template argument: a setting's text value, a function's name.
using detail::FixedString;

/// Where a setting is set: on the integrator, or on its linear-solver interface (after the linear
/// solver is attached, which resets those; their failures carry the linear solver's flag names).
enum class Interface { integrator, linear_solver };

/// @brief One solver setting. Config is what values may depend on: the method and its options.
/// Made by setting(), reported() or written out for the few calls that take something else.
template <class Config>
struct Setting {
  std::string_view key;                    ///< settings()' key
  std::string (*text)(const Config&);      ///< the value as settings() reports it
  int (*set)(void* mem, const Config&);    ///< sets it; nullptr: set by another entry's call
  const char* (*function)(const Config&);  ///< the SUNDIALS function that sets it, or nullptr
  Interface interface = Interface::integrator;
  bool (*applies)(const Config&) = nullptr;  ///< nullptr: for every method of the adapter
  std::string_view note;                     ///< for the docs table
};

// ------------------------------------------------------------------ values

/// The text of a value (numbers: the shortest text that reads back; enums: value_text() next to
/// the enum, found by argument-dependent lookup).
inline std::string value_text(Real v) { return setting_text(v); }
inline std::string value_text(int v) { return setting_text(v); }
inline std::string value_text(long v) { return setting_text(v); }
inline std::string value_text(long long v) { return std::to_string(v); }
inline std::string value_text(bool v) { return setting_text(v); }
inline std::string value_text(std::string_view v) { return std::string(v); }

/// A value as SUNDIALS takes it: booleans as SUNTRUE / SUNFALSE, ordo's enums (scoped, named
/// after SUNDIALS' codes) as their code; SUNDIALS' own values as they are.
template <class T>
constexpr auto sundials_value(T v) {
  if constexpr (std::is_same_v<T, bool>) {
    return v ? SUNTRUE : SUNFALSE;
  } else if constexpr (std::is_enum_v<T> && !std::is_convertible_v<T, int>) {
    return static_cast<std::underlying_type_t<T>>(v);
  } else {
    return v;
  }
}

/// A value of an entry: a constant, a function or field of the config, a field of its
/// IntegratorOptions (`&IntegratorOptions::h_init`), or a FixedString (a text).
template <auto V, class Config>
auto value_of(const Config& c) {
  using T = decltype(V);
  if constexpr (std::is_invocable_v<T, const Config&>) {
    return std::invoke(V, c);
  } else if constexpr (std::is_invocable_v<T, const IntegratorOptions&>) {
    return std::invoke(V, c.options);
  } else if constexpr (requires { V.view(); }) {
    return V.view();
  } else {
    return V;
  }
}

/// The values' texts, separated by blanks ("0 1.5" for a pair of bounds).
template <class Config, auto... Values>
std::string values_text(const Config& c) {
  std::string text;
  [[maybe_unused]] const auto add = [&text](const std::string& value) {
    if (!text.empty()) text += ' ';
    text += value;
  };
  (add(value_text(value_of<Values>(c))), ...);
  return text;
}

// ------------------------------------------------------------------ entries

/// Where an entry's call comes from: a fixed SUNDIALS function (CVODE)...
template <auto Fn, FixedString Name>
struct Function {
  template <class Config>
  static Call<std::remove_pointer_t<decltype(Fn)>> of(const Config&) {
    return {Fn, Name.chars};
  }
};
/// ... or a member of the config's call table (ARKODE: ERKStep's or ARKStep's function).
template <auto Member>
struct MemberCall {
  template <class Config>
  static const auto& of(const Config& c) {
    return c.calls().*Member;
  }
};

/// An entry set by `Callee(mem, values...)` and reported as the values' texts.
template <class Config, class Callee, auto... Values>
constexpr Setting<Config> setting(std::string_view key, std::string_view note = {},
                                  Interface interface = Interface::integrator,
                                  bool (*applies)(const Config&) = nullptr) {
  return {key,
          &values_text<Config, Values...>,
          [](void* mem, const Config& c) {
            return Callee::of(c).fn(mem, sundials_value(value_of<Values>(c))...);
          },
          [](const Config& c) { return Callee::of(c).name; },
          interface,
          applies,
          note};
}

/// An entry that is only reported: set by Callee's call in another entry (a call that sets
/// several), or, with Callee void, not a SUNDIALS option at all.
template <class Config, class Callee, auto... Values>
constexpr Setting<Config> reported(std::string_view key, std::string_view note = {},
                                   bool (*applies)(const Config&) = nullptr) {
  const char* (*function)(const Config&) = nullptr;
  if constexpr (!std::is_void_v<Callee>)
    function = [](const Config& c) { return Callee::of(c).name; };
  return {key, &values_text<Config, Values...>, nullptr, function, Interface::integrator, applies,
          note};
}

/// The entry e, reported as the Shown values instead of the values its call takes (for calls
/// such as *SStolerances(rtol, atol), whose values are entries of their own).
template <class Config, auto... Shown>
constexpr Setting<Config> shown_as(Setting<Config> e) {
  e.text = &values_text<Config, Shown...>;
  return e;
}

// ------------------------------------------------------------------ using a table

template <class Config>
bool applies(const Setting<Config>& e, const Config& c) {
  return e.applies == nullptr || e.applies(c);
}

/// Appends (key, text) of every entry that applies to c, in the table's order.
template <class Config>
void append(std::span<const Setting<Config>> table, const Config& c, Settings& s) {
  for (const auto& e : table) {
    if (applies(e, c)) s.emplace_back(e.key, e.text(c));
  }
}

/// @brief Sets every entry on `interface` that applies to c and has a call, in the table's
/// order; check(flag, function, interface) checks each call.
template <class Config, class Check>
void apply(std::span<const Setting<Config>> table, Interface interface, const Config& c, void* mem,
           Check&& check) {
  for (const auto& e : table) {
    if (e.interface != interface || e.set == nullptr || !applies(e, c)) continue;
    check(e.set(mem, c), e.function(c), interface);
  }
}

/// One row of a docs table: the key, its value for each method (empty: does not apply), the
/// SUNDIALS functions that set it and the note.
struct SettingRow {
  std::string key;
  std::vector<std::string> values;
  std::vector<std::string> functions;
  std::string note;
};

/// The rows of a table for the given configs (one column each).
template <class Config>
std::vector<SettingRow> setting_rows(std::span<const Setting<Config>> table,
                                     std::span<const Config> configs) {
  std::vector<SettingRow> rows;
  for (const auto& e : table) {
    SettingRow row{std::string(e.key), {}, {}, std::string(e.note)};
    for (const Config& c : configs) {
      const bool used = applies(e, c);
      row.values.push_back(used ? e.text(c) : "");
      if (!used || e.function == nullptr) continue;
      std::string name = e.function(c);
      if (std::find(row.functions.begin(), row.functions.end(), name) == row.functions.end())
        row.functions.push_back(std::move(name));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

/// @brief A Markdown table: "| key | <column>... | set with | note |", values and names in
/// backticks, as docs/methods.md has it.
std::string settings_markdown(const std::vector<std::string>& columns,
                              const std::vector<SettingRow>& rows);

/// docs/methods.md's CVODE table: the entries of cvode_integrator.cpp for cvode-bdf and
/// cvode-adams at the default options.
std::string cvode_settings_markdown();
/// docs/methods.md's ARKODE table: the entries of arkode_integrator.cpp for arkode-erk,
/// arkode-dirk and arkode-imex at the default options.
std::string arkode_settings_markdown();

}  // namespace ordo::sundials_detail
