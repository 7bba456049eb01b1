// SPDX-License-Identifier: BSD-3-Clause
// Shared pieces of the `ordo` tool's commands: error guard, option parsing, value parsing and
// number formatting.
#include "cli.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <new>

#include "interruption.hpp"
#include "method_options.hpp"
#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"
#include "ordo/core/interrupt.hpp"

namespace po = boost::program_options;

namespace ordo::cli {
namespace {

/// Error messages are one line: newlines the library may have let through become "; ".
std::string one_line(std::string text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '\n' || c == '\r') {
      if (!out.empty() && out.back() != ' ') out += ';';
      out += ' ';
    } else {
      out += c;
    }
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == ';')) out.pop_back();
  return out;
}

int report(const std::string& command, const std::string& message, int status) {
  std::cerr << "ordo " << command << ": " << one_line(message) << '\n';
  return status;
}

/// The name of the hidden option that collects stray positional arguments.
constexpr const char* positional_name = "positional-arguments";

}  // namespace

int run_guarded(const std::string& command, const std::function<int()>& body) {
  // An error thrown while an interrupt is pending is the interrupt's doing (a library layer may
  // have wrapped ordo::Interrupted): it is reported as the interrupt.
  auto interrupted = [] {
    report_interrupt();
    return exit_interrupted;
  };
  try {
    const int status = body();
    return interrupt_requested() ? interrupted() : status;
  } catch (const Interrupted&) {
    return interrupted();
  } catch (...) {
    if (interrupt_requested()) return interrupted();
    return report_error(command);
  }
}

int report_error(const std::string& command) {
  try {
    throw;
  } catch (const OptionError& e) {  // the library names its field; the tool names the flag
    return report(command, flag_of_field(e.field(), command) + ": " + e.message(), exit_usage);
  } catch (const InputError& e) {
    return report(command, e.what(), exit_usage);
  } catch (const SolverError& e) {
    return report(command, e.what(), exit_failure);
  } catch (const std::bad_alloc&) {  // ordo's own allocations; OutOfMemory names its cause
    return report(command, "out of memory", exit_failure);
  } catch (const std::exception& e) {
    return report(command, e.what(), exit_failure);
  } catch (...) {
    return report(command, "unknown error", exit_failure);
  }
}

bool wants_help(const std::vector<std::string>& args) {
  for (const auto& a : args)
    if (a == "--help" || a == "-h") return true;
  return false;
}

po::variables_map parse_options(const po::options_description& options,
                                const std::vector<std::string>& args) {
  po::options_description all;
  all.add(options);
  all.add_options()(positional_name, po::value<std::vector<std::string>>());
  po::positional_options_description positional;
  positional.add(positional_name, -1);
  // Long options only: "--dt -1" then reads -1 as the value, and no abbreviation of an option
  // name is accepted silently.
  const int style = po::command_line_style::allow_long |
                    po::command_line_style::long_allow_adjacent |
                    po::command_line_style::long_allow_next;
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(args).options(all).positional(positional).style(style).run(),
              vm);
    po::notify(vm);
  } catch (const po::multiple_occurrences& e) {
    throw InputError(e.get_option_name() + ": given more than once");
  } catch (const po::unknown_option& e) {
    throw InputError(e.get_option_name() + ": unknown option (see --help)");
  } catch (const po::invalid_command_line_syntax& e) {
    if (e.kind() == po::invalid_syntax::missing_parameter)
      throw InputError(e.get_option_name() + ": needs a value");
    if (e.kind() == po::invalid_syntax::extra_parameter)
      throw InputError(e.get_option_name() + ": takes no value");
    throw InputError(e.what());
  } catch (const po::error& e) {
    throw InputError(e.what());
  }
  if (vm.count(positional_name)) {
    const auto& extra = vm[positional_name].as<std::vector<std::string>>();
    throw InputError("unexpected argument '" + extra.front() +
                     "' (options are long, e.g. --method; see --help)");
  }
  return vm;
}

Format parse_format(const std::string& text, bool csv) {
  if (text == "table") return Format::table;
  if (text == "json") return Format::json;
  if (csv && text == "csv") return Format::csv;
  reject("--format", csv ? "must be table, json or csv" : "must be table or json", text);
}

Real parse_positive(std::string_view flag, const std::string& text) {
  const Real v = parse_real(flag, text);
  if (!(v > 0)) reject(flag, "must be > 0", text);
  return v;
}

int parse_integer_in(std::string_view flag, const std::string& text, std::int64_t lo,
                     std::int64_t hi) {
  const std::int64_t v = parse_integer(flag, text);
  if (v < lo || v > hi)
    reject(flag, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
           text);
  return static_cast<int>(v);
}

void reject(std::string_view flag, std::string_view requirement, std::string_view text) {
  std::string msg(flag);
  msg += ": ";
  msg += requirement;
  msg += " (got ";
  msg += text.empty() ? std::string_view("an empty value") : text;
  msg += ')';
  throw InputError(msg);
}

Real parse_real(std::string_view flag, const std::string& text) {
  std::string_view s = text;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double value = 0;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, value);
  if (s.empty() || ec != std::errc() || ptr != end) reject(flag, "must be a number", text);
  if (!std::isfinite(value)) reject(flag, "must be a finite number", text);
  return value;
}

std::int64_t parse_integer(std::string_view flag, const std::string& text) {
  std::string_view s = text;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  std::int64_t value = 0;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, value);
  if (!s.empty() && ec == std::errc() && ptr == end) return value;
  // "1e6" is a common way to write a step budget: accept it when it is an integer.
  double real = 0;
  const auto [rptr, rec] = std::from_chars(s.data(), end, real);
  if (s.empty() || rec != std::errc() || rptr != end || !std::isfinite(real) ||
      real != std::trunc(real) || std::abs(real) > 9.0e18)
    reject(flag, "must be an integer", text);
  return static_cast<std::int64_t>(real);
}

nlohmann::json json_number(double value) {
  if (!std::isfinite(value)) return nullptr;
  return value;
}

std::string table_number(double value) { return format_measured(value, 6); }

std::string csv_number(double value) { return std::isfinite(value) ? format_exact(value) : ""; }

std::string shell_join(const std::vector<std::string>& argv) {
  std::string out;
  for (const auto& arg : argv) {
    if (!out.empty()) out += ' ';
    const bool plain = !arg.empty() && arg.find_first_not_of(
                                           "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                           "0123456789_@%+=:,./-") == std::string::npos;
    if (plain) {
      out += arg;
      continue;
    }
    out += '\'';
    for (char c : arg) {
      if (c == '\'')
        out += "'\\''";
      else
        out += c;
    }
    out += '\'';
  }
  return out;
}

void print_help(std::ostream& out, std::string_view usage, std::string_view description,
                const po::options_description& options, std::string_view epilogue) {
  out << "Usage: " << usage << "\n\n" << description << "\n\n" << options;
  if (!epilogue.empty()) out << '\n' << epilogue;
}

std::optional<std::string> option_value(const boost::program_options::variables_map& vm,
                                        const char* name) {
  if (!vm.count(name)) return std::nullopt;
  return vm[name].as<std::string>();
}

std::vector<ParameterSweep> read_sweeps(const po::variables_map& vm, bool scene_given) {
  if (!vm.count("sweep")) return {};
  if (scene_given)
    throw InputError("--sweep: only with --problem (a scene file has no parameters)");
  const boost::any& value = vm["sweep"].value();
  std::vector<std::string> texts;
  if (const auto* many = boost::any_cast<std::vector<std::string>>(&value))
    texts = *many;
  else
    texts.push_back(boost::any_cast<std::string>(value));
  std::vector<ParameterSweep> sweeps;
  for (const auto& text : texts) sweeps.push_back(parse_sweep(text));
  return sweeps;
}

std::vector<Real> read_number_file(
    const std::string& flag, const std::string& path,
    const std::function<Real(const std::string& where, const std::string& word)>& parse) {
  std::ifstream in(path);
  if (!in) throw InputError(flag + ": cannot read " + path);
  std::vector<Real> values;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string text = line.substr(0, line.find('#'));
    std::size_t end = 0;
    for (;;) {
      const std::size_t begin = text.find_first_not_of(" \t\r,", end);
      if (begin == std::string::npos) break;
      end = std::min(text.find_first_of(" \t\r,", begin), text.size());
      const std::string where =
          flag + ": " + path + ":" + std::to_string(number) + ":" + std::to_string(begin + 1);
      values.push_back(parse(where, text.substr(begin, end - begin)));
    }
  }
  if (in.bad()) throw InputError(flag + ": cannot read " + path);
  if (values.empty()) throw InputError(flag + ": " + path + " holds no number");
  return values;
}

std::vector<std::string> split_list(const std::string& flag, const std::string& text) {
  std::vector<std::string> items;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    items.push_back(text.substr(start, comma - start));
    if (items.back().empty())
      reject(flag, "must be a comma-separated list without empty items", text);
    if (comma == std::string::npos) return items;
    start = comma + 1;
  }
}

}  // namespace ordo::cli
