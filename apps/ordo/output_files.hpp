// SPDX-License-Identifier: BSD-3-Clause
// Output files of the `ordo` tool, one set of rules for every command and every output flag:
// each path is checked before any work (OutputPlan), regular files are written under a temporary
// name in the same folder and renamed when whole (TemporaryFile, AtomicFile), and a character
// device such as /dev/null is written directly, never renamed over. docs/cli.md, "Output files".
#pragma once

#include <sys/types.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ordo::cli {

/// An output path, checked: where to write and how.
struct OutputTarget {
  std::string flag;  ///< "--out", "--plot", ...
  std::string path;  ///< as given (for messages)
  /// The file written: path, or the file a symbolic link at path points to (the link stays).
  std::string write_path;
  bool device = false;  ///< a character device: written directly, no temporary, no sidecar
  mode_t mode = 0644;   ///< permissions of the file written: an existing file's, else 0666 & ~umask
};

/// @brief The inputs and outputs of one command, checked before any work.
/// Contract of add_output (each violation throws InputError "<flag>: ..." naming the path):
/// - the path is not empty, ends in one of extensions (when given, case-insensitive);
/// - an existing path is a regular file we may write (in a folder we may write, for the rename)
///   or a character device we may write; a directory, FIFO, socket or block device is rejected;
/// - a new path has an existing, writable parent folder;
/// - it names neither an input nor an earlier output of the command (the same device and inode
///   when the file exists, the same normalised absolute path otherwise); two outputs naming one
///   character device (/dev/null twice) are allowed.
class OutputPlan {
 public:
  /// An input file of the command (--scene, --reference FILE). An existing input that is not a
  /// regular file (a FIFO would block the reader) is rejected naming flag.
  void add_input(const std::string& flag, const std::string& path);
  OutputTarget add_output(const std::string& flag, const std::string& path,
                          const std::vector<std::string_view>& extensions = {});
  /// @brief An output folder (--vtk DIR): an existing path must be a folder we can create files
  /// in; a new one needs an existing, writable parent (the command creates it). It may name
  /// neither an input nor an earlier output; what it may hold is the command's rule. The
  /// target's write_path is the normalised absolute path. @throws InputError naming flag.
  OutputTarget add_output_folder(const std::string& flag, const std::string& path);

 private:
  struct Named {
    std::string flag, path, key;  ///< key: normalised absolute path
    bool exists = false, device = false;
    dev_t dev = 0;
    ino_t ino = 0;
  };
  static Named identify(const std::string& flag, const std::string& path);
  static bool same(const Named& a, const Named& b);
  /// Rejects path when it names an input or an earlier output (two devices may match), then
  /// records it as an output.
  void record_output(const std::string& flag, const std::string& path);
  std::vector<Named> inputs_, outputs_;
};

/// The extensions --plot accepts (the formats the plotting scripts are documented to write).
inline const std::vector<std::string_view> plot_extensions = {".png", ".svg", ".pdf"};

/// @brief A temporary file "<target>.XXXXXX.tmp" next to a regular target, registered with the
/// watchdog (interruption.hpp); removed by the destructor unless commit() renamed it to target.
class TemporaryFile {
 public:
  explicit TemporaryFile(const OutputTarget& target);
  ~TemporaryFile();
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  const std::string& path() const { return path_; }
  /// The open descriptor (the caller may take it over once, see release_fd).
  int release_fd();
  /// Renames to the target; throws std::runtime_error "<flag>: cannot write ..." on failure.
  void commit();

 private:
  OutputTarget target_;
  std::string path_;
  int fd_ = -1;
  bool committed_ = false;
};

/// @brief A file that appears whole or not at all: a TemporaryFile renamed on commit() for a
/// regular target, or the device itself for a character device (written directly).
/// - commit() flushes and closes; a write error (a full disk, /dev/full) throws
///   std::runtime_error "<flag>: cannot write '<path>': <reason>" and nothing is renamed;
/// - an interrupt requested before commit() throws ordo::Interrupted instead of committing;
/// - destroying an uncommitted file removes the temporary; an older file at the path is left.
class AtomicFile {
 public:
  explicit AtomicFile(const OutputTarget& target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::FILE* get() const { return file_; }
  void commit();

 private:
  OutputTarget target_;
  std::FILE* file_ = nullptr;
  std::unique_ptr<TemporaryFile> temporary_;  ///< none for a device
};

/// @brief The metadata sidecar "<path>.json" of an output, checked as an output of its own (same
/// flag); none for a device target: `--out /dev/null` discards the metadata with the data.
std::optional<OutputTarget> sidecar_target(OutputPlan& plan, const OutputTarget& of);

}  // namespace ordo::cli
