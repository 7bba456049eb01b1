// SPDX-License-Identifier: BSD-3-Clause
// ARKODE's built-in Butcher tables as ordo tableaux, so that ordo's own steppers (ExplicitRk,
// EmbeddedRk, Dirk) run any of them: the methods erk, erk-adaptive and dirk take --table NAME,
// NAME one of ARKODE's tables or one of ordo's own (butcher_tableau.hpp). No SUNDIALS type here.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ordo/steppers/butcher_tableau.hpp"

namespace ordo {

/// Which tables a method runs on.
enum class TableKind {
  explicit_table,           ///< explicit (A strictly lower triangular)
  embedded_explicit_table,  ///< explicit with an embedding (adaptive steps need one)
  dirk_table                ///< diagonally implicit
};

/// @brief ARKODE's table `name` (as ARKodeButcherTable_Load*ByName spells it, e.g.
/// "ARKODE_DORMAND_PRINCE_7_4_5") converted: A, b, c, the order q, and the embedding d with its
/// order p where the table has one; named as ARKODE names it. nullopt for an unknown name.
std::optional<ButcherTableau> arkode_tableau(std::string_view name);

/// @brief The names usable for kind: ordo's own tableaux of that kind, then ARKODE's.
std::vector<std::string> table_names(TableKind kind);

/// @brief The tableau named `name` among table_names(kind).
/// @param[in] method the method asking (for the message)
/// @throws OptionError on "table": an unknown name, or one of the wrong kind, with the message
///         listing the valid names
ButcherTableau named_tableau(std::string_view name, TableKind kind, std::string_view method);

}  // namespace ordo
