// SPDX-License-Identifier: BSD-3-Clause
// `ordo run --snapshot PNG [--snapshot-times t1,t2,...]`: the scene drawn at chosen times, one
// 3-D panel per time (validation/scripts/plot_scene.py, through draw_plot of converge_io.hpp).
// The states drawn are states the run has: SceneSnapshot is an Observer that keeps the observed
// states at the requested times.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "ordo/integrate/run.hpp"
#include "ordo/scenes/mass_spring.hpp"

namespace ordo::cli {

/// The text of validation/scripts/plot_scene.py, compiled in (apps/ordo/CMakeLists.txt).
extern const char* const plot_scene_script;

/// At most this many snapshot times (one panel each).
inline constexpr std::size_t max_snapshot_times = 16;

/// @brief count times evenly spread over [t0, t_end]: t0 + (t_end - t0) i / (count - 1), the
/// last exactly t_end. count >= 2.
std::vector<Real> default_snapshot_times(Real t0, Real t_end, int count = 4);

/// @brief The times of --snapshot-times "t1,t2,...": finite, strictly increasing, at most
/// max_snapshot_times. @throws InputError naming flag.
std::vector<Real> parse_snapshot_times(const std::string& flag, const std::string& text);

/// @brief Every time within [t0, t_end]. @throws InputError "<flag>: ... outside [t0, t_end]".
void check_snapshot_times(const std::string& flag, const std::vector<Real>& times, Real t0,
                          Real t_end);

/// @brief Keeps, for each requested time, the observed state at that time.
/// - a state observed at exactly a requested time is kept as it is (exact);
/// - when the run steps over a requested time without a state at it, the nearer of the states
///   before and after it is kept, marked not exact (the plot says so); a run that emits the
///   requested times as output times never needs this;
/// - requested times after the last observed state (a run that diverged or stopped) are left
///   out of the picture.
/// Only positions are kept (3 x particles per time).
class SceneSnapshot final : public Observer {
 public:
  /// times: increasing (parse_snapshot_times); system must outlive this object.
  SceneSnapshot(const MassSpringSystem& system, std::vector<Real> times);
  bool observe(std::int64_t step, Real t, const Vector& y) override;
  /// The requested times.
  const std::vector<Real>& times() const { return times_; }
  /// Number of requested times with a kept state.
  std::size_t kept() const { return frames_.size(); }
  /// @brief The input of plot_scene.py: {"problem", "particles", "springs": [[a, b], ...],
  /// "pinned": [i, ...], "frames": [{"t", "requested", "exact", "x": [...], "y", "z"}, ...]}.
  nlohmann::json to_json(const std::string& problem_name) const;

 private:
  struct Frame {
    Real t = 0, requested = 0;
    bool exact = true;
    Eigen::Matrix3Xd positions;
  };
  void keep(Real t, const Vector& y, Real requested);
  const MassSpringSystem& system_;
  std::vector<Real> times_;
  std::size_t next_ = 0;  ///< the first requested time not settled
  std::vector<Frame> frames_;
  bool have_previous_ = false;
  Real previous_t_ = 0;
  Vector previous_y_;
};

}  // namespace ordo::cli
