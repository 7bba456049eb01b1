// SPDX-License-Identifier: BSD-3-Clause
// Private helper of the integrators' settings(): a number as the text of a setting.
#pragma once

#include <charconv>
#include <string>

#include "ordo/core/types.hpp"

namespace ordo::detail {

/// The shortest decimal that reads back as the same double.
inline std::string setting_text(Real value) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  return {buffer, end};
}
inline std::string setting_text(long value) { return std::to_string(value); }
inline std::string setting_text(int value) { return std::to_string(value); }
inline std::string setting_text(bool value) { return value ? "true" : "false"; }

}  // namespace ordo::detail
