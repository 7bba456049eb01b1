// SPDX-License-Identifier: BSD-3-Clause
// The summary `ordo run` prints: method, problem, counters, final error and energy drift, as an
// aligned table or as JSON. Quantities that are unknown or not finite print as "n/a" / null.
#pragma once

#include <iosfwd>
#include <limits>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "ordo/core/stats.hpp"
#include "ordo/core/types.hpp"

namespace ordo::cli {

struct RunSummary {
  static constexpr Real absent = std::numeric_limits<Real>::quiet_NaN();
  std::string method;
  std::string problem;
  IntegrationStats stats;
  Real t_end = 0;              ///< the time the run reached
  Real error = absent;         ///< final error against the exact solution; NaN if none
  Real energy_drift = absent;  ///< E(t_end) - E(t0); NaN if the system has no energy
  bool diverged = false;
  std::map<std::string, Real> params;  ///< the problem's resolved parameters
};

/// @brief Exactly the keys method, problem, steps, failed_steps, rhs_evals, jac_evals,
/// lin_setups, lin_solves, factorizations, lin_iters, lin_fallbacks, matrix_nonzeros,
/// factor_nonzeros, wall_s, t_end, error, energy_drift, diverged, params.
nlohmann::json to_json(const RunSummary& summary);

/// @brief One "key  value" line per JSON key, values aligned.
void print_table(std::ostream& out, const RunSummary& summary);

}  // namespace ordo::cli
