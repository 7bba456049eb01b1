// SPDX-License-Identifier: BSD-3-Clause
// The one way ordo writes a number as text, for messages, reports, settings and files (the
// library and the tool): messages use a few significant digits ("%.*g"); settings and
// parameters that must read back exactly the shortest round-trip form; data files "%.17g".
#pragma once

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

#include "ordo/core/types.hpp"

namespace ordo {

/// @brief x with `significant` significant digits, as printf's "%.*g" writes it ("0.001",
/// "1e-06", "nan", "inf"); the same text as an ostream of that precision.
inline std::string format_number(double x, int significant) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*g", significant, x);
  return buffer;
}

/// @brief format_number(), or "n/a" for NaN and infinities (a quantity that was not measured).
inline std::string format_measured(double x, int significant) {
  return std::isfinite(x) ? format_number(x, significant) : "n/a";
}

/// @brief x in scientific notation with `digits` digits after the point ("%.*e": "1.250e-03").
inline std::string format_scientific(double x, int digits) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*e", digits, x);
  return buffer;
}

/// @brief x in fixed notation with `digits` digits after the point ("%.*f": "1.25").
inline std::string format_fixed(double x, int digits) {
  char buffer[352];  // the largest double in "%f" has 309 digits before the point
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, x);
  return buffer;
}

/// @brief x with 17 significant digits ("%.17g"), which reads back as the same double: the form
/// of numbers in data files (CSV).
inline std::string format_exact(double x) { return format_number(x, 17); }

/// The shortest decimal that reads back as the same double (std::to_chars).
inline std::string setting_text(Real value) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  return {buffer, end};
}
inline std::string setting_text(long value) { return std::to_string(value); }
inline std::string setting_text(int value) { return std::to_string(value); }
inline std::string setting_text(bool value) { return value ? "true" : "false"; }

}  // namespace ordo
