// SPDX-License-Identifier: BSD-3-Clause
// `ordo converge` in units of work (converge_units.hpp): one study per method, merged, must be
// the all-methods study of the library bit for bit (lossless JSON, wall times aside) -- with an
// analytic reference (fixed and adaptive methods: the compared states at the union of times), a
// SUNDIALS reference shared through a cache (computed once; the trust warning of the method with
// the smallest error), richardson, local errors, a trace and a linear solver only one method
// takes. And the cases that cannot be merged exactly are said so.
#define BOOST_TEST_MODULE converge_units
#include "converge_units.hpp"

#include <boost/test/unit_test.hpp>

#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "ordo/problems/problem.hpp"
#include "results_json.hpp"

using namespace ordo;
using namespace ordo::cli;
using nlohmann::json;

namespace {

/// A reference cache in memory, counting what it computes (stores) and serves (finds).
class MemoryCache final : public ReferenceCache {
 public:
  std::optional<ReferenceSolution> find(const std::string& key) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto it = known_.find(key);
    if (it == known_.end()) return std::nullopt;
    ++found;
    return it->second;
  }
  void store(const std::string& key, const ReferenceSolution& reference) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++stored;
    known_.emplace(key, reference);
  }
  int found = 0, stored = 0;

 private:
  std::map<std::string, ReferenceSolution> known_;
  std::mutex mutex_;
};

/// The JSON without the members that measure time (wall_s, at any depth).
json without_wall_times(json j) {
  if (j.is_object()) {
    j.erase("wall_s");
    for (auto& [key, value] : j.items()) value = without_wall_times(value);
  } else if (j.is_array()) {
    for (auto& value : j) value = without_wall_times(value);
  }
  return j;
}

/// The study of every method on its own, as the units run it.
std::vector<ConvergenceResult> unit_results(const Problem& problem,
                                            const ConvergenceOptions& study) {
  BOOST_REQUIRE_EQUAL(per_method_obstacle(problem, study), "");
  std::vector<ConvergenceResult> parts;
  for (std::size_t i = 0; i < study.methods.size(); ++i)
    parts.push_back(run_convergence_study(problem, method_unit_options(study, i)));
  return parts;
}

/// The units' results, merged.
ConvergenceResult merged_units(const Problem& problem, const ConvergenceOptions& study) {
  std::vector<ConvergenceResult> parts = unit_results(problem, study);
  std::string why;
  std::optional<ConvergenceResult> merged = merge_method_units(problem, std::move(parts), &why);
  BOOST_REQUIRE_MESSAGE(merged, why);
  return std::move(*merged);
}

/// The merged units and the all-methods study: the same lossless JSON apart from wall times.
void check_same(const Problem& problem, const ConvergenceOptions& study) {
  const ConvergenceResult whole = run_convergence_study(problem, study);
  const ConvergenceResult merged = merged_units(problem, study);
  const std::string a = without_wall_times(to_json_lossless(whole)).dump();
  const std::string b = without_wall_times(to_json_lossless(merged)).dump();
  BOOST_TEST(a == b);
}

ConvergenceOptions fixed_study() {
  ConvergenceOptions o;
  o.methods = {"euler", "rk4", "verlet"};
  o.steps = {0.05, 0.025, 0.0125, 0.00625};
  return o;
}

}  // namespace

BOOST_AUTO_TEST_CASE(analytic_fixed_with_trace) {
  ConvergenceOptions o = fixed_study();
  o.trace_method = "rk4";
  o.trace_level = 1;
  check_same(make_problem("harmonic"), o);
}

BOOST_AUTO_TEST_CASE(analytic_fixed_and_adaptive_with_a_linear_solver_of_one_method) {
  ConvergenceOptions o = fixed_study();
  o.methods = {"rk4", "cvode-bdf", "euler"};
  o.steps = {0.06, 0.03, 0.015};      // 105, 209, 419 steps: the fixed output times are not the
  o.tolerances = {1e-3, 1e-4, 1e-5};  // adaptive ones, the compared states are at the union
  o.method_options.linsol = LinearSolver::dense;  // cvode-bdf's; rk4 and euler take none
  check_same(make_problem("harmonic"), o);
}

BOOST_AUTO_TEST_CASE(sundials_reference_computed_once_and_trust_warning_merged) {
  // The finest errors of rk4 and yoshida6 are both within 100x the reference's estimated error
  // (1.6e-9): each unit warns, naming its own method; the merge keeps the warning of the smaller
  // error, as the all-methods study judges trust by the smallest error of all.
  const Problem problem = make_problem("harmonic");
  ConvergenceOptions o = fixed_study();
  o.methods = {"euler", "rk4", "yoshida6"};
  o.reference.kind = ReferenceKind::sundials;
  const auto cache = std::make_shared<MemoryCache>();
  o.reference.cache = cache;
  const std::vector<ConvergenceResult> parts = unit_results(problem, o);
  BOOST_TEST(cache->stored == 1);  // the first unit computes it, the other two find it
  BOOST_TEST(cache->found == 2);
  BOOST_TEST(parts[0].warnings.empty());
  BOOST_TEST(parts[1].warnings.size() == 1u);
  BOOST_TEST(parts[2].warnings.size() == 1u);
  check_same(problem, o);
}

BOOST_AUTO_TEST_CASE(richardson_and_local_errors) {
  ConvergenceOptions o = fixed_study();
  o.reference.kind = ReferenceKind::richardson;
  check_same(make_problem("harmonic"), o);
  o = fixed_study();
  o.error = ErrorKind::local;
  check_same(make_problem("harmonic"), o);
}

BOOST_AUTO_TEST_CASE(obstacles_to_per_method_units) {
  const Problem problem = make_problem("harmonic");
  ConvergenceOptions o = fixed_study();
  o.methods = {"rk4", "cvode-bdf"};
  o.tolerances = {1e-3, 1e-4};
  BOOST_TEST(per_method_obstacle(problem, o).empty());  // analytic: no computed reference
  o.reference.kind = ReferenceKind::precise;
  BOOST_TEST(per_method_obstacle(problem, o).find("different output times") != std::string::npos);
  o.reference.kind = ReferenceKind::richardson;
  BOOST_TEST(!per_method_obstacle(problem, o).empty());  // refused before any run
  o = fixed_study();
  o.steps.push_back(1e3);  // longer than the interval: refused before any run
  BOOST_TEST(!per_method_obstacle(problem, o).empty());
}

BOOST_AUTO_TEST_CASE(parts_that_cannot_be_merged_exactly) {
  const Problem problem = make_problem("harmonic");
  ConvergenceOptions o = fixed_study();
  std::vector<ConvergenceResult> parts = {
      run_convergence_study(problem, method_unit_options(o, 0)),
      run_convergence_study(problem, method_unit_options(o, 1))};
  std::string why;
  std::vector<ConvergenceResult> ill = parts;
  ill[1].ill_conditioned = true;
  BOOST_TEST(!merge_method_units(problem, ill, &why));
  BOOST_TEST(why.find("ill-conditioned") != std::string::npos);
  o.t_end = 2.0;  // another interval: another setup
  parts[1] = run_convergence_study(problem, method_unit_options(o, 1));
  BOOST_TEST(!merge_method_units(problem, parts, &why));
  BOOST_TEST(why.find("rk4") != std::string::npos);
}
