// SPDX-License-Identifier: BSD-3-Clause
// The --vtk and --snapshot flags of `ordo run`.
#include "scene_outputs.hpp"

#include <utility>

#include "cli.hpp"
#include "converge_io.hpp"
#include "ordo/core/errors.hpp"
#include "scene_frame.hpp"

namespace po = boost::program_options;

namespace ordo::cli {

void add_scene_output_options(po::options_description& options) {
  options.add_options()                                                                     //
      ("vtk", po::value<std::string>()->value_name("DIR"),                                  //
       "write the scene at the written states as a ParaView series DIR/<name of DIR>.pvd")  //
      ("snapshot", po::value<std::string>()->value_name("FILE.png"),                        //
       "draw the scene at the snapshot times (matplotlib; .png, .svg or .pdf)")             //
      ("snapshot-times", po::value<std::string>()->value_name("T1,T2,..."),                 //
       "with --snapshot: the times drawn (default: 4 evenly spread from t0 to t_end)");
}

SceneOutputFlags read_scene_output_flags(const po::variables_map& vm) {
  SceneOutputFlags flags;
  flags.vtk = option_value(vm, "vtk");
  if (flags.vtk) require_vtk("--vtk");
  flags.snapshot = option_value(vm, "snapshot");
  if (const auto times = option_value(vm, "snapshot-times")) {
    if (!flags.snapshot) throw InputError("--snapshot-times: only with --snapshot");
    flags.snapshot_times = parse_snapshot_times("--snapshot-times", *times);
  }
  return flags;
}

SceneOutputPlan plan_scene_outputs(const SceneOutputFlags& flags, OutputPlan& plan) {
  SceneOutputPlan out;
  if (flags.vtk) out.vtk = plan_series_folder(plan, "--vtk", *flags.vtk);
  if (flags.snapshot) {
    out.snapshot = plan.add_output("--snapshot", *flags.snapshot, plot_extensions);
    out.snapshot_times = flags.snapshot_times;
    out.python = find_plot_python("--snapshot");
  }
  return out;
}

SceneOutputs::SceneOutputs(SceneOutputPlan plan, const Problem& problem, std::int64_t every)
    : plan_(std::move(plan)), problem_(problem) {
  const std::string flag = plan_.vtk ? "--vtk" : "--snapshot";
  const MassSpringSystem& system = mass_spring_of(problem, flag);
  if (plan_.snapshot) {
    std::vector<Real> times = plan_.snapshot_times
                                  ? *plan_.snapshot_times
                                  : default_snapshot_times(problem.t0, problem.t_end);
    check_snapshot_times("--snapshot-times", times, problem.t0, problem.t_end);
    snapshot_ = std::make_unique<SceneSnapshot>(system, std::move(times));
  }
  if (plan_.vtk) series_ = std::make_unique<VtkSeries>(system, *plan_.vtk, every);
}

bool SceneOutputs::observe(std::int64_t step, Real t, const Vector& y) {
  observe(step, t, y, true);
  return true;
}

void SceneOutputs::observe(std::int64_t step, Real t, const Vector& y, bool series) {
  if (series_ && series) series_->observe(step, t, y);
  if (snapshot_) snapshot_->observe(step, t, y);
}

std::vector<Real> SceneOutputs::snapshot_times() const {
  return snapshot_ ? snapshot_->times() : std::vector<Real>{};
}

void SceneOutputs::finish() {
  if (snapshot_)
    draw_plot(snapshot_->to_json(problem_.name), *plan_.snapshot, plan_.python, plot_scene_script);
  if (series_) series_->finish();
}

}  // namespace ordo::cli
