// SPDX-License-Identifier: BSD-3-Clause
// A problem's invariants beyond the energy: their drifts, and the check of a declared list.
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include "ordo/problems/problem.hpp"
#include "problems/plain_name.hpp"

namespace ordo {

InvariantDrifts::InvariantDrifts(const std::vector<Invariant>& invariants, Real t0,
                                 ConstVectorRef y0)
    : invariants_(&invariants),
      current_(invariants.size(), std::numeric_limits<Real>::quiet_NaN()),
      max_(invariants.size(), std::numeric_limits<Real>::quiet_NaN()) {
  for (const Invariant& inv : invariants) {
    initial_.emplace_back(inv.size);
    value_.emplace_back(inv.size);
    inv.value(t0, y0, initial_.back());
  }
}

const std::vector<Real>& InvariantDrifts::update(Real t, ConstVectorRef y) {
  for (std::size_t i = 0; i < initial_.size(); ++i) {
    (*invariants_)[i].value(t, y, value_[i]);
    const Real d = (value_[i] - initial_[i]).norm();
    current_[i] = d;
    if (std::isfinite(d) && !(d <= max_[i])) max_[i] = d;  // NaN max: the first finite drift
  }
  return current_;
}

std::string invariants_defect(const Problem& problem) {
  std::set<std::string> seen;
  for (const Invariant& inv : problem.invariants) {
    const std::string where = "invariant " + detail::in_quotes(inv.name) + ": ";
    if (!detail::is_plain_name(inv.name))
      return where + "the name must be letters, digits, - _ . only";
    if (inv.name == "energy") return where + "the energy is the system's own (has_energy())";
    if (!seen.insert(inv.name).second) return where + "given twice";
    if (inv.size < 1) return where + "size must be >= 1";
    if (!inv.value) return where + "no value function";
    if (problem.y0.size() == 0) continue;
    Vector value(inv.size);
    try {
      inv.value(problem.t0, problem.y0, value);
    } catch (const std::exception& e) {
      return where + "its value at (t0, y0) failed: " + e.what();
    }
    if (!value.allFinite()) return where + "its value at (t0, y0) is not finite";
  }
  return {};
}

Index find_invariant(const Problem& problem, const std::string& name) {
  for (std::size_t i = 0; i < problem.invariants.size(); ++i)
    if (problem.invariants[i].name == name) return static_cast<Index>(i);
  return -1;
}

}  // namespace ordo
