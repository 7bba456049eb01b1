// SPDX-License-Identifier: BSD-3-Clause
// `ordo bench`: work-precision diagram of methods on one problem. Parses and checks every flag,
// calls ordo::run_work_precision, and prints the diagram (points, omitted settings, Pareto front,
// the cheapest method for a target error) as a table, JSON or CSV, with the machine, build and
// every solver setting; optional plot. The numerics are all the library's. See docs/bench.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "build_info.hpp"
#include "commands.hpp"
#include "converge_io.hpp"
#include "ordo/core/errors.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/studies/work_precision.hpp"
#include "problem_options.hpp"
#include "trajectory_csv.hpp"

#ifndef ORDO_CXX_FLAGS
#define ORDO_CXX_FLAGS "unknown"
#endif

namespace po = boost::program_options;

namespace ordo::cli {
namespace {

enum class BenchFormat { table, json, csv };

struct BenchRequest {
  ProblemSpec problem;
  WorkPrecisionOptions study;
  std::string reference_file;
  bool reference_given = false;
  BenchFormat format = BenchFormat::table;
  std::string plot;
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
      ("atol-ratio", text("A"), "adaptive methods: atol = A rtol (default 1)")               //
      ("linsol", text("NAME"),
       "implicit SUNDIALS methods: dense, band, klu, gmres (default gmres, see docs/bench.md)")  //
      ("repeat", text("R"), "timed runs per setting; the median is reported (default 3)")        //
      ("warmup", text("W"), "untimed runs before them (default 1)")                              //
      ("budget", text("S"), "a first run of S seconds or more is the only one (default 2)")      //
      ("t-end", text("T"), "end time (default: the problem's)")                                  //
      ("reference", text("KIND|FILE"),
       "analytic, sundials or a CSV/JSON file (default: analytic if exact, else sundials)")    //
      ("reference-method", text("M"), "SUNDIALS reference method (default cvode-bdf)")         //
      ("reference-rtol", text("R"), "reference tolerance (default 1e-12)")                     //
      ("reference-atol", text("A"), "reference atol (default 1e-2 rtol max(1, |y0|))")         //
      ("norm", text("NAME"), "max, wrms or position (default: position for scenes, max)")      //
      ("target-error", text("E"), "the error of the `cheapest` answer (default: mid-range)")   //
      ("format", text("table|json|csv")->default_value("table"), "output format")              //
      ("plot", text("FILE"), "draw error vs time and vs RHS evaluations into .png|.svg|.pdf")  //
      ("help", "print this help");
  return o;
}

Real positive_real(const char* flag, const std::string& text) {
  const Real v = parse_real(flag, text);
  if (!(v > 0)) reject(flag, "must be > 0", text);
  return v;
}

int count_in(const char* flag, const std::string& text, std::int64_t lo, std::int64_t hi) {
  const std::int64_t v = parse_integer(flag, text);
  if (v < lo || v > hi)
    reject(flag, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
           text);
  return static_cast<int>(v);
}

/// "A:B:K" (K log-spaced values from A to B) or "r1,r2,...".
std::vector<Real> parse_tols(const std::string& text) {
  const char* flag = "--tols";
  std::vector<Real> tols;
  if (text.find(':') == std::string::npos) {
    for (const auto& item : split_list(flag, text)) tols.push_back(positive_real(flag, item));
    return tols;
  }
  const std::size_t a = text.find(':'), b = text.find(':', a + 1);
  if (b == std::string::npos || text.find(':', b + 1) != std::string::npos)
    reject(flag, "must be A:B:K or a comma-separated list", text);
  const Real first = positive_real(flag, text.substr(0, a));
  const Real last = positive_real(flag, text.substr(a + 1, b - a - 1));
  const int k = count_in(flag, text.substr(b + 1), 2, 40);
  for (int i = 0; i < k; ++i)
    tols.push_back(first * std::pow(last / first, static_cast<Real>(i) / (k - 1)));
  return tols;
}

BenchRequest read_request(const po::variables_map& vm) {
  BenchRequest r;
  WorkPrecisionOptions& s = r.study;
  const std::string format = vm["format"].as<std::string>();
  const char* const formats[] = {"table", "json", "csv"};  // BenchFormat order
  const auto f = std::find(std::begin(formats), std::end(formats), format);
  if (f == std::end(formats)) reject("--format", "must be table, json or csv", format);
  r.format = static_cast<BenchFormat>(f - std::begin(formats));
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
      s.steps.push_back(positive_real("--dts", item));
  if (const auto v = option_value(vm, "tols")) {
    s.tolerances = parse_tols(*v);
    for (Real t : s.tolerances)
      if (!(t < 1)) reject("--tols", "every tolerance must be < 1", *v);
  }
  if (const auto v = option_value(vm, "atol-ratio")) {
    s.atol_ratio = parse_real("--atol-ratio", *v);
    if (!(s.atol_ratio >= 0)) reject("--atol-ratio", "must be >= 0", *v);
  }
  // Default gmres for implicit SUNDIALS methods (docs/bench.md), none when no method takes one.
  bool takes_linsol = false;
  for (const auto& name : s.methods)
    for (const auto& m : ordo::methods()) takes_linsol |= m.name == name && !m.linsols.empty();
  s.linsol = option_value(vm, "linsol").value_or(takes_linsol ? "gmres" : "");
  if (const auto v = option_value(vm, "repeat")) s.repeat = count_in("--repeat", *v, 1, 1000);
  if (const auto v = option_value(vm, "warmup")) s.warmup = count_in("--warmup", *v, 0, 1000);
  if (const auto v = option_value(vm, "budget")) s.budget_s = positive_real("--budget", *v);
  if (const auto v = option_value(vm, "t-end")) s.t_end = parse_real("--t-end", *v);
  r.reference_given = read_reference_flags(vm, false, s.reference, r.reference_file);
  if (const auto v = option_value(vm, "norm")) s.norm = parse_error_norm(*v);
  if (const auto v = option_value(vm, "target-error"))
    s.target_error = positive_real("--target-error", *v);
  if (const auto v = option_value(vm, "plot")) {
    if (!plot_extension_ok(*v)) reject("--plot", "must name a .png, .svg or .pdf file", *v);
    r.plot = *v;
  }
  std::string why;
  if (!s.is_valid(&why)) throw InputError(why);
  return r;
}

nlohmann::json machine_json(const BenchRequest& request, const WorkPrecisionResult& r,
                            const std::vector<std::string>& argv) {
  std::string cpu = "unknown";
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);)
    if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  nlohmann::json m = build_info();
  m["cpu"] = cpu;
  m["cores"] = std::thread::hardware_concurrency();
  m["cxx_flags"] = ORDO_CXX_FLAGS;
  m["command_line"] = shell_join(argv);
  m["timing"] = {{"clock", "std::chrono::steady_clock"},
                 {"timed_region", "make_integrator + init + advance_to(t_end)"},
                 {"repeat", r.repeat},
                 {"warmup", r.warmup},
                 {"budget_s", request.study.budget_s},
                 {"isolation", r.isolated ? "one forked child per setting" : "none"},
                 {"peak_rss", r.peak_rss_method}};
  return m;
}

nlohmann::json bench_json(const BenchRequest& request, const WorkPrecisionResult& r,
                          const Problem& problem, const std::vector<std::string>& argv) {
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
                {"median_s", p.median_s},
                {"min_s", p.min_s},
                {"max_s", p.max_s},
                {"runs", p.times_s.size()},
                {"rhs_evals", p.rhs_evals},
                {"jac_evals", p.jac_evals},
                {"lin_solves", p.lin_solves},
                {"steps", p.steps},
                {"peak_rss_kb",
                 p.peak_rss_kb < 0 ? nlohmann::json(nullptr) : nlohmann::json(p.peak_rss_kb)}});
      points.push_back(std::move(j));
    }
    methods.push_back({{"method", m.method},
                       {"adaptive", m.adaptive},
                       {"settings", std::move(settings)},
                       {"points", std::move(points)}});
  }
  nlohmann::json omitted = nlohmann::json::array();
  for (const auto& o : r.omitted)
    omitted.push_back({{"method", o.method}, {"setting", o.setting}, {"reason", o.reason}});
  auto ref_json = [&](const PointRef& ref) {
    const auto& p = r.at(ref);
    return nlohmann::json{{"method", r.methods[ref.method].method},
                          {"setting", p.setting()},
                          {"error", json_number(p.error)},
                          {"median_s", p.median_s}};
  };
  nlohmann::json pareto = nlohmann::json::array();
  for (const auto& ref : r.pareto) pareto.push_back(ref_json(ref));
  nlohmann::json cheapest = {{"target_error", json_number(r.target_error)},
                             {"method", nullptr},
                             {"setting", nullptr},
                             {"median_s", nullptr},
                             {"next", nlohmann::json::array()}};
  for (std::size_t i = 0; i < r.cheapest.size(); ++i) {
    nlohmann::json j = ref_json(r.cheapest[i]);
    if (i > 0) {
      cheapest["next"].push_back(std::move(j));
      continue;
    }
    for (const char* k : {"method", "setting", "median_s"}) cheapest[k] = j[k];
  }
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [k, v] : problem.params) params[k] = json_number(v);
  return {{"problem",
           {{"name", r.problem},
            {"params", std::move(params)},
            {"size", problem.system->size()},
            {"t0", r.t0},
            {"t_end", r.t_end},
            {"norm", std::string(to_string(r.norm))},
            {"scale", r.scale}}},
          {"reference",
           {{"kind", std::string(to_string(r.reference))},
            {"description", r.reference_description},
            {"estimated_error", json_number(r.reference_accuracy.get(r.norm))}}},
          {"machine", machine_json(request, r, argv)},
          {"methods", std::move(methods)},
          {"omitted", std::move(omitted)},
          {"pareto", std::move(pareto)},
          {"cheapest", std::move(cheapest)}};
}

std::string e3(double x) {
  if (!std::isfinite(x)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", x);
  return buf;
}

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
      << " warm-up(s); peak_rss: " << r.peak_rss_method << "\n";
  for (const auto& m : r.methods) {
    out << '\n' << m.method << ":";
    for (const auto& [k, v] : m.settings) out << ' ' << k << '=' << v << ';';
    out << "\n  " << std::left << std::setw(11) << (m.adaptive ? "rtol" : "dt") << std::setw(11)
        << "error" << std::setw(11) << "median_s" << std::setw(11) << "min_s" << std::setw(11)
        << "max_s" << std::setw(5) << "runs" << std::setw(9) << "steps" << std::setw(10) << "rhs"
        << std::setw(7) << "jac" << std::setw(9) << "solves"
        << "peak_kb\n";
    for (const auto& p : m.points)
      out << "  " << std::setw(11) << e3(m.adaptive ? p.rtol : p.h) << std::setw(11) << e3(p.error)
          << std::setw(11) << e3(p.median_s) << std::setw(11) << e3(p.min_s) << std::setw(11)
          << e3(p.max_s) << std::setw(5) << p.times_s.size() << std::setw(9) << p.steps
          << std::setw(10) << p.rhs_evals << std::setw(7) << p.jac_evals << std::setw(9)
          << p.lin_solves << p.peak_rss_kb << '\n';
  }
  out << "\nomitted    " << (r.omitted.empty() ? "none" : "") << '\n';
  for (const auto& o : r.omitted)
    out << "  " << o.method << " " << o.setting << ": " << o.reason << '\n';
  out << "pareto     ";
  for (std::size_t i = 0; i < r.pareto.size(); ++i)
    out << (i ? ", " : "") << r.methods[r.pareto[i].method].method << " "
        << r.at(r.pareto[i]).setting();
  out << "\ncheapest   " << r.cheapest_sentence() << '\n';
  for (const auto& w : r.warnings) out << "warning: " << w << '\n';
}

void print_csv(std::ostream& out, const WorkPrecisionResult& r) {
  out << "method,setting,error,median_s,min_s,max_s,runs,rhs_evals,jac_evals,lin_solves,steps,"
         "peak_rss_kb,pareto\n";
  char buf[64];
  auto g = [&buf](double x) {
    if (!std::isfinite(x)) return std::string();
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return std::string(buf);
  };
  for (std::size_t mi = 0; mi < r.methods.size(); ++mi)
    for (std::size_t pi = 0; pi < r.methods[mi].points.size(); ++pi) {
      const auto& p = r.methods[mi].points[pi];
      bool front = false;
      for (const auto& ref : r.pareto) front = front || (ref.method == mi && ref.point == pi);
      out << r.methods[mi].method << ',' << p.setting() << ',' << g(p.error) << ',' << g(p.median_s)
          << ',' << g(p.min_s) << ',' << g(p.max_s) << ',' << p.times_s.size() << ',' << p.rhs_evals
          << ',' << p.jac_evals << ',' << p.lin_solves << ',' << p.steps << ','
          << (p.peak_rss_kb < 0 ? std::string() : std::to_string(p.peak_rss_kb)) << ','
          << (front ? 1 : 0) << '\n';
    }
}

}  // namespace

int cmd_bench(const Invocation& invocation) {
  const po::options_description options = bench_options_description();
  if (wants_help(invocation.args)) {
    print_help(
        std::cout,
        "ordo bench (--problem NAME [--param k=v ...] | --scene FILE) --methods a,b,c\n"
        "           [--dts h1,h2,...] [--tols 1e-2:1e-10:9] [--repeat R] [--warmup W]\n"
        "           [--reference KIND|FILE] [--target-error E] [--format table|json|csv]\n"
        "           [--plot FILE.png]",
        "Work-precision diagram: each method at a sweep of steps (fixed-step methods) or\n"
        "tolerances (adaptive ones), its error against one reference (as `ordo converge`\n"
        "measures it) and its cost: median wall time of R runs after W warm-ups, counters and\n"
        "peak memory, each setting measured in its own process. Then the Pareto front and the\n"
        "cheapest method reaching a target error. See docs/bench.md.",
        options, "Exit status: 0 done, 1 solver or other failure, 2 bad input.\n");
    return exit_ok;
  }
  // 1. Every flag, the problem and the reference file: bad input writes nothing.
  BenchRequest request = read_request(parse_options(options, invocation.args));
  const Problem problem = build_problem(request.problem);
  const std::optional<ReferenceSolution> file_reference = resolve_reference(
      problem, request.reference_given, request.study.reference, request.reference_file);
  if (!request.plot.empty()) {  // is the place writable? (checked before any work)
    AtomicFile probe(request.plot, "--plot");
  }
  // 2. The study, then the report.
  const WorkPrecisionResult result =
      run_work_precision(problem, request.study, file_reference ? &*file_reference : nullptr);
  const nlohmann::json json = bench_json(request, result, problem, invocation.argv);
  switch (request.format) {
    case BenchFormat::json:
      std::cout << json.dump(2) << '\n';
      break;
    case BenchFormat::csv:
      print_csv(std::cout, result);
      break;
    case BenchFormat::table:
      print_table(std::cout, json, result);
      break;
  }
  std::cout.flush();
  if (request.format != BenchFormat::table)
    for (const auto& w : result.warnings) std::cerr << "ordo bench: warning: " << w << '\n';
  if (!request.plot.empty()) {
    draw_plot(json, request.plot, plot_work_precision_script);
    if (request.format == BenchFormat::table) std::cout << "plot       " << request.plot << '\n';
  }
  return exit_ok;
}

}  // namespace ordo::cli
