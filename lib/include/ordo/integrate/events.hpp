// SPDX-License-Identifier: BSD-3-Clause
// Events: functions g_i(t, y) whose sign changes the run locates (root finding), reports, and
// may answer by stopping or by resetting the state (a bouncing ball). A system declares them in
// its Problem (Problem::events); a study or a user program passes them to run_to (RunOptions).
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "ordo/core/types.hpp"

namespace ordo {

/// @brief What one event function means and what the run does when it crosses zero.
struct EventSpec {
  std::string name;  ///< short identifier for reports ("ground", "bounce", "particle 3 ground")
  /// The crossings that count: +1 only g rising through 0 (from < 0 to >= 0), -1 only falling
  /// (from > 0 to <= 0), 0 both.
  int direction = 0;
  bool terminal = false;  ///< the run stops at the event
  bool resets = false;    ///< the run applies Events::reset and restarts the integrator there
};

/// @brief A set of event functions, evaluated together (as SUNDIALS' root finding does).
///
/// Contract:
/// - values(t, y, g) writes g_i(t, y) for every spec; it must not allocate and must be
///   continuous in t along a solution (a root is located from a sign change). A value that is
///   not finite stops the run with SolverError naming the event.
/// - reset(i, t, y) overwrites y, the state at event i, by the state the run continues from
///   (needed when some spec has resets).
/// - The functions are called by one thread at a time; a Problem's rebuild gives each worker
///   thread its own Events, like its own system.
struct Events {
  std::vector<EventSpec> specs;
  std::function<void(Real t, ConstVectorRef y, VectorRef g)> values;
  std::function<void(std::size_t index, Real t, VectorRef y)> reset;

  std::size_t size() const { return specs.size(); }
  /// @brief Checks the declaration on its own.
  /// @throws std::invalid_argument when values is empty, a direction is not -1, 0 or 1, or a
  ///         spec resets and reset is empty
  void validate() const;
};

/// @brief One event the run found.
struct EventRecord {
  Real t = 0;             ///< where g_index crossed zero (located to round-off in t)
  std::size_t index = 0;  ///< which function (Events::specs)
  int direction = 0;      ///< +1 rising, -1 falling
  Vector y;               ///< the state at t, before any reset
  /// True when the integrator's own root finding located it (SUNDIALS: CVodeRootInit,
  /// ARKStepRootInit); false when run_to did, by TOMS 748 on the dense output.
  bool native = false;
};

}  // namespace ordo
