// SPDX-License-Identifier: BSD-3-Clause
// `ordo bench`: work-precision diagram of methods on one problem. Parses and checks every flag,
// calls ordo::run_work_precision, and prints the diagram (points, omitted settings, Pareto front,
// the cheapest method for a target error) as a table, JSON or CSV, with the machine, build and
// every solver setting; optional plot. With --sweep, one diagram per point of a parameter grid
// (ordo::run_crossover) and, per point and target error, the cheapest method and the runner-up.
// The numerics are all the library's. See docs/bench.md.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "build_info.hpp"
#include "commands.hpp"
#include "converge_io.hpp"
#include "jobs_option.hpp"
#include "method_options.hpp"
#include "mpi_ranks.hpp"
#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/studies/crossover.hpp"
#include "ordo/studies/spectrum.hpp"
#include "ordo/studies/work_precision.hpp"
#include "problem_options.hpp"
#include "provenance.hpp"
#include "results_json.hpp"
#include "study_units.hpp"
#include "trajectory_csv.hpp"

namespace po = boost::program_options;

namespace ordo::cli {
namespace {

struct BenchRequest {
  ProblemSpec problem;
  WorkPrecisionOptions study;
  AtolInput atol_ratio;  ///< --atol-ratio, one or per component (apply_atol_ratio())
  std::string reference_file;
  bool reference_given = false;
  Format format = Format::table;
  std::optional<std::string> plot;  ///< --plot's path, when given
  CrossoverOptions crossover;       ///< with --sweep (crossover.sweeps not empty); study is above
  ResultsRequest results;           ///< --results, --resume, --reference-cache
};

po::options_description bench_options_description() {
  po::options_description o("Options", 100);
  add_problem_options(o);
  auto text = [](const char* name) { return po::value<std::string>()->value_name(name); };
  o.add_options()                                                                             //
      ("methods", text("LIST"), "comma-separated methods (see `ordo methods`)")               //
      ("dts", text("LIST"), "fixed-step methods: steps (default: from the stability limit)")  //
      ("tols", text("A:B:K|LIST"),
       "adaptive methods: K rtols log-spaced from A to B, or a list (default 1e-3:1e-7:5)")  //
      ("atol-ratio", text("A"),
       "adaptive methods: atol = A rtol, or per component A1,A2,... (default 1, or the "
       "problem's recommended atol, scaled to a largest ratio of 1)")                        //
      ("repeat", text("R"), "timed runs per setting; the median is reported (default 3)")    //
      ("warmup", text("W"), "untimed runs before them (default 1)")                          //
      ("budget", text("S"), "a first run of S seconds or more is the only one (default 2)")  //
      ("max-steps", text("N"), "step budget of one run (default 1e7; 2e5 with --sweep)")     //
      ("t-end", text("T"), "end time (default: the problem's)")                              //
      ("reference", text("KIND|FILE"),
       "analytic, precise, sundials or a CSV/JSON file (default: analytic if exact, else "
       "precise)")                                                                            //
      ("reference-error", text("E"), "a file's estimated error (default: measured)")          //
      ("reference-method", text("M"), "SUNDIALS reference method (default cvode-bdf)")        //
      ("reference-rtol", text("R"), "reference tolerance (default 1e-12)")                    //
      ("reference-atol", text("A"), "reference atol (default 1e-2 rtol max(1, |y0|))")        //
      ("reference-linsol", text("NAME"), "reference linear solver (default: the method's)")   //
      ("norm", text("NAME"), "max, wrms or position (default: position for scenes, max)")     //
      ("target-error", text("E"), "the error of the `cheapest` answer (default: mid-range)")  //
      ("tie-rounds", text("N"),
       "confirmation of the cheapest: interleaved rounds of the close contenders at most "
       "(default 128; 0: none, a tie)")                                                        //
      ("tie-budget", text("S"), "wall-time budget of one confirmation, seconds (default 10)")  //
      ("tie-margin", text("F"),
       "differences under this fraction are a tie even when the intervals separate "
       "(default 0.05)")  //
      ("accuracy", text("error|energy|invariant:NAME"),
       "the accuracy axis: the final error (default), or the largest drift of the energy or of "
       "an invariant over the output times (max |H - H0|)")  //
      ("sweep", po::value<std::vector<std::string>>()->value_name("KEY=LO:HI:N"),
       "repeatable: one diagram per point of the grid of log-spaced parameter values")  //
      ("sweep-errors", text("LIST"),
       "with --sweep: the target errors of the answers (default 1e-4,1e-6)")                   //
      ("format", text("table|json|csv")->default_value("table"), "output format")              //
      ("plot", text("FILE"), "draw error vs time and vs RHS evaluations into .png|.svg|.pdf")  //
      ("help", "print this help");
  add_jobs_option(o,
                  "threads: with --sweep, grid points measured at once, each on a core of its "
                  "own; without, for the untimed work (references, default steps) while the "
                  "timed runs run one at a time");
  add_results_options(o);
  add_method_options(o);
  return o;
}

/// "A:B:K" (K log-spaced values from A to B) or "r1,r2,...".
std::vector<Real> parse_tols(const std::string& text) {
  const char* flag = "--tols";
  std::vector<Real> tols;
  if (text.find(':') == std::string::npos) {
    for (const auto& item : split_list(flag, text)) tols.push_back(parse_positive(flag, item));
    return tols;
  }
  const std::size_t a = text.find(':'), b = text.find(':', a + 1);
  if (b == std::string::npos || text.find(':', b + 1) != std::string::npos)
    reject(flag, "must be A:B:K or a comma-separated list", text);
  const Real first = parse_positive(flag, text.substr(0, a));
  const Real last = parse_positive(flag, text.substr(a + 1, b - a - 1));
  const int k = parse_integer_in(flag, text.substr(b + 1), 2, 40);
  for (int i = 0; i < k; ++i)
    tols.push_back(first * std::pow(last / first, static_cast<Real>(i) / (k - 1)));
  return tols;
}

BenchRequest read_request(const po::variables_map& vm) {
  BenchRequest r;
  WorkPrecisionOptions& s = r.study;
  r.format = parse_format(vm["format"].as<std::string>(), true);
  r.problem = read_problem_spec(vm);
  const auto methods = option_value(vm, "methods");
  if (!methods) throw InputError("--methods: required (see `ordo methods`)");
  for (const auto& name : split_list("--methods", *methods)) {
    for (const auto& m : s.methods)
      if (m == name) throw InputError("--methods: '" + name + "' given twice");
    s.methods.push_back(name);
  }
  if (const auto v = option_value(vm, "dts"))
    for (const auto& item : split_list("--dts", *v))
      s.steps.push_back(parse_positive("--dts", item));
  if (const auto v = option_value(vm, "tols")) {
    s.tolerances = parse_tols(*v);
    for (Real t : s.tolerances)
      if (!(t < 1)) reject("--tols", "every tolerance must be < 1", *v);
  }
  r.atol_ratio = read_atol(vm, "atol-ratio");
  // Without --linsol every method uses its own default for the system (docs/bench.md).
  read_method_options(vm, s.method_options);
  if (const auto v = option_value(vm, "repeat"))
    s.repeat = parse_integer_in("--repeat", *v, 1, 1000);
  if (const auto v = option_value(vm, "warmup"))
    s.warmup = parse_integer_in("--warmup", *v, 0, 1000);
  if (const auto v = option_value(vm, "budget")) s.budget_s = parse_positive("--budget", *v);
  s.jobs = read_jobs(vm);
  r.crossover.sweeps = read_sweeps(vm, !r.problem.scene.empty());
  const bool sweep = !r.crossover.sweeps.empty();
  s.max_steps = sweep ? CrossoverOptions::default_max_steps : WorkPrecisionOptions{}.max_steps;
  if (const auto v = option_value(vm, "max-steps")) {
    s.max_steps = parse_integer("--max-steps", *v);
    if (s.max_steps < 1) reject("--max-steps", "must be >= 1", *v);
  }
  if (const auto v = option_value(vm, "t-end")) s.t_end = parse_real("--t-end", *v);
  r.reference_given = read_reference_flags(vm, false, s.reference, r.reference_file);
  if (const auto v = option_value(vm, "reference-linsol")) {
    try {
      s.reference.linsol = parse_linear_solver(*v);
    } catch (const OptionError& e) {
      throw InputError("--reference-linsol: " + e.message());
    }
  }
  if (const auto v = option_value(vm, "norm")) s.norm = parse_error_norm(*v);
  if (const auto v = option_value(vm, "target-error"))
    s.target_error = parse_positive("--target-error", *v);
  if (const auto v = option_value(vm, "tie-rounds"))
    s.ties.max_rounds = parse_integer_in("--tie-rounds", *v, 0, 100000);
  if (const auto v = option_value(vm, "tie-budget"))
    s.ties.budget_s = parse_positive("--tie-budget", *v);
  if (const auto v = option_value(vm, "tie-margin")) {
    s.ties.margin = parse_real("--tie-margin", *v);
    if (!(s.ties.margin >= 0 && s.ties.margin <= 1))
      reject("--tie-margin", "must be in [0, 1]", *v);
  }
  if (const auto v = option_value(vm, "accuracy"))
    s.accuracy = AccuracyAxis::parse(*v);  // checked against the problem before any run
  r.plot = option_value(vm, "plot");       // the path is checked by OutputPlan
  if (const auto v = option_value(vm, "sweep-errors")) {
    if (!sweep) throw InputError("--sweep-errors: only with --sweep");
    r.crossover.target_errors.clear();
    for (const auto& item : split_list("--sweep-errors", *v))
      r.crossover.target_errors.push_back(parse_positive("--sweep-errors", item));
  }
  if (sweep) {
    if (s.target_error) throw InputError("--target-error: not with --sweep (use --sweep-errors)");
    if (r.plot) throw InputError("--plot: not with --sweep (one diagram per grid point)");
    if (s.accuracy.kind != AccuracyAxis::Kind::error)
      throw InputError("--accuracy: not with --sweep (the crossover answers are by error)");
    s.output_times = 0;  // no drift runs: nothing of the crossover reads them
    if (s.reference.kind == ReferenceKind::file)
      throw InputError("--reference: a file holds the reference of one problem; not with --sweep");
  }
  s.validate();  // OptionError naming the field: run_guarded names the flag
  return r;
}

/// The machine and the timing protocol, for the report.
nlohmann::json machine_json(const BenchRequest& request, const WorkPrecisionResult& r,
                            const std::vector<std::string>& argv) {
  nlohmann::json m = build_info();
  m["cpu"] = cpu_model();
  m["cores"] = std::thread::hardware_concurrency();
  m["cxx_flags"] = cxx_flags();
  m["command_line"] = shell_join(argv);
  m["timing"] = {{"clock", "std::chrono::steady_clock"},
                 {"timed_region", "make_integrator + init + advance_to(t_end)"},
                 {"repeat", r.repeat},
                 {"warmup", r.warmup},
                 {"budget_s", request.study.budget_s},
                 {"isolation", r.isolated ? "one forked child per setting" : "none"},
                 {"jobs", request.study.jobs},
                 {"threads",
                  "the untimed work on jobs threads; the timed runs one at a time, "
                  "no other thread busy"},
                 {"peak_rss", r.peak_rss_method}};
  return m;
}

/// The study's own parts of the JSON: methods, omitted, pareto, cheapest.
/// A point's largest drifts over the output times: energy_drift_max and <name>_drift_max.
void add_drifts(nlohmann::json& j, const WorkPrecisionResult& r, const WorkPrecisionPoint& p) {
  j["energy_drift_max"] = json_number(p.energy_drift_max);
  for (std::size_t i = 0; i < r.invariants.size(); ++i)
    j[r.invariants[i] + "_drift_max"] = json_number(p.invariant_drift_max[i]);
}

/// A median interval of the confirmation runs: {"median_s", "ci_s": [lo, hi], "coverage",
/// "runs"} (the bounds null when the runs are too few for one), or null when not confirmed.
nlohmann::json interval_json(const MedianInterval* m) {
  if (!m) return nullptr;
  return {{"median_s", json_number(m->median)},
          {"ci_s", {json_number(m->lo), json_number(m->hi)}},
          {"coverage", json_number(m->coverage)},
          {"runs", m->runs}};
}

/// The cheapest answer (docs/bench.md, "Ties"): the first method, its tie, the confirmation, and
/// the others ranked in "next"; each with its study median and its confirmed interval.
nlohmann::json cheapest_json(const WorkPrecisionResult& r) {
  const CheapestAnswer& a = r.answers.front();
  nlohmann::json tied = nlohmann::json::array();
  for (std::size_t k = 0; k < a.tied; ++k) tied.push_back(r.methods[a.ranked[k].method].method);
  nlohmann::json c = {{"target_error", json_number(r.target_error)},
                      {"method", nullptr},
                      {"setting", nullptr},
                      {"median_s", nullptr},
                      {"confirmed", nullptr},
                      {"tie", a.tie()},
                      {"tied", std::move(tied)},
                      {"confirmation",
                       {{"contenders", a.contenders()},
                        {"rounds", a.rounds},
                        {"seconds", a.seconds},
                        {"stopped", std::string(to_string(a.stop))},
                        {"level", r.ties.level},
                        {"margin", r.ties.margin},
                        {"max_rounds", r.ties.max_rounds},
                        {"budget_s", r.ties.budget_s},
                        {"contender_factor", r.ties.contender_factor}}},
                      {"next", nlohmann::json::array()}};
  for (std::size_t k = 0; k < a.ranked.size(); ++k) {
    const WorkPrecisionPoint& p = r.at(a.ranked[k]);
    nlohmann::json j = {
        {"method", r.methods[a.ranked[k].method].method},
        {"setting", p.setting()},
        {"error", json_number(p.error)},
        {"accuracy", json_number(p.accuracy)},
        {"median_s", p.median_s},
        {"confirmed", interval_json(k < a.contenders() ? &a.intervals[k] : nullptr)}};
    if (k > 0) {
      c["next"].push_back(std::move(j));
      continue;
    }
    for (const char* key : {"method", "setting", "median_s", "confirmed"}) c[key] = j[key];
  }
  return c;
}

nlohmann::json study_json(const WorkPrecisionResult& r) {
  nlohmann::json methods = nlohmann::json::array();
  for (const auto& m : r.methods) {
    nlohmann::json settings = nlohmann::json::object();
    for (const auto& [k, v] : m.settings) settings[k] = v;
    nlohmann::json points = nlohmann::json::array();
    for (const auto& p : m.points) {
      nlohmann::json j;
      if (m.adaptive)
        j["rtol"] = p.rtol;
      else
        j["dt"] = p.h;
      j.update({{"error", json_number(p.error)},
                {"scd", json_number(p.errors.scd)},
                {"median_s", p.median_s},
                {"min_s", p.min_s},
                {"max_s", p.max_s},
                {"runs", p.times_s.size()},
                {"rhs_evals", p.rhs_evals},
                {"jac_evals", p.jac_evals},
                {"lin_solves", p.lin_solves},
                {"steps", p.steps},
                {"peak_rss_kb",
                 p.peak_rss_kb < 0 ? nlohmann::json(nullptr) : nlohmann::json(p.peak_rss_kb)},
                {"accuracy", json_number(p.accuracy)}});
      add_drifts(j, r, p);
      points.push_back(std::move(j));
    }
    methods.push_back({{"method", m.method},
                       {"adaptive", m.adaptive},
                       {"settings", std::move(settings)},
                       {"points", std::move(points)}});
  }
  nlohmann::json omitted = nlohmann::json::array();
  for (const auto& o : r.omitted)
    omitted.push_back({{"method", o.method},
                       {"setting", o.setting},
                       {"kind", to_string(o.kind)},
                       {"reason", o.reason}});
  auto ref_json = [&](const PointRef& ref) {
    const auto& p = r.at(ref);
    return nlohmann::json{{"method", r.methods[ref.method].method},
                          {"setting", p.setting()},
                          {"error", json_number(p.error)},
                          {"accuracy", json_number(p.accuracy)},
                          {"median_s", p.median_s}};
  };
  nlohmann::json pareto = nlohmann::json::array();
  for (const auto& ref : r.pareto) pareto.push_back(ref_json(ref));
  return {{"accuracy", to_string(r.accuracy)}, {"invariants", r.invariants},
          {"output_times", r.output_times},    {"methods", std::move(methods)},
          {"omitted", std::move(omitted)},     {"pareto", std::move(pareto)},
          {"cheapest", cheapest_json(r)}};
}

nlohmann::json reference_json(const WorkPrecisionResult& r) {
  return {{"kind", std::string(to_string(r.reference))},
          {"description", r.reference_description},
          {"estimated_error", json_number(r.reference_accuracy.get(r.norm))}};
}

/// The problem as studied: name, resolved parameters, size, interval, measure.
nlohmann::json problem_json(const WorkPrecisionResult& r, const Problem& problem) {
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [k, v] : problem.params) params[k] = json_number(v);
  return {{"name", r.problem},
          {"params", std::move(params)},
          {"size", problem.system->size()},
          {"t0", r.t0},
          {"t_end", r.t_end},
          {"norm", std::string(to_string(r.norm))}};
}

/// The methods' settings as the study recorded them (every setting the initialised integrator
/// reports), for the provenance block.
nlohmann::json provenance_methods(const WorkPrecisionResult& r) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& m : r.methods) out.push_back(method_settings_json(m.method, m.settings));
  return out;
}

nlohmann::json bench_json(const BenchRequest& request, const WorkPrecisionResult& r,
                          const Problem& problem, const std::vector<std::string>& argv) {
  nlohmann::json j = study_json(r);
  j["problem"] = problem_json(r, problem);
  j["problem"]["scale"] = r.scale;
  j["reference"] = reference_json(r);
  j["machine"] = machine_json(request, r, argv);
  j["provenance"] = provenance_json(argv, provenance_methods(r));
  return j;
}

std::string e3(double x) { return std::isfinite(x) ? format_scientific(x, 3) : "-"; }

void print_table(std::ostream& out, const nlohmann::json& j, const WorkPrecisionResult& r) {
  const auto& mj = j["machine"];
  out << "problem    " << r.problem << ", t in [" << table_number(r.t0) << ", "
      << table_number(r.t_end) << "], norm " << to_string(r.norm) << "\n"
      << "reference  " << to_string(r.reference) << ": " << r.reference_description << "\n"
      << "machine    " << mj["cpu"].get<std::string>() << ", " << mj["cores"].get<unsigned>()
      << " cores; " << mj["compiler"].get<std::string>() << ", "
      << mj["build_type"].get<std::string>() << " " << mj["cxx_flags"].get<std::string>()
      << "; SUNDIALS " << mj["sundials_version"].get<std::string>() << "\n"
      << "timing     median of " << r.repeat << " after " << r.warmup
      << " warm-up(s); peak_rss: " << r.peak_rss_method << "\n"
      << "ties       cheapest confirmed by at most " << r.ties.max_rounds
      << " interleaved rounds or " << table_number(r.ties.budget_s) << " s of its contenders; "
      << table_number(100 * r.ties.level) << "% median intervals, margin "
      << table_number(100 * r.ties.margin) << "%\n";
  if (r.output_times > 0)
    out << "drifts     largest over " << r.output_times
        << " output times, from one more untimed run per setting (dense output)\n";
  if (r.accuracy.kind != AccuracyAxis::Kind::error)
    out << "accuracy   " << to_string(r.accuracy)
        << ": the Pareto front and the cheapest answer are by its largest drift\n";
  for (const auto& m : r.methods) {
    out << '\n' << m.method << ":";
    for (const auto& [k, v] : m.settings) out << ' ' << k << '=' << v << ';';
    out << "\n  " << std::left << std::setw(11) << (m.adaptive ? "rtol" : "dt") << std::setw(11)
        << "error" << std::setw(6) << "scd" << std::setw(11) << "median_s" << std::setw(11)
        << "min_s" << std::setw(11) << "max_s" << std::setw(5) << "runs" << std::setw(9) << "steps"
        << std::setw(10) << "rhs" << std::setw(7) << "jac" << std::setw(9) << "solves"
        << std::setw(10) << "peak_kb";
    if (r.output_times > 0) out << std::setw(11) << "E drift";
    for (const auto& name : r.invariants)
      out << std::setw(std::max<int>(11, static_cast<int>(name.size()) + 6)) << name + " max";
    out << '\n';
    for (const auto& p : m.points) {
      out << "  " << std::setw(11) << e3(m.adaptive ? p.rtol : p.h) << std::setw(11) << e3(p.error)
          << std::setw(6) << scd_text(p.errors.scd) << std::setw(11) << e3(p.median_s)
          << std::setw(11) << e3(p.min_s) << std::setw(11) << e3(p.max_s) << std::setw(5)
          << p.times_s.size() << std::setw(9) << p.steps << std::setw(10) << p.rhs_evals
          << std::setw(7) << p.jac_evals << std::setw(9) << p.lin_solves << std::setw(10)
          << p.peak_rss_kb;
      if (r.output_times > 0) out << std::setw(11) << e3(p.energy_drift_max);
      for (std::size_t i = 0; i < r.invariants.size(); ++i)
        out << std::setw(std::max<int>(11, static_cast<int>(r.invariants[i].size()) + 6))
            << e3(p.invariant_drift_max[i]);
      out << '\n';
    }
  }
  out << "\nomitted    " << (r.omitted.empty() ? "none" : "") << '\n';
  for (const auto& o : r.omitted)
    out << "  " << o.method << " " << o.setting << ": " << o.reason << '\n';
  out << "pareto     ";
  for (std::size_t i = 0; i < r.pareto.size(); ++i)
    out << (i ? ", " : "") << r.methods[r.pareto[i].method].method << " "
        << r.at(r.pareto[i]).setting();
  out << "\ncheapest   " << r.cheapest_sentence() << '\n';
  out << "time       " << time_split_text(j["time"]) << '\n';
  for (const auto& w : r.warnings) out << "warning: " << w << '\n';
}

void print_csv(std::ostream& out, const WorkPrecisionResult& r) {
  out << "method,setting,error,scd,median_s,min_s,max_s,runs,rhs_evals,jac_evals,lin_solves,steps,"
         "peak_rss_kb,pareto,energy_drift_max";
  for (const auto& name : r.invariants) out << ',' << name << "_drift_max";
  out << ",accuracy\n";
  const auto g = csv_number;
  for (std::size_t mi = 0; mi < r.methods.size(); ++mi)
    for (std::size_t pi = 0; pi < r.methods[mi].points.size(); ++pi) {
      const auto& p = r.methods[mi].points[pi];
      bool front = false;
      for (const auto& ref : r.pareto) front = front || (ref.method == mi && ref.point == pi);
      out << r.methods[mi].method << ',' << p.setting() << ',' << g(p.error) << ','
          << g(p.errors.scd) << ',' << g(p.median_s) << ',' << g(p.min_s) << ',' << g(p.max_s)
          << ',' << p.times_s.size() << ',' << p.rhs_evals << ',' << p.jac_evals << ','
          << p.lin_solves << ',' << p.steps << ','
          << (p.peak_rss_kb < 0 ? std::string() : std::to_string(p.peak_rss_kb)) << ','
          << (front ? 1 : 0) << ',' << g(p.energy_drift_max);
      for (Real d : p.invariant_drift_max) out << ',' << g(d);
      out << ',' << g(p.accuracy) << '\n';
    }
}

// ---------------------------------------------------------------- --sweep: the crossover

nlohmann::json choice_json(const std::optional<CrossoverChoice>& c) {
  if (!c) return nullptr;
  return {{"method", c->method},
          {"setting", c->setting},
          {"kind", std::string(to_string(c->kind))},
          {"error", json_number(c->error)},
          {"median_s", c->median_s},
          {"confirmed", interval_json(c->confirmed.runs > 0 ? &c->confirmed : nullptr)}};
}

nlohmann::json crossover_json(const BenchRequest& request, const CrossoverResult& x,
                              const Problem& base, const std::vector<std::string>& argv) {
  const WorkPrecisionResult& first = x.points.front().study;
  nlohmann::json sweeps = nlohmann::json::array();
  for (const auto& s : x.sweeps)
    sweeps.push_back(
        {{"key", s.key}, {"lo", s.lo}, {"hi", s.hi}, {"count", s.count}, {"values", s.values()}});
  nlohmann::json grid = nlohmann::json::array();
  for (const auto& p : x.points) {
    nlohmann::json j = study_json(p.study);
    nlohmann::json params = nlohmann::json::object();
    for (std::size_t i = 0; i < x.sweeps.size(); ++i) params[x.sweeps[i].key] = p.values[i];
    nlohmann::json answers = nlohmann::json::array();
    for (const auto& a : p.answers)
      answers.push_back({{"target_error", a.target_error},
                         {"cheapest", choice_json(a.cheapest)},
                         {"runner_up", choice_json(a.runner_up)},
                         {"tie", a.tie()},
                         {"tied", a.tied_methods}});
    j.update({{"params", std::move(params)},
              {"scale", p.study.scale},
              {"reference", reference_json(p.study)},
              {"over_budget", p.over_budget},
              {"answers", std::move(answers)}});
    grid.push_back(std::move(j));
  }
  nlohmann::json lines = nlohmann::json::array();
  for (const auto& l : x.lines) {
    nlohmann::json fixed = nlohmann::json::object();
    for (const auto& [k, v] : l.fixed) fixed[k] = v;
    lines.push_back({{"target_error", l.target_error},
                     {"axis", x.sweeps.front().key},
                     {"fixed", std::move(fixed)},
                     {"implicit_from",
                      l.implicit_from ? nlohmann::json(*l.implicit_from) : nlohmann::json(nullptr)},
                     {"summary", l.summary}});
  }
  nlohmann::json machine = machine_json(request, first, argv);
  machine["timing"]["max_steps"] = request.study.max_steps;
  return {{"problem", problem_json(first, base)},
          {"sweeps", std::move(sweeps)},
          {"target_errors", x.target_errors},
          {"machine", std::move(machine)},
          {"provenance", provenance_json(argv, provenance_methods(first))},
          {"grid", std::move(grid)},
          {"crossover", std::move(lines)}};
}

/// " k=1000 c=0.01": a grid point's swept values.
std::string point_text(const CrossoverResult& x, const CrossoverPoint& p) {
  std::string s;
  for (std::size_t i = 0; i < x.sweeps.size(); ++i)
    s += ' ' + x.sweeps[i].key + '=' + format_param_value(p.values[i]);
  return s;
}

std::string choice_text(const std::optional<CrossoverChoice>& c) {
  return c ? c->method + " " + c->setting : std::string("none reaches it");
}

/// "timed on   host (rank 0, core 1): points 1, 4; ...": which process timed which grid point
/// (numbered from 1 in the table's order).
void print_timed_on(std::ostream& out, const nlohmann::json& grid) {
  std::map<std::string, std::string> points;  // "host (rank r, core c)" -> "1, 4"
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const nlohmann::json& on = grid[i]["timed_on"];
    const std::string where = on["host"].get<std::string>() + " (rank " +
                              std::to_string(on["rank"].get<int>()) + ", core " +
                              std::to_string(on["core"].get<int>()) + ")";
    std::string& list = points[where];
    list += (list.empty() ? "" : ", ") + std::to_string(i + 1);
  }
  out << "\ntimed on  ";
  for (const auto& [where, list] : points) out << ' ' << where << ": points " << list << ';';
  out << '\n';
}

void print_crossover_table(std::ostream& out, const nlohmann::json& j, const BenchRequest& request,
                           const CrossoverResult& x) {
  const auto& mj = j["machine"];
  const WorkPrecisionResult& first = x.points.front().study;
  out << "problem    " << x.problem;
  for (const auto& [k, v] : x.base_params) out << ' ' << k << '=' << v;
  out << ", t in [" << table_number(first.t0) << ", " << table_number(first.t_end) << "], norm "
      << to_string(first.norm) << "\nsweeps    ";
  for (const auto& s : x.sweeps)
    out << ' ' << s.key << " = " << format_param_value(s.lo) << " .. " << format_param_value(s.hi)
        << " (" << s.count << ", log-spaced)";
  out << "\nreference  " << to_string(first.reference)
      << " at every point: " << first.reference_description << "\nmachine    "
      << mj["cpu"].get<std::string>() << ", " << mj["cores"].get<unsigned>() << " cores; "
      << mj["compiler"].get<std::string>() << ", " << mj["build_type"].get<std::string>()
      << "; SUNDIALS " << mj["sundials_version"].get<std::string>() << "\ntiming     median of "
      << first.repeat << " after " << first.warmup << " warm-up(s); step budget "
      << request.study.max_steps << " per run\n\n";
  for (const auto& s : x.sweeps) out << std::left << std::setw(10) << s.key;
  for (Real e : x.target_errors)
    out << "| error <= " << std::setw(19) << e3(e) << std::setw(11) << "median_s" << std::setw(10)
        << "kind" << std::setw(14) << "runner-up";
  out << "| over budget\n";
  for (const auto& p : x.points) {
    for (Real v : p.values) out << std::setw(10) << format_param_value(v);
    for (const auto& a : p.answers)
      out << "| " << std::setw(28) << choice_text(a.cheapest) << std::setw(11)
          << (a.cheapest ? e3(a.cheapest->median_s) : "-") << std::setw(10)
          << (a.cheapest ? std::string(to_string(a.cheapest->kind)) : "-") << std::setw(14)
          << (a.runner_up ? (a.tie() ? "= " : "") + a.runner_up->method : std::string("-"));
    out << "| " << p.over_budget << '\n';
  }
  bool any_tie = false;
  for (const auto& p : x.points)
    for (const auto& a : p.answers) any_tie = any_tie || a.tie();
  if (any_tie)
    out << "\n= runner-up tied with the cheapest: their median intervals do not separate by more "
           "than\n  the margin after the confirmation runs (docs/bench.md, \"Ties\"); "
           "in the crossover lines\n  '=' marks a tie of an explicit and an implicit method\n";
  out << "\ncrossover  along " << x.sweeps.front().key << ":\n";
  for (const auto& l : x.lines) {
    out << "  error <= " << e3(l.target_error);
    for (const auto& [k, v] : l.fixed) out << ", " << k << " = " << format_param_value(v);
    out << ": " << l.summary << '\n';
  }
  std::size_t over = 0;
  for (const auto& p : x.points) over += p.over_budget;
  if (over > 0)
    out << "\nover budget: " << over << " setting(s) over the step budget of "
        << request.study.max_steps << " steps (not run, or stopped; see `omitted`\n"
        << "in --format json). A method with such settings might reach a target with more "
           "steps:\nan answer holds within the budget (--max-steps).\n";
  print_timed_on(out, j["grid"]);
  out << "time       " << time_split_text(j["time"]) << '\n';
  for (const auto& p : x.points)
    for (const auto& w : p.study.warnings)
      out << "warning:" << point_text(x, p) << ": " << w << '\n';
}

/// One row per (grid point, target error).
void print_crossover_csv(std::ostream& out, const CrossoverResult& x) {
  const auto g = csv_number;
  for (const auto& s : x.sweeps) out << s.key << ',';
  out << "target_error,method,setting,kind,error,median_s,runner_up,runner_up_setting,"
         "runner_up_kind,runner_up_error,runner_up_median_s,over_budget,tie\n";
  auto fields = [&](const std::optional<CrossoverChoice>& c) {
    if (!c) return std::string(",,,,");
    return c->method + ',' + c->setting + ',' + std::string(to_string(c->kind)) + ',' +
           g(c->error) + ',' + g(c->median_s);
  };
  for (const auto& p : x.points)
    for (const auto& a : p.answers) {
      for (Real v : p.values) out << format_param_value(v) << ',';
      out << format_param_value(a.target_error) << ',' << fields(a.cheapest) << ','
          << fields(a.runner_up) << ',' << p.over_budget << ',' << (a.tie() ? 1 : 0) << '\n';
    }
}

/// " k=1000 c=0.01" of grid point i, before it is measured.
std::string grid_point_text(const CrossoverOptions& options, const SweepPoint& point) {
  std::string s;
  for (std::size_t i = 0; i < options.sweeps.size(); ++i)
    s += ' ' + options.sweeps[i].key + '=' + format_param_value(point.values[i]);
  return s;
}

/// The study's reference cache, set in the study's reference options.
std::shared_ptr<ToolReferenceCache> reference_cache(const BenchRequest& request, ResultsFile* file,
                                                    WorkPrecisionOptions& study) {
  auto cache = std::make_shared<ToolReferenceCache>(
      system_source(request.problem.scene, request.problem.system, request.problem.problem), file,
      request.results.reference_cache);
  study.reference.cache = cache;
  return cache;
}

/// Which host, rank and core timed each unit: {"host", "rank", "core"} of its line.
nlohmann::json timed_on(const nlohmann::json& line) {
  return {{"host", line["host"]}, {"rank", line["rank"]}, {"core", line["core"]}};
}

/// --sweep: the crossover study, one unit of work per grid point, and its report.
int run_sweep(const BenchRequest& request, const Problem& base, const Invocation& invocation) {
  CrossoverOptions options = request.crossover;
  options.study = request.study;
  const std::vector<SweepPoint> grid =
      crossover_grid(request.problem.problem, request.problem.params, options);  // checks
  check_unit_jobs(request.study.jobs, true);
  const std::unique_ptr<ResultsFile> file =
      open_results(request.results, study_identity("bench", invocation.args));
  const std::shared_ptr<ToolReferenceCache> cache =
      reference_cache(request, file.get(), options.study);
  const bool show = isatty(STDERR_FILENO) == 1 && mpi::rank() == 0;
  std::mutex progress;
  std::size_t finished = 0;
  StudyUnits units;
  units.command = "bench";
  units.count = grid.size();
  units.timed = true;
  units.key = [&](std::size_t i) { return "point" + grid_point_text(options, grid[i]); };
  units.cost = [&](std::size_t i) {  // steps of an explicit method ~ lambda_max span, times size
    const Problem& p = grid[i].problem;
    const Real span = options.study.t_end.value_or(p.t_end) - p.t0;
    return estimate_spectrum(*p.system, p.t0, p.y0).lambda_max * span *
           static_cast<double>(p.y0.size());
  };
  units.run = [&](std::size_t i, const std::function<void()>& poll) {
    CrossoverOptions o = options;
    o.study.progress = [&](std::size_t, std::size_t) { poll(); };
    nlohmann::json data = to_json_lossless(run_crossover_point(grid, i, o, 1));
    if (show) {
      const std::lock_guard<std::mutex> lock(progress);
      std::cerr << "\rordo bench: " << ++finished << " of " << grid.size() << " grid points done"
                << std::flush;
    }
    return data;
  };
  UnitsTime time;
  const std::vector<nlohmann::json> lines =
      run_units(units, file.get(), request.study.jobs, cache.get(), &time);
  if (show) std::cerr << "\r" << std::string(60, ' ') << '\r' << std::flush;
  if (mpi::rank() != 0) return exit_ok;
  // 2. The report, from the lines (whether run now, by another rank, or read back).
  std::vector<CrossoverPoint> points;
  StudyTime parts;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    points.push_back(crossover_point_from_json(lines[i]["data"]));
    if (time.fresh[i]) parts += points.back().study.time;
  }
  const CrossoverResult result = assemble_crossover(request.problem.problem, request.problem.params,
                                                    options, std::move(points));
  nlohmann::json json = crossover_json(request, result, base, invocation.argv);
  for (std::size_t i = 0; i < lines.size(); ++i) json["grid"][i]["timed_on"] = timed_on(lines[i]);
  json["time"] = time_split_json(time, lines.size(), parts);
  switch (request.format) {
    case Format::json:
      std::cout << json.dump(2) << '\n';
      break;
    case Format::csv:
      print_crossover_csv(std::cout, result);
      break;
    case Format::table:
      print_crossover_table(std::cout, json, request, result);
      break;
  }
  std::cout.flush();
  if (request.format != Format::table)
    for (const auto& p : result.points)
      for (const auto& w : p.study.warnings)
        std::cerr << "ordo bench: warning:" << point_text(result, p) << ": " << w << '\n';
  return exit_ok;
}

}  // namespace

int cmd_bench(const Invocation& invocation) {
  const po::options_description options = bench_options_description();
  if (wants_help(invocation.args)) {
    print_help(
        std::cout,
        "ordo bench (--problem NAME [--param k=v ...] | --scene FILE | --system LIB.so ...) "
        "--methods a,b,c\n"
        "           [--dts h1,h2,...] [--tols 1e-2:1e-10:9] [--repeat R] [--warmup W]\n"
        "           [--max-order K] [--max-steps N] [--reference KIND|FILE] [--target-error E]\n"
        "           [--tie-rounds N] [--tie-budget S] [--tie-margin F]\n"
        "           [--sweep KEY=LO:HI:N ... [--sweep-errors 1e-4,1e-6]]\n"
        "           [--format table|json|csv] [--plot FILE.png] [--jobs J]",
        "Work-precision diagram: each method at a sweep of steps (fixed-step methods) or\n"
        "tolerances (adaptive ones), its error against one reference (as `ordo converge`\n"
        "measures it) and its cost: median wall time of R runs after W warm-ups, counters and\n"
        "peak memory, each setting measured in its own process. Then the Pareto front and the\n"
        "cheapest method reaching a target error: its close contenders are timed again,\n"
        "interleaved, until their medians' confidence intervals separate, or they are a tie.\n"
        "With --sweep, one diagram per point of a parameter grid and, per point and target\n"
        "error, the cheapest method and the runner-up, explicit or implicit. See docs/bench.md.",
        options, "Exit status: 0 done, 1 solver or other failure, 2 bad input, 130 interrupted.\n");
    return exit_ok;
  }
  // 1. Every flag, the output path, the problem and the reference file: bad input writes nothing.
  const po::variables_map vm = parse_options(options, invocation.args);
  BenchRequest request = read_request(vm);
  OutputPlan plan;
  add_problem_inputs(plan, request.problem);
  request.results = read_results_options(vm, plan);
  if (!request.reference_file.empty()) plan.add_input("--reference", request.reference_file);
  std::optional<OutputTarget> plot_target;
  if (request.plot) plot_target = plan.add_output("--plot", *request.plot, plot_extensions);
  const std::string python = plot_target ? find_plot_python() : std::string();
  const Problem problem = build_problem(request.problem);
  apply_atol_ratio(request.atol_ratio, problem, request.study.atol_ratio,
                   request.study.atol_ratios);
  const std::optional<ReferenceSolution> file_reference = resolve_reference(
      problem, request.reference_given, request.study.reference, request.reference_file);
  if (request.study.reference.linsol != LinearSolver::automatic &&
      request.study.reference.kind != ReferenceKind::sundials &&
      request.study.reference.kind != ReferenceKind::precise)
    throw InputError("--reference-linsol: only with --reference sundials or precise");
  if (!request.crossover.sweeps.empty()) return run_sweep(request, problem, invocation);
  // 2. The study, one unit of work (its timed runs compare on one machine), then the report.
  const std::unique_ptr<ResultsFile> file =
      open_results(request.results, study_identity("bench", invocation.args));
  WorkPrecisionOptions study = request.study;
  const std::shared_ptr<ToolReferenceCache> cache = reference_cache(request, file.get(), study);
  StudyUnits units;
  units.command = "bench";
  units.count = 1;
  units.key = [](std::size_t) { return std::string("study"); };
  units.run = [&](std::size_t, const std::function<void()>&) {
    return to_json_lossless(
        run_work_precision(problem, study, file_reference ? &*file_reference : nullptr));
  };
  UnitsTime time;
  const std::vector<nlohmann::json> lines = run_units(units, file.get(), 1, cache.get(), &time);
  if (mpi::rank() != 0) return exit_ok;
  const WorkPrecisionResult result = work_precision_from_json(lines.front()["data"]);
  nlohmann::json json = bench_json(request, result, problem, invocation.argv);
  json["time"] = time_split_json(time, 1, time.fresh.front() ? result.time : StudyTime{});
  switch (request.format) {
    case Format::json:
      std::cout << json.dump(2) << '\n';
      break;
    case Format::csv:
      print_csv(std::cout, result);
      break;
    case Format::table:
      print_table(std::cout, json, result);
      break;
  }
  std::cout.flush();
  if (request.format != Format::table)
    for (const auto& w : result.warnings) std::cerr << "ordo bench: warning: " << w << '\n';
  if (plot_target) {
    draw_plot(json, *plot_target, python, plot_work_precision_script);
    if (request.format == Format::table) std::cout << "plot       " << *request.plot << '\n';
  }
  return exit_ok;
}

}  // namespace ordo::cli
