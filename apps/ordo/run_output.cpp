// SPDX-License-Identifier: BSD-3-Clause
// `ordo run`'s output times, size estimate and event reports.
#include "run_output.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "cli.hpp"
#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"

namespace po = boost::program_options;

namespace ordo::cli {
namespace {

/// Strictly increasing, else InputError naming where.
void check_increasing(const std::string& flag, const std::vector<Real>& times) {
  for (std::size_t k = 1; k < times.size(); ++k) {
    if (!(times[k] > times[k - 1])) {
      throw InputError(flag + ": the times must increase strictly (" + table_number(times[k - 1]) +
                       " is followed by " + table_number(times[k]) + ")");
    }
  }
}

/// T0:T1:N into request.
void read_range(const std::string& text, OutputTimesRequest& request) {
  const std::size_t first = text.find(':');
  const std::size_t second = text.find(':', first + 1);
  if (second == std::string::npos || text.find(':', second + 1) != std::string::npos)
    reject("--times", "must be steps, T0:T1:N or a comma-separated list of times", text);
  request.from = parse_real("--times", text.substr(0, first));
  request.to = parse_real("--times", text.substr(first + 1, second - first - 1));
  request.points = parse_integer("--times", text.substr(second + 1));
  if (request.points < 2) reject("--times", "needs N >= 2 points in T0:T1:N", text);
  if (request.points > 100'000'000) reject("--times", "N must be <= 1e8", text);
  if (!(*request.to > *request.from)) reject("--times", "needs T1 > T0 in T0:T1:N", text);
}

}  // namespace

OutputTimesRequest read_output_times(const po::variables_map& vm) {
  OutputTimesRequest request;
  const auto times = option_value(vm, "times");
  const auto file = option_value(vm, "times-file");
  if (times && file) throw InputError("--times: give it or --times-file, not both");
  if (file) {
    request.flag = "--times-file";
    request.listed = read_number_file(
        request.flag, *file,
        [](const std::string& where, const std::string& word) { return parse_real(where, word); });
    check_increasing(request.flag, request.listed);
  } else if (times && *times == "steps") {
    request.every_step = true;
  } else if (times && times->find(':') != std::string::npos) {
    read_range(*times, request);
  } else if (times) {
    for (const std::string& item : split_list("--times", *times))
      request.listed.push_back(parse_real("--times", item));
    check_increasing("--times", request.listed);
  }
  return request;
}

std::vector<Real> resolve_output_times(const OutputTimesRequest& request, Real t0, Real t_end) {
  if (request.every_step) return {};
  std::vector<Real> times = request.listed;
  if (times.empty()) {
    const Real from = request.from.value_or(t0), to = request.to.value_or(t_end);
    const auto n = request.points;
    times.reserve(static_cast<std::size_t>(n));
    // t_i = T0 + i (T1 - T0) / (N - 1), the last exactly T1
    for (std::int64_t i = 0; i + 1 < n; ++i)
      times.push_back(from + static_cast<Real>(i) * (to - from) / static_cast<Real>(n - 1));
    times.push_back(to);
  }
  for (const Real t : times) {
    if (t < t0 || t > t_end) {
      throw InputError(request.flag + ": the time " + table_number(t) + " lies outside the run [" +
                       table_number(t0) + ", " + table_number(t_end) + "]");
    }
  }
  return times;
}

std::int64_t csv_row_bytes(Index n) { return 24 * (static_cast<std::int64_t>(n) + 1); }

std::string output_size_warning(std::int64_t rows, Index columns, std::int64_t every) {
  constexpr double limit = 256e6;  // "a few hundred MB"
  const double row = static_cast<double>(csv_row_bytes(columns));
  if (rows < 0) {
    const double per_10k_steps = row * 1e4 / static_cast<double>(every);
    if (per_10k_steps < limit) return {};
    return "ordo run: warning: --times steps with an adaptive method writes a row of about " +
           format_number(row / 1e3, 3) + " kB every " + std::to_string(every) + " step(s), " +
           format_number(per_10k_steps / 1e9, 3) +
           " GB per 10,000 steps (the step count is not known in advance; --times T0:T1:N "
           "bounds it)";
  }
  const double bytes = row * static_cast<double>(rows);
  if (bytes < limit) return {};
  return "ordo run: warning: --out will write about " + format_number(bytes / 1e9, 3) + " GB (" +
         std::to_string(rows) + " rows of " + std::to_string(columns + 1) +
         " columns); --times T0:T1:N or --every K writes fewer";
}

void write_events_csv(std::FILE* file, const std::vector<EventRecord>& events,
                      const Problem& problem, const std::vector<std::string>& columns) {
  std::fputs("t,event,name,direction", file);
  for (const std::string& c : columns) std::fprintf(file, ",%s", c.c_str());
  std::fputc('\n', file);
  for (const EventRecord& e : events) {
    std::fprintf(file, "%.17g,%zu,%s,%d", e.t, e.index, problem.events->specs[e.index].name.c_str(),
                 e.direction);
    for (Index i = 0; i < e.y.size(); ++i) std::fprintf(file, ",%.17g", e.y[i]);
    std::fputc('\n', file);
  }
}

nlohmann::json events_json(const std::vector<EventRecord>& events, const Problem& problem) {
  nlohmann::json list = nlohmann::json::array();
  for (const EventRecord& e : events) {
    nlohmann::json state = nlohmann::json::array();
    for (Index i = 0; i < e.y.size(); ++i) state.push_back(json_number(e.y[i]));
    list.push_back({{"t", json_number(e.t)},
                    {"index", e.index},
                    {"name", problem.events->specs[e.index].name},
                    {"direction", e.direction},
                    {"located_by", e.native ? "sundials" : "toms748-on-dense-output"},
                    {"state", std::move(state)}});
  }
  return list;
}

std::string events_table(const std::vector<EventRecord>& events, const Problem& problem,
                         std::size_t max_lines) {
  if (!problem.events) return {};
  std::string text = "events          " + std::to_string(events.size()) + "\n";
  for (std::size_t k = 0; k < events.size() && k < max_lines; ++k) {
    const EventRecord& e = events[k];
    char t[40];
    std::snprintf(t, sizeof t, "%.17g", e.t);
    text += "  " + problem.events->specs[e.index].name + " (" +
            (e.direction > 0 ? "rising" : "falling") + ") at t = " + t + "\n";
  }
  if (events.size() > max_lines)
    text += "  ... " + std::to_string(events.size() - max_lines) + " more (--events FILE.csv)\n";
  return text;
}

}  // namespace ordo::cli
