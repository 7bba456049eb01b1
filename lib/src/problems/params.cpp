// SPDX-License-Identifier: BSD-3-Clause
// Problem parameters: admissible values, their wording in messages, parsing, and resolution of
// --param overrides against the declared defaults (ordo/problems/params.hpp).
#include "ordo/problems/params.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

#include "ordo/core/errors.hpp"

namespace ordo {

std::string_view to_string(ParamKind kind) {
  switch (kind) {
    case ParamKind::real:
      return "real";
    case ParamKind::positive:
      return "positive";
    case ParamKind::non_negative:
      return "non_negative";
    case ParamKind::non_positive:
      return "non_positive";
    case ParamKind::eccentricity:
      return "eccentricity";
    case ParamKind::restitution:
      return "restitution";
    case ParamKind::count:
      return "count";
    case ParamKind::flag:
      return "flag";
  }
  return "real";
}

std::string requirement(const ParamSpec& spec) {
  switch (spec.kind) {
    case ParamKind::real:
      return "a finite number";
    case ParamKind::positive:
      return "a number > 0";
    case ParamKind::non_negative:
      return "a number >= 0";
    case ParamKind::non_positive:
      return "a number <= 0";
    case ParamKind::eccentricity:
      return "a number in [0, 1)";
    case ParamKind::restitution:
      return "a number in (0, 1]";
    case ParamKind::count:
      return "an integer in [" + std::to_string(spec.min) + ", " + std::to_string(spec.max) + "]";
    case ParamKind::flag:
      return "0 or 1";
  }
  return "a number";
}

bool accepts(const ParamSpec& spec, Real value) {
  if (!std::isfinite(value)) return false;
  switch (spec.kind) {
    case ParamKind::real:
      return true;
    case ParamKind::positive:
      return value > 0;
    case ParamKind::non_negative:
      return value >= 0;
    case ParamKind::non_positive:
      return value <= 0;
    case ParamKind::eccentricity:
      return value >= 0 && value < 1;
    case ParamKind::restitution:
      return value > 0 && value <= 1;
    case ParamKind::count:
      return value == std::floor(value) && value >= static_cast<Real>(spec.min) &&
             value <= static_cast<Real>(spec.max);
    case ParamKind::flag:
      return value == 0 || value == 1;
  }
  return false;
}

std::optional<Real> parse_param_value(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  if (text.size() > 1 && text.front() == '+' && text[1] != '-' && text[1] != '+') {
    text.remove_prefix(1);
  }
  if (text.empty()) return std::nullopt;
  Real value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

ResolvedParams resolve_params(std::string_view problem, const std::vector<ParamSpec>& specs,
                              const ParamMap& params) {
  ResolvedParams resolved;
  for (const ParamSpec& spec : specs) resolved[spec.name] = spec.default_value;
  for (const auto& [key, text] : params) {
    const ParamSpec* spec = nullptr;
    for (const ParamSpec& s : specs) {
      if (s.name == key) spec = &s;
    }
    if (spec == nullptr) {
      std::string known;
      for (const ParamSpec& s : specs) known += (known.empty() ? "" : ", ") + s.name;
      throw OptionError("params." + key, "unknown parameter of problem '" + std::string(problem) +
                                             "' (known: " + (known.empty() ? "none" : known) + ")");
    }
    const std::optional<Real> value = parse_param_value(text);
    if (!value || !accepts(*spec, *value)) {
      throw OptionError("params." + key, "expected " + requirement(*spec) + ", got '" + text + "'");
    }
    resolved[key] = *value;
  }
  return resolved;
}

}  // namespace ordo
