// SPDX-License-Identifier: BSD-3-Clause
// Results files: JSON lines appended whole, read back with a torn last line cut off.
#include "results_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>
#include <stdexcept>

#include "ordo/core/errors.hpp"
#include "provenance.hpp"

namespace ordo::cli {
namespace {

/// Whether an option changes how or where a study runs and reports, not what it finds.
bool run_only(const std::string& flag) {
  static const std::set<std::string> options = {"--jobs",   "--results",       "--resume",
                                                "--format", "--plot",          "--reference-cache",
                                                "--check",  "--save-reference"};
  return options.count(flag) > 0;
}

std::string in_quotes(const std::string& path) { return "'" + path + "'"; }

}  // namespace

nlohmann::json study_identity(const std::string& command, const std::vector<std::string>& args) {
  std::vector<std::vector<std::string>> groups;
  for (const std::string& arg : args) {
    const bool flag = arg.size() > 2 && arg.compare(0, 2, "--") == 0;
    if (flag || groups.empty()) groups.push_back({});
    groups.back().push_back(arg);
  }
  std::vector<std::string> options;
  for (const auto& group : groups) {
    const std::string flag = group.front().substr(0, group.front().find('='));
    if (run_only(flag)) continue;
    std::string text;
    for (const std::string& part : group) text += (text.empty() ? "" : " ") + part;
    options.push_back(text);
  }
  std::sort(options.begin(), options.end());
  return {{"command", command}, {"options", options}};
}

// ------------------------------------------------------------------------------ JsonLinesFile

JsonLinesFile::JsonLinesFile(const std::string& flag, const std::string& path, bool create_new)
    : flag_(flag), path_(path) {
  const int flags = O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC | (create_new ? O_EXCL : 0);
  fd_ = ::open(path.c_str(), flags, 0666);
  if (fd_ < 0) {
    const int error = errno;
    throw InputError(flag + ": cannot open " + in_quotes(path) + ": " +
                     (error == EEXIST ? std::string("it exists (use --resume ") + path +
                                            " to continue that study, or another name)"
                                      : std::strerror(error)));
  }
}

JsonLinesFile::~JsonLinesFile() {
  if (fd_ >= 0) ::close(fd_);
}

void JsonLinesFile::append(const nlohmann::json& line) {
  const std::string text = line.dump() + '\n';
  const std::lock_guard<std::mutex> lock(mutex_);
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw std::runtime_error(flag_ + ": cannot write " + in_quotes(path_) + ": " +
                               std::strerror(errno));
    written += static_cast<std::size_t>(n);
  }
  if (::fdatasync(fd_) != 0 && errno != EINVAL)  // EINVAL: a device such as /dev/null
    throw std::runtime_error(flag_ + ": cannot write " + in_quotes(path_) + ": " +
                             std::strerror(errno));
}

std::vector<nlohmann::json> JsonLinesFile::read(const std::string& flag, const std::string& path,
                                                std::size_t* whole_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(flag + ": cannot read " + in_quotes(path) + ": " + std::strerror(errno));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<nlohmann::json> lines;
  std::size_t start = 0, number = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos) break;  // torn by a kill during its write
    ++number;
    try {
      lines.push_back(nlohmann::json::parse(text.begin() + static_cast<std::ptrdiff_t>(start),
                                            text.begin() + static_cast<std::ptrdiff_t>(end)));
    } catch (const nlohmann::json::exception& e) {
      throw InputError(flag + ": " + path + ":" + std::to_string(number) + ": not a JSON line (" +
                       e.what() + ")");
    }
    start = end + 1;
  }
  if (whole_bytes) *whole_bytes = start;
  return lines;
}

void JsonLinesFile::cut_torn_line(const std::string& flag, const std::string& path,
                                  std::size_t whole_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || static_cast<std::size_t>(st.st_size) == whole_bytes) return;
  if (::truncate(path.c_str(), static_cast<off_t>(whole_bytes)) != 0)
    throw InputError(flag + ": cannot cut the torn last line off " + in_quotes(path) + ": " +
                     std::strerror(errno));
}

// -------------------------------------------------------------------------------- ResultsFile

ResultsFile::ResultsFile(const std::string& flag, const std::string& path, bool create_new)
    : file_(flag, path, create_new) {}

std::unique_ptr<ResultsFile> ResultsFile::create(const std::string& path,
                                                 const nlohmann::json& study) {
  std::unique_ptr<ResultsFile> file(new ResultsFile("--results", path, true));
  file->file_.append({{"ordo_results", 1}, {"study", study}, {"created_utc", utc_now()}});
  return file;
}

std::unique_ptr<ResultsFile> ResultsFile::resume(const std::string& path,
                                                 const nlohmann::json& study) {
  std::size_t whole_bytes = 0;
  const std::vector<nlohmann::json> lines = JsonLinesFile::read("--resume", path, &whole_bytes);
  const std::string where = "--resume: " + path + ":1: ";
  if (lines.empty() || !lines.front().is_object() || !lines.front().contains("ordo_results"))
    throw InputError(where + "not a results file of ordo (no header line)");
  const nlohmann::json& held = lines.front().value("study", nlohmann::json());
  if (held != study) {
    std::string differs = "the command";
    if (held.value("command", "") == study["command"]) {
      const auto a = held.value("options", std::vector<std::string>());
      const auto b = study["options"].get<std::vector<std::string>>();
      std::vector<std::string> only;
      std::set_symmetric_difference(a.begin(), a.end(), b.begin(), b.end(),
                                    std::back_inserter(only));
      differs = only.empty() ? "the options" : "'" + only.front() + "'";
    }
    throw InputError(where + "it holds another study (" + differs +
                     " differs; resume with the options it was started with)");
  }
  for (std::size_t i = 1; i < lines.size(); ++i)
    if (!lines[i].is_object() || !lines[i].contains("data") ||
        !(lines[i].contains("unit") || lines[i].contains("reference")))
      throw InputError("--resume: " + path + ":" + std::to_string(i + 1) +
                       ": not a unit or reference line");
  JsonLinesFile::cut_torn_line("--resume", path, whole_bytes);  // the file is a results file
  std::unique_ptr<ResultsFile> file(new ResultsFile("--resume", path, false));
  for (std::size_t i = 1; i < lines.size(); ++i) file->remember(lines[i]);
  file->resumed_units_ = file->units_.size();
  return file;
}

const nlohmann::json* ResultsFile::unit(const std::string& key) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = units_.find(key);
  return it == units_.end() ? nullptr : &it->second;
}

void ResultsFile::append(const nlohmann::json& line) {
  file_.append(line);
  remember(line);
}

void ResultsFile::remember(const nlohmann::json& line) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (line.contains("unit"))
    units_[line["unit"].get<std::string>()] = line;
  else
    references_.emplace(line["reference"].get<std::string>(), line["data"]);
}

}  // namespace ordo::cli
