// SPDX-License-Identifier: BSD-3-Clause
// The snapshot of `ordo run --snapshot`: its times (default, parsed, checked) and the observer
// that keeps the states at those times, fed known (t, y) pairs; the JSON handed to plot_scene.py.
#define BOOST_TEST_MODULE scene_snapshot
#include "scene_snapshot.hpp"

#include <boost/test/unit_test.hpp>

#include <string>
#include <vector>

#include "ordo/core/errors.hpp"
#include "ordo/problems/problem.hpp"

using namespace ordo;
using namespace ordo::cli;

namespace {

Problem rope() { return make_problem("rope", {{"N", "5"}}); }

const MassSpringSystem& system_of(const Problem& p) {
  return dynamic_cast<const MassSpringSystem&>(*p.system);
}

/// A state told apart by k: every component of y0 plus k.
Vector state(const Problem& p, int k) { return p.y0.array() + static_cast<Real>(k); }

}  // namespace

BOOST_AUTO_TEST_CASE(default_times_spread_evenly_and_end_exactly) {
  const std::vector<Real> times = default_snapshot_times(0.5, 2.0);
  BOOST_TEST_REQUIRE(times.size() == 4u);
  BOOST_TEST(times[0] == 0.5);
  BOOST_TEST(times[1] == 1.0);
  BOOST_TEST(times[2] == 1.5);
  BOOST_TEST(times[3] == 2.0);  // t_end itself, not t0 + 3 (t_end - t0) / 3
}

BOOST_AUTO_TEST_CASE(times_are_parsed_strictly) {
  BOOST_TEST(
      (parse_snapshot_times("--snapshot-times", "0,0.25,1") == std::vector<Real>{0, 0.25, 1}));
  BOOST_CHECK_THROW(parse_snapshot_times("--snapshot-times", "1,0.5"), InputError);
  BOOST_CHECK_THROW(parse_snapshot_times("--snapshot-times", "0,0"), InputError);
  BOOST_CHECK_THROW(parse_snapshot_times("--snapshot-times", "0,x"), InputError);
  BOOST_CHECK_THROW(parse_snapshot_times("--snapshot-times", "0,,1"), InputError);
  std::string seventeen = "0";
  for (int i = 1; i < 17; ++i) seventeen += "," + std::to_string(i);
  BOOST_CHECK_THROW(parse_snapshot_times("--snapshot-times", seventeen), InputError);
  BOOST_CHECK_NO_THROW(check_snapshot_times("--snapshot-times", {0, 1}, 0, 1));
  BOOST_CHECK_EXCEPTION(check_snapshot_times("--snapshot-times", {0, 1.5}, 0, 1), InputError,
                        [](const InputError& e) {
                          return std::string(e.what()) ==
                                 "--snapshot-times: time 1.5 is outside the run [0, 1]";
                        });
}

BOOST_AUTO_TEST_CASE(keeps_the_states_at_the_requested_times) {
  const Problem p = rope();
  const MassSpringSystem& sys = system_of(p);
  // Requested: 0 and 0.5 and 1 are observed exactly; 0.35 lies between 0.3 and 0.5 (0.3 nearer),
  // 0.7 between 0.5 and 0.8 (0.8 nearer); 2 is after the last state (left out).
  SceneSnapshot snapshot(sys, {0, 0.35, 0.5, 0.7, 1, 2});
  const std::vector<Real> observed = {0, 0.3, 0.5, 0.8, 1};
  for (std::size_t k = 0; k < observed.size(); ++k)
    snapshot.observe(static_cast<std::int64_t>(k), observed[k], state(p, static_cast<int>(k)));
  BOOST_TEST_REQUIRE(snapshot.kept() == 5u);

  const nlohmann::json json = snapshot.to_json("rope");
  BOOST_TEST(json["problem"] == "rope");
  BOOST_TEST(json["particles"] == 5);
  BOOST_TEST(json["springs"].size() == 4u);  // N - 1 springs (i, i+1)
  BOOST_TEST(json["springs"][3] == nlohmann::json({3, 4}));
  BOOST_TEST(json["pinned"] == nlohmann::json({0}));  // particle 0 (builders.hpp)
  const std::vector<Real> kept_t = {0, 0.3, 0.5, 0.8, 1};
  const std::vector<int> kept_k = {0, 1, 2, 3, 4};
  const std::vector<bool> exact = {true, false, true, false, true};
  const auto& frames = json["frames"];
  for (std::size_t f = 0; f < frames.size(); ++f) {
    BOOST_TEST_CONTEXT("frame " << f) {
      BOOST_TEST(frames[f]["t"].get<Real>() == kept_t[f]);
      BOOST_TEST(frames[f]["exact"].get<bool>() == exact[f]);
      // Positions of every particle (the pinned one from the scene), exactly the state's.
      const Eigen::Matrix3Xd x = sys.all_positions(state(p, kept_k[f]));
      for (Index i = 0; i < x.cols(); ++i) {
        BOOST_TEST(frames[f]["x"][i].get<Real>() == x(0, i));
        BOOST_TEST(frames[f]["y"][i].get<Real>() == x(1, i));
        BOOST_TEST(frames[f]["z"][i].get<Real>() == x(2, i));
      }
    }
  }
  BOOST_TEST(frames[1]["requested"].get<Real>() == 0.35);
  BOOST_TEST(frames[3]["requested"].get<Real>() == 0.7);
}
