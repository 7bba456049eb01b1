// SPDX-License-Identifier: BSD-3-Clause
// `ordo methods`: prints the method registry (ordo::methods()) as an aligned table or as JSON, so
// that no one has to remember method names.
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "ordo/methods/registry.hpp"

namespace po = boost::program_options;

namespace ordo::cli {
namespace {

std::string join(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

std::vector<std::string> needs(const MethodInfo& info) {
  std::vector<std::string> out;
  if (info.needs_second_order) out.emplace_back("second-order");
  if (info.needs_split) out.emplace_back("split");
  if (info.needs_jacobian) out.emplace_back("jacobian");
  if (info.needs_distance_constraints) out.emplace_back("springs");
  return out;
}

std::vector<std::string> linsol_names(const MethodInfo& info) {
  std::vector<std::string> out;
  for (LinearSolver l : info.linsols) out.emplace_back(to_string(l));
  return out;
}

/// The method options (flags) a method takes beyond its step or tolerances.
std::vector<std::string> takes(const MethodInfo& info) {
  std::vector<std::string> out;
  if (!info.linsols.empty()) out.insert(out.end(), {"linsol", "ordering"});
  if (info.takes_newton) out.emplace_back("newton");
  if (info.takes_table) out.emplace_back("table");
  if (info.takes_max_order) out.emplace_back("max-order");
  if (info.takes_substeps) out.emplace_back("substeps");
  if (info.provider == Provider::sundials) out.emplace_back("nvector");
  return out;
}

nlohmann::json methods_json() {
  nlohmann::json list = nlohmann::json::array();
  for (const MethodInfo& info : methods())
    list.push_back({{"name", info.name},
                    {"provider", to_string(info.provider)},
                    {"kind", std::string(to_string(info.kind))},
                    {"adaptive", info.adaptive},
                    {"order", info.order},
                    {"dense_output_order", info.dense_output_order},
                    {"stages", info.stages},
                    {"fsal", info.fsal},
                    {"needs_second_order", info.needs_second_order},
                    {"needs_split", info.needs_split},
                    {"needs_jacobian", info.needs_jacobian},
                    {"needs_distance_constraints", info.needs_distance_constraints},
                    {"linsols", linsol_names(info)},
                    {"takes", takes(info)},
                    {"description", info.description}});
  return {{"methods", std::move(list)}};
}

void print_methods_table(std::ostream& out) {
  std::vector<std::vector<std::string>> rows = {
      {"name", "provider", "kind", "step", "order", "dense", "needs", "linsols", "description"}};
  for (const MethodInfo& info : methods()) {
    const auto n = needs(info);
    rows.push_back({info.name, std::string(to_string(info.provider)),
                    std::string(to_string(info.kind)), info.adaptive ? "adaptive" : "fixed",
                    std::to_string(info.order), std::to_string(info.dense_output_order),
                    n.empty() ? "-" : join(n, ","),
                    info.linsols.empty() ? "-" : join(linsol_names(info), ","), info.description});
  }
  std::vector<std::size_t> width(rows.front().size(), 0);
  for (const auto& row : rows)
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      line += row[c];
      if (c + 1 < row.size()) line += std::string(width[c] + 2 - row[c].size(), ' ');
    }
    out << line << '\n';
  }
}

}  // namespace

int cmd_methods(const Invocation& invocation) {
  po::options_description options("Options", 100);
  options.add_options()  //
      ("format", po::value<std::string>()->value_name("table|json")->default_value("table"),
       "output format")  //
      ("help", "print this help");
  if (wants_help(invocation.args)) {
    print_help(std::cout, "ordo methods [--format table|json]",
               "Lists every registered method: name (the --method of `ordo run`), provider\n"
               "(ordo or sundials), kind (explicit, implicit, imex), fixed or adaptive step\n"
               "(fixed-step methods take --dt, adaptive ones --rtol/--atol), order, what the\n"
               "method needs of the system (second-order structure, an explicit/implicit\n"
               "split), the linear solvers it accepts (--linsol) and a description.",
               options);
    return exit_ok;
  }
  const auto vm = parse_options(options, invocation.args);
  const Format format = parse_format(vm["format"].as<std::string>());
  if (format == Format::json)
    std::cout << methods_json().dump(2) << '\n';
  else
    print_methods_table(std::cout);
  return exit_ok;
}

}  // namespace ordo::cli
