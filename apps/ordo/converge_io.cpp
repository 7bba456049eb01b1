// SPDX-License-Identifier: BSD-3-Clause
// Reference files (CSV/JSON), the trace CSV, and the plot through an external matplotlib.
#include "converge_io.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

#include <cctype>

#include "child_process.hpp"
#include "cli.hpp"
#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"
#include "ordo/core/message_text.hpp"
#include "ordo/methods/registry.hpp"

namespace ordo::cli {
namespace {

std::string g17(double x) { return format_exact(x); }

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

[[noreturn]] void bad_file(const std::string& path, std::size_t line, const std::string& what) {
  throw InputError("--reference: " + path + (line ? ":" + std::to_string(line) : "") + ": " + what);
}

bool parse_number(std::string_view s, double& value) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  return !s.empty() && ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(value);
}

constexpr std::string_view csv_label_prefix = "# ordo reference: ";

/// Throws when a file recorded for `recorded` is read for `expected` (both labels, non-empty).
void check_label(const std::string& path, std::size_t line, const std::string& recorded,
                 const std::string& expected) {
  if (expected.empty() || recorded.empty() || recorded == expected) return;
  bad_file(path, line,
           "the file was made for problem " + quote_for_message(recorded) + ", not for " +
               quote_for_message(expected));
}

ReferenceSolution read_csv(const std::string& path, std::istream& in, Index size,
                           const std::string& problem) {
  std::string line;
  std::size_t number = 0;
  bool header = false;
  std::vector<Real> times;
  std::vector<Vector> states;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!header && line.rfind(csv_label_prefix, 0) == 0) {
      const std::string rest = line.substr(csv_label_prefix.size());
      check_label(path, number, rest.substr(0, rest.find(", ")), problem);
    }
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string_view> fields;
    std::string_view rest = line;
    for (;;) {
      const auto comma = rest.find(',');
      fields.push_back(rest.substr(0, comma));
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
    if (!header) {
      header = true;
      if (fields.front() != "t") bad_file(path, number, "the header must start with 't'");
      if (static_cast<Index>(fields.size()) != size + 1)
        bad_file(path, number,
                 "the header has " + std::to_string(fields.size() - 1) +
                     " state columns; the problem has " + std::to_string(size));
      continue;
    }
    if (static_cast<Index>(fields.size()) != size + 1)
      bad_file(
          path, number,
          "expected " + std::to_string(size + 1) + " fields, got " + std::to_string(fields.size()));
    double t = 0;
    if (!parse_number(fields[0], t)) bad_file(path, number, "'t' is not a finite number");
    Vector y(size);
    for (Index i = 0; i < size; ++i)
      if (!parse_number(fields[static_cast<std::size_t>(i + 1)], y[i]))
        bad_file(path, number, "field " + std::to_string(i + 2) + " is not a finite number");
    times.push_back(t);
    states.push_back(std::move(y));
  }
  if (!header) bad_file(path, 0, "empty file (expected a header 't,...')");
  if (times.empty()) bad_file(path, 0, "no state rows");
  return ReferenceSolution::from_states(ReferenceKind::file, "file " + path, std::move(times),
                                        std::move(states));
}

ReferenceSolution read_json(const std::string& path, std::istream& in, Index size,
                            const std::string& problem) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    bad_file(path, 0, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("t") || !j.contains("states") || !j["t"].is_array() ||
      !j["states"].is_array())
    bad_file(path, 0, "expected an object with arrays \"t\" and \"states\"");
  if (j.contains("problem") && j["problem"].is_string())
    check_label(path, 0, j["problem"].get<std::string>(), problem);
  if (j["t"].size() != j["states"].size() || j["t"].empty())
    bad_file(path, 0, "\"t\" and \"states\" must be non-empty and of the same length");
  std::vector<Real> times;
  std::vector<Vector> states;
  for (std::size_t i = 0; i < j["t"].size(); ++i) {
    const auto& t = j["t"][i];
    const auto& s = j["states"][i];
    if (!t.is_number()) bad_file(path, 0, "t[" + std::to_string(i) + "] is not a number");
    if (!s.is_array() || static_cast<Index>(s.size()) != size)
      bad_file(path, 0,
               "states[" + std::to_string(i) + "] must be an array of " + std::to_string(size) +
                   " numbers");
    Vector y(size);
    for (Index k = 0; k < size; ++k) {
      const auto& v = s[static_cast<std::size_t>(k)];
      if (!v.is_number()) bad_file(path, 0, "states[" + std::to_string(i) + "] has a non-number");
      y[k] = v.get<double>();
    }
    times.push_back(t.get<double>());
    states.push_back(std::move(y));
  }
  return ReferenceSolution::from_states(ReferenceKind::file, "file " + path, std::move(times),
                                        std::move(states));
}

}  // namespace

ReferenceSolution read_reference_file(const std::string& path, Index size,
                                      const std::string& problem) {
  std::ifstream in(path);
  if (!in) bad_file(path, 0, "cannot open");
  return ends_with(path, ".json") ? read_json(path, in, size, problem)
                                  : read_csv(path, in, size, problem);
}

std::string reference_label(const Problem& problem) {
  std::string label = problem.name;
  for (const auto& [key, value] : problem.params) label += " " + key + "=" + setting_text(value);
  return label;
}

std::string format_reference(const ReferenceSolution& reference,
                             const std::vector<std::string>& columns, const std::string& problem,
                             bool json) {
  if (json) {
    nlohmann::json j;
    j["problem"] = problem;
    j["description"] = reference.description();
    j["t"] = reference.times();
    nlohmann::json states = nlohmann::json::array();
    for (const auto& s : reference.states())
      states.push_back(std::vector<double>(s.data(), s.data() + s.size()));
    j["states"] = std::move(states);
    return j.dump() + "\n";
  }
  std::string out =
      std::string(csv_label_prefix) + problem + ", " + reference.description() + "\nt";
  for (const auto& c : columns) {
    out += ',';
    out += c;
  }
  out += '\n';
  for (std::size_t i = 0; i < reference.times().size(); ++i) {
    out += g17(reference.times()[i]);
    for (Index k = 0; k < reference.states()[i].size(); ++k) {
      out += ',';
      out += g17(reference.states()[i][k]);
    }
    out += '\n';
  }
  return out;
}

std::string format_trace(const std::vector<TraceRecord>& trace) {
  std::string out = "t,h,error_estimate,accepted,rejected_before\n";
  for (const auto& r : trace) {
    out += g17(r.t) + "," + g17(r.h) + "," +
           (std::isfinite(r.error_estimate) ? g17(r.error_estimate) : "") + "," +
           (r.accepted ? "1" : "0") + "," + std::to_string(r.rejected_before) + "\n";
  }
  return out;
}

std::string find_plot_python(const std::string& flag) {
  std::vector<std::string> candidates;  // $ORDO_PYTHON, when set, is the only one tried
  if (const char* env = std::getenv("ORDO_PYTHON"); env && *env)
    candidates.emplace_back(env);
  else
    candidates = {"/usr/bin/python3", "python3"};
  std::string tried;
  for (const auto& c : candidates) {
    tried += (tried.empty() ? "" : ", ") + c;
    if (run_child({c, "-c", "import matplotlib"}).exited_ok) return c;
  }
  throw std::runtime_error(flag + ": no Python interpreter that imports matplotlib (tried " +
                           tried + "); install python3-matplotlib or set ORDO_PYTHON");
}

void draw_plot(const nlohmann::json& study, const OutputTarget& target, const std::string& python,
               const char* script_text) {
  std::string format = target.path.substr(target.path.rfind('.') + 1);
  for (char& c : format) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::optional<TemporaryFile> image;
  if (!target.device) {
    image.emplace(target);
    ::close(image->release_fd());  // the interpreter opens it by name
  }
  const std::string image_path = image ? image->path() : target.write_path;
  // The study goes through a pipe (no data file), the script as -c: only the image is written.
  const ChildOutcome outcome =
      run_child({python, "-c", script_text, "/dev/stdin", image_path, "--format", format},
                study.dump() + "\n");
  if (!outcome.exited_ok)
    throw std::runtime_error(target.flag + ": " +
                             (outcome.last_line.empty()
                                  ? "the plotting script failed (" + python + ")"
                                  : outcome.last_line));
  if (image) image->commit();
}

std::optional<ReferenceSolution> resolve_reference(const Problem& problem, bool reference_given,
                                                   ReferenceOptions& reference,
                                                   const std::string& reference_file) {
  if (!reference_given)
    reference.kind = problem.exact ? ReferenceKind::analytic : ReferenceKind::precise;
  if (reference.kind != ReferenceKind::file) return std::nullopt;
  return read_reference_file(reference_file, problem.system->size(), reference_label(problem));
}

bool read_reference_flags(const boost::program_options::variables_map& vm, bool allow_richardson,
                          ReferenceOptions& reference, std::string& reference_file) {
  const std::string kinds = allow_richardson ? "analytic, precise, sundials, richardson or a file"
                                             : "analytic, precise, sundials or a file";
  const auto v = option_value(vm, "reference");
  if (v) {
    if (*v == "analytic")
      reference.kind = ReferenceKind::analytic;
    else if (*v == "precise")
      reference.kind = ReferenceKind::precise;
    else if (*v == "sundials")
      reference.kind = ReferenceKind::sundials;
    else if (*v == "richardson" && allow_richardson)
      reference.kind = ReferenceKind::richardson;
    else if (v->empty() || *v == "richardson")
      reject("--reference", "must be " + kinds, *v);
    else {
      reference.kind = ReferenceKind::file;
      reference_file = *v;
    }
  }
  // a precise reference falls back to SUNDIALS on very stiff problems: the flags set that run
  const bool sundials_ref =
      !v || reference.kind == ReferenceKind::sundials || reference.kind == ReferenceKind::precise;
  for (const char* flag : {"reference-method", "reference-rtol", "reference-atol"})
    if (vm.count(flag) && !sundials_ref)
      throw InputError(std::string("--") + flag + ": only with --reference sundials or precise");
  if (const auto e = option_value(vm, "reference-error")) {
    if (!v || reference.kind != ReferenceKind::file)
      throw InputError("--reference-error: only with --reference FILE");
    reference.file_error = parse_real("--reference-error", *e);
    if (!(reference.file_error >= 0)) reject("--reference-error", "must be >= 0", *e);
  }
  if (const auto m = option_value(vm, "reference-method")) {
    try {
      if (!method_info(*m).adaptive)
        throw InputError(*m +
                         " is a fixed-step method; give an adaptive one (e.g. cvode-bdf, "
                         "arkode-erk)");
    } catch (const InputError& e) {
      throw InputError(std::string("--reference-method: ") + e.what());
    }
    reference.method = *m;
  }
  if (const auto r = option_value(vm, "reference-rtol")) {
    reference.rtol = parse_real("--reference-rtol", *r);
    if (!(reference.rtol > 0)) reject("--reference-rtol", "must be > 0", *r);
  }
  if (const auto a = option_value(vm, "reference-atol")) {
    reference.atol = parse_real("--reference-atol", *a);
    if (!(reference.atol >= 0)) reject("--reference-atol", "must be >= 0", *a);
  }
  return v.has_value();
}

}  // namespace ordo::cli
