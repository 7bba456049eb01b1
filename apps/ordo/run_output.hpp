// SPDX-License-Identifier: BSD-3-Clause
// What `ordo run` writes and when: the output times (--times, --times-file, the default grid),
// the size estimate printed before a large run, and the events as CSV and JSON.
#pragma once

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include "ordo/integrate/run.hpp"
#include "ordo/problems/problem.hpp"

namespace ordo::cli {

/// The rows of --out when neither --times nor --every is given: this many equally spaced times.
inline constexpr std::int64_t default_output_points = 501;

/// @brief When the trajectory is written: at every step, or at given times.
struct OutputTimesRequest {
  bool every_step = false;       ///< --times steps (or --every K)
  std::optional<Real> from, to;  ///< --times T0:T1:N (unset: the problem's interval)
  std::int64_t points = default_output_points;
  std::vector<Real> listed;      ///< --times-file FILE
  std::string flag = "--times";  ///< the flag that gave them, for messages
};

/// @brief Reads --times (steps | T0:T1:N | T1,T2,...) and --times-file FILE (numbers separated by
/// blanks, commas or newlines, strictly increasing).
/// @throws InputError naming the flag (and FILE:LINE:COLUMN) for bad text.
OutputTimesRequest read_output_times(const boost::program_options::variables_map& vm);

/// @brief The output times for a run over [t0, t_end] (empty: every step).
/// @throws InputError naming the flag for a time outside [t0, t_end].
std::vector<Real> resolve_output_times(const OutputTimesRequest& request, Real t0, Real t_end);

/// @brief The bytes of one CSV row of a state of n components (%.17g with separators).
std::int64_t csv_row_bytes(Index n);
/// @brief The warning (empty: none) for a --out that will be large: "ordo run: --out will write
/// about 6.4 GB (N rows x M columns) ...", printed before the run starts. rows < 0: unknown
/// (every step of an adaptive method, a row every `every` steps: warned when 10,000 steps would
/// write more than 256 MB).
std::string output_size_warning(std::int64_t rows, Index columns, std::int64_t every = 1);

/// @brief Writes the events as CSV: "t,event,name,direction,<state columns>", one row each.
void write_events_csv(std::FILE* file, const std::vector<EventRecord>& events,
                      const Problem& problem, const std::vector<std::string>& columns);
/// The events as JSON: [{"t", "index", "name", "direction", "located_by", "state"}, ...].
nlohmann::json events_json(const std::vector<EventRecord>& events, const Problem& problem);
/// Lines for the table summary ("events    3 (bounce) ..."), at most max_lines events listed.
std::string events_table(const std::vector<EventRecord>& events, const Problem& problem,
                         std::size_t max_lines = 20);

}  // namespace ordo::cli
