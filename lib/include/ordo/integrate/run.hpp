// SPDX-License-Identifier: BSD-3-Clause
// The integration loop: drives an Integrator to t_end, calls an observer after each step or at
// requested output times (from the dense output, without changing the steps), locates events,
// and stops on divergence (a non-finite state or one that grew past a bound).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ordo/integrate/integrator.hpp"

namespace ordo {

/// @brief Called after every accepted step (and once at the start, with step 0), or, with
/// RunOptions::output_times, at exactly those times.
class Observer {
 public:
  virtual ~Observer() = default;
  /// @param[in] step accepted steps so far; @param[in] t, y the time and state
  /// @return false to stop the run.
  virtual bool observe(std::int64_t step, Real t, const Vector& y) = 0;
};

struct RunOptions {
  /// The run counts as diverged when some |y_i| exceeds this factor times max(1, max_i |y0_i|).
  Real divergence_factor = 1e8;
  /// @brief Output times (sorted, strictly increasing, in [t0, t_end]); empty: the observer sees
  /// every step. Given, the observer sees exactly these times and nothing else: a time the step
  /// sequence reaches is its state, any other comes from Integrator::interpolate(). The steps are
  /// those of a run without output times.
  std::vector<Real> output_times;
  /// @brief Event functions (null: none), located after every step: by the integrator itself
  /// where it can (Integrator::locates_events(), SUNDIALS), else as sign changes between the
  /// step's ends, each refined by TOMS 748 (Boost.Math) on the dense output to round-off in t.
  /// A function that is 0 at the start of a step (just after an event) counts only once it has
  /// left zero; two roots of one function within one step are not seen (as in SUNDIALS).
  const Events* events = nullptr;
  /// A run that finds more events than this throws SolverError (a Zeno sequence of bounces).
  std::int64_t max_events = 100'000;
};

struct RunResult {
  bool diverged = false;
  bool stopped_by_observer = false;
  bool stopped_by_event = false;    ///< a terminal event ended the run (at t)
  std::int64_t steps = 0;           ///< accepted steps taken by the loop
  std::int64_t outputs = 0;         ///< observer calls at output times
  std::int64_t interpolated = 0;    ///< of those, the ones from interpolation
  Real t = 0;                       ///< time reached (t_end unless diverged or stopped)
  std::string message;              ///< on divergence: "diverged at t = ..., step ...: ..."
  std::vector<EventRecord> events;  ///< the events found, in time order
};

/// @brief Integrates from the integrator's current state to t_end.
/// Contract:
/// - integrator.init() has been called; the run starts at integrator.time().
/// - after each step the state is checked; on divergence the run stops there and the result
///   says when, the observer having seen only finite states.
/// - with options.output_times, the observer is called at each of them that the run reaches;
///   with options.events, every event found is recorded (and answered: a terminal one stops the
///   run there, one that resets restarts the integrator from the reset state).
/// - SolverError from the integrator propagates.
/// @throws std::invalid_argument for output times that are not increasing or lie outside
///         [time(), t_end], and for events that do not validate()
RunResult run_to(Integrator& integrator, Real t_end, Observer* observer = nullptr,
                 const RunOptions& options = {});

}  // namespace ordo
