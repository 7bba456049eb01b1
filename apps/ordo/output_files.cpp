// SPDX-License-Identifier: BSD-3-Clause
// Checks of output paths before any work, temporary files next to their targets, and the
// all-or-nothing writer.
#include "output_files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "interruption.hpp"
#include "ordo/core/errors.hpp"
#include "ordo/core/interrupt.hpp"

namespace fs = std::filesystem;

namespace ordo::cli {
namespace {

[[noreturn]] void bad_output(const std::string& flag, const std::string& path,
                             const std::string& why) {
  throw InputError(flag + ": '" + path + "' " + why);
}

bool ends_with_any(const std::string& path, const std::vector<std::string_view>& extensions) {
  for (const std::string_view ext : extensions) {
    if (path.size() < ext.size()) continue;
    bool equal = true;
    for (std::size_t i = 0; i < ext.size(); ++i)
      equal =
          equal &&
          std::tolower(static_cast<unsigned char>(path[path.size() - ext.size() + i])) == ext[i];
    if (equal) return true;
  }
  return false;
}

/// The permissions a new file gets from open(..., 0666): read once, before any thread exists.
mode_t new_file_mode() {
  static const mode_t mode = [] {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    return static_cast<mode_t>(0666 & ~mask);
  }();
  return mode;
}

std::string normalised(const std::string& path) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  if (ec) return path;
  const fs::path canonical = fs::weakly_canonical(absolute, ec);
  return (ec ? absolute.lexically_normal() : canonical).string();
}

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "is a directory";
  if (S_ISFIFO(mode)) return "is a FIFO";
  if (S_ISSOCK(mode)) return "is a socket";
  if (S_ISBLK(mode)) return "is a block device";
  if (S_ISCHR(mode)) return "is a character device";
  return "is not a regular file";
}

/// The folder a new file or a temporary next to the target is created in.
void check_folder(const std::string& flag, const std::string& path, const fs::path& file) {
  const fs::path parent = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  struct stat st {};
  if (::stat(parent.c_str(), &st) != 0)
    bad_output(flag, path,
               errno == ENOENT ? "is in a folder that does not exist ('" + parent.string() + "')"
                               : "cannot be written: " + std::string(std::strerror(errno)));
  if (!S_ISDIR(st.st_mode))
    bad_output(flag, path, "is in '" + parent.string() + "', which is not a folder");
  // A probe, created and removed at once: the only test that also sees read-only mounts,
  // pseudo-filesystems and quotas as the write will (access() says yes to root everywhere).
  std::string probe = (parent / ".ordo-probe-XXXXXX.tmp").string();
  const int fd = ::mkostemps(probe.data(), 4, O_CLOEXEC);
  if (fd < 0)
    bad_output(flag, path,
               "cannot be written: folder '" + parent.string() + "': " + std::strerror(errno));
  ::close(fd);
  ::unlink(probe.c_str());
}

}  // namespace

OutputPlan::Named OutputPlan::identify(const std::string& flag, const std::string& path) {
  Named n;
  n.flag = flag;
  n.path = path;
  n.key = normalised(path);
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    n.exists = true;
    n.device = S_ISCHR(st.st_mode);
    n.dev = st.st_dev;
    n.ino = st.st_ino;
  }
  return n;
}

bool OutputPlan::same(const Named& a, const Named& b) {
  if (a.exists && b.exists) return a.dev == b.dev && a.ino == b.ino;
  return a.key == b.key;
}

void OutputPlan::add_input(const std::string& flag, const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    bad_output(flag, path, std::string(kind_of(st.st_mode)) + "; give a regular file");
  inputs_.push_back(identify(flag, path));
}

void OutputPlan::record_output(const std::string& flag, const std::string& path) {
  const Named named = identify(flag, path);
  for (const Named& in : inputs_)
    if (same(named, in)) bad_output(flag, path, "is the input file of " + in.flag);
  for (const Named& out : outputs_)
    if (same(named, out) && !(named.device && out.device))
      bad_output(flag, path, "is also the output of " + out.flag + " ('" + out.path + "')");
  outputs_.push_back(named);
}

OutputTarget OutputPlan::add_output(const std::string& flag, const std::string& path,
                                    const std::vector<std::string_view>& extensions) {
  if (path.empty()) throw InputError(flag + ": must name a file (got an empty value)");
  if (!extensions.empty() && !ends_with_any(path, extensions)) {
    std::string list;
    for (std::size_t i = 0; i < extensions.size(); ++i)
      list += (i == 0                       ? ""
               : i + 1 == extensions.size() ? " or "
                                            : ", ") +
              std::string(extensions[i]);
    bad_output(flag, path, "must end in " + list);
  }
  if (fs::path(path).filename().string().size() > 240)  // room for ".XXXXXX.tmp" in NAME_MAX
    bad_output(flag, path.substr(0, 40) + "...", "has a file name longer than 240 bytes");
  OutputTarget target{flag, path, path, false, new_file_mode()};
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    std::error_code ec;
    target.write_path = fs::canonical(path, ec).string();  // through a symbolic link
    if (ec) target.write_path = path;
    if (S_ISCHR(st.st_mode)) {
      target.device = true;
    } else if (!S_ISREG(st.st_mode)) {
      bad_output(flag, path, std::string(kind_of(st.st_mode)) + "; give a regular file");
    } else {
      target.mode = st.st_mode & 07777;
      check_folder(flag, path, target.write_path);
    }
    if (::access(target.write_path.c_str(), W_OK) != 0)
      bad_output(flag, path, "cannot be written: " + std::string(std::strerror(errno)));
  } else if (errno == ENOENT) {
    check_folder(flag, path, path);
  } else {
    bad_output(flag, path, "cannot be written: " + std::string(std::strerror(errno)));
  }
  record_output(flag, path);
  return target;
}

OutputTarget OutputPlan::add_output_folder(const std::string& flag, const std::string& path) {
  if (path.empty()) throw InputError(flag + ": must name a folder (got an empty value)");
  fs::path folder = normalised(path);
  if (!folder.has_filename() && folder.has_parent_path()) folder = folder.parent_path();  // "d/"
  OutputTarget target{flag, path, folder.string(), false, new_file_mode()};
  fs::path given = path;  // for the messages, as the user wrote it
  if (!given.has_filename() && given.has_parent_path()) given = given.parent_path();
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (!S_ISDIR(st.st_mode))
      bad_output(
          flag, path,
          std::string(S_ISREG(st.st_mode) ? "is a file" : kind_of(st.st_mode)) + "; give a folder");
    check_folder(flag, path, given / "probe");  // a file is created in the folder itself
  } else if (errno == ENOENT) {
    check_folder(flag, path, given);
  } else {
    bad_output(flag, path, "cannot be written: " + std::string(std::strerror(errno)));
  }
  record_output(flag, path);
  return target;
}

std::optional<OutputTarget> sidecar_target(OutputPlan& plan, const OutputTarget& of) {
  if (of.device) return std::nullopt;
  return plan.add_output(of.flag, of.path + ".json");
}

TemporaryFile::TemporaryFile(const OutputTarget& target) : target_(target) {
  std::string name = target.write_path + ".XXXXXX.tmp";
  fd_ = ::mkostemps(name.data(), 4, O_CLOEXEC);
  if (fd_ < 0)
    throw std::runtime_error(target.flag + ": cannot write '" + target.path +
                             "': " + std::strerror(errno));
  path_ = name;
  register_temporary(path_);
  ::fchmod(fd_, target.mode);
}

TemporaryFile::~TemporaryFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) {
    ::unlink(path_.c_str());
    unregister_temporary(path_);
  }
}

int TemporaryFile::release_fd() {
  const int fd = fd_;
  fd_ = -1;
  return fd;
}

void TemporaryFile::commit() {
  throw_if_interrupted();
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  if (const int err = rename_temporary(path_, target_.write_path); err != 0)
    throw std::runtime_error(target_.flag + ": cannot write '" + target_.path +
                             "': " + std::strerror(err));
  committed_ = true;
}

AtomicFile::AtomicFile(const OutputTarget& target) : target_(target) {
  int fd = -1;
  if (target.device) {
    fd = ::open(target.write_path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  } else {
    temporary_ = std::make_unique<TemporaryFile>(target);
    fd = temporary_->release_fd();
  }
  if (fd >= 0) file_ = ::fdopen(fd, "w");
  if (!file_) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    throw std::runtime_error(target.flag + ": cannot write '" + target.path +
                             "': " + std::strerror(err));
  }
  std::setvbuf(file_, nullptr, _IOFBF, std::size_t{1} << 20);
}

AtomicFile::~AtomicFile() {
  if (file_) std::fclose(file_);
}  // then temporary_ removes the temporary file if it was not committed

void AtomicFile::commit() {
  throw_if_interrupted();
  const bool write_failed = std::fflush(file_) != 0 || std::ferror(file_) != 0;
  const int saved = errno;
  const int closed = std::fclose(file_);
  const int close_errno = errno;
  file_ = nullptr;
  if (write_failed || closed != 0)
    throw std::runtime_error(target_.flag + ": cannot write '" + target_.path +
                             "': " + std::strerror(write_failed ? saved : close_errno));
  if (temporary_) temporary_->commit();
}

}  // namespace ordo::cli
