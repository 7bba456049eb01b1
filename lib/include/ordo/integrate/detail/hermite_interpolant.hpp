// SPDX-License-Identifier: BSD-3-Clause
// The dense output of the hand-written methods: the cubic Hermite interpolant of a step from its
// end values and derivatives (Hairer, Norsett, Wanner, Solving ODEs I, sec. II.6, eq. (6.7)).
#pragma once

#include <cstdint>

#include "ordo/core/ode_system.hpp"

namespace ordo::detail {

/// @brief u(theta) = (1 - theta) y0 + theta y1
///                   + theta (theta - 1) ((1 - 2 theta)(y1 - y0) + (theta - 1) h f0 + theta h f1),
/// theta = (t - t0) / h, with f0 = f(t0, y0), f1 = f(t1, y1). It matches y and y' at both ends;
/// its local error is O(h^4) when y0, y1 are exact, so it is a continuous extension of order
/// min(p, 3) of a method of order p.
///
/// The derivatives are evaluated only in steps where the interpolant is used (counted by
/// evaluations()); f1 of one step is reused as f0 of the next.
class HermiteInterpolant {
 public:
  void resize(Index n) {
    f0_.resize(n);
    f1_.resize(n);
    invalidate();
  }
  /// Forget both derivatives (after init() or restart()).
  void invalidate() { f0_valid_ = f1_valid_ = false; }
  /// A step was taken: the old end is the new start.
  void step_taken() {
    if (f1_valid_) f0_.swap(f1_);
    f0_valid_ = f1_valid_;
    f1_valid_ = false;
  }
  /// @brief y = u((t - t0) / (t1 - t0)) for t in [t0, t1] (the end values themselves at the ends).
  void evaluate(const OdeSystem& sys, Real t0, ConstVectorRef y0, Real t1, ConstVectorRef y1,
                Real t, VectorRef y) {
    if (t == t0) {
      y = y0;
      return;
    }
    if (t == t1) {
      y = y1;
      return;
    }
    if (!f0_valid_) {
      sys.rhs(t0, y0, f0_);
      f0_valid_ = true;
      ++evaluations_;
    }
    if (!f1_valid_) {
      sys.rhs(t1, y1, f1_);
      f1_valid_ = true;
      ++evaluations_;
    }
    const Real h = t1 - t0;
    const Real th = (t - t0) / h;
    y = (1 - th) * y0 + th * y1 +
        (th * (th - 1)) * ((1 - 2 * th) * (y1 - y0) + ((th - 1) * h) * f0_ + (th * h) * f1_);
  }
  /// Evaluations of f made for the interpolant since the integrator's init()
  /// (IntegrationStats::dense_output_evals).
  std::int64_t evaluations() const { return evaluations_; }
  void reset_count() { evaluations_ = 0; }

 private:
  Vector f0_, f1_;
  bool f0_valid_ = false, f1_valid_ = false;
  std::int64_t evaluations_ = 0;
};

}  // namespace ordo::detail
