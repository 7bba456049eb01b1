// SPDX-License-Identifier: BSD-3-Clause
// Private: the largest drifts of the energy and of a problem's invariants over the states a study
// records (its output times), shared by the convergence and work-precision studies.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "ordo/problems/problem.hpp"

namespace ordo::detail {

/// @brief max |E(t) - E(t0)| and, per invariant, max |I(t) - I(t0)| over the update() calls.
/// One per run (it keeps workspace); the problem must outlive it.
class DriftTracker {
 public:
  explicit DriftTracker(const Problem& problem)
      : problem_(problem), invariants_(problem.invariants, problem.t0, problem.y0) {
    if (problem.system->has_energy()) e0_ = problem.system->energy(problem.t0, problem.y0);
  }
  void update(Real t, ConstVectorRef y) {
    if (problem_.system->has_energy()) {
      const Real d = std::abs(problem_.system->energy(t, y) - e0_);
      energy_max_ = std::isnan(energy_max_) ? d : std::max(energy_max_, d);
    }
    invariants_.update(t, y);
  }
  /// E(t0) (NaN without an energy).
  Real e0() const { return e0_; }
  /// max |E(t) - E(t0)| so far (NaN without an energy or before any update).
  Real energy_max() const { return energy_max_; }
  /// Per invariant (Problem::invariants order) its largest drift so far (NaN before any).
  const std::vector<Real>& invariant_max() const { return invariants_.max(); }

 private:
  static constexpr Real nan = std::numeric_limits<Real>::quiet_NaN();
  const Problem& problem_;
  InvariantDrifts invariants_;
  Real e0_ = nan;
  Real energy_max_ = nan;
};

}  // namespace ordo::detail
