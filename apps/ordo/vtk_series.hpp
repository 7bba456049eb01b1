// SPDX-License-Identifier: BSD-3-Clause
// `ordo run --vtk DIR`: the trajectory of a mass-point scene as a ParaView series, one PolyData
// file (.vtp, VTK's own vtkXMLPolyDataWriter) per observed time under a .pvd collection
// (series_folder.hpp). VTK's headers stay in vtk_series.cpp; a tool built without VTK refuses
// the flag (require_vtk).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ordo/integrate/run.hpp"
#include "ordo/scenes/mass_spring.hpp"
#include "series_folder.hpp"

namespace ordo::cli {

/// @brief Whether this build of the tool writes VTK files.
bool built_with_vtk();

/// @brief VTK's version ("9.1.0"), empty when built without VTK.
std::string vtk_version();

/// @throws InputError "<flag>: ordo was built without VTK (install libvtk9-dev)" if it was.
void require_vtk(const std::string& flag);

/// @brief An Observer that writes the states it is given as frames of a series.
/// Each frame (PolyData) holds, in the scene's orders:
/// - points: every particle, pinned ones included (double precision);
/// - lines: one cell (a, b) per spring;
/// - point fields `velocity` (3), `force` (3: m a from the system's rhs, the net force; zero for
///   pinned particles), `pinned` (0/1, unsigned char);
/// - cell field `strain` ((|d| - r) / r; NaN for a spring of rest length 0);
/// - field data `TimeValue` (1 value, t).
/// Frames: the state of step 0, every every-th step, and (finish()) the last state seen when it
/// was not written; a state at the time of the frame before it is not written again.
/// Contract: writes only into the SeriesFolder's temporary folder; finish() writes the last
/// frame and commits the series (SeriesFolder::commit); without finish() nothing is left. A
/// write error throws std::runtime_error "<flag>: cannot write 'DIR/<stem>_NNNNNN.vtp'...".
class VtkSeries final : public Observer {
 public:
  /// system must outlive this object.
  VtkSeries(const MassSpringSystem& system, SeriesFolderTarget target, std::int64_t every = 1);
  ~VtkSeries() override;
  VtkSeries(const VtkSeries&) = delete;
  VtkSeries& operator=(const VtkSeries&) = delete;

  bool observe(std::int64_t step, Real t, const Vector& y) override;
  /// Writes the pending last state, then the collection, and moves the series into place.
  void finish();
  /// The times of the frames written so far.
  const std::vector<Real>& times() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ordo::cli
