// SPDX-License-Identifier: BSD-3-Clause
// The integration loop: drives an Integrator to t_end, calls an observer after each step, and
// stops on divergence (a non-finite state or one that grew past a bound).
#pragma once

#include <cstdint>
#include <string>

#include "ordo/integrate/integrator.hpp"

namespace ordo {

/// @brief Called after every accepted step (and once at the start, with step 0).
class Observer {
 public:
  virtual ~Observer() = default;
  /// @return false to stop the run.
  virtual bool observe(std::int64_t step, Real t, const Vector& y) = 0;
};

struct RunOptions {
  /// The run counts as diverged when some |y_i| exceeds this factor times max(1, max_i |y0_i|).
  Real divergence_factor = 1e8;
};

struct RunResult {
  bool diverged = false;
  bool stopped_by_observer = false;
  std::int64_t steps = 0;  ///< accepted steps taken by the loop
  Real t = 0;              ///< time reached (t_end unless diverged or stopped)
  std::string message;     ///< on divergence: "diverged at t = ..., step ...: ..."
};

/// @brief Integrates from the integrator's current state to t_end.
/// Contract:
/// - integrator.init() has been called; the run starts at integrator.time().
/// - after each step the state is checked; on divergence the run stops there and the result
///   says when, the observer having seen only finite states.
/// - SolverError from the integrator propagates.
RunResult run_to(Integrator& integrator, Real t_end, Observer* observer = nullptr,
                 const RunOptions& options = {});

}  // namespace ordo
