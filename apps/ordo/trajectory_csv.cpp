// SPDX-License-Identifier: BSD-3-Clause
// All-or-nothing output files and the CSV trajectory observer.
#include "trajectory_csv.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "ordo/core/errors.hpp"

namespace ordo::cli {

AtomicFile::AtomicFile(std::string path, const std::string& flag)
    : path_(std::move(path)), tmp_path_(path_ + ".tmp") {
  file_ = std::fopen(tmp_path_.c_str(), "w");
  if (!file_)
    throw InputError(flag + ": cannot write '" + tmp_path_ + "': " + std::strerror(errno));
  std::setvbuf(file_, nullptr, _IOFBF, std::size_t{1} << 20);
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::discard() noexcept {
  if (file_) {
    std::fclose(file_);
    file_ = nullptr;
    std::remove(tmp_path_.c_str());
  }
}

void AtomicFile::commit() {
  const bool write_failed = std::fflush(file_) != 0 || std::ferror(file_) != 0;
  const int saved = errno;
  if (write_failed) {
    discard();
    throw std::runtime_error("cannot write '" + tmp_path_ + "': " + std::strerror(saved));
  }
  const int closed = std::fclose(file_);
  file_ = nullptr;
  if (closed != 0 || std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp_path_.c_str());
    throw std::runtime_error("cannot write '" + path_ + "': " + std::strerror(err));
  }
}

TrajectoryCsv::TrajectoryCsv(std::FILE* file, const std::vector<std::string>& columns,
                             std::int64_t every)
    : file_(file), every_(every) {
  std::fputc('t', file_);
  for (const auto& c : columns) {
    std::fputc(',', file_);
    std::fputs(c.c_str(), file_);
  }
  std::fputc('\n', file_);
}

bool TrajectoryCsv::observe(std::int64_t step, Real t, const Vector& y) {
  if (step % every_ == 0) {
    write_row(t, y);
    pending_ = false;
  } else {
    last_t_ = t;
    last_y_ = y;  // same size every time after the first: no allocation
    pending_ = true;
  }
  return true;
}

void TrajectoryCsv::finish() {
  if (pending_) write_row(last_t_, last_y_);
  pending_ = false;
}

void TrajectoryCsv::write_row(Real t, const Vector& y) {
  std::fprintf(file_, "%.17g", t);
  for (Index i = 0; i < y.size(); ++i) std::fprintf(file_, ",%.17g", y[i]);
  std::fputc('\n', file_);
  ++rows_;
}

}  // namespace ordo::cli
