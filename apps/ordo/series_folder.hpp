// SPDX-License-Identifier: BSD-3-Clause
// The folder of a time series (`ordo run --vtk DIR`): DIR/<stem>.pvd over one file
// DIR/<stem>_NNNNNN.vtp per time, <stem> the folder's own name. Checked before any work
// (plan_series_folder); written into a temporary folder inside DIR and moved into place whole by
// commit(), so an interrupted or failed run leaves no half series (docs/cli.md, "--vtk").
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "ordo/core/types.hpp"
#include "output_files.hpp"

namespace ordo::cli {

/// A checked series folder.
struct SeriesFolderTarget {
  OutputTarget folder;  ///< write_path: the folder's normalised absolute path
  /// The folder's name as given (for "." or "..", the folder's own name; "series" for "/"):
  /// the files are <stem>.pvd and <stem>_NNNNNN.vtp.
  std::string stem;
};

/// @brief Checks DIR as an output of plan (OutputPlan::add_output_folder) and its contents: an
/// existing DIR must be empty or hold only an earlier series of the same stem (<stem>.pvd and
/// <stem>_NNNNNN.vtp, regular files).
/// @throws InputError "<flag>: 'DIR' holds 'x', which is not part of a series '<stem>' ..."
SeriesFolderTarget plan_series_folder(OutputPlan& plan, const std::string& flag,
                                      const std::string& path);

/// @brief A series being written. The constructor creates DIR if it is missing and a temporary
/// folder DIR/.<stem>.tmp-XXXXXX (registered with the watchdog, interruption.hpp); the frames
/// are written into it by name (frame_path). The destructor removes the temporary folder with its
/// files, and DIR if this object created it, unless commit() succeeded.
class SeriesFolder {
 public:
  explicit SeriesFolder(SeriesFolderTarget target);
  ~SeriesFolder();
  SeriesFolder(const SeriesFolder&) = delete;
  SeriesFolder& operator=(const SeriesFolder&) = delete;

  const std::string& flag() const { return target_.folder.flag; }
  /// "<stem>_NNNNNN.vtp" (six digits or more) for frame index.
  std::string frame_name(std::size_t index) const;
  /// The frame's path inside the temporary folder.
  std::string frame_path(std::size_t index) const;
  /// The frame's path as the user sees it once committed ("DIR/<stem>_000003.vtp").
  std::string shown_path(std::size_t index) const;

  /// @brief Writes <stem>.pvd listing frames 0 .. times.size()-1 with their times (%.17g), then
  /// moves the series into DIR: the files of an earlier series of the stem are removed, the
  /// frames renamed into DIR, the .pvd last.
  /// @throws ordo::Interrupted when an interrupt is pending, std::runtime_error
  ///         "<flag>: cannot write '...': <reason>" on a file-system error.
  void commit(const std::vector<Real>& times);

 private:
  void write_collection(const std::vector<Real>& times) const;
  SeriesFolderTarget target_;
  std::string temporary_;  ///< the temporary folder
  bool created_folder_ = false;
  bool committed_ = false;
};

}  // namespace ordo::cli
