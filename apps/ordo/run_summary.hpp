// SPDX-License-Identifier: BSD-3-Clause
// The summary `ordo run` prints: method, problem, counters, final error, energy drift and the
// drift of each invariant, as an aligned table or as JSON. Quantities that are unknown or not
// finite print as "n/a" / null.
#pragma once

#include <iosfwd>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "ordo/core/stats.hpp"
#include "ordo/core/types.hpp"
#include "ordo/problems/problem.hpp"

namespace ordo::cli {

struct RunSummary {
  static constexpr Real absent = std::numeric_limits<Real>::quiet_NaN();
  std::string method;
  std::string problem;
  IntegrationStats stats;
  Real t_end = 0;              ///< the time the run reached
  Real error = absent;         ///< final error against the exact solution; NaN if none
  Real energy_drift = absent;  ///< E(t_end) - E(t0); NaN if the system has no energy
  /// Per invariant of the problem (Problem::invariants, in order): its name and its drift
  /// |I(t_end) - I(t0)| (NaN for a diverged run).
  std::vector<std::pair<std::string, Real>> invariant_drifts;
  bool diverged = false;
  std::map<std::string, Real> params;  ///< the problem's resolved parameters
};

/// @brief Exactly the keys method, problem, steps, failed_steps, rhs_evals, jac_evals,
/// lin_setups, lin_solves, factorizations, lin_iters, lin_fallbacks, matrix_nonzeros,
/// factor_nonzeros, wall_s, t_end, error, energy_drift, one "<name>_drift" per invariant,
/// diverged, params.
nlohmann::json to_json(const RunSummary& summary);

/// @brief Per invariant of the problem its name and drift |I(t, y) - I(t0, y0)|; NaN drifts
/// when y is null (a run that diverged).
std::vector<std::pair<std::string, Real>> invariant_drifts(const Problem& problem, Real t,
                                                           const Vector* y);

/// @brief One "key  value" line per JSON key, values aligned.
void print_table(std::ostream& out, const RunSummary& summary);

}  // namespace ordo::cli
