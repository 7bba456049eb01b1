// SPDX-License-Identifier: BSD-3-Clause
// A study's results as they come: JSON lines, appended one whole line at a time, so that a kill
// leaves every finished unit of work (a sweep cell, a method's runs, a reference) readable, and
// `--resume FILE` continues the study where it stopped. docs/scaling.md, "Results files".
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ordo::cli {

/// @brief The study a results file holds: {"command", "options"}, the options every
/// "--flag value..." group of args that decides the numbers, sorted (so their order on the
/// command line does not matter). Left out: --jobs, --results, --resume, --reference-cache,
/// --format, --plot, --check and --save-reference, which change how or where a study runs and
/// reports, not what it finds.
nlohmann::json study_identity(const std::string& command, const std::vector<std::string>& args);

/// @brief A file of JSON lines opened for appending: every append() is one write(2) of one whole
/// line followed by fdatasync(2), under a mutex (thread-safe). A reader of the file sees whole
/// lines only, apart from a torn last line after a kill during a write (readers drop it).
class JsonLinesFile {
 public:
  /// @brief Opens path to append (created when missing with `create_new` false; with it true
  /// the file must not exist). @throws InputError "<flag>: cannot open '<path>': <why>"
  JsonLinesFile(const std::string& flag, const std::string& path, bool create_new);
  ~JsonLinesFile();
  JsonLinesFile(const JsonLinesFile&) = delete;
  JsonLinesFile& operator=(const JsonLinesFile&) = delete;

  /// @throws std::runtime_error "<flag>: cannot write '<path>': <why>"
  void append(const nlohmann::json& line);
  /// @brief The whole lines of path, parsed; a torn last line (no newline) is left out, and
  /// *whole_bytes (when given) receives the size of the whole lines, to cut it off with
  /// cut_torn_line() once the caller knows the file is its own.
  /// @throws InputError "<flag>: <path>:<line>: <why>" for a line that is not JSON
  static std::vector<nlohmann::json> read(const std::string& flag, const std::string& path,
                                          std::size_t* whole_bytes = nullptr);
  /// @brief Cuts path to whole_bytes (a torn last line off). @throws InputError naming flag
  static void cut_torn_line(const std::string& flag, const std::string& path,
                            std::size_t whole_bytes);

 private:
  std::string flag_, path_;
  int fd_ = -1;
  std::mutex mutex_;
};

/// @brief A study's results file: the first line is the header {"ordo_results": 1, "study":
/// study_identity(), "created_utc"}, each other line one finished unit {"unit": KEY, "host",
/// "rank", "core", "seconds", "data"} or one computed reference {"reference": KEY, "data"}.
class ResultsFile {
 public:
  /// @brief `--results FILE`: a new file (an existing one is refused, so that no earlier study
  /// is overwritten), its header written at once.
  /// @throws InputError on --results
  static std::unique_ptr<ResultsFile> create(const std::string& path, const nlohmann::json& study);
  /// @brief `--resume FILE`: the finished lines of an earlier run of the same study, opened to
  /// append the rest. @throws InputError on --resume: not a results file, a line that is not JSON
  /// (with its number), or another study (naming the first option that differs)
  static std::unique_ptr<ResultsFile> resume(const std::string& path, const nlohmann::json& study);

  /// The line of a finished unit, or null.
  const nlohmann::json* unit(const std::string& key) const;
  /// The references the file holds, key -> data.
  const std::map<std::string, nlohmann::json>& references() const { return references_; }
  /// Appends a unit or reference line (JsonLinesFile::append) and remembers it.
  void append(const nlohmann::json& line);
  std::size_t resumed_units() const { return resumed_units_; }

 private:
  ResultsFile(const std::string& flag, const std::string& path, bool create_new);
  void remember(const nlohmann::json& line);

  JsonLinesFile file_;
  std::map<std::string, nlohmann::json> units_, references_;
  std::size_t resumed_units_ = 0;
  mutable std::mutex mutex_;
};

}  // namespace ordo::cli
