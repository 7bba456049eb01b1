// SPDX-License-Identifier: BSD-3-Clause
// Output files that appear whole or not at all (written to FILE.tmp, renamed on commit, removed
// otherwise), and the observer that writes a trajectory to one as CSV.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "ordo/integrate/run.hpp"

namespace ordo::cli {

/// @brief A file written to "<path>.tmp" and renamed to path by commit().
/// Contract:
/// - the constructor opens the temporary file; failure throws InputError naming flag;
/// - commit() flushes, closes and renames; a write error throws std::runtime_error (and the
///   temporary is removed);
/// - destroying an uncommitted file (an exception, an interrupt) removes the temporary, so no
///   half-written file is ever left under either name; an older file at path is left untouched.
class AtomicFile {
 public:
  AtomicFile(std::string path, const std::string& flag);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::FILE* get() const { return file_; }
  const std::string& path() const { return path_; }
  void commit();

 private:
  void discard() noexcept;
  std::string path_;
  std::string tmp_path_;
  std::FILE* file_ = nullptr;
};

/// @brief Writes "t,<columns>" then one row per every-th accepted step, plus the initial state
/// (step 0) and, through finish(), the last state seen, all as %.17g.
class TrajectoryCsv final : public Observer {
 public:
  TrajectoryCsv(std::FILE* file, const std::vector<std::string>& columns, std::int64_t every);
  bool observe(std::int64_t step, Real t, const Vector& y) override;
  /// Writes the last observed state if its row is not written yet.
  void finish();
  std::int64_t rows() const { return rows_; }

 private:
  void write_row(Real t, const Vector& y);
  std::FILE* file_;
  std::int64_t every_;
  std::int64_t rows_ = 0;
  bool pending_ = false;  ///< last_t_/last_y_ hold a state whose row is not written
  Real last_t_ = 0;
  Vector last_y_;
};

}  // namespace ordo::cli
