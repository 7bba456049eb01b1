// SPDX-License-Identifier: BSD-3-Clause
// Problem parameters: a name, a default and the admissible values, declared once and used by the
// built-in problems, the scene files' builders and plugin systems (ordo/problems/plugin.hpp), so
// that all of them accept exactly the same values and word their errors the same way.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ordo/core/types.hpp"
#include "ordo/problems/problem.hpp"

namespace ordo {

/// The admissible values of a parameter.
enum class ParamKind {
  real,          ///< any finite number
  positive,      ///< > 0
  non_negative,  ///< >= 0
  non_positive,  ///< <= 0
  eccentricity,  ///< in [0, 1)
  restitution,   ///< in (0, 1] (a coefficient of restitution)
  count,         ///< an integer in [min, max]
  flag           ///< 0 or 1
};

/// @brief One parameter of a problem: `--param name=value` on the command line.
struct ParamSpec {
  std::string name;
  Real default_value = 0;
  ParamKind kind = ParamKind::real;
  Index min = 0;  ///< count only
  Index max = 0;  ///< count only
};

/// "real", "positive", ..., "flag" (the names of `ordo problems --format json`).
std::string_view to_string(ParamKind kind);
/// What the parameter accepts, for messages: "a number > 0", "an integer in [2, 2048]", ...
std::string requirement(const ParamSpec& spec);
/// True when value is admissible for spec.
bool accepts(const ParamSpec& spec, Real value);
/// The number in text (surrounding blanks and a leading '+' allowed), or nothing.
std::optional<Real> parse_param_value(std::string_view text);

/// Every parameter of a problem with the value used, defaults included.
using ResolvedParams = std::map<std::string, Real>;

/// @brief The defaults of specs overridden by params.
/// @param[in] problem the problem's name, for messages
/// @throws OptionError on "params.<key>": "unknown parameter of problem '<problem>' (known: ...)"
///         for a key that specs do not declare, "expected <requirement>, got '<text>'" for a value
///         that is not a number or not admissible
ResolvedParams resolve_params(std::string_view problem, const std::vector<ParamSpec>& specs,
                              const ParamMap& params);

/// @brief The problems one source offers (the built-in ones, or a plugin's systems), as listed by
/// `ordo problems`: what a user may choose and set, before anything is built.
struct ProblemDeclaration {
  std::string name;         ///< the --problem NAME
  std::string description;  ///< one line: the equations or what the problem is for
  std::vector<ParamSpec> params;
};

/// The built-in problems, in the order of problem_names().
std::vector<ProblemDeclaration> builtin_problems();

}  // namespace ordo
