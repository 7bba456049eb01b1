// SPDX-License-Identifier: BSD-3-Clause
// Shared pieces of the `ordo` tool's commands: the invocation, exit statuses, the error guard that
// turns exceptions into one-line messages, strict parsing of option values, and number formatting
// that never prints NaN.
#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include "ordo/core/types.hpp"
#include "ordo/studies/parameter_sweep.hpp"

namespace ordo::cli {

/// Exit statuses of every command (docs/cli.md).
enum ExitStatus : int {
  exit_ok = 0,
  exit_failure = 1,       ///< a solver failure (SolverError) or any other runtime error
  exit_usage = 2,         ///< bad input: a flag, a parameter, a scene file (InputError)
  exit_diverged = 3,      ///< `ordo run`: the solution diverged
  exit_check_failed = 4,  ///< `ordo converge --check`: a verdict other than pass or exact
  exit_interrupted = 130  ///< stopped by SIGINT/SIGTERM; no output is left behind
};

/// One command's invocation: its name, its own arguments and the whole command line.
struct Invocation {
  std::string command;            ///< "run", "methods"
  std::vector<std::string> args;  ///< the arguments after the command name
  std::vector<std::string> argv;  ///< the full command line, argv[0] included
};

/// @brief Runs a command, mapping exceptions to a one-line message on stderr and a status.
/// - ordo::InputError -> "ordo <command>: <message>", exit_usage;
/// - ordo::SolverError and any other std::exception -> the same, exit_failure;
/// - ordo::Interrupted, or any error or return while an interrupt is pending ->
///   "ordo <command>: interrupted (SIGINT)", exit_interrupted (temporary files are gone by then:
///   their owners' destructors removed them while unwinding).
int run_guarded(const std::string& command, const std::function<int()>& body);
/// @brief Inside a catch block: prints the current exception as one line, returns its status.
int report_error(const std::string& command);

/// @brief True when args ask for help ("--help" or "-h" anywhere).
bool wants_help(const std::vector<std::string>& args);

/// @brief Parses long options only (no short options, no abbreviations, no positional
/// arguments). Every Boost.Program_options error becomes an ordo::InputError naming the flag.
boost::program_options::variables_map parse_options(
    const boost::program_options::options_description& options,
    const std::vector<std::string>& args);

/// @brief "table" or "json", and "csv" where the command writes CSV; anything else throws
/// InputError naming --format.
enum class Format { table, json, csv };
Format parse_format(const std::string& text, bool csv = false);

/// @brief A finite real number, the whole text consumed; otherwise InputError naming flag.
Real parse_real(std::string_view flag, const std::string& text);
/// @brief An integer (also accepted in exponent form if integral, "1e6"); otherwise InputError.
std::int64_t parse_integer(std::string_view flag, const std::string& text);
/// @brief A finite real number > 0; otherwise InputError "<flag>: must be > 0 (got ...)".
Real parse_positive(std::string_view flag, const std::string& text);
/// @brief An integer in [lo, hi]; otherwise InputError "<flag>: must be an integer in [lo, hi]".
int parse_integer_in(std::string_view flag, const std::string& text, std::int64_t lo,
                     std::int64_t hi);

/// The text of an option, or nothing when it was not given.
std::optional<std::string> option_value(const boost::program_options::variables_map& vm,
                                        const char* name);

/// The items of a comma-separated list; an empty list or an empty item is rejected naming flag.
std::vector<std::string> split_list(const std::string& flag, const std::string& text);
/// @brief The blank-separated words of a text file (a `#` starts a comment to the end of the
/// line), each turned into a number by parse(where, word) with where = "FLAG: PATH:LINE:COLUMN".
/// @throws InputError "FLAG: cannot read PATH", "FLAG: PATH holds no number", or parse's own.
std::vector<Real> read_number_file(
    const std::string& flag, const std::string& path,
    const std::function<Real(const std::string& where, const std::string& word)>& parse);

/// @brief The --sweep KEY=LO:HI:N values of a command, parsed by ordo::parse_sweep (an option
/// declared as std::string takes one sweep, as std::vector<std::string> repeats); none when
/// --sweep is not given.
/// @throws InputError "--sweep: only with --problem ..." when a scene file is given, or the
///         parser's "--sweep: ..." for a bad value
std::vector<ParameterSweep> read_sweeps(const boost::program_options::variables_map& vm,
                                        bool scene_given);

/// @brief Throws InputError "<flag>: <requirement> (got <text>)".
[[noreturn]] void reject(std::string_view flag, std::string_view requirement,
                         std::string_view text);

/// @brief A number for JSON: null when not finite (JSON has no NaN or infinity).
nlohmann::json json_number(double value);
/// @brief A number for tables, "%.6g", or "n/a" when not finite (ordo::format_measured).
std::string table_number(double value);
/// @brief A number for CSV files, "%.17g" (reads back exactly), or an empty field when not finite.
std::string csv_number(double value);

/// @brief The command line as one string a shell would accept (single quotes where needed).
std::string shell_join(const std::vector<std::string>& argv);

/// @brief Prints the help of a command: usage line, description, options, then an epilogue.
void print_help(std::ostream& out, std::string_view usage, std::string_view description,
                const boost::program_options::options_description& options,
                std::string_view epilogue = {});

}  // namespace ordo::cli
