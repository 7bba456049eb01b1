// SPDX-License-Identifier: BSD-3-Clause
// The library's side of studies in units of work (docs/scaling.md): a crossover study in pieces
// gives the numbers of the whole call; the reference cache hook computes a reference once and
// keys it by everything it depends on; the time split's parts add up to what was measured.
#define BOOST_TEST_MODULE study_units
#include <boost/test/unit_test.hpp>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "ordo/problems/builtin.hpp"
#include "ordo/studies/crossover.hpp"
#include "ordo/studies/reference_solution.hpp"
#include "ordo/studies/work_precision.hpp"

using ordo::Real;

namespace {

/// A ReferenceCache in memory (the tool's keeps its map in a file too), counting its calls.
class MemoryCache final : public ordo::ReferenceCache {
 public:
  std::optional<ordo::ReferenceSolution> find(const std::string& key) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++finds;
    const auto it = store_.find(key);
    if (it == store_.end()) return std::nullopt;
    return it->second;
  }
  void store(const std::string& key, const ordo::ReferenceSolution& r) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++stores;
    store_.emplace(key, r);
  }
  int finds = 0, stores = 0;

 private:
  std::map<std::string, ordo::ReferenceSolution> store_;
  std::mutex mutex_;
};

/// A small study with a computed reference (damped has no exact solution at every parameter:
/// precise is asked for explicitly).
ordo::WorkPrecisionOptions damped_study() {
  ordo::WorkPrecisionOptions o;
  o.methods = {"rk4", "cvode-bdf"};
  o.steps = {2e-2, 1e-2};
  o.tolerances = {1e-4, 1e-6};
  o.reference.kind = ordo::ReferenceKind::precise;
  o.repeat = 2;
  o.warmup = 1;
  o.isolate = false;
  o.ties.max_rounds = 8;
  return o;
}

/// Every deterministic number of a study: the errors and counters of every point.
std::vector<Real> numbers(const ordo::WorkPrecisionResult& r) {
  std::vector<Real> v{r.scale};
  for (const auto& m : r.methods)
    for (const auto& p : m.points)
      v.insert(v.end(), {p.error, p.errors.max, static_cast<Real>(p.steps),
                         static_cast<Real>(p.rhs_evals), static_cast<Real>(p.lin_solves)});
  return v;
}

}  // namespace

BOOST_AUTO_TEST_CASE(crossover_in_pieces_gives_the_numbers_of_the_whole_call) {
  ordo::CrossoverOptions o;
  o.sweeps = {ordo::parse_sweep("k=1:9:3")};
  o.study.methods = {"euler", "rk4"};
  o.study.steps = {1e-2, 5e-3};
  o.study.repeat = 1;
  o.study.warmup = 0;
  o.study.isolate = false;
  const ordo::CrossoverResult whole = ordo::run_crossover("harmonic", {}, o);
  const std::vector<ordo::SweepPoint> grid = ordo::crossover_grid("harmonic", {}, o);
  BOOST_TEST_REQUIRE(grid.size() == 3u);
  std::vector<ordo::CrossoverPoint> points;
  for (std::size_t i = grid.size(); i-- > 0;)  // any order: each point is its own study
    points.insert(points.begin(), ordo::run_crossover_point(grid, i, o, 1));
  const ordo::CrossoverResult pieces = ordo::assemble_crossover("harmonic", {}, o, points);
  BOOST_TEST_REQUIRE(pieces.points.size() == whole.points.size());
  for (std::size_t i = 0; i < whole.points.size(); ++i) {
    BOOST_TEST(pieces.points[i].values == whole.points[i].values);
    BOOST_TEST(numbers(pieces.points[i].study) == numbers(whole.points[i].study),
               boost::test_tools::per_element());
  }
  // Euler never reaches 1e-4 here (test_crossover.cpp): the lines are rk4's in both.
  BOOST_TEST_REQUIRE(pieces.lines.size() == whole.lines.size());
  for (std::size_t l = 0; l < whole.lines.size(); ++l)
    BOOST_TEST(pieces.lines[l].summary == whole.lines[l].summary);
}

BOOST_AUTO_TEST_CASE(a_cached_reference_is_computed_once_and_gives_the_same_numbers) {
  const ordo::Problem problem = ordo::make_problem("damped", {});
  auto cache = std::make_shared<MemoryCache>();
  ordo::WorkPrecisionOptions o = damped_study();
  const ordo::WorkPrecisionResult plain = ordo::run_work_precision(problem, o);
  o.reference.cache = cache;
  const ordo::WorkPrecisionResult first = ordo::run_work_precision(problem, o);
  const ordo::WorkPrecisionResult second = ordo::run_work_precision(problem, o);
  BOOST_TEST(cache->stores == 1);
  BOOST_TEST(cache->finds == 2);
  BOOST_TEST(first.time.references_cached == 0);
  BOOST_TEST(second.time.references_cached == 1);
  BOOST_TEST(second.reference_description == plain.reference_description);
  BOOST_TEST(numbers(second) == numbers(plain), boost::test_tools::per_element());
  BOOST_TEST(numbers(first) == numbers(plain), boost::test_tools::per_element());
}

BOOST_AUTO_TEST_CASE(the_reference_key_names_what_the_reference_depends_on) {
  const ordo::Problem a = ordo::make_problem("damped", {});
  ordo::ReferenceOptions r;
  r.kind = ordo::ReferenceKind::precise;
  const std::string key = ordo::reference_key(a, r, {a.t_end});
  BOOST_TEST(key == ordo::reference_key(ordo::make_problem("damped", {}), r, {a.t_end}));
  ordo::ReferenceOptions tighter = r;
  tighter.rtol = 1e-13;
  ordo::Problem later = a;
  later.t_end *= 2;
  ordo::Problem moved = a;
  moved.y0[0] = std::nextafter(moved.y0[0], 2.0);  // one ulp: another initial state
  ordo::ReferenceOptions sundials = r;
  sundials.kind = ordo::ReferenceKind::sundials;
  for (const std::string& other :
       {ordo::reference_key(a, tighter, {a.t_end}), ordo::reference_key(later, r, {later.t_end}),
        ordo::reference_key(moved, r, {a.t_end}), ordo::reference_key(a, sundials, {a.t_end}),
        ordo::reference_key(a, r, {a.t_end / 2, a.t_end})})
    BOOST_TEST(other != key);
}

BOOST_AUTO_TEST_CASE(the_time_split_adds_up_to_what_was_measured) {
  const ordo::Problem problem = ordo::make_problem("damped", {});
  const ordo::WorkPrecisionResult r = ordo::run_work_precision(problem, damped_study());
  const ordo::StudyTime& t = r.time;
  // timed_s is the sum of every timed run the study kept: the settings' and the confirmation's.
  double timed = 0;
  for (const auto& m : r.methods)
    for (const auto& p : m.points)
      for (double s : p.times_s) timed += s;
  for (const auto& a : r.answers)
    for (const auto& runs : a.times_s)
      for (double s : runs) timed += s;
  // Omitted settings' runs count too; none is omitted here (checked).
  BOOST_TEST_REQUIRE(r.omitted.empty());
  BOOST_TEST(t.timed_s == timed, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(t.isolation_s == 0.0);  // not isolated
  BOOST_TEST(t.reference_s > 0.0);
  BOOST_TEST(t.warmup_s > 0.0);
  BOOST_TEST(t.untimed_runs_s > 0.0);  // damped has an energy: one drift run per setting
  // The parts never exceed the wall time (each is measured inside it, without overlap).
  BOOST_TEST(t.other_s() >= 0.0);
  BOOST_TEST(t.other_s() < t.wall_s);
}
