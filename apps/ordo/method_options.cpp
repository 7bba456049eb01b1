// SPDX-License-Identifier: BSD-3-Clause
// The one reader of the method options, shared by run, converge, bench and stability.
#include "method_options.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "cli.hpp"
#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"

namespace po = boost::program_options;

namespace ordo::cli {
namespace {

/// Re-raises the library's OptionError from a parser as an InputError naming the flag.
template <class F>
auto parsed(const char* flag, F&& parse) {
  try {
    return parse();
  } catch (const OptionError& e) {
    throw InputError(std::string(flag) + ": " + e.message());
  }
}

/// A number >= 0 of an atol list or file; otherwise InputError "<where>: ...".
Real atol_value(const std::string& where, const std::string& text) {
  const Real value = parse_real(where, text);
  if (!(value >= 0)) reject(where, "must be >= 0", text);
  return value;
}

/// The numbers of an atol file, each checked, errors naming FILE:LINE:COLUMN.
std::vector<Real> read_atol_file(const std::string& flag, const std::string& path) {
  return read_number_file(flag, path, atol_value);
}

}  // namespace

AtolInput read_atol(const po::variables_map& vm, const char* name, const char* file_name) {
  const std::string flag = std::string("--") + name;
  const auto list = option_value(vm, name);
  const auto file = file_name ? option_value(vm, file_name) : std::nullopt;
  if (list && file) throw InputError(flag + ": give it or --" + file_name + ", not both");
  AtolInput atol;
  if (list) {
    atol.flag = flag;
    for (const std::string& item : split_list(flag, *list))
      atol.values.push_back(atol_value(flag, item));
  } else if (file) {
    atol.flag = std::string("--") + file_name;
    atol.values = read_atol_file(atol.flag, *file);
  }
  return atol;
}

Vector atol_for(const AtolInput& atol, const Problem& problem) {
  const Index n = problem.y0.size();
  if (!atol.given()) return problem.default_atol;
  if (atol.values.size() == 1) return Vector::Constant(n, atol.values.front());
  if (static_cast<Index>(atol.values.size()) != n)
    throw InputError(atol.flag + ": has " + std::to_string(atol.values.size()) +
                     " values, the state of " + problem.name + " has " + std::to_string(n) +
                     " components");
  return Eigen::Map<const Vector>(atol.values.data(), n);
}

void apply_atol(const AtolInput& atol, const Problem& problem, IntegratorOptions& options) {
  if (atol.values.size() == 1) {
    options.atol = atol.values.front();
    return;
  }
  options.atol_components = atol_for(atol, problem);
}

void apply_atol_ratio(const AtolInput& ratio, const Problem& problem, Real& atol_ratio,
                      Vector& atol_ratios) {
  if (ratio.values.size() == 1) {
    atol_ratio = ratio.values.front();
    return;
  }
  atol_ratios = atol_for(ratio, problem);
  if (!ratio.given() && atol_ratios.size() > 0) {
    const Real largest = atol_ratios.maxCoeff();
    atol_ratios = largest > 0 ? Vector(atol_ratios / largest) : Vector();
  }
}

std::string scd_text(Real scd) {
  if (std::isnan(scd)) return "-";
  if (std::isinf(scd)) return scd > 0 ? "inf" : "-inf";
  return format_fixed(scd, 1);
}

void add_method_options(po::options_description& options) {
  const NewtonOptions newton;
  const auto text = [](const char* name) { return po::value<std::string>()->value_name(name); };
  const std::string tol =
      "hand-written implicit methods: Newton stops when |dy| <= TOL (1 + |y|) "
      "(default " +
      table_number(newton.tol) + ")";
  const std::string iters =
      "hand-written implicit methods: Newton iterations before a step "
      "fails (default " +
      std::to_string(newton.max_iterations) + ")";
  const std::string setup =
      "hand-written implicit methods: iterations on one Newton matrix "
      "(default " +
      std::to_string(newton.iterations_per_setup) + ")";
  const std::string theta =
      "hand-written implicit methods: a new Newton matrix when the "
      "contraction exceeds THETA (default " +
      table_number(newton.max_contraction) + ")";
  options.add_options()         //
      ("linsol", text("NAME"),  //
       "linear solver of implicit methods: dense, band, klu, gmres, reduced-klu, reduced-cg "
       "(`ordo methods` lists each method's)")                                                    //
      ("ordering", text("amd|colamd"), "KLU's fill-reducing ordering (default amd)")              //
      ("table", text("NAME"), "ARKODE Butcher table (arkode-erk, arkode-dirk)")                   //
      ("max-order", text("K"), "largest order of cvode-bdf (1-5) or cvode-adams (1-12)")          //
      ("substeps", text("N"), "xpbd: substeps per step, one constraint sweep each (default 10)")  //
      ("nvector", text("ordo|serial"),
       "SUNDIALS methods' vectors: ordo's own (default) or NVECTOR_SERIAL, for runs that must "
       "match a raw SUNDIALS program to the bit")                                        //
      ("newton-tol", text("TOL"), tol.c_str())                                           //
      ("newton-max-iterations", text("N"), iters.c_str())                                //
      ("newton-iterations-per-setup", text("N"), setup.c_str())                          //
      ("newton-max-contraction", text("THETA"), theta.c_str())                           //
      ("h-min", text("H"), "SUNDIALS methods: the smallest step (min_step; default 0)")  //
      ("max-err-test-fails", text("N"),
       "SUNDIALS methods: error-test failures per step (default 7)")  //
      ("max-conv-fails", text("N"),
       "implicit SUNDIALS methods: convergence failures per step (default 10)")  //
      ("max-nonlin-iters", text("N"),
       "implicit SUNDIALS methods: Newton iterations per solve (default 3)")  //
      ("nonlin-conv-coef", text("C"),
       "implicit SUNDIALS methods: Newton's tolerance coefficient (default 0.1)")  //
      ("stab-lim-det", text("true|false"),
       "cvode-bdf: BDF stability-limit detection (default false)")  //
      ("controller", text("NAME"),
       "ARKODE: step controller pid, pi, i, explicit-gustafsson, implicit-gustafsson, "
       "imex-gustafsson (default: the stepper's, pi for arkode-erk, pid otherwise)")  //
      ("predictor", text("NAME"),
       "arkode-dirk, arkode-imex: implicit predictor trivial, maximum-order, variable-order, "
       "cutoff, bootstrap, minimum-correction (default trivial)")  //
      ("preconditioner", text("NAME"),
       "--linsol gmres: none, system (the system's own), block-jacobi (default none)")  //
      ("sundials", po::value<std::vector<std::string>>()->value_name("KEY=VALUE"),
       "any other SUNDIALS setting, keys as `settings` prints them (repeatable; several numbers "
       "separated by blanks)");
}

namespace {

/// The typed SUNDIALS options: --h-min ... --preconditioner.
void read_sundials_options(const po::variables_map& vm, SundialsOptions& s) {
  if (const auto v = option_value(vm, "h-min")) {
    s.h_min = parse_real("--h-min", *v);
    if (!(*s.h_min >= 0)) reject("--h-min", "must be >= 0", *v);
  }
  const auto count = [&](const char* name, const std::string& flag, std::optional<int>& out) {
    if (const auto v = option_value(vm, name)) out = parse_integer_in(flag, *v, 1, 1'000'000);
  };
  count("max-err-test-fails", "--max-err-test-fails", s.max_err_test_fails);
  count("max-conv-fails", "--max-conv-fails", s.max_conv_fails);
  count("max-nonlin-iters", "--max-nonlin-iters", s.max_nonlin_iters);
  if (const auto v = option_value(vm, "nonlin-conv-coef"))
    s.nonlin_conv_coef = parse_positive("--nonlin-conv-coef", *v);
  if (const auto v = option_value(vm, "stab-lim-det")) {
    if (*v != "true" && *v != "false") reject("--stab-lim-det", "must be true or false", *v);
    s.stab_lim_det = *v == "true";
  }
  if (const auto v = option_value(vm, "controller"))
    s.controller = parsed("--controller", [&] { return parse_adaptivity_controller(*v); });
  if (const auto v = option_value(vm, "predictor"))
    s.predictor = parsed("--predictor", [&] { return parse_implicit_predictor(*v); });
  if (const auto v = option_value(vm, "preconditioner"))
    s.preconditioner = parsed("--preconditioner", [&] { return parse_preconditioner(*v); });
  if (!vm.count("sundials")) return;
  for (const std::string& item : vm["sundials"].as<std::vector<std::string>>()) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
      reject("--sundials", "must be KEY=VALUE", item);
    s.settings.emplace_back(item.substr(0, eq), item.substr(eq + 1));
  }
}

}  // namespace

void read_method_options(const po::variables_map& vm, IntegratorOptions& options) {
  read_sundials_options(vm, options.sundials);
  if (const auto v = option_value(vm, "linsol"))
    options.linsol = parsed("--linsol", [&] { return parse_linear_solver(*v); });
  if (const auto v = option_value(vm, "ordering"))
    options.ordering = parsed("--ordering", [&] { return parse_klu_ordering(*v); });
  if (const auto v = option_value(vm, "table")) {
    if (v->empty()) reject("--table", "must name an ARKODE Butcher table", *v);
    options.table = *v;  // the method checks the name against ARKODE's tables
  }
  if (const auto v = option_value(vm, "nvector"))
    options.nvector = parsed("--nvector", [&] { return parse_nvector_kind(*v); });
  if (const auto v = option_value(vm, "max-order"))
    options.max_order = parse_integer_in("--max-order", *v, 1, 12);  // each method's range: library
  if (const auto v = option_value(vm, "substeps"))
    options.substeps = parse_integer_in("--substeps", *v, 1, 1'000'000);
  if (const auto v = option_value(vm, "newton-tol")) {
    options.newton.tol = parse_real("--newton-tol", *v);
    if (!(options.newton.tol > 0)) reject("--newton-tol", "must be > 0", *v);
  }
  if (const auto v = option_value(vm, "newton-max-iterations"))
    options.newton.max_iterations = parse_integer_in("--newton-max-iterations", *v, 1, 1000);
  if (const auto v = option_value(vm, "newton-iterations-per-setup"))
    options.newton.iterations_per_setup =
        parse_integer_in("--newton-iterations-per-setup", *v, 1, 1000);
  if (const auto v = option_value(vm, "newton-max-contraction")) {
    options.newton.max_contraction = parse_real("--newton-max-contraction", *v);
    if (!(options.newton.max_contraction > 0 && options.newton.max_contraction < 1))
      reject("--newton-max-contraction", "must be in (0, 1)", *v);
  }
}

namespace {

/// The typed SUNDIALS options (null: unset, the settings table's value) and the pass-through.
nlohmann::json sundials_options_json(const SundialsOptions& s) {
  const auto optional = [](const auto& v, auto&& as_json) {
    return v ? as_json(*v) : nlohmann::json();
  };
  const auto number = [](Real x) { return json_number(x); };
  const auto integer = [](int x) { return nlohmann::json(x); };
  nlohmann::json settings = nlohmann::json::object();
  for (const auto& [key, value] : s.settings) settings[key] = value;
  return {
      {"h_min", optional(s.h_min, number)},
      {"max_err_test_fails", optional(s.max_err_test_fails, integer)},
      {"max_conv_fails", optional(s.max_conv_fails, integer)},
      {"max_nonlin_iters", optional(s.max_nonlin_iters, integer)},
      {"nonlin_conv_coef", optional(s.nonlin_conv_coef, number)},
      {"stab_lim_det", optional(s.stab_lim_det, [](bool b) { return nlohmann::json(b); })},
      {"controller", optional(s.controller, [](auto c) { return nlohmann::json(to_string(c)); })},
      {"predictor", optional(s.predictor, [](auto p) { return nlohmann::json(to_string(p)); })},
      {"preconditioner", to_string(s.preconditioner)},
      {"settings", settings}};
}

}  // namespace

nlohmann::json method_options_json(const IntegratorOptions& o) {
  return {
      {"linsol", to_string(o.linsol)},
      {"ordering", o.ordering ? nlohmann::json(to_string(*o.ordering)) : nlohmann::json()},
      {"table", o.table},
      {"max_order", o.max_order},
      {"substeps", o.substeps},
      {"nvector", to_string(o.nvector)},
      {"atol_components", std::vector<Real>(o.atol_components.begin(), o.atol_components.end())},
      {"newton",
       {{"tol", json_number(o.newton.tol)},
        {"max_iterations", o.newton.max_iterations},
        {"iterations_per_setup", o.newton.iterations_per_setup},
        {"max_contraction", json_number(o.newton.max_contraction)}}},
      {"sundials", sundials_options_json(o.sundials)}};
}

std::string flag_of_field(std::string_view field, std::string_view command) {
  if (field == "h") return "--dt";
  if (field.rfind("params.", 0) == 0) return "--param " + std::string(field.substr(7));
  // Study fields without a flag of their own name: the sweeps' steps and tolerances are given
  // as --dt0 (with --levels, --refine, or as --dts) and --rtol0 (with --levels, --tol-refine) by
  // converge, as --dts and --tols by bench.
  struct Alias {
    std::string_view command, field, flag;
  };
  static constexpr Alias aliases[] = {
      {"converge", "steps", "--dt0"},    {"converge", "tolerances", "--rtol0"},
      {"bench", "steps", "--dts"},       {"bench", "tolerances", "--tols"},
      {"bench", "budget_s", "--budget"}, {"bench", "target_errors", "--sweep-errors"},
      {"", "sweeps", "--sweep"},         {"", "sundials.settings", "--sundials"}};
  for (const Alias& a : aliases)
    if (a.field == field && (a.command.empty() || a.command == command)) return std::string(a.flag);
  // The typed SUNDIALS options have flags of their own names: sundials.h_min is --h-min.
  if (field.rfind("sundials.", 0) == 0) field.remove_prefix(9);
  std::string flag = "--";
  for (char c : field) flag += (c == '.' || c == '_') ? '-' : c;
  return flag;
}

}  // namespace ordo::cli
