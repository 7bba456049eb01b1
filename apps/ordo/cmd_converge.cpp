// SPDX-License-Identifier: BSD-3-Clause
// `ordo converge`: convergence-order study of methods on one problem against a reference
// (analytic, precise, sundials, richardson or a file). Parses and checks every flag, calls
// ordo::run_convergence_study once per method as units of work (study_units.hpp: --results,
// --resume, --jobs, MPI ranks; merged exactly, converge_units.hpp), and prints the result as a
// table, JSON or CSV; optional plot, trace and saved reference. The numerics are all the
// library's.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "converge_io.hpp"
#include "converge_units.hpp"
#include "jobs_option.hpp"
#include "method_options.hpp"
#include "mpi_ranks.hpp"
#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/studies/convergence.hpp"
#include "problem_options.hpp"
#include "provenance.hpp"
#include "results_json.hpp"
#include "study_units.hpp"
#include "trajectory_csv.hpp"

namespace po = boost::program_options;

namespace ordo::cli {
namespace {

constexpr Real nan = ErrorMeasures::none;

struct ConvergeRequest {
  ProblemSpec problem;
  ConvergenceOptions study;
  AtolInput atol_ratio;        ///< --atol-ratio, one or per component (apply_atol_ratio())
  std::string reference_file;  ///< --reference FILE
  bool reference_given = false;
  Format format = Format::table;
  bool check = false;  ///< --check: exit_check_failed when a verdict does not confirm a method
  std::optional<std::string> plot, trace, save_reference;  ///< the paths, when given
  /// The methods `--methods fixed` selected: those that do not apply to the problem are dropped
  /// once it is built (a scene-only or second-order method on another system).
  std::vector<std::string> selected_by_fixed;
  ResultsRequest results;  ///< --results, --resume, --reference-cache
};

po::options_description converge_options_description() {
  po::options_description o("Options", 100);
  add_problem_options(o);
  auto text = [](const char* name) { return po::value<std::string>()->value_name(name); };
  o.add_options()                                                                               //
      ("methods", text("LIST"),                                                                 //
       "comma-separated methods; `fixed` = every hand-written fixed-step method that applies")  //
      ("dt0", text("H"), "fixed-step methods: the coarsest step")                               //
      ("levels", text("K"), "number of steps (and of tolerances) in the sweep (default 5)")     //
      ("refine", text("R"), "ratio between successive steps, any R > 1 (default 2)")            //
      ("dts", text("LIST"), "fixed-step methods: explicit comma-separated steps")               //
      ("rtol0", text("R"), "adaptive methods: the loosest rtol (default 1e-3)")                 //
      ("tol-refine", text("F"), "adaptive methods: ratio between tolerances (default 10)")      //
      ("atol-ratio", text("A"),
       "adaptive methods: atol = A rtol, or per component A1,A2,... (default 1, or the "
       "problem's recommended atol, scaled to a largest ratio of 1)")  //
      ("t-end", text("T"), "end time (default: the problem's)")        //
      ("reference", text("KIND|FILE"),
       "analytic, precise, sundials, richardson or a CSV/JSON file (default: analytic when "
       "the problem has an exact solution, else precise)")                              //
      ("reference-error", text("E"), "a file's estimated error (default: measured)")    //
      ("reference-method", text("M"), "SUNDIALS reference method (default cvode-bdf)")  //
      ("reference-rtol", text("R"), "reference tolerance (default 1e-12)")              //
      ("reference-atol", text("A"), "reference atol (default 1e-2 rtol max(1, |y0|))")  //
      ("error", text("global|local"), "global error at t_end or one-step local error")  //
      ("norm", text("NAME"),
       "fitted measure: max, wrms, max-times, position (default: position for scenes, max)")   //
      ("order-tol", text("D"), "verdict pass when |observed - expected| <= D (default 0.15)")  //
      ("output-at", text("interpolate|stop"),
       "adaptive methods: states at the output times (max-times, drifts) from the dense output, "
       "the steps unchanged (default), or by stopping there")                                //
      ("format", text("table|json|csv")->default_value("table"), "output format")            //
      ("plot", text("FILE"), "draw error vs h and vs work into FILE.png|.svg|.pdf")          //
      ("trace", text("FILE.csv"), "write every step of one run: t, h, error estimate, ...")  //
      ("trace-method", text("M"), "the traced method (default: the first)")                  //
      ("trace-level", text("K"), "the traced level, 0 = coarsest (default: the finest)")     //
      ("save-reference", text("FILE"), "write the reference states used (CSV, or .json)")    //
      ("check",
       "after the report, exit 4 unless every method's verdict is pass or exact (the order "
       "verdict of fixed-step methods, the tolerance verdict of adaptive ones)")  //
      ("help", "print this help");
  add_jobs_option(o,
                  "threads: the methods' studies at once, one thread each (the first on all "
                  "while it makes the reference), or one study's runs");
  add_results_options(o);
  add_method_options(o);
  return o;
}

/// Which kinds of method --methods lists.
struct MethodMix {
  bool fixed = false, adaptive = false;
};

/// --methods, with `fixed` expanded; each name once.
MethodMix read_methods(const po::variables_map& vm, ConvergenceOptions& s,
                       std::vector<std::string>& selected_by_fixed) {
  const auto methods = option_value(vm, "methods");
  if (!methods)
    throw InputError(
        "--methods: required (see `ordo methods`; `fixed` selects all "
        "hand-written fixed-step methods)");
  MethodMix mix;
  for (const auto& name : split_list("--methods", *methods)) {
    std::vector<std::string> names = {name};
    if (name == "fixed") {
      names = fixed_step_method_names();
      selected_by_fixed.insert(selected_by_fixed.end(), names.begin(), names.end());
    }
    for (const auto& n : names) {
      try {
        const MethodInfo& info = method_info(n);
        (info.adaptive ? mix.adaptive : mix.fixed) = true;
      } catch (const OptionError& e) {
        throw InputError("--methods: " + e.message());
      }
      for (const auto& m : s.methods)
        if (m == n) throw InputError("--methods: '" + n + "' given twice");
      s.methods.push_back(n);
    }
  }
  return mix;
}

/// The fixed-step sweep: --dt0 with --levels and --refine, or --dts.
void read_steps(const po::variables_map& vm, bool any_fixed, std::int64_t levels,
                ConvergenceOptions& s) {
  Real refine = 2;
  if (const auto v = option_value(vm, "refine")) {
    refine = parse_real("--refine", *v);
    if (!(refine > 1)) reject("--refine", "must be > 1", *v);
  }
  const auto dt0 = option_value(vm, "dt0");
  const auto dts = option_value(vm, "dts");
  if (dt0 && dts) throw InputError("--dts: cannot be combined with --dt0");
  if (!any_fixed) {
    if (dt0 || dts)
      throw InputError(std::string(dt0 ? "--dt0" : "--dts") +
                       ": every method in --methods is adaptive; give --rtol0 instead");
    return;
  }
  if (dts) {
    if (vm.count("refine")) throw InputError("--refine: not with --dts (the list gives the steps)");
    for (const auto& item : split_list("--dts", *dts))
      s.steps.push_back(parse_positive("--dts", item));
    if (s.steps.size() < 2) reject("--dts", "needs at least 2 steps", *dts);
    for (std::size_t i = 0; i < s.steps.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (s.steps[i] == s.steps[j]) reject("--dts", "steps must differ", *dts);
  } else if (dt0) {
    const Real h0 = parse_positive("--dt0", *dt0);
    for (std::int64_t k = 0; k < levels; ++k)
      s.steps.push_back(h0 / std::pow(refine, static_cast<Real>(k)));
    if (!(s.steps.back() >= std::numeric_limits<Real>::min()))  // underflow to 0 or subnormal
      throw InputError((vm.count("refine") ? "--refine: " : "--levels: ") +
                       std::string("the finest step --dt0 / refine^(levels - 1) = ") +
                       table_number(s.steps.back()) + " is below the smallest normal number");
  } else {
    throw InputError("--dt0: required by the fixed-step method(s) in --methods (or give --dts)");
  }
}

/// The adaptive sweep: --rtol0, --tol-refine, --atol-ratio.
void read_tolerances(const po::variables_map& vm, bool any_adaptive, std::int64_t levels,
                     ConvergenceOptions& s) {
  if (!any_adaptive) {
    for (const char* flag : {"rtol0", "tol-refine", "atol-ratio"})
      if (vm.count(flag))
        throw InputError(std::string("--") + flag + ": no adaptive method in --methods");
    return;
  }
  Real rtol0 = 1e-3, tol_refine = 10;
  if (const auto v = option_value(vm, "rtol0")) rtol0 = parse_positive("--rtol0", *v);
  if (const auto v = option_value(vm, "tol-refine")) {
    tol_refine = parse_real("--tol-refine", *v);
    if (!(tol_refine > 1)) reject("--tol-refine", "must be > 1", *v);
  }
  for (std::int64_t k = 0; k < levels; ++k)
    s.tolerances.push_back(rtol0 / std::pow(tol_refine, static_cast<Real>(k)));
}

/// --trace, --trace-method, --trace-level, --save-reference.
void read_outputs(const po::variables_map& vm, std::int64_t levels, ConvergeRequest& r) {
  ConvergenceOptions& s = r.study;
  r.plot = option_value(vm, "plot");  // the paths are checked by OutputPlan
  r.save_reference = option_value(vm, "save-reference");
  if (const auto v = option_value(vm, "trace")) {
    r.trace = *v;
    s.trace_method = s.methods.front();
  }
  if (const auto v = option_value(vm, "trace-method")) {
    if (!r.trace) throw InputError("--trace-method: only with --trace");
    bool found = false;
    for (const auto& m : s.methods) found = found || m == *v;
    if (!found) reject("--trace-method", "must be one of the methods in --methods", *v);
    s.trace_method = *v;
  }
  if (const auto v = option_value(vm, "trace-level")) {
    if (!r.trace) throw InputError("--trace-level: only with --trace");
    const std::int64_t k = parse_integer("--trace-level", *v);
    if (k < 0 || k >= levels) reject("--trace-level", "must be in [0, levels - 1]", *v);
    s.trace_level = static_cast<int>(k);
  }
}

ConvergeRequest read_request(const po::variables_map& vm) {
  ConvergeRequest r;
  ConvergenceOptions& s = r.study;
  r.format = parse_format(vm["format"].as<std::string>(), true);
  r.check = vm.count("check") > 0;
  r.problem = read_problem_spec(vm);
  const MethodMix mix = read_methods(vm, s, r.selected_by_fixed);
  std::int64_t levels = 5;
  if (const auto v = option_value(vm, "levels")) {
    levels = parse_integer("--levels", *v);
    if (levels < 2 || levels > 40) reject("--levels", "must be an integer in [2, 40]", *v);
  }
  read_steps(vm, mix.fixed, levels, s);
  read_tolerances(vm, mix.adaptive, levels, s);
  r.atol_ratio = read_atol(vm, "atol-ratio");
  if (const auto v = option_value(vm, "t-end")) s.t_end = parse_real("--t-end", *v);
  r.reference_given = read_reference_flags(vm, true, s.reference, r.reference_file);
  if (const auto v = option_value(vm, "error")) {
    if (*v == "global")
      s.error = ErrorKind::global;
    else if (*v == "local")
      s.error = ErrorKind::local;
    else
      reject("--error", "must be global or local", *v);
  }
  if (const auto v = option_value(vm, "norm")) s.norm = parse_error_norm(*v);
  if (const auto v = option_value(vm, "order-tol")) s.order_tol = parse_positive("--order-tol", *v);
  if (const auto v = option_value(vm, "output-at")) {
    if (*v == "interpolate")
      s.output_at = OutputAt::interpolate;
    else if (*v == "stop")
      s.output_at = OutputAt::stop;
    else
      reject("--output-at", "must be interpolate or stop", *v);
    if (!mix.adaptive)
      throw InputError(
          "--output-at: no adaptive method in --methods (fixed-step runs give their "
          "output times at step ends)");
  }
  s.jobs = read_jobs(vm);
  read_outputs(vm, levels, r);
  read_method_options(vm, s.method_options);
  s.validate();  // OptionError naming the field: run_guarded names the flag
  return r;
}

nlohmann::json point_json(const ConvergencePoint& p, const std::vector<std::string>& invariants) {
  const bool excluded = static_cast<bool>(p.excluded);
  nlohmann::json j = {
      {"h", json_number(p.h)},
      {"requested_h", json_number(p.requested_h)},
      {"tolerance", json_number(p.tolerance)},
      {"error", json_number(p.error)},
      {"errors",
       {{"max", json_number(p.errors.max)},
        {"wrms", json_number(p.errors.wrms)},
        {"scd", json_number(p.errors.scd)},
        {"max-times", json_number(p.errors.max_times)},
        {"position", json_number(p.errors.position)}}},
      {"local_slope", json_number(p.local_slope)},
      {"steps", p.steps},
      {"failed_steps", p.failed_steps},
      {"rhs_evals", p.rhs_evals},
      {"wall_s", p.wall_s},
      {"energy_drift", json_number(p.energy_drift)},
      {"energy_drift_max", json_number(p.energy_drift_max)},
      {"tolerance_ratio", json_number(p.tolerance_ratio)},
      {"excluded_kind",
       excluded ? nlohmann::json(to_string(p.excluded.kind)) : nlohmann::json(nullptr)},
      {"excluded", excluded ? nlohmann::json(p.excluded.detail) : nlohmann::json(nullptr)}};
  for (std::size_t i = 0; i < invariants.size(); ++i)
    j[invariants[i] + "_drift_max"] = json_number(p.invariant_drift_max[i]);
  return j;
}

/// An adaptive method's tolerance proportionality (null for fixed-step methods).
nlohmann::json tolerance_json(const std::optional<ToleranceProportionality>& t) {
  if (!t) return nullptr;
  return {{"slope", json_number(t->slope)},
          {"error_over_tol_max", json_number(t->error_over_tol_max)},
          {"error_over_tol_median", json_number(t->error_over_tol_median)},
          {"points", t->points},
          {"verdict", to_string(t->verdict)},
          {"note", t->note}};
}

nlohmann::json study_json(const ConvergenceResult& r, const Problem& problem) {
  nlohmann::json methods = nlohmann::json::array();
  for (const auto& m : r.methods) {
    nlohmann::json points = nlohmann::json::array();
    for (const auto& p : m.points) points.push_back(point_json(p, r.invariants));
    methods.push_back({{"method", m.method},
                       {"adaptive", m.adaptive},
                       {"expected_order", m.expected_order},
                       {"observed_order", json_number(m.observed_order)},
                       {"constant", json_number(m.constant)},
                       {"verdict", to_string(m.verdict)},
                       {"note", m.note},
                       {"fitted_points", m.fitted_points},
                       {"self_convergence_order", json_number(m.self_convergence_order)},
                       {"tolerance_slope", json_number(m.tolerance ? m.tolerance->slope : nan)},
                       {"tolerance_proportionality", tolerance_json(m.tolerance)},
                       {"output_source", std::string(to_string(m.output_source))},
                       {"points", std::move(points)}});
  }
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [k, v] : problem.params) params[k] = json_number(v);
  return {{"problem", r.problem},
          {"params", std::move(params)},
          {"t0", json_number(r.t0)},
          {"t_end", json_number(r.t_end)},
          {"reference", std::string(to_string(r.reference))},
          {"reference_description", r.reference_description},
          {"reference_error",
           {{"max", json_number(r.reference_accuracy.max)},
            {"wrms", json_number(r.reference_accuracy.wrms)},
            {"scd", json_number(r.reference_accuracy.scd)},
            {"max-times", json_number(r.reference_accuracy.max_times)},
            {"position", json_number(r.reference_accuracy.position)}}},
          {"norm", std::string(to_string(r.norm))},
          {"error", std::string(to_string(r.error))},
          {"error_floor", json_number(r.error_floor)},
          {"ill_conditioned", r.ill_conditioned},
          {"invariants", r.invariants},
          {"warnings", r.warnings},
          {"methods", std::move(methods)}};
}

std::string sci(double x, int digits = 3) {
  return std::isfinite(x) ? format_scientific(x, digits) : "-";
}

std::string fixed2(double x) { return std::isfinite(x) ? format_fixed(x, 2) : "-"; }

/// Where the states at the output times came from, for the table.
const char* output_source_text(OutputSource source) {
  switch (source) {
    case OutputSource::step_ends:
      return "step ends (fixed steps on the grid)";
    case OutputSource::interpolation:
      return "interpolated (dense output; the steps of a run without output times)";
    case OutputSource::stopping:
      return "stopped there (run to each; the steps differ from a plain run's)";
    case OutputSource::none:
      break;
  }
  return "none";
}

/// The column width of an invariant's largest drift: its name and " max", or a number.
int drift_width(const std::string& name) { return std::max(11, static_cast<int>(name.size()) + 6); }

/// One method: its verdict(s), where the output times came from, and its points.
void print_method(std::ostream& out, const ConvergenceResult& r, const MethodConvergence& m) {
  out << '\n' << m.method;
  if (m.tolerance)
    out << " (adaptive, registry order " << m.expected_order << "): tolerance "
        << to_string(m.tolerance->verdict) << " - " << m.tolerance->note
        << "\n  order: " << to_string(m.verdict) << " - " << m.note << '\n';
  else
    out << " (expected order " << m.expected_order << "): " << to_string(m.verdict) << " - "
        << m.note << '\n';
  if (m.output_source != OutputSource::none)
    out << "  output times: " << output_source_text(m.output_source) << '\n';
  out << "  " << std::left << std::setw(11) << (m.adaptive ? "mean h" : "h");
  if (m.adaptive) out << std::setw(10) << "rtol" << std::setw(9) << "err/tol";
  out << std::setw(11) << "error" << std::setw(6) << "scd" << std::setw(7) << "slope"
      << std::setw(9) << "steps" << std::setw(10) << "rhs" << std::setw(10) << "wall_s"
      << std::setw(11) << "E drift";
  for (const auto& name : r.invariants) out << std::setw(drift_width(name)) << name + " max";
  out << "excluded\n";
  for (const auto& p : m.points) {
    out << "  " << std::setw(11) << sci(p.h, 3);
    if (m.adaptive)
      out << std::setw(10) << sci(p.tolerance, 1) << std::setw(9) << sci(p.tolerance_ratio, 1);
    out << std::setw(11) << sci(p.error, 3) << std::setw(6) << scd_text(p.errors.scd)
        << std::setw(7) << fixed2(p.local_slope) << std::setw(9) << p.steps << std::setw(10)
        << p.rhs_evals << std::setw(10) << sci(p.wall_s, 1) << std::setw(11)
        << sci(p.energy_drift, 2);
    for (std::size_t i = 0; i < r.invariants.size(); ++i)
      out << std::setw(drift_width(r.invariants[i])) << sci(p.invariant_drift_max[i], 2);
    out << (p.excluded ? p.excluded.detail : "-") << '\n';
  }
}

/// The order table, then (with adaptive methods) the tolerance table.
void print_summary_tables(std::ostream& out, const ConvergenceResult& r) {
  out << "\nOrder table\n";
  out << "  " << std::left << std::setw(20) << "method" << std::setw(10) << "expected"
      << std::setw(10) << "observed" << std::setw(8) << "fitted" << std::setw(12) << "constant"
      << "verdict\n";
  for (const auto& m : r.methods) {
    out << "  " << std::setw(20) << m.method << std::setw(10) << m.expected_order << std::setw(10)
        << fixed2(m.observed_order) << std::setw(8)
        << (std::to_string(m.fitted_points) + "/" + std::to_string(m.points.size()))
        << std::setw(12) << sci(m.constant, 2) << to_string(m.verdict) << '\n';
  }
  bool any_adaptive = false;
  for (const auto& m : r.methods) any_adaptive = any_adaptive || m.tolerance.has_value();
  if (!any_adaptive) return;
  out << "\nTolerance table (adaptive methods: error against rtol)\n";
  out << "  " << std::setw(20) << "method" << std::setw(8) << "slope" << std::setw(13)
      << "err/tol med" << std::setw(13) << "err/tol max" << std::setw(8) << "points"
      << "verdict\n";
  for (const auto& m : r.methods) {
    if (!m.tolerance) continue;
    const ToleranceProportionality& t = *m.tolerance;
    out << "  " << std::setw(20) << m.method << std::setw(8) << fixed2(t.slope) << std::setw(13)
        << sci(t.error_over_tol_median, 2) << std::setw(13) << sci(t.error_over_tol_max, 2)
        << std::setw(8) << (std::to_string(t.points) + "/" + std::to_string(m.points.size()))
        << to_string(t.verdict) << '\n';
  }
}

void print_table(std::ostream& out, const ConvergenceResult& r, const nlohmann::json& time) {
  out << "problem    " << r.problem << ", t in [" << table_number(r.t0) << ", "
      << table_number(r.t_end) << "]\n"
      << "reference  " << to_string(r.reference) << ": " << r.reference_description;
  if (r.reference == ReferenceKind::sundials || r.reference == ReferenceKind::precise ||
      r.reference == ReferenceKind::file)
    out << "; estimated error " << sci(r.reference_accuracy.get(r.norm), 1);
  out << "\nerror      " << to_string(r.error) << ", norm " << to_string(r.norm)
      << ", round-off floor " << sci(r.error_floor, 1) << "\n";
  for (const auto& m : r.methods) print_method(out, r, m);
  print_summary_tables(out, r);
  out << "\ntime       " << time_split_text(time) << '\n';
  for (const auto& w : r.warnings) out << "warning: " << w << '\n';
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

void print_csv(std::ostream& out, const ConvergenceResult& r) {
  const auto g = csv_number;
  out << "method,expected_order,observed_order,constant,verdict,output_source,tolerance_verdict,"
         "tolerance_slope,error_over_tol_max,error_over_tol_median,h,tolerance,error,"
         "error_max,error_wrms,error_scd,error_max_times,error_position,local_slope,steps,"
         "failed_steps,rhs_evals,wall_s,energy_drift,energy_drift_max";
  for (const auto& name : r.invariants) out << ',' << name << "_drift_max";
  out << ",tolerance_ratio,excluded_kind,excluded\n";
  for (const auto& m : r.methods) {
    const std::optional<ToleranceProportionality>& t = m.tolerance;
    std::ostringstream method;  // the method's columns, repeated on each of its rows
    method << m.method << ',' << m.expected_order << ',' << g(m.observed_order) << ','
           << g(m.constant) << ',' << to_string(m.verdict) << ',' << to_string(m.output_source)
           << ',' << (t ? to_string(t->verdict) : "") << ',' << g(t ? t->slope : nan) << ','
           << g(t ? t->error_over_tol_max : nan) << ',' << g(t ? t->error_over_tol_median : nan);
    for (const auto& p : m.points) {
      out << method.str() << ',' << g(p.h) << ',' << g(p.tolerance) << ',' << g(p.error) << ','
          << g(p.errors.max) << ',' << g(p.errors.wrms) << ',' << g(p.errors.scd) << ','
          << g(p.errors.max_times) << ',' << g(p.errors.position) << ',' << g(p.local_slope) << ','
          << p.steps << ',' << p.failed_steps << ',' << p.rhs_evals << ',' << g(p.wall_s) << ','
          << g(p.energy_drift) << ',' << g(p.energy_drift_max);
      for (Real d : p.invariant_drift_max) out << ',' << g(d);
      out << ',' << g(p.tolerance_ratio) << ','
          << (p.excluded ? std::string(to_string(p.excluded.kind)) : "") << ','
          << csv_field(p.excluded.detail) << '\n';
    }
  }
}

/// --check: exit_check_failed, with one line naming every method whose decisive verdict does
/// not confirm it, or exit_ok.
int check_verdicts(const ConvergenceResult& r) {
  const std::vector<const MethodConvergence*> unconfirmed = r.unconfirmed();
  if (unconfirmed.empty()) return exit_ok;
  std::string line;
  for (const MethodConvergence* m : unconfirmed)
    line += (line.empty() ? "" : ", ") + m->method + " (" +
            (m->tolerance ? "tolerance " : "order ") +
            std::string(to_string(m->decisive_verdict())) + ")";
  std::cout.flush();
  std::cerr << "ordo converge: --check: " << unconfirmed.size() << " of " << r.methods.size()
            << " methods not confirmed (verdict other than pass or exact): " << line << '\n';
  return exit_check_failed;
}

/// A progress bar on stderr, drawn only on rank 0 when stderr is a terminal and after the first
/// second: the runs done of the units run now (on several threads), of all the study's runs.
class Progress {
 public:
  Progress(std::size_t units, std::size_t total_runs)
      : enabled_(isatty(STDERR_FILENO) == 1 && mpi::rank() == 0),
        start_(std::chrono::steady_clock::now()),
        done_(units, 0),
        total_(total_runs) {}
  ~Progress() { clear(); }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  /// Unit `unit` has done `done` of its runs.
  void update(std::size_t unit, std::size_t done) {
    if (!enabled_) return;
    const std::lock_guard<std::mutex> lock(mutex_);
    done_.at(unit) = done;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (elapsed < 1.0) return;
    std::size_t sum = 0;
    for (std::size_t d : done_) sum += d;
    const std::size_t width = 30, filled = total_ ? std::min(sum, total_) * width / total_ : width;
    std::cerr << "\rordo converge [" << std::string(filled, '#') << std::string(width - filled, '.')
              << "] " << sum << '/' << total_ << " runs" << std::flush;
    drawn_ = true;
  }
  /// Removes the bar (before anything is printed).
  void clear() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (drawn_) std::cerr << '\r' << std::string(60, ' ') << '\r' << std::flush;
    drawn_ = false;
  }

 private:
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
  std::vector<std::size_t> done_;
  std::size_t total_;
  std::mutex mutex_;
};

/// @brief Holds the units after the first until the first has its reference in the cache (when
/// they run side by side in this process), so that they take it from there instead of computing
/// it at the same time. Opened for good: by the first unit's reference, or its end, or at once.
class ReferenceGate {
 public:
  void open() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      open_ = true;
    }
    opened_.notify_all();
  }
  void wait() {
    std::unique_lock<std::mutex> lock(mutex_);
    opened_.wait(lock, [this] { return open_; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable opened_;
  bool open_ = false;
};

/// A unit's view of the study's reference cache: it counts the references the unit takes from
/// the cache and times the one it computes (from the miss to the store), for the time split;
/// and opens the gate (the first unit's) once it has the reference. Called by the unit's study
/// on its calling thread only.
class UnitReferenceCache final : public ReferenceCache {
 public:
  UnitReferenceCache(ReferenceCache& shared, ReferenceGate* gate) : shared_(shared), gate_(gate) {}
  std::optional<ReferenceSolution> find(const std::string& key) override {
    std::optional<ReferenceSolution> found = shared_.find(key);
    if (found) {
      ++cached_;
      if (gate_) gate_->open();
    }
    miss_ = std::chrono::steady_clock::now();
    return found;
  }
  void store(const std::string& key, const ReferenceSolution& reference) override {
    reference_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - miss_).count();
    shared_.store(key, reference);
    if (gate_) gate_->open();
  }
  /// {"reference_s", "references_cached"}
  nlohmann::json time_json() const {
    return {{"reference_s", reference_s_}, {"references_cached", cached_}};
  }

 private:
  ReferenceCache& shared_;
  ReferenceGate* gate_;
  std::chrono::steady_clock::time_point miss_;
  double reference_s_ = 0;
  int cached_ = 0;
};

/// The study's units of work: one per method when their merge is exact, else the whole study.
struct ConvergeUnits {
  std::vector<ConvergenceOptions> options;  ///< the study of each unit
  std::vector<std::string> keys;            ///< "method rk4", or "methods rk4,cvode-bdf"
};

/// The key of the whole study as one unit.
std::string whole_study_key(const ConvergenceOptions& study) {
  std::string key = study.methods.size() == 1 ? "method " : "methods ";
  for (std::size_t i = 0; i < study.methods.size(); ++i) key += (i ? "," : "") + study.methods[i];
  return key;
}

ConvergeUnits plan_units(const Problem& problem, const ConvergenceOptions& study) {
  ConvergeUnits u;
  if (study.methods.size() > 1 && per_method_obstacle(problem, study).empty()) {
    for (std::size_t i = 0; i < study.methods.size(); ++i) {
      u.options.push_back(method_unit_options(study, i));
      u.keys.push_back("method " + study.methods[i]);
    }
  } else {
    u.options = {study};
    u.keys = {whole_study_key(study)};
  }
  return u;
}

/// The problem with a system of its own (Problem::rebuild), for a unit on another thread.
Problem own_instance(const Problem& problem) {
  Problem instance = problem;
  const Problem fresh = problem.rebuild();
  instance.system = fresh.system;
  instance.exact = fresh.exact;
  return instance;
}

/// What every unit of a study shares.
struct UnitContext {
  const Problem& problem;
  const ReferenceSolution* file_reference;
  ResultsFile* file;
  ToolReferenceCache* cache;
  int jobs;  ///< --jobs
  Progress* progress;
};

/// @brief The units over --jobs threads (or the MPI ranks), handed out in order. One unit alone
/// uses the --jobs threads itself; side by side each has one thread and an instance of the
/// problem of its own, and the later ones wait at the gate while the first, on all the threads,
/// computes a precise or sundials reference (under MPI each rank computes it once: the ranks'
/// caches learn nothing from each other during a run).
std::vector<nlohmann::json> run_plan(const UnitContext& c, const ConvergeUnits& plan,
                                     UnitsTime& time) {
  const bool side_by_side = plan.keys.size() > 1 && c.jobs > 1;
  const ReferenceKind kind = plan.options.front().reference.kind;
  const bool gated = side_by_side && !mpi::active() &&
                     (kind == ReferenceKind::precise || kind == ReferenceKind::sundials) &&
                     !(c.file && c.file->unit(plan.keys.front()));
  ReferenceGate gate;
  if (!gated) gate.open();
  StudyUnits units;
  units.command = "converge";
  units.count = plan.keys.size();
  units.key = [&](std::size_t i) { return plan.keys[i]; };
  units.run = [&](std::size_t i, const std::function<void()>& poll) {
    if (i > 0) gate.wait();
    ConvergenceOptions o = plan.options[i];
    o.jobs = side_by_side && !(gated && i == 0) ? 1 : c.jobs;
    const auto unit_cache =
        std::make_shared<UnitReferenceCache>(*c.cache, i == 0 ? &gate : nullptr);
    o.reference.cache = unit_cache;
    o.progress = [&, i](std::size_t done, std::size_t) {
      poll();
      c.progress->update(i, done);
    };
    try {
      const Problem instance = side_by_side ? own_instance(c.problem) : c.problem;
      const ConvergenceResult r = run_convergence_study(instance, o, c.file_reference);
      if (i == 0) gate.open();
      return nlohmann::json{{"result", to_json_lossless(r)}, {"time", unit_cache->time_json()}};
    } catch (...) {
      if (i == 0) gate.open();  // the others go on, and meet the runner's stop
      throw;
    }
  };
  return run_units(units, c.file, c.jobs, c.cache, &time);
}

/// The study's result from its units' lines (rank 0), and where their time went.
struct StudyOutcome {
  ConvergenceResult result;
  nlohmann::json time;
};

/// Runs the plan and merges its units. When the merge is not exact, the whole study once more.
/// @return the outcome on rank 0; nothing on the other ranks
std::optional<StudyOutcome> run_study(const UnitContext& c, const ConvergenceOptions& study) {
  const ConvergeUnits plan = plan_units(c.problem, study);
  UnitsTime time;
  const std::vector<nlohmann::json> lines = run_plan(c, plan, time);
  if (mpi::rank() != 0) return std::nullopt;
  std::vector<ConvergenceResult> parts;
  for (const nlohmann::json& line : lines)
    parts.push_back(convergence_from_json(line["data"]["result"], &c.problem));
  std::optional<ConvergenceResult> result;
  std::string why;
  if (parts.size() == 1)
    result = std::move(parts.front());
  else
    result = merge_method_units(c.problem, std::move(parts), &why);
  StudyTime split;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (!time.fresh[i]) continue;
    const nlohmann::json& t = lines[i]["data"]["time"];
    split.reference_s += t["reference_s"].get<double>();
    split.untimed_runs_s += lines[i]["seconds"].get<double>() - t["reference_s"].get<double>();
    split.references_cached += t["references_cached"].get<int>();
  }
  if (!result) {  // the whole study on rank 0 (the other ranks are done), its reference cached
    std::cerr << "ordo converge: note: " << why << ": the whole study is run once more\n";
    const auto start = std::chrono::steady_clock::now();
    ConvergenceOptions o = study;
    o.progress = nullptr;
    result = run_convergence_study(c.problem, o, c.file_reference);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    time.wall_s += seconds;
    split.untimed_runs_s += seconds;
  }
  return StudyOutcome{std::move(*result), time_split_json(time, lines.size(), split)};
}

/// All the runs of the study (for the progress bar).
std::size_t total_runs(const ConvergenceOptions& study) {
  std::size_t runs = 0;
  for (const std::string& m : study.methods)
    runs += method_info(m).adaptive ? study.tolerances.size() : study.steps.size();
  return runs;
}

/// @brief What the library checks of each method before any run, for all of them before the
/// first unit (a later unit must not fail on it after the first has run); and units side by
/// side need instances of the problem of their own.
/// @throws OptionError as the all-methods study would, InputError on --jobs
void check_units(const Problem& problem, const ConvergenceOptions& study) {
  study_methods(study.methods, *problem.system, study.method_options);
  if (study.jobs > 1 && !problem.rebuild)
    throw InputError(
        "--jobs: more than one job needs a problem that rebuilds (one system "
        "instance per thread); '" +
        problem.name + "' has none: use --jobs 1");
}

/// The study in units of work (every rank), its reference shared through the study's cache (of
/// the results file and --reference-cache); the progress bar cleared before it returns.
/// @return the outcome on rank 0; nothing on the other ranks
std::optional<StudyOutcome> run_in_units(const ConvergeRequest& request, const Problem& problem,
                                         const ReferenceSolution* file_reference,
                                         const Invocation& invocation) {
  const std::unique_ptr<ResultsFile> file =
      open_results(request.results, study_identity("converge", invocation.args));
  const auto cache = std::make_shared<ToolReferenceCache>(
      system_source(request.problem.scene, request.problem.system, request.problem.problem),
      file.get(), request.results.reference_cache);
  ConvergenceOptions study = request.study;
  study.reference.cache = cache;
  Progress progress(study.methods.size(), total_runs(study));
  const UnitContext context{problem,     file_reference, file.get(),
                            cache.get(), study.jobs,     &progress};
  std::optional<StudyOutcome> outcome = run_study(context, study);
  progress.clear();  // before anything is printed
  return outcome;
}

}  // namespace

int cmd_converge(const Invocation& invocation) {
  const po::options_description options = converge_options_description();
  if (wants_help(invocation.args)) {
    print_help(
        std::cout,
        "ordo converge (--problem NAME [--param k=v ...] | --scene FILE | --system LIB.so ...) "
        "--methods a,b,c\n"
        "              (--dt0 H [--levels K] [--refine R] | --dts h1,h2,...) [--rtol0 R]\n"
        "              [--reference analytic|sundials|richardson|FILE] [--error global|local]\n"
        "              [--norm NAME] [--output-at interpolate|stop] [--format table|json|csv]\n"
        "              [--plot FILE.png] [--jobs J] [--check]\n"
        "              [--results FILE | --resume FILE] [--reference-cache FILE]",
        "Measures the order of convergence of each method: a sweep of steps (fixed-step\n"
        "methods) or tolerances (adaptive ones) against one reference, a least-squares fit of\n"
        "log(error) over log(h) on the asymptotic range only (round-off and pre-asymptotic\n"
        "points are marked and left out), and a verdict per method. See docs/convergence.md.",
        options,
        "Methods: `ordo methods`; `fixed` selects euler, symplectic-euler, ... from the registry.\n"
        "Exit status: 0 done, 1 solver or other failure, 2 bad input, 4 (--check only) a\n"
        "verdict other than pass or exact, after the full report, 130 interrupted.\n");
    return exit_ok;
  }

  // 1. Every flag, every output path, the problem and the reference file: bad input writes
  // nothing, and no output can name an input or another output.
  const po::variables_map vm = parse_options(options, invocation.args);
  ConvergeRequest request = read_request(vm);
  OutputPlan plan;
  add_problem_inputs(plan, request.problem);
  request.results = read_results_options(vm, plan);
  if (!request.reference_file.empty()) plan.add_input("--reference", request.reference_file);
  std::optional<OutputTarget> trace_target, reference_target, plot_target;
  if (request.trace) trace_target = plan.add_output("--trace", *request.trace);
  if (request.save_reference)
    reference_target = plan.add_output("--save-reference", *request.save_reference);
  if (request.plot) plot_target = plan.add_output("--plot", *request.plot, plot_extensions);
  const std::string python = plot_target ? find_plot_python() : std::string();
  const Problem problem = build_problem(request.problem);
  std::erase_if(request.study.methods, [&](const std::string& m) {
    return std::find(request.selected_by_fixed.begin(), request.selected_by_fixed.end(), m) !=
               request.selected_by_fixed.end() &&
           !applies_to(method_info(m), *problem.system);
  });
  apply_atol_ratio(request.atol_ratio, problem, request.study.atol_ratio,
                   request.study.atol_ratios);
  const std::optional<ReferenceSolution> file_reference = resolve_reference(
      problem, request.reference_given, request.study.reference, request.reference_file);
  check_units(problem, request.study);
  std::optional<AtomicFile> trace_file, reference_out;
  if (trace_target && mpi::rank() == 0) trace_file.emplace(*trace_target);
  if (reference_target && mpi::rank() == 0) reference_out.emplace(*reference_target);

  // 2. The study.
  const std::optional<StudyOutcome> outcome =
      run_in_units(request, problem, file_reference ? &*file_reference : nullptr, invocation);
  if (!outcome) return exit_ok;  // a rank other than 0: rank 0 reports
  const ConvergenceResult& result = outcome->result;

  // 3. Files, then the report.
  if (trace_file) {
    const std::string text = format_trace(result.trace);
    std::fputs(text.c_str(), trace_file->get());
    trace_file->commit();
  }
  if (reference_out) {
    const bool json =
        request.save_reference->size() >= 5 &&
        request.save_reference->compare(request.save_reference->size() - 5, 5, ".json") == 0;
    const std::string text = format_reference(result.reference_solution, state_columns(problem),
                                              reference_label(problem), json);
    std::fputs(text.c_str(), reference_out->get());
    reference_out->commit();
  }
  nlohmann::json json = study_json(result, problem);
  json["time"] = outcome->time;
  json["provenance"] = provenance_json(
      invocation.argv,
      study_method_settings(request.study.methods, request.study.method_options, problem));
  switch (request.format) {
    case Format::json:
      std::cout << json.dump(2) << '\n';
      break;
    case Format::csv:
      print_csv(std::cout, result);
      break;
    case Format::table:
      print_table(std::cout, result, json["time"]);
      break;
  }
  std::cout.flush();
  if (request.format != Format::table)
    for (const auto& w : result.warnings) std::cerr << "ordo converge: warning: " << w << '\n';
  if (plot_target) {
    draw_plot(json, *plot_target, python);
    if (request.format == Format::table) std::cout << "plot       " << *request.plot << '\n';
  }
  return request.check ? check_verdicts(result) : exit_ok;
}

}  // namespace ordo::cli
