// SPDX-License-Identifier: BSD-3-Clause
// Printing of the `ordo run` summary.
#include "run_summary.hpp"

#include <algorithm>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "cli.hpp"

namespace ordo::cli {

std::vector<std::pair<std::string, Real>> invariant_drifts(const Problem& problem, Real t,
                                                           const Vector* y) {
  std::vector<std::pair<std::string, Real>> out;
  InvariantDrifts drifts(problem.invariants, problem.t0, problem.y0);
  const std::vector<Real> values =
      y ? drifts.update(t, *y) : std::vector<Real>(drifts.size(), RunSummary::absent);
  for (std::size_t i = 0; i < values.size(); ++i)
    out.emplace_back(problem.invariants[i].name, values[i]);
  return out;
}

nlohmann::json to_json(const RunSummary& s) {
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [key, value] : s.params) params[key] = json_number(value);
  nlohmann::json j = {{"method", s.method},
                      {"problem", s.problem},
                      {"steps", s.stats.steps},
                      {"failed_steps", s.stats.failed_steps},
                      {"rhs_evals", s.stats.rhs_evals},
                      {"dense_output_evals", s.stats.dense_output_evals},
                      {"jac_evals", s.stats.jac_evals},
                      {"lin_setups", s.stats.lin_setups},
                      {"lin_solves", s.stats.lin_solves},
                      {"factorizations", s.stats.factorizations},
                      {"lin_iters", s.stats.lin_iters},
                      {"lin_fallbacks", s.stats.lin_fallbacks},
                      {"matrix_nonzeros", s.stats.matrix_nonzeros},
                      {"factor_nonzeros", s.stats.factor_nonzeros},
                      {"pattern_changes", s.stats.pattern_changes},
                      {"wall_s", json_number(s.stats.wall_s)},
                      {"t_end", json_number(s.t_end)},
                      {"error", json_number(s.error)},
                      {"energy_drift", json_number(s.energy_drift)},
                      {"diverged", s.diverged},
                      {"params", std::move(params)}};
  for (const auto& [name, drift] : s.invariant_drifts) j[name + "_drift"] = json_number(drift);
  return j;
}

void print_table(std::ostream& out, const RunSummary& s) {
  std::string params;
  for (const auto& [key, value] : s.params)
    params += (params.empty() ? "" : " ") + key + "=" + table_number(value);
  std::vector<std::pair<std::string, std::string>> rows = {
      {"method", s.method},
      {"problem", s.problem},
      {"params", params.empty() ? "-" : params},
      {"t_end", table_number(s.t_end)},
      {"steps", std::to_string(s.stats.steps)},
      {"failed_steps", std::to_string(s.stats.failed_steps)},
      {"rhs_evals", std::to_string(s.stats.rhs_evals)},
      {"dense_output_evals", std::to_string(s.stats.dense_output_evals)},
      {"jac_evals", std::to_string(s.stats.jac_evals)},
      {"lin_setups", std::to_string(s.stats.lin_setups)},
      {"lin_solves", std::to_string(s.stats.lin_solves)},
      {"factorizations", std::to_string(s.stats.factorizations)},
      {"lin_iters", std::to_string(s.stats.lin_iters)},
      {"lin_fallbacks", std::to_string(s.stats.lin_fallbacks)},
      {"matrix_nonzeros", std::to_string(s.stats.matrix_nonzeros)},
      {"factor_nonzeros", std::to_string(s.stats.factor_nonzeros)},
      {"pattern_changes", std::to_string(s.stats.pattern_changes)},
      {"wall_s", table_number(s.stats.wall_s)},
      {"error", table_number(s.error)},
      {"energy_drift", table_number(s.energy_drift)},
      {"diverged", s.diverged ? "yes" : "no"}};
  auto at = rows.end() - 1;  // the invariants beside the energy drift, before "diverged"
  for (const auto& [name, drift] : s.invariant_drifts)
    at = rows.insert(at, {name + "_drift", table_number(drift)}) + 1;
  std::size_t width = 0;
  for (const auto& row : rows) width = std::max(width, row.first.size());
  for (const auto& [key, value] : rows)
    out << key << std::string(width + 2 - key.size(), ' ') << value << '\n';
}

}  // namespace ordo::cli
