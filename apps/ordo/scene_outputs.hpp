// SPDX-License-Identifier: BSD-3-Clause
// The scene outputs of `ordo run`: --vtk DIR (vtk_series.hpp) and --snapshot FILE with
// --snapshot-times (scene_snapshot.hpp). Read with the other flags, checked before any work,
// fed by the run's observer and finished after the run; cmd_run.cpp only calls these.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "ordo/integrate/run.hpp"
#include "ordo/problems/problem.hpp"
#include "output_files.hpp"
#include "scene_snapshot.hpp"
#include "series_folder.hpp"
#include "vtk_series.hpp"

namespace ordo::cli {

/// Adds --vtk, --snapshot and --snapshot-times.
void add_scene_output_options(boost::program_options::options_description& options);

/// The scene-output flags as given.
struct SceneOutputFlags {
  std::optional<std::string> vtk, snapshot;
  std::optional<std::vector<Real>> snapshot_times;  ///< parsed, increasing
  bool any() const { return vtk || snapshot; }
};

/// @brief Reads the flags. @throws InputError for --vtk in a build without VTK, a bad
/// --snapshot-times, or --snapshot-times without --snapshot.
SceneOutputFlags read_scene_output_flags(const boost::program_options::variables_map& vm);

/// The outputs, checked.
struct SceneOutputPlan {
  std::optional<SeriesFolderTarget> vtk;
  std::optional<OutputTarget> snapshot;
  std::optional<std::vector<Real>> snapshot_times;
  std::string python;  ///< the interpreter of the snapshot, found before any work
};

/// @brief Checks the output paths in plan (--vtk: plan_series_folder; --snapshot: add_output
/// with plot_extensions) and finds the snapshot's interpreter. Call before building the problem.
SceneOutputPlan plan_scene_outputs(const SceneOutputFlags& flags, OutputPlan& plan);

/// @brief The writers of one run, an Observer forwarding to each.
/// Contract: the constructor refuses a problem that is not a mass-point scene and snapshot times
/// outside [t0, t_end] (InputError naming the flag) before writing anything; observe() never
/// stops the run; finish() writes the series and the picture of the states observed (also after
/// a divergence); destroyed without finish(), nothing is left.
class SceneOutputs final : public Observer {
 public:
  /// every: the --every stride of the series. problem must outlive this object.
  SceneOutputs(SceneOutputPlan plan, const Problem& problem, std::int64_t every);
  bool observe(std::int64_t step, Real t, const Vector& y) override;
  /// The same, with the series only when series (a snapshot's time that is not an output time
  /// reaches the snapshot alone).
  void observe(std::int64_t step, Real t, const Vector& y, bool series);
  /// The snapshot's times (empty without --snapshot): the times a run should emit as outputs.
  std::vector<Real> snapshot_times() const;
  void finish();

 private:
  SceneOutputPlan plan_;
  const Problem& problem_;
  std::unique_ptr<VtkSeries> series_;
  std::unique_ptr<SceneSnapshot> snapshot_;
};

}  // namespace ordo::cli
