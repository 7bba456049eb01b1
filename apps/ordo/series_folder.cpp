// SPDX-License-Identifier: BSD-3-Clause
// The series folder of --vtk: its checks, the temporary folder and the final move.
#include "series_folder.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "interruption.hpp"
#include "ordo/core/errors.hpp"
#include "ordo/core/interrupt.hpp"

namespace fs = std::filesystem;

namespace ordo::cli {
namespace {

std::string collection_name(const std::string& stem) { return stem + ".pvd"; }

/// <stem>.pvd, or <stem>_ followed by six or more digits and .vtp.
bool is_series_file(const std::string& name, const std::string& stem) {
  if (name == collection_name(stem)) return true;
  const std::string head = stem + "_", tail = ".vtp";
  if (name.size() < head.size() + 6 + tail.size() || name.compare(0, head.size(), head) != 0 ||
      name.compare(name.size() - tail.size(), tail.size(), tail) != 0)
    return false;
  for (std::size_t i = head.size(); i < name.size() - tail.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(name[i]))) return false;
  return true;
}

[[noreturn]] void cannot_write(const std::string& flag, const std::string& path, int err) {
  throw std::runtime_error(flag + ": cannot write '" + path + "': " + std::strerror(err));
}

}  // namespace

SeriesFolderTarget plan_series_folder(OutputPlan& plan, const std::string& flag,
                                      const std::string& path) {
  SeriesFolderTarget target{plan.add_output_folder(flag, path), ""};
  fs::path given = path;  // the name as given (a symbolic link keeps its own name)
  if (!given.has_filename() && given.has_parent_path()) given = given.parent_path();  // "d/"
  target.stem = given.filename().string();
  if (target.stem == "." || target.stem == "..")
    target.stem = fs::path(target.folder.write_path).filename().string();
  if (target.stem.empty()) target.stem = "series";  // DIR is the root folder
  std::error_code ec;
  if (!fs::is_directory(target.folder.write_path, ec)) return target;  // created by the writer
  for (fs::directory_iterator it(target.folder.write_path, ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!is_series_file(name, target.stem) || !it->is_regular_file(ec))
      throw InputError(flag + ": '" + path + "' holds '" + name +
                       "', which is not part of a series '" + target.stem + "' (give an empty " +
                       "folder, or one holding only " + collection_name(target.stem) + " and " +
                       target.stem + "_NNNNNN.vtp)");
  }
  if (ec) throw InputError(flag + ": '" + path + "' cannot be read: " + ec.message());
  return target;
}

SeriesFolder::SeriesFolder(SeriesFolderTarget target) : target_(std::move(target)) {
  const std::string& dir = target_.folder.write_path;
  if (::mkdir(dir.c_str(), 0777) == 0)
    created_folder_ = true;
  else if (errno != EEXIST)
    cannot_write(flag(), target_.folder.path, errno);
  std::string name = (fs::path(dir) / ("." + target_.stem + ".tmp-XXXXXX")).string();
  if (!::mkdtemp(name.data())) {
    const int err = errno;
    if (created_folder_) ::rmdir(dir.c_str());
    cannot_write(flag(), target_.folder.path, err);
  }
  temporary_ = name;
  register_temporary(temporary_);
}

SeriesFolder::~SeriesFolder() {
  if (committed_) return;
  std::error_code ignored;
  fs::remove_all(temporary_, ignored);
  unregister_temporary(temporary_);
  if (created_folder_) ::rmdir(target_.folder.write_path.c_str());  // only if empty
}

std::string SeriesFolder::frame_name(std::size_t index) const {
  char digits[32];
  std::snprintf(digits, sizeof digits, "_%06zu.vtp", index);
  return target_.stem + digits;
}

std::string SeriesFolder::frame_path(std::size_t index) const {
  return (fs::path(temporary_) / frame_name(index)).string();
}

std::string SeriesFolder::shown_path(std::size_t index) const {
  return (fs::path(target_.folder.path) / frame_name(index)).string();
}

void SeriesFolder::write_collection(const std::vector<Real>& times) const {
  const std::string name = collection_name(target_.stem);
  const std::string path = (fs::path(temporary_) / name).string();
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (!file) cannot_write(flag(), (fs::path(target_.folder.path) / name).string(), errno);
  std::fputs(
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n",
      file);
  for (std::size_t i = 0; i < times.size(); ++i)
    std::fprintf(file, "    <DataSet timestep=\"%.17g\" group=\"\" part=\"0\" file=\"%s\"/>\n",
                 times[i], frame_name(i).c_str());
  std::fputs("  </Collection>\n</VTKFile>\n", file);
  const bool failed = std::fflush(file) != 0 || std::ferror(file) != 0;
  const int err = errno;
  if (std::fclose(file) != 0 || failed)
    cannot_write(flag(), (fs::path(target_.folder.path) / name).string(), failed ? err : errno);
}

void SeriesFolder::commit(const std::vector<Real>& times) {
  throw_if_interrupted();
  write_collection(times);
  const fs::path dir = target_.folder.write_path;
  const std::string collection = collection_name(target_.stem);
  // The earlier series: its collection first (no .pvd ever lists a missing frame), then frames.
  std::error_code ec;
  fs::remove(dir / collection, ec);
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (is_series_file(name, target_.stem)) ::unlink(it->path().c_str());
  }
  throw_if_interrupted();
  for (std::size_t i = 0; i < times.size(); ++i)
    if (::rename(frame_path(i).c_str(), (dir / frame_name(i)).c_str()) != 0)
      cannot_write(flag(), shown_path(i), errno);
  const fs::path from = fs::path(temporary_) / collection;
  if (::rename(from.c_str(), (dir / collection).c_str()) != 0)
    cannot_write(flag(), (fs::path(target_.folder.path) / collection).string(), errno);
  ::rmdir(temporary_.c_str());
  unregister_temporary(temporary_);
  committed_ = true;
}

}  // namespace ordo::cli
