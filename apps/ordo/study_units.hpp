// SPDX-License-Identifier: BSD-3-Clause
// A study as units of work (a sweep cell, a method's runs): each unit runs once, on a worker
// thread pinned to its own core (--jobs) or on an MPI rank, and its line goes to the results file
// the moment it is done (rank 0 writes every line); units the file already holds (--resume) are
// not run again. The report is rendered from the lines, whichever process made them.
// docs/scaling.md.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include "ordo/studies/reference_solution.hpp"
#include "ordo/studies/work_precision.hpp"
#include "results_file.hpp"

namespace ordo::cli {

class OutputPlan;

/// `--results FILE`, `--resume FILE`, `--reference-cache FILE` of bench, converge and stability.
struct ResultsRequest {
  std::optional<std::string> results, resume, reference_cache;
};
/// Adds the three options.
void add_results_options(boost::program_options::options_description& options);
/// @brief Reads them and checks their paths as outputs (OutputPlan): --results and --resume not
/// both; --resume FILE must exist. @throws InputError naming the flag
ResultsRequest read_results_options(const boost::program_options::variables_map& vm,
                                    OutputPlan& plan);
/// @brief The results file of the request on rank 0 (created, or resumed when it holds `study`;
/// null without either flag, and on the other ranks). Call it after every check of the command.
std::unique_ptr<ResultsFile> open_results(const ResultsRequest& request,
                                          const nlohmann::json& study);

/// The units of one study.
struct StudyUnits {
  std::string command;  ///< "bench", for messages
  std::size_t count = 0;
  /// The stable key of unit i in the results file ("point k=1000 c=0.01", "method rk4").
  std::function<std::string(std::size_t)> key;
  /// @brief Runs unit i on the calling thread and returns its data. poll() must be called now
  /// and then between its parts, outside timed regions (it serves the other MPI ranks on rank 0,
  /// a no-op elsewhere).
  std::function<nlohmann::json(std::size_t, const std::function<void()>& poll)> run;
  /// An estimate of unit i's cost, any unit (null: all alike). The units are handed out most
  /// costly first, so that the longest ones do not come last to one worker while the others
  /// idle; the report's order is the units' own.
  std::function<double(std::size_t)> cost;
  /// Timed units: each worker thread is pinned to a core of its own, and --jobs may not exceed
  /// the cores this process may use (sched_getaffinity).
  bool timed = false;
};

/// Where the wall time of run_units() went, for the report.
struct UnitsTime {
  double wall_s = 0;        ///< of run_units()
  std::size_t workers = 1;  ///< threads of this process times ranks
  std::size_t run = 0;      ///< units run now (the others came from the results file)
  std::vector<bool> fresh;  ///< per unit: run now
};

/// @brief Runs the units the results file does not hold yet, over `jobs` threads of this process
/// or over the MPI ranks, each line appended to `file` (when given) as soon as it is done.
/// @return on rank 0 (and without MPI): every unit's line {"unit", "host", "rank", "core",
///         "seconds", "data"}, in unit order; on the other ranks: empty, after their share
/// @throws what a unit throws (the lowest unit's error first, as a serial run meets it); a unit
///         failing on a rank other than 0 ends the whole job (MPI_Abort) after its message
/// Checks before any unit: with `timed`, jobs <= the usable cores; under MPI, jobs == 1.
class ToolReferenceCache;
/// @brief The checks of run_units() on jobs, for a command to make before it writes anything.
/// @throws InputError on --jobs
void check_unit_jobs(int jobs, bool timed);
std::vector<nlohmann::json> run_units(const StudyUnits& units, ResultsFile* file, int jobs,
                                      ToolReferenceCache* cache, UnitsTime* time);

/// @brief The reference cache of a study: the references of its results file (--resume), of
/// `--reference-cache FILE` (read at the start, appended to), and those computed now, which go
/// into both files (from an MPI rank other than 0: sent to rank 0, which writes them).
/// Keys are prefixed with `source`, the identity of the system that reference_key() cannot see
/// (a scene file's or plugin's content hash; "" for a built-in problem). Thread-safe.
class ToolReferenceCache final : public ReferenceCache {
 public:
  /// @throws InputError on --reference-cache (a file that cannot be read or opened)
  ToolReferenceCache(std::string source, ResultsFile* file,
                     const std::optional<std::string>& cache_path);
  std::optional<ReferenceSolution> find(const std::string& key) override;
  void store(const std::string& key, const ReferenceSolution& reference) override;
  /// A reference line from another rank (rank 0): written to both files and kept.
  void accept_line(const nlohmann::json& line);
  std::size_t computed() const;  ///< stored in this process since the start

 private:
  void write_line(const nlohmann::json& line);
  std::string source_;
  ResultsFile* file_;
  std::unique_ptr<JsonLinesFile> cache_file_;
  std::map<std::string, nlohmann::json> known_;
  std::size_t computed_ = 0;
  mutable std::mutex mutex_;
};

/// @brief Where a study's wall time went, for its report: the parts summed over the units run
/// now (`parts`), against the worker time (wall time times workers); `other_s` is what no part
/// holds (the tool's own work, and workers idle at the end). JSON {"wall_s", "workers",
/// "units_run", "units_resumed", "reference_s", "timed_s", "warmup_s", "untimed_runs_s",
/// "planning_s", "isolation_s", "other_s", "references_cached"}.
nlohmann::json time_split_json(const UnitsTime& time, std::size_t units, const StudyTime& parts);
/// "wall 44.1 s, 2 workers (9 units run): references 12%, timed runs 55%, ..." from the JSON.
std::string time_split_text(const nlohmann::json& split);

/// @brief The identity of the system a study runs, for the reference keys: "" for a built-in
/// problem; the content hash of the scene file or plugin library (and the system's name). An
/// empty path: none.
std::string system_source(const std::string& scene_file, const std::string& plugin_file,
                          const std::string& system_name);

}  // namespace ordo::cli
