// SPDX-License-Identifier: BSD-3-Clause
// The ParaView series of `ordo run --vtk` (issue 13's acceptance): a cloth N=16 series is written
// by VtkSeries from the states of a real run, then read back with VTK's own readers
// (vtkXMLDataParser for the .pvd, vtkXMLPolyDataReader for every .vtp) and compared with the
// states the run produced, the scene's springs, and the system's rhs. Also the rules of the
// series folder: what DIR may hold, an earlier series replaced, nothing left by a failed run.
#define BOOST_TEST_MODULE vtk_series
#include "vtk_series.hpp"

#include <boost/test/unit_test.hpp>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLPolyDataReader.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "ordo/core/errors.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"
#include "output_files.hpp"
#include "scene_frame.hpp"

namespace fs = std::filesystem;
using namespace ordo;
using namespace ordo::cli;

namespace {

constexpr Index side = 16;  // cloth N = 16: 256 particles

/// A scratch folder, removed at the end.
struct Scratch {
  fs::path root;
  Scratch() {
    std::string name = (fs::temp_directory_path() / "ordo_vtk_XXXXXX").string();
    root = ::mkdtemp(name.data());
  }
  ~Scratch() { fs::remove_all(root); }
};

/// Every state a run passed to its observer.
struct RecordedRun {
  std::vector<std::int64_t> steps;
  std::vector<Real> times;
  std::vector<Vector> states;
};

/// Records every state the run passes to it, and forwards it to the series.
class Recorder final : public Observer {
 public:
  Recorder(VtkSeries& series, RecordedRun& run) : series_(series), run_(run) {}
  bool observe(std::int64_t step, Real t, const Vector& y) override {
    run_.steps.push_back(step);
    run_.times.push_back(t);
    run_.states.push_back(y);
    return series_.observe(step, t, y);
  }

 private:
  VtkSeries& series_;
  RecordedRun& run_;
};

Problem cloth() { return make_problem("cloth", {{"N", std::to_string(side)}}); }

/// rk4 with h = 1e-3 over [0, t_end], every-th step written into dir; returns the run.
RecordedRun run_series(const Problem& problem, const fs::path& dir, Real t_end,
                       std::int64_t every) {
  OutputPlan plan;
  VtkSeries series(mass_spring_of(problem, "--vtk"),
                   plan_series_folder(plan, "--vtk", dir.string()), every);
  RecordedRun run;
  Recorder recorder(series, run);
  IntegratorOptions options;
  options.h = 1e-3;
  const auto integrator = make_integrator("rk4", options);
  integrator->init(*problem.system, problem.t0, problem.y0);
  run_to(*integrator, t_end, &recorder);
  series.finish();
  return run;
}

struct DataSetEntry {
  Real time;
  std::string file;
};

/// The DataSet entries of a .pvd, parsed by VTK's XML parser.
std::vector<DataSetEntry> read_collection(const fs::path& pvd) {
  vtkNew<vtkXMLDataParser> parser;
  parser->SetFileName(pvd.c_str());
  BOOST_TEST_REQUIRE(parser->Parse() == 1);
  vtkXMLDataElement* root = parser->GetRootElement();
  BOOST_TEST_REQUIRE(root != nullptr);
  BOOST_TEST(std::string(root->GetName()) == "VTKFile");
  BOOST_TEST(std::string(root->GetAttribute("type")) == "Collection");
  vtkXMLDataElement* collection = root->FindNestedElementWithName("Collection");
  BOOST_TEST_REQUIRE(collection != nullptr);
  std::vector<DataSetEntry> entries;
  for (int i = 0; i < collection->GetNumberOfNestedElements(); ++i) {
    vtkXMLDataElement* e = collection->GetNestedElement(i);
    BOOST_TEST(std::string(e->GetName()) == "DataSet");
    double t = 0;
    BOOST_TEST_REQUIRE(e->GetScalarAttribute("timestep", t) == 1);
    entries.push_back({t, e->GetAttribute("file")});
  }
  return entries;
}

/// Max |a - b| over all components of an array of 3-vectors against a 3 x n matrix.
Real max_difference(vtkDataArray* array, const Eigen::Matrix3Xd& expected) {
  BOOST_TEST_REQUIRE(array != nullptr);
  BOOST_TEST_REQUIRE(array->GetNumberOfComponents() == 3);
  BOOST_TEST_REQUIRE(array->GetNumberOfTuples() == expected.cols());
  Real worst = 0;
  for (Index p = 0; p < expected.cols(); ++p)
    for (int d = 0; d < 3; ++d)
      worst = std::max(worst, std::abs(array->GetComponent(p, d) - expected(d, p)));
  return worst;
}

/// The net force m a of every particle from an rhs evaluation of the test's own (zero if pinned).
Eigen::Matrix3Xd expected_forces(const MassSpringSystem& sys, Real t, const Vector& y) {
  const Scene& scene = sys.scene();
  Vector ydot(y.size());
  sys.rhs(t, y, ydot);
  Eigen::Matrix3Xd forces = Eigen::Matrix3Xd::Zero(3, static_cast<Index>(scene.particles.size()));
  const Index n = sys.free_count();
  for (Index slot = 0; slot < n; ++slot) {
    const Index p = sys.free_particles()[static_cast<std::size_t>(slot)];
    forces.col(p) =
        scene.particles[static_cast<std::size_t>(p)].mass * ydot.segment<3>(3 * n + 3 * slot);
  }
  return forces;
}

void check_frame(const MassSpringSystem& sys, vtkPolyData* poly, Real t, const Vector& y) {
  const Scene& scene = sys.scene();
  // Every particle (pinned too) a point, every spring a line: 2 N (N-1) + 2 (N-1)^2 = 930 for
  // the cloth without bend springs (builders.hpp).
  BOOST_TEST_REQUIRE(poly->GetNumberOfPoints() == side * side);
  BOOST_TEST_REQUIRE(poly->GetNumberOfLines() ==
                     2 * side * (side - 1) + 2 * (side - 1) * (side - 1));
  BOOST_TEST_REQUIRE(static_cast<std::size_t>(poly->GetNumberOfLines()) == scene.springs.size());
  vtkNew<vtkIdList> ends;
  vtkCellArray* lines = poly->GetLines();
  lines->InitTraversal();
  for (const Spring& s : scene.springs) {
    BOOST_TEST_REQUIRE(lines->GetNextCell(ends) == 1);
    BOOST_TEST_REQUIRE(ends->GetNumberOfIds() == 2);
    BOOST_TEST((ends->GetId(0) == s.a && ends->GetId(1) == s.b));
  }
  // Positions and velocities are written as binary doubles: they read back bit for bit.
  Eigen::Matrix3Xd points(3, poly->GetNumberOfPoints());
  for (Index p = 0; p < points.cols(); ++p) poly->GetPoint(p, points.col(p).data());
  BOOST_TEST((points - sys.all_positions(y)).cwiseAbs().maxCoeff() == 0.0);
  Eigen::Matrix3Xd velocities = Eigen::Matrix3Xd::Zero(3, points.cols());
  for (Index slot = 0; slot < sys.free_count(); ++slot)
    velocities.col(sys.free_particles()[static_cast<std::size_t>(slot)]) =
        y.segment<3>(3 * sys.free_count() + 3 * slot);
  BOOST_TEST(max_difference(poly->GetPointData()->GetArray("velocity"), velocities) == 0.0);
  // The force is m a from one rhs evaluation of the same state: the same arithmetic, so equal up
  // to the summation order only; 1e-12 of the largest force is far above that round-off.
  const Eigen::Matrix3Xd forces = expected_forces(sys, t, y);
  BOOST_TEST(max_difference(poly->GetPointData()->GetArray("force"), forces) <=
             1e-12 * forces.cwiseAbs().maxCoeff());
  vtkDataArray* pinned = poly->GetPointData()->GetArray("pinned");
  BOOST_TEST_REQUIRE(pinned != nullptr);
  for (Index p = 0; p < points.cols(); ++p)
    BOOST_TEST(pinned->GetComponent(p, 0) == (scene.particles[p].pinned ? 1.0 : 0.0));
  // Strain from the points read back and the scene's rest lengths; the lengths are computed the
  // same way, so only a few ulps of the strain may differ.
  vtkDataArray* strain = poly->GetCellData()->GetArray("strain");
  BOOST_TEST_REQUIRE(strain != nullptr);
  for (std::size_t s = 0; s < scene.springs.size(); ++s) {
    const Spring& spring = scene.springs[s];
    const Real length = (points.col(spring.b) - points.col(spring.a)).norm();
    BOOST_TEST(std::abs(strain->GetComponent(static_cast<Index>(s), 0) -
                        (length - spring.rest) / spring.rest) <= 1e-13);
  }
  vtkDataArray* time_value = poly->GetFieldData()->GetArray("TimeValue");
  BOOST_TEST_REQUIRE(time_value != nullptr);
  BOOST_TEST(time_value->GetComponent(0, 0) == t);
}

vtkSmartPointer<vtkPolyData> read_frame(const fs::path& file) {
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(file.c_str());
  reader->Update();
  BOOST_TEST_REQUIRE(reader->GetErrorCode() == 0);
  vtkSmartPointer<vtkPolyData> poly = reader->GetOutput();
  return poly;
}

std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.insert(entry.path().filename());
  return names;
}

}  // namespace

BOOST_AUTO_TEST_CASE(cloth_series_reads_back_with_vtk) {
  Scratch scratch;
  const fs::path dir = scratch.root / "cloth16";  // created by the writer
  const Problem problem = cloth();
  const auto& sys = mass_spring_of(problem, "--vtk");
  const RecordedRun run =
      run_series(problem, dir, 0.022, 5);  // 22 steps: frames 0, 5, 10, 15, 20 and 22

  // Which states are frames: step 0, every 5th, and the last one.
  std::vector<std::size_t> expected;
  for (std::size_t i = 0; i < run.steps.size(); ++i)
    if (run.steps[i] % 5 == 0 || i + 1 == run.steps.size()) expected.push_back(i);
  BOOST_TEST_REQUIRE(expected.size() == 6u);
  BOOST_TEST(run.times.back() == 0.022);

  const std::vector<DataSetEntry> entries = read_collection(dir / "cloth16.pvd");
  BOOST_TEST_REQUIRE(entries.size() == expected.size());
  BOOST_TEST(names_in(dir).size() == expected.size() + 1);  // the frames and the .pvd, no more
  for (std::size_t f = 0; f < entries.size(); ++f) {
    const std::size_t i = expected[f];
    BOOST_TEST_CONTEXT("frame " << f << ", t = " << run.times[i]) {
      BOOST_TEST(entries[f].time == run.times[i]);  // %.17g reads back exactly
      const auto poly = read_frame(dir / entries[f].file);
      check_frame(sys, poly, run.times[i], run.states[i]);
    }
  }

  // Theory at t = 0: the cloth is at rest with every spring at its rest length, so the strain is
  // zero and the net force on a free particle is its weight m g (spring forces k (|d| - r) of
  // round-off size, 1e3 * 1e-16, far below the 1e-10 allowed; pinned particles have zero).
  const auto first = read_frame(dir / entries[0].file);
  const Real m = 1.0 / (side * side);
  vtkDataArray* force = first->GetPointData()->GetArray("force");
  vtkDataArray* strain = first->GetCellData()->GetArray("strain");
  for (Index p = 0; p < side * side; ++p) {
    const bool pinned = sys.scene().particles[p].pinned;
    BOOST_TEST(std::abs(force->GetComponent(p, 0)) <= 1e-10);
    BOOST_TEST(std::abs(force->GetComponent(p, 1)) <= 1e-10);
    BOOST_TEST(std::abs(force->GetComponent(p, 2) - (pinned ? 0.0 : -9.81 * m)) <= 1e-10);
  }
  for (Index s = 0; s < strain->GetNumberOfTuples(); ++s)
    BOOST_TEST(std::abs(strain->GetComponent(s, 0)) <= 1e-13);
  // The two pinned corners (0, N-1) and (N-1, N-1): indices (N-1) N and N^2 - 1.
  vtkDataArray* pinned = first->GetPointData()->GetArray("pinned");
  BOOST_TEST(pinned->GetComponent((side - 1) * side, 0) == 1.0);
  BOOST_TEST(pinned->GetComponent(side * side - 1, 0) == 1.0);
}

BOOST_AUTO_TEST_CASE(an_earlier_series_of_the_stem_is_replaced) {
  Scratch scratch;
  const fs::path dir = scratch.root / "run";
  const Problem problem = cloth();
  run_series(problem, dir, 0.005, 1);  // 6 frames
  BOOST_TEST(names_in(dir).size() == 7u);
  run_series(problem, dir, 0.002, 1);  // 3 frames: the old frames 3..5 must go
  BOOST_TEST((names_in(dir) == std::set<std::string>{"run.pvd", "run_000000.vtp", "run_000001.vtp",
                                                     "run_000002.vtp"}));
  BOOST_TEST(read_collection(dir / "run.pvd").size() == 3u);
}

BOOST_AUTO_TEST_CASE(a_folder_holding_other_files_is_refused_before_any_work) {
  Scratch scratch;
  const fs::path dir = scratch.root / "out";
  fs::create_directory(dir);
  std::ofstream(dir / "out.pvd") << "old";
  std::ofstream(dir / "notes.txt") << "mine";
  OutputPlan plan;
  BOOST_CHECK_EXCEPTION(
      plan_series_folder(plan, "--vtk", dir.string()), InputError, [](const InputError& e) {
        return std::string(e.what()).find("holds 'notes.txt'") != std::string::npos;
      });
  std::ofstream(scratch.root / "file") << "x";
  OutputPlan plan2;
  BOOST_CHECK_THROW(plan_series_folder(plan2, "--vtk", (scratch.root / "file").string()),
                    InputError);
  OutputPlan plan3;
  BOOST_CHECK_THROW(plan_series_folder(plan3, "--vtk", (scratch.root / "no/such").string()),
                    InputError);
}

BOOST_AUTO_TEST_CASE(a_series_not_finished_leaves_nothing) {
  Scratch scratch;
  const Problem problem = cloth();
  const auto& sys = mass_spring_of(problem, "--vtk");
  {
    OutputPlan plan;
    VtkSeries series(sys, plan_series_folder(plan, "--vtk", (scratch.root / "new").string()));
    series.observe(0, problem.t0, problem.y0);
    BOOST_TEST(fs::exists(scratch.root / "new"));
  }  // destroyed as by an exception or an interrupt: the folder it created is gone
  BOOST_TEST(!fs::exists(scratch.root / "new"));
  // An existing folder with an earlier series keeps it untouched.
  run_series(problem, scratch.root / "old", 0.002, 1);
  const std::set<std::string> before = names_in(scratch.root / "old");
  {
    OutputPlan plan;
    VtkSeries series(sys, plan_series_folder(plan, "--vtk", (scratch.root / "old").string()));
    for (int i = 0; i < 5; ++i) series.observe(i, problem.t0 + i, problem.y0);
  }
  BOOST_TEST((names_in(scratch.root / "old") == before));
}

BOOST_AUTO_TEST_CASE(a_problem_that_is_not_a_scene_is_refused) {
  const Problem harmonic = make_problem("harmonic");
  BOOST_CHECK_EXCEPTION(mass_spring_of(harmonic, "--vtk"), InputError, [](const InputError& e) {
    return std::string(e.what()).rfind("--vtk: problem 'harmonic' is not a mass-point scene", 0) ==
           0;
  });
}
