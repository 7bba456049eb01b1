// SPDX-License-Identifier: BSD-3-Clause
// Lossless JSON of the studies' results (results_json.hpp). Every type has one transfer(), which
// writes or reads it as the Io it is given says: the writer and the reader of a type are the same
// list of fields, so they cannot disagree.
#include "results_json.hpp"

#include <array>
#include <cmath>
#include <complex>
#include <concepts>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "ordo/core/errors.hpp"

namespace ordo::cli {
namespace {

using nlohmann::json;

/// One node of a transfer: the JSON it writes to, or the JSON it reads with its key path (for
/// the error messages) and the problem that rebuilds exact references.
class Io {
 public:
  /// A writer into out (its old value is replaced).
  explicit Io(json& out) : out_(&out) {}
  /// A reader of in, at path ("" at the top).
  Io(const json& in, std::string path, const Problem* problem)
      : in_(&in), path_(std::move(path)), problem_(problem) {}

  bool reading() const { return in_ != nullptr; }
  json& out() const { return *out_; }
  const json& in() const { return *in_; }
  const Problem* problem() const { return problem_; }

  /// Transfers value as the member key of this node, an object.
  template <class T>
  void operator()(const char* key, T& value) const;
  /// The reader of member key (InputError "<path>.key: missing" when absent).
  Io member(const std::string& key) const {
    expect(in_->is_object(), "an object");
    const std::string path = path_.empty() ? key : path_ + "." + key;
    const auto found = in_->find(key);
    if (found == in_->end()) throw InputError(path + ": missing");
    return Io(*found, path, problem_);
  }
  /// The reader of item i (< in().size()) of this node, an array.
  Io item(std::size_t i) const {
    return Io((*in_)[i], path_ + "[" + std::to_string(i) + "]", problem_);
  }
  /// The writer of a new last item of this node (made an array).
  Io append() const {
    out_->push_back(nullptr);
    return Io(out_->back());
  }

  /// InputError "<path>: expected <what> (got <JSON type>)" unless ok.
  void expect(bool ok, std::string_view what) const {
    if (!ok) fail("expected " + std::string(what) + " (got " + in_->type_name() + ")");
  }
  /// The value read, for a message: its JSON text, cut to 40 characters, or its type.
  std::string excerpt() const {
    if (in_->is_structured()) return in_->type_name();
    const std::string text = in_->dump();
    return text.size() <= 40 ? text : text.substr(0, 37) + "...";
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path_.empty() ? what : path_ + ": " + what);
  }

 private:
  json* out_ = nullptr;
  const json* in_ = nullptr;
  std::string path_;
  const Problem* problem_ = nullptr;
};

// ---- Leaves -------------------------------------------------------------------------------

/// A double as JSON: finite ones as numbers (nlohmann writes the shortest text that reads back to
/// the same bits), NaN as "nan" or "-nan" (sign bit set), infinities as "inf" and "-inf".
void transfer(const Io& io, double& value) {
  if (!io.reading()) {
    if (std::isnan(value))
      io.out() = std::signbit(value) ? "-nan" : "nan";
    else if (std::isinf(value))
      io.out() = value > 0 ? "inf" : "-inf";
    else
      io.out() = value;
    return;
  }
  const json& in = io.in();
  if (in.is_number()) {
    value = in.get<double>();
    return;
  }
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr double inf = std::numeric_limits<double>::infinity();
  static const std::map<std::string, double, std::less<>> words = {
      {"nan", nan}, {"-nan", std::copysign(nan, -1.0)}, {"inf", inf}, {"-inf", -inf}};
  if (in.is_string()) {
    const auto found = words.find(in.get_ref<const std::string&>());
    if (found != words.end()) {
      value = found->second;
      return;
    }
  }
  io.fail("expected a number, \"nan\", \"inf\" or \"-inf\" (got " + io.excerpt() + ")");
}

/// A value nlohmann holds as it is (bool, string), checked with is_kind when read.
template <class T>
void transfer_plain(const Io& io, T& value, bool (json::*is_kind)() const noexcept,
                    std::string_view what) {
  if (!io.reading()) {
    io.out() = value;
    return;
  }
  io.expect((io.in().*is_kind)(), what);
  value = io.in().get<T>();
}
void transfer(const Io& io, bool& value) {
  transfer_plain(io, value, &json::is_boolean, "true or false");
}
void transfer(const Io& io, std::string& value) {
  transfer_plain(io, value, &json::is_string, "a string");
}

/// Integers (counters, sizes, indices) as JSON integers, range-checked when read.
template <std::integral I>
requires(!std::same_as<I, bool>) void transfer(const Io& io, I& value) {
  if (!io.reading()) {
    io.out() = value;
    return;
  }
  const json& in = io.in();
  io.expect(in.is_number_integer(), "an integer");
  const bool is_unsigned = in.is_number_unsigned();
  const std::uint64_t as_unsigned = is_unsigned ? in.get<std::uint64_t>() : 0;
  const std::int64_t as_signed = is_unsigned ? 0 : in.get<std::int64_t>();
  if (is_unsigned ? !std::in_range<I>(as_unsigned) : !std::in_range<I>(as_signed))
    io.fail("integer out of range (got " + io.excerpt() + ")");
  value = is_unsigned ? static_cast<I>(as_unsigned) : static_cast<I>(as_signed);
}

// ---- Enums, as the library's stable words ------------------------------------------------

/// Every value of each enum written (the inverse of its to_string() is a search of these).
constexpr auto every(ErrorNorm) {
  return std::array{ErrorNorm::max, ErrorNorm::wrms, ErrorNorm::max_times, ErrorNorm::position};
}
constexpr auto every(ReferenceKind) {
  return std::array{ReferenceKind::analytic, ReferenceKind::precise, ReferenceKind::sundials,
                    ReferenceKind::richardson, ReferenceKind::file};
}
constexpr auto every(Omission) {
  return std::array{Omission::not_run_over_budget,
                    Omission::not_run_budget_exhausted,
                    Omission::budget_exhausted,
                    Omission::solver_failed,
                    Omission::diverged,
                    Omission::isolated_run_failed,
                    Omission::no_finite_error,
                    Omission::no_correct_digit,
                    Omission::misses_tolerance};
}
constexpr auto every(TieStop) {
  return std::array{TieStop::not_needed, TieStop::separated, TieStop::rounds, TieStop::time};
}
constexpr auto every(MethodKind) {
  return std::array{MethodKind::explicit_method, MethodKind::implicit_method,
                    MethodKind::imex_method};
}
constexpr auto every(ErrorKind) { return std::array{ErrorKind::global, ErrorKind::local}; }
constexpr auto every(OutputSource) {
  return std::array{OutputSource::none, OutputSource::step_ends, OutputSource::interpolation,
                    OutputSource::stopping};
}
constexpr auto every(Verdict) {
  return std::array{Verdict::pass,           Verdict::fail,   Verdict::exact,
                    Verdict::pre_asymptotic, Verdict::no_fit, Verdict::ill_conditioned,
                    Verdict::informative};
}
constexpr auto every(Exclusion) {
  return std::array{Exclusion::none,
                    Exclusion::diverged,
                    Exclusion::solver_failed,
                    Exclusion::no_finite_error,
                    Exclusion::round_off,
                    Exclusion::reference_accuracy,
                    Exclusion::no_correct_digit,
                    Exclusion::approaching_floor,
                    Exclusion::pre_asymptotic,
                    Exclusion::ill_conditioned};
}
constexpr auto every(StabilityCriterion::Kind) {
  return std::array{StabilityCriterion::Kind::energy, StabilityCriterion::Kind::norm};
}

template <class E>
std::string_view stable_word(E value) {
  return to_string(value);
}
/// The library has no to_string() of the criterion's kind: its kind_name() words.
std::string_view stable_word(StabilityCriterion::Kind kind) {
  return kind == StabilityCriterion::Kind::energy ? "energy" : "norm";
}

template <class E>
requires std::is_enum_v<E>
void transfer(const Io& io, E& value) {
  std::string word(io.reading() ? std::string_view() : stable_word(value));
  transfer(io, word);
  if (!io.reading()) return;
  for (const E candidate : every(E{}))
    if (stable_word(candidate) == word) {
      value = candidate;
      return;
    }
  io.fail("unknown value " + io.excerpt());
}

// ---- Containers ---------------------------------------------------------------------------

template <class T>
void transfer(const Io& io, std::vector<T>& values) {
  if (!io.reading()) {
    io.out() = json::array();
    for (T& value : values) transfer(io.append(), value);
    return;
  }
  io.expect(io.in().is_array(), "an array");
  values.assign(io.in().size(), T{});
  for (std::size_t i = 0; i < values.size(); ++i) transfer(io.item(i), values[i]);
}

/// Two values as a JSON array [first, second].
template <class A, class B>
void transfer_two(const Io& io, A& first, B& second, std::string_view what) {
  if (!io.reading()) {
    io.out() = json::array();
    transfer(io.append(), first);
    transfer(io.append(), second);
    return;
  }
  io.expect(io.in().is_array() && io.in().size() == 2, what);
  transfer(io.item(0), first);
  transfer(io.item(1), second);
}
void transfer(const Io& io, std::pair<std::string, std::string>& setting) {
  transfer_two(io, setting.first, setting.second, "a [key, value] pair");
}
void transfer(const Io& io, std::complex<double>& z) {
  double re = z.real(), im = z.imag();
  transfer_two(io, re, im, "a [re, im] pair");
  z = {re, im};
}

template <class T>
void transfer(const Io& io, std::optional<T>& value) {
  if (!io.reading()) {
    if (value)
      transfer(io, *value);
    else
      io.out() = nullptr;
    return;
  }
  if (io.in().is_null()) {
    value.reset();
    return;
  }
  T read{};
  transfer(io, read);
  value = std::move(read);
}

/// A map with string keys as a JSON object.
template <class V>
void transfer(const Io& io, std::map<std::string, V>& values) {
  if (!io.reading()) {
    io.out() = json::object();
    for (auto& [key, value] : values) transfer(Io(io.out()[key]), value);
    return;
  }
  io.expect(io.in().is_object(), "an object");
  values.clear();
  for (const auto& item : io.in().items()) transfer(io.member(item.key()), values[item.key()]);
}

/// Eigen vectors (real or complex) as arrays of their coefficients.
template <class Scalar>
void transfer(const Io& io, Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& vector) {
  std::vector<Scalar> coefficients(vector.data(), vector.data() + vector.size());
  transfer(io, coefficients);
  if (io.reading())
    vector = Eigen::Map<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>(
        coefficients.data(), static_cast<Index>(coefficients.size()));
}

template <class T>
void Io::operator()(const char* key, T& value) const {
  if (reading())
    transfer(member(key), value);
  else
    transfer(Io((*out_)[key]), value);
}

// ---- Shared structs -----------------------------------------------------------------------

void transfer(const Io& io, ErrorMeasures& e) {
  io("max", e.max);
  io("wrms", e.wrms);
  io("scd", e.scd);
  io("max_times", e.max_times);
  io("position", e.position);
}

void transfer(const Io& io, ReferenceSolution& reference) {
  ReferenceKind kind = reference.kind();
  std::string description = reference.description();
  bool exact = reference.is_exact();
  std::vector<Real> times = reference.times();
  std::vector<Vector> states = reference.states();
  ErrorMeasures accuracy = reference.accuracy();
  io("kind", kind);
  io("description", description);
  io("exact", exact);
  io("times", times);
  io("states", states);
  io("accuracy", accuracy);
  if (!io.reading()) return;
  if (exact && !io.problem()) io.fail("an exact reference needs its problem to be rebuilt");
  try {
    if (exact) {
      reference = ReferenceSolution::analytic(*io.problem());
    } else {
      reference = ReferenceSolution::from_states(kind, description, times, std::move(states));
    }
  } catch (const InputError& e) {
    io.fail(e.what());
  } catch (const std::invalid_argument& e) {
    io.fail(e.what());
  }
  reference.set_description(std::move(description));
  reference.set_accuracy(accuracy);
}

void transfer(const Io& io, MedianInterval& m) {
  io("median", m.median);
  io("lo", m.lo);
  io("hi", m.hi);
  io("coverage", m.coverage);
  io("runs", m.runs);
}

void transfer(const Io& io, IntegrationStats& s) {
  io("steps", s.steps);
  io("failed_steps", s.failed_steps);
  io("rhs_evals", s.rhs_evals);
  io("dense_output_evals", s.dense_output_evals);
  io("jac_evals", s.jac_evals);
  io("lin_setups", s.lin_setups);
  io("lin_solves", s.lin_solves);
  io("factorizations", s.factorizations);
  io("lin_iters", s.lin_iters);
  io("lin_fallbacks", s.lin_fallbacks);
  io("matrix_nonzeros", s.matrix_nonzeros);
  io("factor_nonzeros", s.factor_nonzeros);
  io("pattern_changes", s.pattern_changes);
  io("wall_s", s.wall_s);
}

// ---- Work-precision and crossover studies -------------------------------------------------

/// The axis as its stable text ("error", "energy", "invariant:NAME", AccuracyAxis::parse()).
void transfer(const Io& io, AccuracyAxis& axis) {
  std::string text = io.reading() ? std::string() : to_string(axis);
  transfer(io, text);
  if (!io.reading()) return;
  try {
    axis = AccuracyAxis::parse(text);
  } catch (const InputError&) {
    io.fail("not an accuracy axis (got " + io.excerpt() + ")");
  }
}

void transfer(const Io& io, TieOptions& t) {
  io("max_rounds", t.max_rounds);
  io("budget_s", t.budget_s);
  io("level", t.level);
  io("margin", t.margin);
  io("contender_factor", t.contender_factor);
}

void transfer(const Io& io, WorkPrecisionPoint& p) {
  io("h", p.h);
  io("rtol", p.rtol);
  io("atol", p.atol);
  io("errors", p.errors);
  io("error", p.error);
  io("energy_drift_max", p.energy_drift_max);
  io("invariant_drift_max", p.invariant_drift_max);
  io("accuracy", p.accuracy);
  io("median_s", p.median_s);
  io("min_s", p.min_s);
  io("max_s", p.max_s);
  io("times_s", p.times_s);
  io("steps", p.steps);
  io("failed_steps", p.failed_steps);
  io("rhs_evals", p.rhs_evals);
  io("jac_evals", p.jac_evals);
  io("lin_setups", p.lin_setups);
  io("lin_solves", p.lin_solves);
  io("peak_rss_kb", p.peak_rss_kb);
}

void transfer(const Io& io, MethodWorkPrecision& m) {
  io("method", m.method);
  io("adaptive", m.adaptive);
  io("settings", m.settings);
  io("points", m.points);
}

void transfer(const Io& io, OmittedSetting& o) {
  io("method", o.method);
  io("setting", o.setting);
  io("reason", o.reason);
  io("over_budget", o.over_budget);
  io("kind", o.kind);
}

void transfer(const Io& io, PointRef& r) {
  io("method", r.method);
  io("point", r.point);
}

void transfer(const Io& io, CheapestAnswer& a) {
  io("target_error", a.target_error);
  io("ranked", a.ranked);
  io("times_s", a.times_s);
  io("intervals", a.intervals);
  io("tied", a.tied);
  io("rounds", a.rounds);
  io("seconds", a.seconds);
  io("stop", a.stop);
}

void transfer(const Io& io, StudyTime& t) {
  io("wall_s", t.wall_s);
  io("reference_s", t.reference_s);
  io("timed_s", t.timed_s);
  io("warmup_s", t.warmup_s);
  io("untimed_runs_s", t.untimed_runs_s);
  io("planning_s", t.planning_s);
  io("isolation_s", t.isolation_s);
  io("references_cached", t.references_cached);
}

void transfer(const Io& io, WorkPrecisionResult& r) {
  io("problem", r.problem);
  io("t0", r.t0);
  io("t_end", r.t_end);
  io("norm", r.norm);
  io("accuracy", r.accuracy);
  io("invariants", r.invariants);
  io("output_times", r.output_times);
  io("reference", r.reference);
  io("reference_description", r.reference_description);
  io("reference_accuracy", r.reference_accuracy);
  io("scale", r.scale);
  io("repeat", r.repeat);
  io("warmup", r.warmup);
  io("ties", r.ties);
  io("isolated", r.isolated);
  io("peak_rss_method", r.peak_rss_method);
  io("methods", r.methods);
  io("omitted", r.omitted);
  io("pareto", r.pareto);
  io("target_error", r.target_error);
  io("cheapest", r.cheapest);
  io("answers", r.answers);
  io("warnings", r.warnings);
  io("time", r.time);
}

void transfer(const Io& io, CrossoverChoice& c) {
  io("method", c.method);
  io("setting", c.setting);
  io("kind", c.kind);
  io("error", c.error);
  io("median_s", c.median_s);
  io("confirmed", c.confirmed);
}

void transfer(const Io& io, CrossoverAnswer& a) {
  io("target_error", a.target_error);
  io("cheapest", a.cheapest);
  io("runner_up", a.runner_up);
  io("tied", a.tied);
  io("tied_methods", a.tied_methods);
  io("kinds_tied", a.kinds_tied);
}

void transfer(const Io& io, CrossoverPoint& p) {
  io("values", p.values);
  io("params", p.params);
  io("study", p.study);
  io("answers", p.answers);
  io("over_budget", p.over_budget);
}

// ---- Convergence studies ------------------------------------------------------------------

void transfer(const Io& io, ExclusionReason& e) {
  io("kind", e.kind);
  io("detail", e.detail);
}

void transfer(const Io& io, ConvergencePoint& p) {
  io("h", p.h);
  io("requested_h", p.requested_h);
  io("tolerance", p.tolerance);
  io("errors", p.errors);
  io("error", p.error);
  io("steps", p.steps);
  io("failed_steps", p.failed_steps);
  io("rhs_evals", p.rhs_evals);
  io("wall_s", p.wall_s);
  io("energy_drift", p.energy_drift);
  io("energy_drift_max", p.energy_drift_max);
  io("invariant_drift_max", p.invariant_drift_max);
  io("tolerance_ratio", p.tolerance_ratio);
  io("diverged", p.diverged);
  io("excluded", p.excluded);
  io("local_slope", p.local_slope);
}

void transfer(const Io& io, ToleranceProportionality& t) {
  io("slope", t.slope);
  io("error_over_tol_max", t.error_over_tol_max);
  io("error_over_tol_median", t.error_over_tol_median);
  io("points", t.points);
  io("verdict", t.verdict);
  io("note", t.note);
}

void transfer(const Io& io, MethodConvergence& m) {
  io("method", m.method);
  io("adaptive", m.adaptive);
  io("expected_order", m.expected_order);
  io("observed_order", m.observed_order);
  io("constant", m.constant);
  io("verdict", m.verdict);
  io("note", m.note);
  io("points", m.points);
  io("output_source", m.output_source);
  io("fitted_points", m.fitted_points);
  io("self_convergence_order", m.self_convergence_order);
  io("tolerance", m.tolerance);
  io("extrapolated", m.extrapolated);
}

void transfer(const Io& io, TraceRecord& r) {
  io("t", r.t);
  io("h", r.h);
  io("error_estimate", r.error_estimate);
  io("accepted", r.accepted);
  io("rejected_before", r.rejected_before);
}

void transfer(const Io& io, ConvergenceResult& r) {
  io("problem", r.problem);
  io("reference", r.reference);
  io("reference_description", r.reference_description);
  io("norm", r.norm);
  io("error", r.error);
  io("t0", r.t0);
  io("t_end", r.t_end);
  io("error_floor", r.error_floor);
  io("reference_accuracy", r.reference_accuracy);
  io("ill_conditioned", r.ill_conditioned);
  io("warnings", r.warnings);
  io("invariants", r.invariants);
  io("methods", r.methods);
  io("reference_solution", r.reference_solution);
  io("trace", r.trace);
}

// ---- Stability studies --------------------------------------------------------------------

void transfer(const Io& io, OscillatorMode& m) {
  io("kappa", m.kappa);
  io("gamma", m.gamma);
}

void transfer(const Io& io, Spectrum& s) {
  io("estimator", s.estimator);
  io("size", s.size);
  io("eigenvalues", s.eigenvalues);
  io("modes", s.modes);
  io("lambda_max", s.lambda_max);
  io("omega_max", s.omega_max);
  io("damping_ratio", s.damping_ratio);
  io("alpha", s.alpha);
  io("beta", s.beta);
  io("residual", s.residual);
  io("krylov_dim", s.krylov_dim);
  io("cycles", s.cycles);
}

void transfer(const Io& io, StabilityCriterion& c) {
  io("kind", c.kind);
  io("growth", c.growth);
  io("e0", c.e0);
  io("scale", c.scale);
}

void transfer(const Io& io, EigenPair& p) {
  io("lambda", p.lambda);
  io("vector", p.vector);
  io("residual", p.residual);
}

void transfer(const Io& io, TrajectoryState& s) {
  io("t", s.t);
  io("y", s.y);
  io("spectrum", s.spectrum);
  io("pairs", s.pairs);
  io("dense", s.dense);
  io("max_real_eigenvalue", s.max_real_eigenvalue);
  io("physics_grows", s.physics_grows);
}

void transfer(const Io& io, TrialRun& r) {
  io("stable", r.stable);
  io("solver_failed", r.solver_failed);
  io("t", r.t);
  io("message", r.message);
  io("stats", r.stats);
}

void transfer(const Io& io, MethodStability& m) {
  io("method", m.method);
  io("adaptive", m.adaptive);
  io("measured_h_max", m.measured_h_max);
  io("predicted_h_max", m.predicted_h_max);
  io("ratio", m.ratio);
  io("unstable_for_every_h", m.unstable_for_every_h);
  io("measured_capped", m.measured_capped);
  io("runs", m.runs);
  io("work", m.work);
  io("growth_h_max", m.growth_h_max);
  io("growth_capped", m.growth_capped);
  io("growth_t", m.growth_t);
  io("predicted_t", m.predicted_t);
  io("state_predicted", m.state_predicted);
  io("state_growth", m.state_growth);
  io("growth_trials", m.growth_trials);
}

void transfer(const Io& io, ProblemStability& p) {
  io("params", p.params);
  io("spectrum", p.spectrum);
  io("criterion", p.criterion);
  io("t_end", p.t_end);
  io("h_min", p.h_min);
  io("states", p.states);
  io("methods", p.methods);
}

// ---- The entry points ---------------------------------------------------------------------

template <class T>
json write_json(const T& value) {
  json out;
  // A writing transfer() only reads its value: the const_cast lets one function do both ways.
  transfer(Io(out), const_cast<T&>(value));
  return out;
}

template <class T>
T read_json(const json& in, const Problem* problem = nullptr) {
  T value{};
  transfer(Io(in, "", problem), value);
  return value;
}

}  // namespace

json to_json_lossless(const ReferenceSolution& reference) { return write_json(reference); }
ReferenceSolution reference_from_json(const json& in, const Problem* problem) {
  return read_json<ReferenceSolution>(in, problem);
}

json to_json_lossless(const WorkPrecisionResult& result) { return write_json(result); }
WorkPrecisionResult work_precision_from_json(const json& in) {
  return read_json<WorkPrecisionResult>(in);
}

json to_json_lossless(const CrossoverPoint& point) { return write_json(point); }
CrossoverPoint crossover_point_from_json(const json& in) { return read_json<CrossoverPoint>(in); }

json to_json_lossless(const ConvergenceResult& result) { return write_json(result); }
ConvergenceResult convergence_from_json(const json& in, const Problem* problem) {
  return read_json<ConvergenceResult>(in, problem);
}

json to_json_lossless(const ProblemStability& result) { return write_json(result); }
ProblemStability stability_from_json(const json& in) { return read_json<ProblemStability>(in); }

json to_json_lossless(const std::vector<ProblemStability>& results) { return write_json(results); }
std::vector<ProblemStability> stability_sweep_from_json(const json& in) {
  return read_json<std::vector<ProblemStability>>(in);
}

}  // namespace ordo::cli
