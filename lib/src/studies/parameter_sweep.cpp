// SPDX-License-Identifier: BSD-3-Clause
// Parameter sweeps: parsing "key=lo:hi:n", the log-spaced values, the grid of several sweeps.
#include "ordo/studies/parameter_sweep.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>

#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"

namespace ordo {
namespace {

/// Shortest "%.*g" text that reads back as the same double; whole numbers below 1e15 in full
/// ("100000", not "1e+05": "%.17g" writes them without exponent or fraction).
std::string shortest(Real value) {
  if (value == std::round(value) && std::abs(value) < 1e15) return format_number(value, 17);
  std::string text;
  for (int precision = 1; precision <= 17; ++precision) {
    text = format_number(value, precision);
    if (std::strtod(text.c_str(), nullptr) == value) break;
  }
  return text;
}

bool parse_number(const std::string& text, Real& out) {
  const char* first = text.data();
  const char* last = first + text.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, out);
  return ec == std::errc() && ptr == last && std::isfinite(out);
}

/// x, or the round number it misses by round-off only (see ParameterSweep::values()).
Real snap(Real x) {
  const Real r = std::round(x);
  if (r != 0 && std::abs(x - r) <= 1e-9 * std::abs(x)) return r;
  const Real y = std::strtod(format_number(x, 6).c_str(), nullptr);
  return std::abs(x - y) <= 1e-12 * std::abs(x) ? y : x;
}

}  // namespace

std::vector<Real> ParameterSweep::values() const {
  std::vector<Real> v;
  for (int i = 0; i < count; ++i) {
    Real x = count == 1 ? lo : lo * std::pow(hi / lo, static_cast<Real>(i) / (count - 1));
    if (i == count - 1 && count > 1) x = hi;
    v.push_back(i == 0 ? lo : snap(x));
  }
  return v;
}

ParameterSweep parse_sweep(const std::string& text) {
  const std::string form = "expected KEY=LO:HI:N, e.g. k=1e2:1e6:9 (got '" + text + "')";
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw OptionError("sweeps", form);
  ParameterSweep s;
  s.key = text.substr(0, eq);
  const std::string rest = text.substr(eq + 1);
  const auto c1 = rest.find(':');
  const auto c2 = c1 == std::string::npos ? c1 : rest.find(':', c1 + 1);
  if (c2 == std::string::npos || rest.find(':', c2 + 1) != std::string::npos)
    throw OptionError("sweeps", form);
  const std::string lo = rest.substr(0, c1), hi = rest.substr(c1 + 1, c2 - c1 - 1),
                    n = rest.substr(c2 + 1);
  if (!parse_number(lo, s.lo) || !parse_number(hi, s.hi))
    throw OptionError("sweeps",
                      "LO and HI must be finite numbers (got '" + lo + "' and '" + hi + "')");
  if (s.lo == 0 || s.hi == 0 || (s.lo < 0) != (s.hi < 0))
    throw OptionError(
        "sweeps", "LO and HI must be non-zero and of one sign for a log-spaced sweep (got '" + lo +
                      "' and '" + hi + "')");
  Real count = 0;
  if (!parse_number(n, count) || count != std::floor(count) || count < 1 || count > 1000)
    throw OptionError("sweeps", "N must be an integer in [1, 1000] (got '" + n + "')");
  s.count = static_cast<int>(count);
  return s;
}

std::string format_param_value(Real value) { return shortest(value); }

std::vector<SweepPoint> sweep_grid(const std::string& problem, const ParamMap& base,
                                   const std::vector<ParameterSweep>& sweeps) {
  const Problem base_problem = make_problem(problem, base);
  for (std::size_t i = 0; i < sweeps.size(); ++i) {
    const std::string& key = sweeps[i].key;
    if (!base_problem.params.count(key)) {
      std::string known;
      for (const auto& [k, v] : base_problem.params) known += (known.empty() ? "" : ", ") + k;
      throw OptionError("sweeps", "'" + key + "' is not a parameter of " + base_problem.name +
                                      " (known: " + known + ")");
    }
    for (std::size_t j = 0; j < i; ++j)
      if (sweeps[j].key == key) throw OptionError("sweeps", "'" + key + "' is swept twice");
  }
  std::vector<std::vector<Real>> values;
  std::size_t total = 1;
  for (const auto& s : sweeps) {
    values.push_back(s.values());
    total *= values.back().size();
  }
  std::vector<SweepPoint> grid;
  grid.reserve(total);
  for (std::size_t flat = 0; flat < total; ++flat) {
    SweepPoint p;
    p.params = base;
    p.values.resize(sweeps.size());
    std::string assigned;
    for (std::size_t i = sweeps.size(), rest = flat; i-- > 0;) {  // the last sweep fastest
      p.values[i] = values[i][rest % values[i].size()];
      rest /= values[i].size();
    }
    for (std::size_t i = 0; i < sweeps.size(); ++i) {
      p.params[sweeps[i].key] = format_param_value(p.values[i]);
      assigned += (i ? ", " : "") + sweeps[i].key + "=" + p.params[sweeps[i].key];
    }
    try {
      p.problem = make_problem(problem, p.params);
    } catch (const InputError& e) {
      throw OptionError("sweeps", assigned + ": " + e.what());
    }
    grid.push_back(std::move(p));
  }
  return grid;
}

}  // namespace ordo
