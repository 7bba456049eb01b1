// SPDX-License-Identifier: BSD-3-Clause
// The lossless JSON of study results (results_json.hpp): real small studies (work-precision,
// crossover, convergence with a trace, stability and its sweep form) written, dumped, parsed,
// read back and written again give the same text, their doubles (NaN and infinities included)
// the same bits; an exact reference is rebuilt from its problem; a missing key, a wrong type and
// other defects throw InputError naming the key path.
#define BOOST_TEST_MODULE results_json
#include "results_json.hpp"

#include <boost/test/unit_test.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "ordo/core/errors.hpp"
#include "ordo/problems/problem.hpp"

using namespace ordo;
using namespace ordo::cli;
using nlohmann::json;

namespace {

/// The same bits: what "lossless" means for a double (NaN == NaN here, and -0 != 0).
bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

/// to_json_lossless -> dump -> parse -> read -> to_json_lossless: the two texts must be equal.
template <class T, class Read>
T round_trip(const T& value, Read read) {
  const std::string text = to_json_lossless(value).dump();
  const T back = read(json::parse(text));
  BOOST_TEST(to_json_lossless(back).dump() == text);
  return back;
}

/// The InputError message of reading text, or "" when it reads.
template <class Read>
std::string read_error(const json& j, Read read) {
  try {
    read(j);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

WorkPrecisionOptions small_study() {
  WorkPrecisionOptions o;
  o.methods = {"rk4", "cvode-bdf"};
  o.steps = {5e-2, 2.5e-2};
  o.tolerances = {1e-4, 1e-6};
  o.isolate = false;
  o.repeat = 1;
  o.warmup = 0;
  o.ties.max_rounds = 0;
  return o;
}

WorkPrecisionResult harmonic_study() {
  return run_work_precision(make_problem("harmonic"), small_study());
}

const auto read_study = [](const json& j) { return work_precision_from_json(j); };

}  // namespace

BOOST_AUTO_TEST_CASE(work_precision_round_trips_bit_for_bit) {
  const WorkPrecisionResult study = harmonic_study();
  BOOST_TEST_REQUIRE(study.methods.size() == 2u);
  BOOST_TEST_REQUIRE(!study.methods[0].points.empty());
  BOOST_TEST_REQUIRE(!study.methods[1].points.empty());
  BOOST_TEST_REQUIRE(!study.answers.empty());
  const WorkPrecisionResult back = round_trip(study, read_study);

  const WorkPrecisionPoint& fixed = study.methods[0].points[0];
  const WorkPrecisionPoint& fixed_back = back.methods[0].points[0];
  BOOST_TEST(same_bits(fixed.h, fixed_back.h));
  BOOST_TEST(same_bits(fixed.errors.max, fixed_back.errors.max));
  BOOST_TEST(same_bits(fixed.median_s, fixed_back.median_s));
  BOOST_TEST(std::isnan(fixed.rtol));  // a fixed-step point has no tolerance: NaN survives
  BOOST_TEST(same_bits(fixed.rtol, fixed_back.rtol));
  const WorkPrecisionPoint& adaptive = study.methods[1].points.back();
  BOOST_TEST(same_bits(adaptive.atol, back.methods[1].points.back().atol));
  BOOST_TEST(adaptive.rhs_evals == back.methods[1].points.back().rhs_evals);
  BOOST_TEST((back.methods[1].settings == study.methods[1].settings));
  BOOST_TEST((back.answers.front().stop == study.answers.front().stop));
  BOOST_TEST(same_bits(back.target_error, study.target_error));
}

BOOST_AUTO_TEST_CASE(special_doubles_and_edited_fields_round_trip) {
  WorkPrecisionResult study = harmonic_study();
  const double inf = std::numeric_limits<double>::infinity();
  WorkPrecisionPoint& p = study.methods[0].points[0];
  p.errors.scd = inf;  // an exact result's digits
  p.energy_drift_max = -inf;
  p.accuracy = std::copysign(std::numeric_limits<double>::quiet_NaN(), -1.0);
  p.min_s = -0.0;
  p.max_s = std::nextafter(1.0, 2.0);  // needs all 17 digits
  p.peak_rss_kb = -1;
  study.omitted.push_back(
      {"rk4", "dt=1e-9", "not run: 1e10 steps", true, Omission::not_run_over_budget});
  study.accuracy = AccuracyAxis::parse("invariant:energy");
  const WorkPrecisionResult back = round_trip(study, read_study);
  const WorkPrecisionPoint& q = back.methods[0].points[0];
  BOOST_TEST(same_bits(q.errors.scd, inf));
  BOOST_TEST(same_bits(q.energy_drift_max, -inf));
  BOOST_TEST(same_bits(q.accuracy, p.accuracy));
  BOOST_TEST(same_bits(q.min_s, -0.0));
  BOOST_TEST(same_bits(q.max_s, p.max_s));
  BOOST_TEST((back.omitted.back().kind == Omission::not_run_over_budget));
  BOOST_TEST(back.omitted.back().over_budget);
  BOOST_TEST(to_string(back.accuracy) == "invariant:energy");
}

BOOST_AUTO_TEST_CASE(crossover_points_round_trip) {
  CrossoverOptions o;
  o.sweeps = {parse_sweep("k=1:4:2")};
  o.study = small_study();
  const CrossoverResult r = run_crossover("harmonic", {}, o);
  BOOST_TEST_REQUIRE(r.points.size() == 2u);
  for (const CrossoverPoint& point : r.points) {
    const CrossoverPoint back =
        round_trip(point, [](const json& j) { return crossover_point_from_json(j); });
    BOOST_TEST((back.params == point.params));
    BOOST_TEST_REQUIRE(back.answers.size() == point.answers.size());
    BOOST_TEST_REQUIRE(back.answers[0].cheapest.has_value());
    BOOST_TEST(back.answers[0].cheapest->method == point.answers[0].cheapest->method);
    BOOST_TEST(
        same_bits(back.answers[0].cheapest->confirmed.lo, point.answers[0].cheapest->confirmed.lo));
    BOOST_TEST(same_bits(back.values[0], point.values[0]));
  }
}

BOOST_AUTO_TEST_CASE(convergence_round_trips_with_trace_and_reference) {
  const Problem problem = make_problem("harmonic");
  ConvergenceOptions o;
  o.methods = {"rk4", "rk4-adaptive"};
  o.steps = {1e-1, 5e-2, 2.5e-2};
  o.tolerances = {1e-4, 1e-6, 1e-8};
  o.trace_method = "rk4-adaptive";
  const ConvergenceResult r = run_convergence_study(problem, o);
  BOOST_TEST_REQUIRE(r.methods.size() == 2u);
  BOOST_TEST_REQUIRE(!r.trace.empty());
  BOOST_TEST_REQUIRE(r.methods[1].tolerance.has_value());
  const ConvergenceResult back =
      round_trip(r, [&](const json& j) { return convergence_from_json(j, &problem); });
  BOOST_TEST(back.trace.size() == r.trace.size());
  BOOST_TEST(same_bits(back.trace.back().error_estimate, r.trace.back().error_estimate));
  BOOST_TEST(same_bits(back.methods[0].observed_order, r.methods[0].observed_order));
  BOOST_TEST(same_bits(back.methods[1].tolerance->slope, r.methods[1].tolerance->slope));
  BOOST_TEST((back.methods[0].verdict == r.methods[0].verdict));
  BOOST_TEST((back.reference_solution.times() == r.reference_solution.times()));
  BOOST_TEST_REQUIRE(!r.reference_solution.states().empty());
  BOOST_TEST(same_bits(back.reference_solution.states().back()[0],
                       r.reference_solution.states().back()[0]));
}

BOOST_AUTO_TEST_CASE(exact_reference_is_rebuilt_from_its_problem) {
  const Problem problem = make_problem("harmonic");
  ReferenceSolution exact = ReferenceSolution::analytic(problem);
  exact.set_description("exact solution, as recorded");
  const auto read = [&](const json& j) { return reference_from_json(j, &problem); };
  const ReferenceSolution back = round_trip(exact, read);
  BOOST_TEST(back.is_exact());
  BOOST_TEST(back.description() == "exact solution, as recorded");
  BOOST_TEST(same_bits(back.accuracy().scd, exact.accuracy().scd));  // +inf
  Vector want(problem.system->size()), got(problem.system->size());
  BOOST_TEST(exact.state(1.5, want));
  BOOST_TEST(back.state(1.5, got));
  BOOST_TEST(same_bits(got[0], want[0]));
  const std::string why = read_error(to_json_lossless(exact),
                                     [](const json& j) { return reference_from_json(j, nullptr); });
  BOOST_TEST(contains(why, "exact reference needs its problem"), why);
}

BOOST_AUTO_TEST_CASE(stability_and_its_sweep_round_trip) {
  StabilityOptions o;
  o.measure.rel_tol = 1e-2;
  const std::vector<std::string> methods = {"euler", "rk4", "cvode-bdf"};
  const Problem one = make_problem("harmonic");
  const ProblemStability r = study_stability(one, methods, o);
  BOOST_TEST_REQUIRE(r.methods.size() == 3u);
  BOOST_TEST_REQUIRE(r.methods[2].work.has_value());
  const ProblemStability back = round_trip(r, [](const json& j) { return stability_from_json(j); });
  BOOST_TEST_REQUIRE(back.methods[1].measured_h_max.has_value());
  BOOST_TEST(same_bits(*back.methods[1].measured_h_max, *r.methods[1].measured_h_max));
  BOOST_TEST(back.methods[2].work->stats.rhs_evals == r.methods[2].work->stats.rhs_evals);
  BOOST_TEST_REQUIRE(!back.states.empty());
  BOOST_TEST_REQUIRE(!back.states[0].pairs.empty());
  BOOST_TEST(same_bits(back.states[0].pairs[0].lambda.imag(), r.states[0].pairs[0].lambda.imag()));
  BOOST_TEST((back.criterion.kind == r.criterion.kind));

  const Problem stiffer = make_problem("harmonic", {{"k", "4"}});
  const std::vector<ProblemStability> sweep = study_stability({&one, &stiffer}, methods, o);
  const std::vector<ProblemStability> sweep_back =
      round_trip(sweep, [](const json& j) { return stability_sweep_from_json(j); });
  BOOST_TEST_REQUIRE(sweep_back.size() == 2u);
  BOOST_TEST(same_bits(sweep_back[1].spectrum.lambda_max, sweep[1].spectrum.lambda_max));
}

BOOST_AUTO_TEST_CASE(defects_name_the_key_path) {
  const json good = to_json_lossless(harmonic_study());
  json missing = good;
  missing["methods"][1]["points"][0].erase("error");
  BOOST_TEST(read_error(missing, read_study) == "methods[1].points[0].error: missing");

  json wrong_type = good;
  wrong_type["methods"][0]["points"][0]["steps"] = "many";
  std::string why = read_error(wrong_type, read_study);
  BOOST_TEST(why == "methods[0].points[0].steps: expected an integer (got string)", why);

  json bad_double = good;
  bad_double["t_end"] = "infinity";
  why = read_error(bad_double, read_study);
  BOOST_TEST(contains(why, "t_end: expected a number"), why);

  json bad_word = good;
  bad_word["answers"][0]["stop"] = "bored";
  why = read_error(bad_word, read_study);
  BOOST_TEST(why == "answers[0].stop: unknown value \"bored\"", why);

  json out_of_range = good;
  out_of_range["repeat"] = 1e3;  // a float where an int is due
  BOOST_TEST(contains(read_error(out_of_range, read_study), "repeat: expected an integer"));
  out_of_range["repeat"] = std::int64_t{1} << 40;
  BOOST_TEST(contains(read_error(out_of_range, read_study), "repeat: integer out of range"));

  json pair = good;
  pair["methods"][0]["settings"][0] = json::array({"kind"});
  BOOST_TEST(contains(read_error(pair, read_study), "methods[0].settings[0]: expected a [key"));

  BOOST_TEST(read_error(json::array(), read_study) == "expected an object (got array)");

  CrossoverPoint point;
  point.study = harmonic_study();
  json nested = to_json_lossless(point);
  nested["study"]["methods"][0].erase("adaptive");
  BOOST_TEST(read_error(nested, [](const json& j) { return crossover_point_from_json(j); }) ==
             "study.methods[0].adaptive: missing");
}
