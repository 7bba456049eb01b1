// SPDX-License-Identifier: BSD-3-Clause
// The ParaView series writer: VTK's PolyData XML writer over the frames of scene_frame.hpp.
// Compiled with ORDO_HAVE_VTK when CMake found VTK; without it, the flag is refused.
#include "vtk_series.hpp"

#include <stdexcept>
#include <utility>

#include "ordo/core/errors.hpp"

#ifdef ORDO_HAVE_VTK
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkErrorCode.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVersionMacros.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>

#include "ordo/core/interrupt.hpp"
#include "scene_frame.hpp"

namespace ordo::cli {
namespace {

/// A named double array with the given number of components.
void name_array(vtkDoubleArray* array, const char* name, int components) {
  array->SetName(name);
  array->SetNumberOfComponents(components);
}

/// Copies a 3 x n matrix (column-major, so x y z per column) into a 3-component array.
void copy_columns(const Eigen::Matrix3Xd& m, vtkDoubleArray* array) {
  array->SetNumberOfTuples(m.cols());
  std::copy(m.data(), m.data() + m.size(), array->GetPointer(0));
  array->Modified();
}

}  // namespace

bool built_with_vtk() { return true; }
std::string vtk_version() { return VTK_VERSION; }
void require_vtk(const std::string&) {}

struct VtkSeries::Impl {
  Impl(const MassSpringSystem& sys, SeriesFolderTarget target, std::int64_t stride)
      : system(sys), folder(std::move(target)), every(stride) {}
  void build_static_parts();
  void write(Real t, const Vector& y);

  const MassSpringSystem& system;
  SeriesFolder folder;
  std::int64_t every;
  std::vector<Real> times;
  bool pending = false;  ///< last_t/last_y hold a state not written
  Real last_t = 0;
  Vector last_y, ydot;
  SceneFrame frame;
  vtkNew<vtkPolyData> poly;
  vtkNew<vtkPoints> points;
  vtkNew<vtkDoubleArray> positions, velocity, force, strain, time_value;
  vtkNew<vtkXMLPolyDataWriter> writer;
};

void VtkSeries::Impl::build_static_parts() {
  const Scene& scene = system.scene();
  name_array(positions, "positions", 3);
  points->SetData(positions);
  poly->SetPoints(points);
  vtkNew<vtkCellArray> lines;
  for (const Spring& s : scene.springs) {
    const vtkIdType ends[2] = {s.a, s.b};
    lines->InsertNextCell(2, ends);
  }
  poly->SetLines(lines);
  vtkNew<vtkUnsignedCharArray> pinned;
  pinned->SetName("pinned");
  pinned->SetNumberOfTuples(static_cast<vtkIdType>(scene.particles.size()));
  for (std::size_t p = 0; p < scene.particles.size(); ++p)
    pinned->SetValue(static_cast<vtkIdType>(p), scene.particles[p].pinned ? 1 : 0);
  name_array(velocity, "velocity", 3);
  name_array(force, "force", 3);
  name_array(strain, "strain", 1);
  name_array(time_value, "TimeValue", 1);
  time_value->SetNumberOfTuples(1);
  poly->GetPointData()->AddArray(velocity);
  poly->GetPointData()->AddArray(force);
  poly->GetPointData()->AddArray(pinned);
  poly->GetCellData()->AddArray(strain);
  poly->GetFieldData()->AddArray(time_value);
  vtkObject::GlobalWarningDisplayOff();  // failures are reported through the error code
  writer->SetInputData(poly);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();  // raw binary, doubles written exactly
  writer->SetCompressorTypeToNone();
}

void VtkSeries::Impl::write(Real t, const Vector& y) {
  if (!times.empty() && times.back() == t) return;  // the same state again
  throw_if_interrupted();
  fill_scene_frame(system, t, y, ydot, frame);
  copy_columns(frame.positions, positions);
  copy_columns(frame.velocities, velocity);
  copy_columns(frame.forces, force);
  strain->SetNumberOfTuples(frame.strain.size());
  std::copy(frame.strain.data(), frame.strain.data() + frame.strain.size(), strain->GetPointer(0));
  strain->Modified();
  time_value->SetValue(0, t);
  time_value->Modified();
  points->Modified();
  poly->Modified();
  const std::size_t index = times.size();
  writer->SetFileName(folder.frame_path(index).c_str());
  if (writer->Write() != 1 || writer->GetErrorCode() != vtkErrorCode::NoError) {
    const unsigned long code = writer->GetErrorCode();
    throw std::runtime_error(folder.flag() + ": cannot write '" + folder.shown_path(index) + "': " +
                             (code == vtkErrorCode::OutOfDiskSpaceError
                                  ? "No space left on device"
                                  : vtkErrorCode::GetStringFromErrorCode(code)));
  }
  times.push_back(t);
}

VtkSeries::VtkSeries(const MassSpringSystem& system, SeriesFolderTarget target, std::int64_t every)
    : impl_(std::make_unique<Impl>(system, std::move(target), every)) {
  if (every < 1) throw std::invalid_argument("VtkSeries: every must be >= 1");
  impl_->build_static_parts();
}

VtkSeries::~VtkSeries() = default;

bool VtkSeries::observe(std::int64_t step, Real t, const Vector& y) {
  Impl& s = *impl_;
  if (step % s.every == 0) {
    s.write(t, y);
    s.pending = false;
  } else {
    s.last_t = t;
    s.last_y = y;  // same size every time after the first: no allocation
    s.pending = true;
  }
  return true;
}

void VtkSeries::finish() {
  Impl& s = *impl_;
  if (s.pending) s.write(s.last_t, s.last_y);
  s.pending = false;
  s.folder.commit(s.times);
}

const std::vector<Real>& VtkSeries::times() const { return impl_->times; }

}  // namespace ordo::cli

#else  // built without VTK: the flag is refused before any work

namespace ordo::cli {

bool built_with_vtk() { return false; }
std::string vtk_version() { return {}; }

void require_vtk(const std::string& flag) {
  throw InputError(flag + ": ordo was built without VTK (install libvtk9-dev)");
}

struct VtkSeries::Impl {
  std::vector<Real> times;
};

VtkSeries::VtkSeries(const MassSpringSystem&, SeriesFolderTarget target, std::int64_t) {
  require_vtk(target.folder.flag);
}
VtkSeries::~VtkSeries() = default;
bool VtkSeries::observe(std::int64_t, Real, const Vector&) { return false; }
void VtkSeries::finish() {}
const std::vector<Real>& VtkSeries::times() const { return impl_->times; }

}  // namespace ordo::cli

#endif
