// SPDX-License-Identifier: BSD-3-Clause
// Files of `ordo converge`: reference states in CSV or JSON (read for --reference FILE, written
// by --save-reference), the step trace (--trace), and the plot (--plot), drawn by the embedded
// matplotlib script validation/scripts/plot_convergence.py with a Python that can import it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <boost/program_options/variables_map.hpp>
#include <nlohmann/json.hpp>

#include "ordo/studies/convergence.hpp"
#include "output_files.hpp"

namespace ordo::cli {

/// @brief Reads a reference file: CSV ("t,<one column per state component>" header, then rows;
/// lines starting with '#' are comments) or JSON ({"t": [...], "states": [[...], ...]}), chosen
/// by the extension .json.
/// @throws InputError "--reference: FILE:LINE: ..." for an unreadable or malformed file, or a
///         state size other than size.
/// When `problem` is not empty and the file records the problem it was made for (the label
/// format_reference() writes: CSV "# ordo reference: <label>, ...", JSON "problem"), the two
/// must be equal: a reference of another problem of the same size is an InputError.
ReferenceSolution read_reference_file(const std::string& path, Index size,
                                      const std::string& problem = "");

/// The label of a problem in reference files: its name and every parameter, "harmonic k=1 m=1".
std::string reference_label(const Problem& problem);

/// Reads --reference, --reference-error (a file's estimated error), --reference-method,
/// --reference-rtol and --reference-atol (sundials or precise, whose fallback they set; shared by
/// `converge` and `bench`; `bench` takes no richardson) into `reference` and, for a file, its
/// path. @return whether --reference was given. Bad values throw InputError naming the flag.
bool read_reference_flags(const boost::program_options::variables_map& vm, bool allow_richardson,
                          ReferenceOptions& reference, std::string& reference_file);

/// Settles the reference of a study once the problem is known: without --reference, `analytic`
/// where the problem has an exact solution and `precise` otherwise; for --reference FILE, the
/// file read (and checked) now, before any work. Returns the file's reference, if any.
std::optional<ReferenceSolution> resolve_reference(const Problem& problem, bool reference_given,
                                                   ReferenceOptions& reference,
                                                   const std::string& reference_file);

/// @brief The reference as text: CSV with the given state column names, or JSON when json;
/// it records `problem`, the label of reference_label(), which read_reference_file() checks.
std::string format_reference(const ReferenceSolution& reference,
                             const std::vector<std::string>& columns, const std::string& problem,
                             bool json);

/// @brief The trace as CSV: t,h,error_estimate,accepted,rejected_before.
std::string format_trace(const std::vector<TraceRecord>& trace);

/// The text of validation/scripts/plot_convergence.py, compiled in (plot_script.cpp).
extern const char* const plot_convergence_script;

/// The text of validation/scripts/plot_work_precision.py, compiled in (`ordo bench --plot`).
extern const char* const plot_work_precision_script;

/// The text of validation/scripts/plot_stability.py, compiled in (`ordo stability --plot`).
extern const char* const plot_stability_script;

/// @brief An interpreter that imports matplotlib: $ORDO_PYTHON if set (and then only it), else
/// /usr/bin/python3 or python3 on PATH, the first that does. Called before the study, so a missing
/// matplotlib is reported before any work.
/// @throws std::runtime_error "<flag>: no Python interpreter ... (tried ...)" when none does.
std::string find_plot_python(const std::string& flag = "--plot");

/// @brief Draws the plot of a study's JSON to target (checked by OutputPlan::add_output with
/// plot_extensions) with python and script: into a temporary file next to it, renamed when the
/// script succeeded (a device target is written directly). The study is passed on a pipe.
/// - the script's failure throws std::runtime_error "<flag>: <last line of its output>";
/// - an interrupt kills and reaps the interpreter and throws ordo::Interrupted;
/// - on any error the temporary image is removed and nothing else is left.
void draw_plot(const nlohmann::json& study, const OutputTarget& target, const std::string& python,
               const char* script = plot_convergence_script);

}  // namespace ordo::cli
