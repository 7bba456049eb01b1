// SPDX-License-Identifier: BSD-3-Clause
// The one-step interface of the hand-written fixed-step methods.
#pragma once

#include <cstdint>
#include <string_view>

#include "ordo/core/ode_system.hpp"

namespace ordo {

/// @brief A one-step method y_{n+1} = Phi(t_n, y_n, h).
///
/// Contract:
/// - init(sys) sizes the workspace for sys and must be called before step() and again whenever
///   the system changes; step() then does not allocate.
/// - step() reads y (size n) and writes y_next (size n); they must not alias.
/// - One step costs at most stages() evaluations of f (or of the acceleration, for methods that
///   need second-order structure); rhs_evals() counts those actually made since init().
/// - Methods with needs_second_order() require sys.is_second_order(); init() throws
///   std::invalid_argument otherwise.
class Stepper {
 public:
  virtual ~Stepper() = default;
  /// Registry id: "euler", "midpoint", "rk4", ...
  virtual std::string_view name() const = 0;
  /// Global order p (local error O(h^{p+1})).
  virtual int order() const = 0;
  /// Evaluations of f per step (the work model).
  virtual int stages() const = 0;
  virtual bool needs_second_order() const { return false; }
  virtual void init(const OdeSystem& sys) = 0;
  virtual void step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) = 0;
  /// Evaluations of f (or of the acceleration) since the last init().
  std::int64_t rhs_evals() const { return rhs_evals_; }

 protected:
  std::int64_t rhs_evals_ = 0;
};

}  // namespace ordo
