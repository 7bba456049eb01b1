// SPDX-License-Identifier: BSD-3-Clause
// `ordo stability`: the largest stable fixed step of each method on a problem, measured by
// bracketing and bisection and predicted from the estimated spectrum, optionally over a
// parameter sweep; the work of adaptive and implicit methods instead, one unit of work per
// studied problem (study_units.hpp: --results, --resume, --jobs, MPI ranks). Numerics: the
// library's ordo/studies/stability.hpp. Options and output: docs/stability.md.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "converge_io.hpp"
#include "jobs_option.hpp"
#include "method_options.hpp"
#include "mpi_ranks.hpp"
#include "ordo/core/errors.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/studies/stability.hpp"
#include "output_files.hpp"
#include "problem_options.hpp"
#include "provenance.hpp"
#include "results_json.hpp"
#include "study_units.hpp"

namespace po = boost::program_options;
using nlohmann::json;

namespace ordo::cli {
namespace {

struct StabilityRequest {
  ProblemSpec problem;
  std::vector<std::string> methods;
  StabilityOptions options;
  AtolInput atol;  ///< --atol / --atol-file, put into the options once the problem is known
  std::string t_end_text;
  std::optional<ParameterSweep> sweep;
  Format format = Format::table;
  std::optional<std::string> plot;  ///< --plot's path, when given
  ResultsRequest results;           ///< --results, --resume, --reference-cache
};

/// One studied parameter value (or the base problem, value empty).
struct Point {
  std::optional<Real> value;
  ProblemStability result;
};

po::options_description stability_options_description() {
  const IntegratorOptions defaults;
  const std::string rtol_help =
      "relative tolerance of the adaptive methods (default " + table_number(defaults.rtol) + ")";
  const std::string atol_help =
      "absolute tolerance of the adaptive methods: one value, or one per component A1,A2,... "
      "(default: the problem's recommendation if it has one, else " +
      table_number(defaults.atol) + ")";
  po::options_description options("Options", 100);
  add_problem_options(options);
  options.add_options()                                                    //
      ("methods", po::value<std::string>()->value_name("A,B,..."),         //
       "methods from the registry, comma-separated (see `ordo methods`)")  //
      ("t-end", po::value<std::string>()->value_name("T"),                 //
       "end time of every run (default: the problem's)")                   //
      ("rel-tol", po::value<std::string>()->value_name("R"),               //
       "relative tolerance of the bisection on h (default 1e-3)")          //
      ("growth", po::value<std::string>()->value_name("G"),                //
       "instability bound factor (default 10): energy above E0 + G x scale, |y| above G x "
       "max|y|")                                                                       //
      ("sweep", po::value<std::string>()->value_name("KEY=LO:HI:N"),                   //
       "repeat for N log-spaced values of a problem parameter, e.g. k=1e2:1e6:9")      //
      ("rtol", po::value<std::string>()->value_name("R"), rtol_help.c_str())           //
      ("atol", po::value<std::string>()->value_name("A"), atol_help.c_str())           //
      ("atol-file", po::value<std::string>()->value_name("FILE"),                      //
       "one absolute tolerance per component, from FILE (blank- or line-separated)")   //
      ("max-steps", po::value<std::string>()->value_name("N"),                         //
       "steps per run (default 1e6): fixed steps below (t_end - t0)/N are not tried")  //
      ("format", po::value<std::string>()->value_name("table|json|csv")->default_value("table"),
       "output format")                                                                     //
      ("plot", po::value<std::string>()->value_name("FILE"),                                //
       "with --sweep: plot h_max against the parameter (log-log) to FILE (png, pdf, svg)")  //
      ("help", "print this help");
  add_jobs_option(options,
                  "threads: with --sweep, points measured at once, one thread each; without, "
                  "the methods in parallel");
  add_results_options(options);
  add_method_options(options);
  return options;
}

std::vector<std::string> split_methods(const std::string& text) {
  std::vector<std::string> out;
  for (const auto& item : split_list("--methods", text)) {
    for (const auto& seen : out)
      if (seen == item) throw InputError("--methods: '" + item + "' is given twice");
    try {
      method_info(item);
    } catch (const OptionError& e) {
      throw InputError("--methods: " + e.message());
    }
    out.push_back(item);
  }
  return out;
}

StabilityRequest read_request(const po::variables_map& vm) {
  StabilityRequest r;
  r.format = parse_format(vm["format"].as<std::string>(), true);
  r.problem = read_problem_spec(vm);
  const auto methods = option_value(vm, "methods");
  if (!methods) throw InputError("--methods: required (see `ordo methods`)");
  r.methods = split_methods(*methods);
  if (const auto t_end = option_value(vm, "t-end")) {
    r.options.t_end = parse_real("--t-end", *t_end);
    r.t_end_text = *t_end;
  }
  if (const auto rel_tol = option_value(vm, "rel-tol")) {
    r.options.measure.rel_tol = parse_real("--rel-tol", *rel_tol);
    if (!(r.options.measure.rel_tol > 0 && r.options.measure.rel_tol < 1))
      reject("--rel-tol", "must be in (0, 1)", *rel_tol);
  }
  if (const auto growth = option_value(vm, "growth")) {
    r.options.growth = parse_real("--growth", *growth);
    if (!(r.options.growth > 0)) reject("--growth", "must be > 0", *growth);
  }
  if (const auto rtol = option_value(vm, "rtol")) {
    r.options.method_options.rtol = parse_real("--rtol", *rtol);
    if (!(r.options.method_options.rtol > 0)) reject("--rtol", "must be > 0", *rtol);
  }
  r.atol = read_atol(vm, "atol", "atol-file");
  r.options.measure.max_steps = 1'000'000;
  if (const auto max_steps = option_value(vm, "max-steps")) {
    r.options.measure.max_steps = parse_integer("--max-steps", *max_steps);
    if (r.options.measure.max_steps < 1) reject("--max-steps", "must be >= 1", *max_steps);
  }
  r.options.method_options.max_steps = r.options.measure.max_steps;
  if (const auto sweeps = read_sweeps(vm, !r.problem.scene.empty()); !sweeps.empty())
    r.sweep = sweeps.front();
  if (const auto plot = option_value(vm, "plot")) {
    if (!r.sweep) throw InputError("--plot: needs --sweep (h_max is plotted against it)");
    r.plot = *plot;
  }
  r.options.jobs = read_jobs(vm);
  read_method_options(vm, r.options.method_options);
  r.options.method_options.validate();  // the methods check the rest in the study
  return r;
}

json optional_number(const std::optional<Real>& v) { return v ? json_number(*v) : json(nullptr); }

json work_json(const std::optional<TrialRun>& work) {
  if (!work) return nullptr;
  const IntegrationStats& s = work->stats;
  return {{"steps", s.steps},
          {"failed_steps", s.failed_steps},
          {"rhs_evals", s.rhs_evals},
          {"jac_evals", s.jac_evals},
          {"lin_setups", s.lin_setups},
          {"lin_solves", s.lin_solves},
          {"wall_s", json_number(s.wall_s)},
          {"stable", work->stable},
          {"solver_failed", work->solver_failed},
          {"t_reached", json_number(work->t)},
          {"message", work->message.empty() ? json(nullptr) : json(work->message)}};
}

json state_limits_json(const MethodStability& m) {
  json out = json::array();
  for (std::size_t i = 0; i < m.state_growth.size(); ++i)
    out.push_back({{"predicted_h_max", optional_number(m.state_predicted[i])},
                   {"growth_h_max", optional_number(m.state_growth[i])}});
  return out;
}

json method_fields(const MethodStability& m) {
  return {{"method", m.method},
          {"adaptive", m.adaptive},
          {"measured_h_max", optional_number(m.measured_h_max)},
          {"predicted_h_max", optional_number(m.predicted_h_max)},
          {"ratio", optional_number(m.ratio)},
          {"runs", m.runs},
          {"unstable_for_every_h", m.unstable_for_every_h},
          {"measured_capped", m.measured_capped},
          {"growth_h_max", optional_number(m.growth_h_max)},
          {"growth_capped", m.growth_capped},
          {"growth_t", optional_number(m.growth_t)},
          {"predicted_t", optional_number(m.predicted_t)},
          {"states", state_limits_json(m)},
          {"work", work_json(m.work)}};
}

/// Two limits differ by more than 10%.
bool differ(const std::optional<Real>& a, const std::optional<Real>& b) {
  return a && b && std::max(*a, *b) > 1.1 * std::min(*a, *b);
}

std::string ratio_text(Real a, Real b) { return table_number(a / b) + "x"; }

/// One line when two of the three limits differ by more than 10%, saying which is likely right
/// and why (docs/stability.md, "Which number to use"); empty when they agree.
std::string disagreement(const MethodStability& m) {
  const auto &M = m.measured_h_max, &P = m.predicted_h_max, &G = m.growth_h_max;
  if (!m.adaptive && M && !G && !m.growth_capped && !m.measured_capped)
    return "measured_h_max " + table_number(*M) +
           " is a finite-time figure: a mode is amplified per step more than the flow at every "
           "step down to h_min (growth_h_max null); no fixed step is stable for long runs";
  if (m.adaptive || !(differ(M, P) || differ(M, G) || differ(P, G))) return {};
  const std::string growth_at = G ? " (set at t = " + table_number(*m.growth_t) + ")" : "";
  if (differ(M, G) && *M > *G)
    return "measured_h_max " + table_number(*M) + " is " + ratio_text(*M, *G) + " growth_h_max " +
           table_number(*G) + growth_at +
           ": a finite-time figure, the unstable mode grew too little by t_end to cross the "
           "bound, or the search stepped over a band of unstable steps below it (stable steps "
           "that are not one interval, as for compositions); growth_h_max is the step's "
           "stability limit";
  if (differ(M, G))
    return "measured_h_max " + table_number(*M) + " is " + ratio_text(*M, *G) + " growth_h_max " +
           table_number(*G) + growth_at +
           ": the run crossed the bound with no mode amplified per step (nonlinear or transient "
           "growth); measured_h_max is the practical limit over this t_end";
  if (differ(P, G) && G)
    return "predicted_h_max " + table_number(*P) + " (t = " + table_number(*m.predicted_t) +
           ") is " + ratio_text(*P, *G) + " growth_h_max " + table_number(*G) + growth_at +
           ": the spectrum estimate or the linear model misses the limiting mode; growth_h_max, "
           "measured on the stepper itself, is the stability limit";
  return "predicted_h_max " + table_number(*P) + " is " + ratio_text(*P, *M) + " measured_h_max " +
         table_number(*M) +
         ": the linear model at the sampled states does not describe the run; measured_h_max is "
         "the limit over this t_end";
}

/// The report's warnings: one line per method and point where the limits disagree, and one
/// per point whose Jacobian grows (an eigenvalue with Re > 0 at some state).
std::vector<std::string> warnings(const ProblemStability& s, const std::string& where) {
  std::vector<std::string> out;
  const TrajectoryState* growing = nullptr;
  for (const TrajectoryState& state : s.states)
    if (state.physics_grows &&
        (!growing || state.max_real_eigenvalue.real() > growing->max_real_eigenvalue.real()))
      growing = &state;
  if (growing)
    out.push_back(
        "the physics itself grows" + where + ": J has eigenvalues with Re > 0, largest Re lambda " +
        table_number(growing->max_real_eigenvalue.real()) + " at t = " + table_number(growing->t) +
        "; growth_h_max allows the flow's exp(h lambda)");
  for (const MethodStability& m : s.methods) {
    std::string line = disagreement(m);
    if (!line.empty() && m.unstable_for_every_h && m.growth_h_max)
      line +=
          " (linear theory: no h is stable; growth_h_max is where one step's excess over the "
          "flow reaches tau = " +
          table_number(growth_tolerance) + ")";
    for (const TrajectoryState& state : s.states)
      if (!line.empty() && m.growth_t && state.t == *m.growth_t && state.physics_grows)
        line += " (at t = " + table_number(state.t) +
                " the physics itself grows, Re lambda up to " +
                table_number(state.max_real_eigenvalue.real()) +
                ": there growth_h_max compares the step with a growing flow; every state's own "
                "limits are in the JSON's methods[].states)";
    if (!line.empty()) out.push_back(m.method + where + ": " + line);
  }
  return out;
}

json trajectory_json(const ProblemStability& s) {
  json out = json::array();
  for (const TrajectoryState& state : s.states)
    out.push_back({{"t", json_number(state.t)},
                   {"lambda_max", json_number(state.spectrum.lambda_max)},
                   {"estimator", state.spectrum.estimator},
                   {"eigenpairs", state.dense ? "dense" : "arnoldi"},
                   {"max_real_eigenvalue",
                    {json_number(state.max_real_eigenvalue.real()),
                     json_number(state.max_real_eigenvalue.imag())}},
                   {"physics_grows", state.physics_grows}});
  return out;
}

json spectrum_json(const Spectrum& s) {
  std::vector<std::complex<Real>> ev = s.eigenvalues;
  std::stable_sort(ev.begin(), ev.end(),
                   [](const auto& a, const auto& b) { return std::abs(a) > std::abs(b); });
  json list = json::array();
  for (std::size_t i = 0; i < ev.size() && i < 16; ++i)
    list.push_back({json_number(ev[i].real()), json_number(ev[i].imag())});
  return {{"lambda_max", json_number(s.lambda_max)},
          {"omega_max", json_number(s.omega_max)},
          {"damping_ratio", json_number(s.damping_ratio)},
          {"estimator", s.estimator},
          {"size", s.size},
          {"krylov_dim", s.krylov_dim},
          {"cycles", s.cycles},
          {"residual", json_number(s.residual)},
          {"alpha", json_number(s.alpha)},
          {"beta", json_number(s.beta)},
          {"eigenvalues", std::move(list)}};
}

json params_json(const std::map<std::string, Real>& params) {
  json out = json::object();
  for (const auto& [key, value] : params) out[key] = json_number(value);
  return out;
}

std::vector<std::string> all_warnings(const StabilityRequest& r, const Point& base,
                                      const std::vector<Point>& sweep) {
  std::vector<std::string> out = warnings(base.result, "");
  for (const Point& p : sweep)
    for (auto& line : warnings(p.result, " (" + r.sweep->key + "=" + table_number(*p.value) + ")"))
      out.push_back(std::move(line));
  return out;
}

json report_json(const std::string& problem, const StabilityRequest& r, const Point& base,
                 const std::vector<Point>& sweep) {
  const ProblemStability& b = base.result;
  json methods = json::array();
  for (std::size_t i = 0; i < b.methods.size(); ++i) {
    json m = method_fields(b.methods[i]);
    json points = json::array();
    for (const Point& p : sweep) {
      json e = method_fields(p.result.methods[i]);
      e.erase("method");
      e.erase("adaptive");
      e["param"] = r.sweep->key;
      e["value"] = json_number(*p.value);
      e["lambda_max"] = json_number(p.result.spectrum.lambda_max);
      e["omega_max"] = json_number(p.result.spectrum.omega_max);
      points.push_back(std::move(e));
    }
    m["sweep"] = std::move(points);
    methods.push_back(std::move(m));
  }
  const StabilityCriterion& c = b.criterion;
  return {{"problem", problem},
          {"params", params_json(b.params)},
          {"criterion",
           {{"kind", c.kind_name()},
            {"growth", json_number(c.growth)},
            {"scale", json_number(c.scale)},
            {"e0", c.kind == StabilityCriterion::Kind::energy ? json_number(c.e0) : json(nullptr)},
            {"bound", json_number(c.bound())},
            {"t_end", json_number(b.t_end)},
            {"rel_tol", json_number(r.options.measure.rel_tol)},
            {"h_min", json_number(b.h_min)}}},
          {"sweep_param", r.sweep ? json(r.sweep->key) : json(nullptr)},
          {"methods", std::move(methods)},
          {"spectrum", spectrum_json(b.spectrum)},
          {"trajectory", trajectory_json(b)},
          {"warnings", all_warnings(r, base, sweep)}};
}

std::string cell(const std::optional<Real>& v, bool every_h = false) {
  if (every_h) return "unstable-all-h";
  return v ? table_number(*v) : "n/a";
}

void print_rows(std::ostream& out, const ProblemStability& s, const std::string& param,
                const std::optional<Real>& value) {
  for (const MethodStability& m : s.methods) {
    out << std::left << std::setw(18) << m.method << std::setw(12)
        << (value           ? table_number(*value)
            : param.empty() ? "-"
                            : "base");
    if (!m.adaptive) {
      out << std::setw(16) << cell(m.measured_h_max) << std::setw(16)
          << cell(m.predicted_h_max, m.unstable_for_every_h) << std::setw(10) << cell(m.predicted_t)
          << std::setw(16) << (m.growth_capped ? "capped" : cell(m.growth_h_max)) << std::setw(10)
          << cell(m.growth_t) << std::setw(10) << cell(m.ratio) << std::setw(12)
          << (m.measured_h_max ? table_number(*m.measured_h_max * s.spectrum.omega_max) : "n/a")
          << m.runs << (m.measured_capped ? "  (stable at h = t_end - t0)" : "") << '\n';
    } else {
      const IntegrationStats& st = m.work->stats;
      out << "steps " << st.steps << ", failed " << st.failed_steps << ", rhs " << st.rhs_evals
          << ", jac " << st.jac_evals << ", setups " << st.lin_setups
          << (m.work->stable ? "" : ", UNSTABLE: " + m.work->message) << '\n';
    }
  }
}

void print_table(std::ostream& out, const std::string& problem, bool base_exact,
                 const StabilityRequest& r, const Point& base, const std::vector<Point>& sweep,
                 const json& time) {
  const ProblemStability& b = base.result;
  const StabilityCriterion& c = b.criterion;
  out << "problem    " << problem;
  for (const auto& [key, value] : b.params) out << ' ' << key << '=' << table_number(value);
  out << "\ncriterion  ";
  if (c.kind == StabilityCriterion::Kind::energy)
    out << "energy: E - E0 > " << table_number(c.growth) << " x " << table_number(c.scale)
        << " J (E0 = " << table_number(c.e0) << ")";
  else
    out << "norm: |y| > " << table_number(c.growth) << " x " << table_number(c.scale);
  out << " before t = " << table_number(b.t_end) << "; bisection to "
      << table_number(r.options.measure.rel_tol) << '\n';
  const Spectrum& s = b.spectrum;
  out << "spectrum   " << s.estimator << ": lambda_max " << table_number(s.lambda_max)
      << ", omega_max " << table_number(s.omega_max) << ", zeta " << table_number(s.damping_ratio)
      << " (size " << s.size << ")\n";
  out << "states     t =";
  for (const TrajectoryState& state : b.states) out << ' ' << table_number(state.t);
  out << " (" << (base_exact ? "exact solution" : "tight adaptive run") << "); eigenpairs "
      << (b.states.front().dense ? "dense" : "arnoldi") << "\n\n";
  out << std::left << std::setw(18) << "method" << std::setw(12)
      << (r.sweep ? r.sweep->key : std::string("param")) << std::setw(16) << "measured_h_max"
      << std::setw(16) << "predicted_h_max" << std::setw(10) << "at t" << std::setw(16)
      << "growth_h_max" << std::setw(10) << "at t" << std::setw(10) << "ratio" << std::setw(12)
      << "h*omega"
      << "runs\n";
  print_rows(out, b, r.sweep ? r.sweep->key : "", std::nullopt);
  for (const Point& p : sweep) print_rows(out, p.result, r.sweep->key, p.value);
  out << "\ntime       " << time_split_text(time) << '\n';
  for (const std::string& line : all_warnings(r, base, sweep)) out << "warning: " << line << '\n';
}

void print_csv(std::ostream& out, const StabilityRequest& r, const Point& base,
               const std::vector<Point>& sweep) {
  out << "method,param,value,measured_h_max,predicted_h_max,ratio,runs,unstable_for_every_h,"
         "measured_capped,steps,failed_steps,rhs_evals,jac_evals,lin_setups,stable,lambda_max,"
         "omega_max,growth_h_max,growth_capped,growth_t,predicted_t\n";
  auto num = [](const std::optional<Real>& v) { return v ? csv_number(*v) : std::string(); };
  auto rows = [&](const Point& p) {
    for (const MethodStability& m : p.result.methods) {
      out << m.method << ',' << (p.value ? r.sweep->key : "") << ',' << num(p.value) << ','
          << num(m.measured_h_max) << ',' << num(m.predicted_h_max) << ',' << num(m.ratio) << ','
          << m.runs << ',' << (m.unstable_for_every_h ? "true" : "false") << ','
          << (m.measured_capped ? "true" : "false") << ',';
      if (m.work) {
        const IntegrationStats& s = m.work->stats;
        out << s.steps << ',' << s.failed_steps << ',' << s.rhs_evals << ',' << s.jac_evals << ','
            << s.lin_setups << ',' << (m.work->stable ? "true" : "false");
      } else {
        out << ",,,,,";
      }
      out << ',' << num(p.result.spectrum.lambda_max) << ',' << num(p.result.spectrum.omega_max)
          << ',' << num(m.growth_h_max) << ',' << (m.growth_capped ? "true" : "false") << ','
          << num(m.growth_t) << ',' << num(m.predicted_t) << '\n';
    }
  };
  rows(base);
  for (const Point& p : sweep) rows(p);
  for (const std::string& line : all_warnings(r, base, sweep))
    std::cerr << "ordo stability: warning: " << line << '\n';
}

/// @brief The study of each problem as a unit of work, its lossless JSON the unit's data: one
/// problem uses the --jobs threads itself (its methods in parallel), several run --jobs at once,
/// one thread each. Their measurements are untimed (timed = false).
/// @return every unit's line on rank 0; nothing on the other ranks
std::vector<json> run_studies(const StabilityRequest& request,
                              const std::vector<const Problem*>& studied,
                              const std::vector<std::string>& keys, ResultsFile* file,
                              UnitsTime& time) {
  StudyUnits units;
  units.command = "stability";
  units.count = studied.size();
  units.key = [&](std::size_t i) { return keys[i]; };
  units.run = [&](std::size_t i, const std::function<void()>&) {
    StabilityOptions o = request.options;
    o.jobs = studied.size() == 1 ? request.options.jobs : 1;
    return to_json_lossless(study_stability(*studied[i], request.methods, o));
  };
  return run_units(units, file, request.options.jobs, nullptr, &time);
}

}  // namespace

int cmd_stability(const Invocation& invocation) {
  const po::options_description options = stability_options_description();
  if (wants_help(invocation.args)) {
    print_help(
        std::cout,
        "ordo stability (--problem NAME [--param k=v ...] | --scene FILE | --system LIB.so ...)\n"
        "           --methods A,B,... [--t-end T] [--rel-tol R] [--growth G]\n"
        "           [--sweep KEY=LO:HI:N]\n"
        "           [--rtol R] [--atol A|A1,..|--atol-file F] [--max-steps N]\n"
        "           [--format table|json|csv] [--plot FILE] [--jobs J]\n"
        "           [--results FILE | --resume FILE] [--reference-cache FILE]",
        "For each fixed-step method, the largest stable step h: measured by bracketing and\n"
        "bisection on runs judged by a growth bound (energy for particle scenes, the state\n"
        "norm otherwise); predicted from the method's stability function on the estimated\n"
        "spectrum of the Jacobian; and growth_h_max, where one step of the method amplifies\n"
        "a seeded eigenmode more than the exact flow does. Predicted and growth limits are\n"
        "minima over t0 and four states along the trajectory; a line warns where two of\n"
        "the three differ by more than 10%. Adaptive methods report the steps and work they\n"
        "need instead. docs/stability.md.",
        options,
        "Methods: `ordo methods`. Exit status: 0 done, 1 failure, 2 bad input, 130 interrupted.\n");
    return exit_ok;
  }

  // 1. Every flag, the output path, the problem and the sweep's problems, before any work.
  const po::variables_map vm = parse_options(options, invocation.args);
  StabilityRequest request = read_request(vm);
  OutputPlan plan;
  add_problem_inputs(plan, request.problem);
  request.results = read_results_options(vm, plan);
  std::optional<OutputTarget> plot_target;
  if (request.plot) plot_target = plan.add_output("--plot", *request.plot, plot_extensions);
  const std::string python = plot_target ? find_plot_python() : std::string();
  const Problem base_problem = build_problem(request.problem);
  apply_atol(request.atol, base_problem, request.options.method_options);
  request.options.method_options.validate();
  if (request.options.t_end && !(*request.options.t_end > base_problem.t0))
    reject("--t-end", "must be > t0 = " + table_number(base_problem.t0), request.t_end_text);
  study_methods(request.methods, *base_problem.system, request.options.method_options);
  std::vector<std::pair<Real, Problem>> sweep_problems;
  if (request.sweep)
    for (auto& point :
         sweep_grid(request.problem.problem, request.problem.params, {*request.sweep}))
      sweep_problems.emplace_back(point.values.front(), std::move(point.problem));

  // 2. The studies, one unit of work per problem (a sweep value equal to the base problem is
  // not studied twice), on --jobs threads or the MPI ranks.
  std::vector<const Problem*> studied = {&base_problem};
  std::vector<std::string> keys = {"base"};
  std::vector<std::size_t> slot;  // sweep point -> index into studied
  for (const auto& [value, problem] : sweep_problems) {
    const bool is_base = problem.params == base_problem.params;
    slot.push_back(is_base ? 0 : studied.size());
    if (is_base) continue;
    studied.push_back(&problem);
    keys.push_back("point " + request.sweep->key + "=" + format_param_value(value));
  }
  const std::unique_ptr<ResultsFile> file =
      open_results(request.results, study_identity("stability", invocation.args));
  UnitsTime time;
  const std::vector<json> lines = run_studies(request, studied, keys, file.get(), time);
  if (mpi::rank() != 0) return exit_ok;  // rank 0 reports
  std::vector<ProblemStability> results;
  StudyTime parts;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    results.push_back(stability_from_json(lines[i]["data"]));
    if (time.fresh[i]) parts.untimed_runs_s += lines[i]["seconds"].get<double>();
  }
  Point base{std::nullopt, results.front()};
  std::vector<Point> sweep;
  for (std::size_t i = 0; i < sweep_problems.size(); ++i)
    sweep.push_back({sweep_problems[i].first, results[slot[i]]});

  // 3. The report, then the plot.
  json report = report_json(base_problem.name, request, base, sweep);
  report["time"] = time_split_json(time, lines.size(), parts);
  report["provenance"] = provenance_json(
      invocation.argv,
      study_method_settings(request.methods, request.options.method_options, base_problem));
  if (request.format == Format::json)
    std::cout << report.dump(2) << '\n';
  else if (request.format == Format::csv)
    print_csv(std::cout, request, base, sweep);
  else
    print_table(std::cout, base_problem.name, base_problem.exact != nullptr, request, base, sweep,
                report["time"]);
  std::cout.flush();
  if (plot_target) draw_plot(report, *plot_target, python, plot_stability_script);
  return exit_ok;
}

}  // namespace ordo::cli
