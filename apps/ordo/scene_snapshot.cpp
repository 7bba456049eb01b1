// SPDX-License-Identifier: BSD-3-Clause
// The snapshot observer and its times.
#include "scene_snapshot.hpp"

#include <cmath>
#include <utility>

#include "cli.hpp"
#include "ordo/core/errors.hpp"

namespace ordo::cli {

std::vector<Real> default_snapshot_times(Real t0, Real t_end, int count) {
  std::vector<Real> times;
  for (int i = 0; i < count; ++i)
    times.push_back(i + 1 == count ? t_end : t0 + (t_end - t0) * i / (count - 1));
  return times;
}

std::vector<Real> parse_snapshot_times(const std::string& flag, const std::string& text) {
  std::vector<Real> times;
  for (const std::string& item : split_list(flag, text)) {
    times.push_back(parse_real(flag, item));
    if (times.size() > 1 && !(times.back() > times[times.size() - 2]))
      reject(flag, "must be strictly increasing", text);
  }
  if (times.size() > max_snapshot_times)
    reject(flag, "at most " + std::to_string(max_snapshot_times) + " times (one panel each)", text);
  return times;
}

void check_snapshot_times(const std::string& flag, const std::vector<Real>& times, Real t0,
                          Real t_end) {
  for (const Real t : times)
    if (t < t0 || t > t_end)
      throw InputError(flag + ": time " + table_number(t) + " is outside the run [" +
                       table_number(t0) + ", " + table_number(t_end) + "]");
}

SceneSnapshot::SceneSnapshot(const MassSpringSystem& system, std::vector<Real> times)
    : system_(system), times_(std::move(times)) {}

void SceneSnapshot::keep(Real t, const Vector& y, Real requested) {
  frames_.push_back({t, requested, t == requested, system_.all_positions(y)});
}

bool SceneSnapshot::observe(std::int64_t, Real t, const Vector& y) {
  while (next_ < times_.size() && times_[next_] <= t) {
    const Real requested = times_[next_++];
    if (requested == t || !have_previous_ || t - requested < requested - previous_t_)
      keep(t, y, requested);
    else
      keep(previous_t_, previous_y_, requested);
  }
  if (next_ < times_.size()) {  // the state before the next requested time, in case it is nearest
    previous_t_ = t;
    previous_y_ = y;
    have_previous_ = true;
  }
  return true;
}

nlohmann::json SceneSnapshot::to_json(const std::string& problem_name) const {
  const Scene& scene = system_.scene();
  nlohmann::json springs = nlohmann::json::array(), pinned = nlohmann::json::array();
  for (const Spring& s : scene.springs) springs.push_back({s.a, s.b});
  for (std::size_t p = 0; p < scene.particles.size(); ++p)
    if (scene.particles[p].pinned) pinned.push_back(p);
  nlohmann::json frames = nlohmann::json::array();
  for (const Frame& f : frames_) {
    nlohmann::json axes[3];
    for (int d = 0; d < 3; ++d)
      for (Index p = 0; p < f.positions.cols(); ++p) axes[d].push_back(f.positions(d, p));
    frames.push_back({{"t", f.t},
                      {"requested", f.requested},
                      {"exact", f.exact},
                      {"x", std::move(axes[0])},
                      {"y", std::move(axes[1])},
                      {"z", std::move(axes[2])}});
  }
  return {{"problem", problem_name},
          {"particles", scene.particles.size()},
          {"springs", std::move(springs)},
          {"pinned", std::move(pinned)},
          {"frames", std::move(frames)}};
}

}  // namespace ordo::cli
