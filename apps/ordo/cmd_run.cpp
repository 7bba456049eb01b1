// SPDX-License-Identifier: BSD-3-Clause
// `ordo run`: integrates one problem (built-in or scene file) with one registered method, writes
// the trajectory as CSV with a JSON metadata sidecar when asked, and prints a summary. Every flag
// is validated before any work; the numerics are all the library's.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "method_options.hpp"
#include "ordo/core/errors.hpp"
#include "ordo/core/interrupt.hpp"
#include "ordo/integrate/run.hpp"
#include "ordo/methods/registry.hpp"
#include "problem_options.hpp"
#include "provenance.hpp"
#include "run_output.hpp"
#include "run_summary.hpp"
#include "scene_outputs.hpp"
#include "trajectory_csv.hpp"

namespace po = boost::program_options;

namespace ordo::cli {
namespace {

/// Everything the command line asks for, validated.
struct RunRequest {
  ProblemSpec problem;
  const MethodInfo* method = nullptr;
  IntegratorOptions options;
  RunOptions run_options;
  AtolInput atol;  ///< --atol / --atol-file, put into options once the problem is known
  std::optional<Real> t_end;
  std::string t_end_text;
  std::optional<std::string> out;     ///< --out's path, when given
  std::optional<std::string> events;  ///< --events' path, when given
  OutputTimesRequest times;
  std::int64_t every = 1;
  SceneOutputFlags scene_outputs;  ///< --vtk, --snapshot, --snapshot-times
  Format format = Format::table;
};

po::options_description run_options_description() {
  const IntegratorOptions defaults;
  const std::string rtol_help =
      "relative tolerance of an adaptive method (default " + table_number(defaults.rtol) + ")";
  const std::string atol_help =
      "absolute tolerance of an adaptive method: one value, or one per component A1,A2,... "
      "(default: the problem's recommendation if it has one, else " +
      table_number(defaults.atol) + ")";
  const std::string max_steps_help =
      "budget of accepted + failed steps (default " + std::to_string(defaults.max_steps) + ")";
  po::options_description options("Options", 100);
  add_problem_options(options);
  options.add_options()                                                                       //
      ("method", po::value<std::string>()->value_name("NAME"),                                //
       "method from the registry (see `ordo methods`)")                                       //
      ("dt", po::value<std::string>()->value_name("H"),                                       //
       "fixed step size (fixed-step methods: required; adaptive: rejected)")                  //
      ("rtol", po::value<std::string>()->value_name("R"), rtol_help.c_str())                  //
      ("atol", po::value<std::string>()->value_name("A"), atol_help.c_str())                  //
      ("atol-file", po::value<std::string>()->value_name("FILE"),                             //
       "one absolute tolerance per component, from FILE (blank- or line-separated)")          //
      ("t-end", po::value<std::string>()->value_name("T"),                                    //
       "end time (default: the problem's)")                                                   //
      ("max-steps", po::value<std::string>()->value_name("N"), max_steps_help.c_str())        //
      ("out", po::value<std::string>()->value_name("FILE.csv"),                               //
       "write the trajectory to FILE.csv, its metadata to FILE.csv.json")                     //
      ("times", po::value<std::string>()->value_name("T0:T1:N|T1,T2,..|steps"),               //
       "output times, from the dense output without changing the steps (default with "        //
       "--out: 501 equally spaced times over the run; steps: every accepted step)")           //
      ("times-file", po::value<std::string>()->value_name("FILE"),                            //
       "output times read from FILE (blank-, comma- or line-separated, increasing)")          //
      ("every", po::value<std::string>()->value_name("K"),                                    //
       "with --out/--vtk: every K-th accepted step (implies --times steps), plus first and "  //
       "last")                                                                                //
      ("events", po::value<std::string>()->value_name("FILE.csv"),                            //
       "write the events found (time, index, name, direction, state) to FILE.csv")            //
      ("format", po::value<std::string>()->value_name("table|json")->default_value("table"),
       "summary format")  //
      ("help", "print this help");
  add_scene_output_options(options);
  add_method_options(options);
  return options;
}

std::string help_epilogue() {
  std::string text = "Problems (parameters: docs/problems.md):";
  std::size_t column = text.size();
  for (const auto& name : problem_names()) {
    if (column + 1 + name.size() > 96) {
      text += "\n ";
      column = 1;
    }
    text += ' ';
    text += name;
    column += 1 + name.size();
  }
  return text +
         "\nPlugin systems: --system LIB.so (`ordo problems --system LIB.so` lists them).\n"
         "Methods: `ordo methods`.\n"
         "Exit status: 0 done, 1 solver or other failure, 2 bad input, 3 diverged, 130 "
         "interrupted.\n";
}

RunRequest read_request(const po::variables_map& vm) {
  RunRequest r;
  r.format = parse_format(vm["format"].as<std::string>());
  r.problem = read_problem_spec(vm);

  const auto method = option_value(vm, "method");
  if (!method) throw InputError("--method: required (see `ordo methods`)");
  try {
    r.method = &method_info(*method);
  } catch (const OptionError& e) {
    throw InputError("--method: " + e.message());
  }
  const MethodInfo& info = *r.method;

  const auto dt = option_value(vm, "dt");
  const auto rtol = option_value(vm, "rtol");
  r.atol = read_atol(vm, "atol", "atol-file");
  if (info.adaptive) {
    if (dt)
      throw InputError("--dt: " + info.name +
                       " is adaptive; give --rtol/--atol instead of a fixed step");
    if (rtol) {
      r.options.rtol = parse_real("--rtol", *rtol);
      if (!(r.options.rtol > 0)) reject("--rtol", "must be > 0", *rtol);
    }
  } else {
    if (rtol || r.atol.given())
      throw InputError((rtol ? std::string("--rtol") : r.atol.flag) + ": " + info.name +
                       " is a fixed-step method; give --dt instead of tolerances");
    if (!dt) throw InputError("--dt: required by the fixed-step method " + info.name);
    r.options.h = parse_real("--dt", *dt);
    if (!(r.options.h > 0)) reject("--dt", "must be > 0", *dt);
  }

  read_method_options(vm, r.options);
  if (const auto max_steps = option_value(vm, "max-steps")) {
    r.options.max_steps = parse_integer("--max-steps", *max_steps);
    if (r.options.max_steps < 1) reject("--max-steps", "must be >= 1", *max_steps);
  }
  if (const auto t_end = option_value(vm, "t-end")) {
    r.t_end = parse_real("--t-end", *t_end);
    r.t_end_text = *t_end;
  }
  if (const auto out = option_value(vm, "out")) {  // the path is checked by OutputPlan
    r.out = *out;
  }
  r.times = read_output_times(vm);
  r.scene_outputs = read_scene_output_flags(vm);
  if (const auto every = option_value(vm, "every")) {
    if (!r.out && !r.scene_outputs.vtk) throw InputError("--every: only with --out or --vtk");
    r.every = parse_integer("--every", *every);
    if (r.every < 1) reject("--every", "must be >= 1", *every);
    if (!r.times.every_step && (option_value(vm, "times") || option_value(vm, "times-file")))
      throw InputError("--every: only with --times steps (it thins the steps, not given times)");
    r.times.every_step = true;
  }
  if (const auto events = option_value(vm, "events")) r.events = *events;
  check_options(info, r.options);  // OptionError naming the field: run_guarded names the flag
  return r;
}

/// Checks what can only be checked once the problem exists.
void check_against_problem(const RunRequest& r, const Problem& problem) {
  const MethodInfo& info = *r.method;
  if (r.t_end && !(*r.t_end > problem.t0))
    reject("--t-end", "must be > t0 = " + table_number(problem.t0), r.t_end_text);
  std::string why;
  if (!applies_to(info, *problem.system, &why)) throw InputError("--method: " + why);
  if (r.events && !problem.events)
    throw InputError("--events: " + problem.name + " declares no events");
}

/// The rows --out will write, when known before the run (-1: every step of an adaptive method).
std::int64_t expected_rows(const RunRequest& r, const Problem& problem) {
  if (!r.run_options.output_times.empty())
    return static_cast<std::int64_t>(r.run_options.output_times.size());
  if (r.method->adaptive) return -1;
  const double steps = std::ceil((problem.t_end - problem.t0) / r.options.h);
  return static_cast<std::int64_t>(std::min(steps, 9e18) / static_cast<double>(r.every)) + 2;
}

/// Checks for an interrupt at every observed state (throws ordo::Interrupted), and forwards to
/// the CSV writer and the scene outputs if there are any: the files see the file times (all
/// states when there are none: every step), the snapshot every state (its times among them).
class RunObserver final : public Observer {
 public:
  RunObserver(TrajectoryCsv* csv, SceneOutputs* scene, const std::vector<Real>& file_times)
      : csv_(csv), scene_(scene), file_times_(file_times) {}
  bool observe(std::int64_t step, Real t, const Vector& y) override {
    throw_if_interrupted();
    bool to_files = file_times_.empty();
    if (!to_files && next_ < file_times_.size() && file_times_[next_] == t) {
      to_files = true;
      ++next_;
    }
    if (csv_ && to_files) csv_->observe(step, t, y);
    if (scene_) scene_->observe(step, t, y, to_files);
    return true;
  }

 private:
  TrajectoryCsv* csv_;
  SceneOutputs* scene_;
  const std::vector<Real>& file_times_;
  std::size_t next_ = 0;
};

/// The union of two increasing lists of times, increasing.
std::vector<Real> merged_times(const std::vector<Real>& a, const std::vector<Real>& b) {
  std::vector<Real> all;
  std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(all));
  return all;
}

/// The linear solver the integrator reports it uses ("none" for a method without one).
std::string resolved_linsol(const nlohmann::json& provenance) {
  const nlohmann::json& settings = provenance["methods"][0]["settings"];
  return settings.contains("linsol") ? settings["linsol"].get<std::string>() : "none";
}

nlohmann::json metadata(const RunRequest& r, const Problem& problem, const RunSummary& summary,
                        const RunResult& result, std::int64_t rows, nlohmann::json provenance) {
  const IntegratorOptions& o = r.options;
  nlohmann::json meta;
  nlohmann::json overrides = nlohmann::json::object();
  for (const auto& [key, value] : r.problem.params) overrides[key] = value;
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [key, value] : problem.params) params[key] = json_number(value);
  meta["csv"] = {{"file", r.out.value_or("")},
                 {"columns", problem.system->size() + 1},
                 {"rows", rows},
                 {"every", r.every},
                 {"times", r.run_options.output_times.empty() ? "steps" : "output times"},
                 {"interpolated_rows", result.interpolated}};
  if (problem.events) meta["events"] = events_json(result.events, problem);
  meta["method"] = {{"name", r.method->name},
                    {"provider", to_string(r.method->provider)},
                    {"kind", std::string(to_string(r.method->kind))},
                    {"adaptive", r.method->adaptive},
                    {"order", r.method->order}};
  meta["integrator_options"] = {{"h", json_number(o.h)},         {"rtol", json_number(o.rtol)},
                                {"atol", json_number(o.atol)},   {"h_init", json_number(o.h_init)},
                                {"h_max", json_number(o.h_max)}, {"max_steps", o.max_steps}};
  meta["integrator_options"].update(method_options_json(o));
  meta["integrator_options"]["linsol"] = resolved_linsol(provenance);
  meta["run_options"] = {{"divergence_factor", json_number(r.run_options.divergence_factor)}};
  meta["problem"] = {{"name", problem.name},
                     {"source", !r.problem.scene.empty()    ? "scene"
                                : !r.problem.system.empty() ? "system"
                                                            : "built-in"},
                     {"scene_file", r.problem.scene.empty() ? nlohmann::json(nullptr)
                                                            : nlohmann::json(r.problem.scene)},
                     {"system_file", r.problem.system.empty() ? nlohmann::json(nullptr)
                                                              : nlohmann::json(r.problem.system)},
                     {"size", problem.system->size()},
                     {"t0", json_number(problem.t0)},
                     {"t_end", json_number(problem.t_end)},
                     {"params", std::move(params)},
                     {"param_overrides", std::move(overrides)}};
  meta["summary"] = to_json(summary);
  meta["message"] =
      result.message.empty() ? nlohmann::json(nullptr) : nlohmann::json(result.message);
  meta["provenance"] = std::move(provenance);
  return meta;
}

}  // namespace

int cmd_run(const Invocation& invocation) {
  const po::options_description options = run_options_description();
  if (wants_help(invocation.args)) {
    print_help(
        std::cout,
        "ordo run (--problem NAME [--param k=v ...] | --scene FILE | --system LIB.so ...) "
        "--method M\n"
        "           (--dt H | [--rtol R] [--atol A|A1,A2,...|--atol-file FILE])\n"
        "           [--t-end T] [--max-steps N]\n"
        "           [--linsol L] [--ordering amd|colamd] [--table NAME] [--max-order K]\n"
        "           [--newton-tol TOL] [--newton-max-iterations N] ...\n"
        "           [--out FILE.csv] [--vtk DIR] [--times T0:T1:N|T1,T2,..|steps |\n"
        "            --times-file FILE] [--every K] [--events FILE.csv]\n"
        "           [--snapshot FILE.png [--snapshot-times T1,T2,...]] [--format table|json]",
        "Integrates one problem with one method from t0 to t_end and prints a summary:\n"
        "the work counters, the final error where the problem has an exact solution,\n"
        "the energy drift E(t_end) - E(t0) where the system has an energy, the drift\n"
        "|I(t_end) - I(t0)| of each invariant the problem declares (momenta), and the\n"
        "events the problem declares (docs/output_and_events.md).",
        options, help_epilogue());
    return exit_ok;
  }

  // 1. Every flag and output path, before any work.
  RunRequest request = read_request(parse_options(options, invocation.args));
  const MethodInfo& info = *request.method;
  OutputPlan plan;
  add_problem_inputs(plan, request.problem);
  std::optional<OutputTarget> csv_target, meta_target, events_target;
  if (request.out) {
    csv_target = plan.add_output("--out", *request.out);
    meta_target = sidecar_target(plan, *csv_target);  // none for a device such as /dev/null
  }
  if (request.events) events_target = plan.add_output("--events", *request.events);
  SceneOutputPlan scene_plan = plan_scene_outputs(request.scene_outputs, plan);

  // 2. The problem and the integrator (the library validates parameters and options).
  Problem problem = build_problem(request.problem);
  check_against_problem(request, problem);
  if (info.adaptive) {
    apply_atol(request.atol, problem, request.options);  // a list sized against the state
    request.options.validate();
  }
  if (request.t_end) problem.t_end = *request.t_end;
  std::optional<SceneOutputs> scene_outputs;  // refuses a problem that is not a scene
  if (request.scene_outputs.any())
    scene_outputs.emplace(std::move(scene_plan), problem, request.every);
  const bool writes_trajectory = request.out || request.scene_outputs.vtk;
  if (writes_trajectory || request.times.from || !request.times.listed.empty())
    request.run_options.output_times =
        resolve_output_times(request.times, problem.t0, problem.t_end);
  // The snapshot's times join the run's output times; only the requested ones reach the files.
  std::vector<Real> file_times = request.run_options.output_times;
  if (scene_outputs)
    request.run_options.output_times =
        merged_times(request.run_options.output_times, scene_outputs->snapshot_times());
  request.run_options.events = problem.events.get();
  const std::unique_ptr<Integrator> integrator = make_integrator(info.name, request.options);
  if (request.out) {
    const std::string warning =
        output_size_warning(expected_rows(request, problem), problem.system->size(), request.every);
    if (!warning.empty()) std::cerr << warning << '\n';
  }

  // 3. Output files, written under temporary names until the run is over.
  std::optional<AtomicFile> csv_file, meta_file;
  std::optional<TrajectoryCsv> csv;
  if (csv_target) {
    csv_file.emplace(*csv_target);
    if (meta_target) meta_file.emplace(*meta_target);
    csv.emplace(csv_file->get(), state_columns(problem), request.every);
  }

  // 4. The run.
  // An interrupt unwinds: no file is committed.
  RunObserver observer(csv ? &*csv : nullptr, scene_outputs ? &*scene_outputs : nullptr,
                       file_times);
  integrator->init(*problem.system, problem.t0, problem.y0);
  const RunResult result = run_to(*integrator, problem.t_end, &observer, request.run_options);

  // 5. Summary (through library calls only).
  RunSummary summary;
  summary.method = info.name;
  summary.problem = problem.name;
  summary.stats = integrator->stats();
  summary.t_end = result.t;
  summary.diverged = result.diverged;
  summary.params = problem.params;
  summary.invariant_drifts =
      invariant_drifts(problem, result.t, result.diverged ? nullptr : &integrator->state());
  if (!result.diverged) {
    const Vector& y_end = integrator->state();
    if (problem.exact) {
      Vector y_exact(problem.system->size());
      problem.exact->exact(result.t, y_exact);
      summary.error = measure_error(problem, y_end, y_exact);
    }
    if (problem.system->has_energy())
      summary.energy_drift =
          problem.system->energy(result.t, y_end) - problem.system->energy(problem.t0, problem.y0);
  }

  // 6. Commit the files, then report.
  nlohmann::json provenance = provenance_json(
      invocation.argv,
      nlohmann::json::array({method_settings_json(info.name, integrator->settings())}));
  if (events_target) {
    AtomicFile events_file(*events_target);
    write_events_csv(events_file.get(), result.events, problem, state_columns(problem));
    events_file.commit();
  }
  if (scene_outputs) scene_outputs->finish();
  if (csv) {
    csv->finish();
    const std::string meta =
        metadata(request, problem, summary, result, csv->rows(), provenance).dump(2) + "\n";
    if (meta_file) std::fputs(meta.c_str(), meta_file->get());
    csv_file->commit();
    if (meta_file) meta_file->commit();
  }
  if (request.format == Format::json) {
    nlohmann::json json = to_json(summary);
    if (problem.events) json["events"] = events_json(result.events, problem);
    json["provenance"] = std::move(provenance);
    std::cout << json.dump(2) << '\n';
  } else {
    print_table(std::cout, summary);
    std::cout << events_table(result.events, problem);
  }
  std::cout.flush();
  if (result.diverged) {
    std::cerr << "ordo run: " << result.message << '\n';
    return exit_diverged;
  }
  return exit_ok;
}

}  // namespace ordo::cli
