// SPDX-License-Identifier: BSD-3-Clause
// The integrator interface shared by the fixed-step driver, step doubling and the SUNDIALS
// adapters (the options every integrator understands are in options.hpp).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ordo/core/ode_system.hpp"
#include "ordo/core/stats.hpp"
#include "ordo/integrate/events.hpp"
#include "ordo/integrate/options.hpp"

namespace ordo {

/// @brief Advances an ODE system in time.
///
/// Contract:
/// - init() must be called first; it may be called again to restart on another system or state.
///   The system must outlive the integrator's use of it.
/// - step(t_stop) takes one accepted step that never passes t_stop and returns the new time().
///   For fixed-step methods the steps lie on the grid t0 + i h; a step is shortened only to land
///   on t_stop (after which the grid restarts there). A final step shorter than 1e-9 h is merged
///   into the previous one rather than taken on its own.
/// - advance_to(t_out) steps until time() == t_out exactly; state() is then y(t_out), never an
///   interpolated value.
/// - Failures throw ordo::SolverError with the reason (a SUNDIALS flag name and message, an
///   exhausted step budget); an allocation failure throws ordo::OutOfMemory.
/// - Every integrator honours options.max_steps (accepted + failed steps since init()).
/// - Each step (each attempt of an adaptive one, each SUNDIALS callback) checks
///   interrupt_requested() and throws ordo::Interrupted (core/interrupt.hpp).
/// - stats() counts from the last init(); restart() keeps counting.
/// - Dense output: after a step, interpolate(t) gives y(t) anywhere in [step_start(), time()]
///   without changing the step sequence, with local error O(h^{q+1}), q = dense_output_order().
///   Hand-written methods use the cubic Hermite interpolant of the step's end values and
///   derivatives (two evaluations of f per step in which it is used, the end one reused by the
///   next step: IntegrationStats::dense_output_evals, apart from rhs_evals);
///   SUNDIALS methods their own interpolants (CVodeGetDky, ARKStepGetDky, ERKStepGetDky).
class Integrator {
 public:
  virtual ~Integrator() = default;
  /// Registry id of the method.
  virtual std::string_view name() const = 0;
  virtual void init(const OdeSystem& sys, Real t0, ConstVectorRef y0) = 0;
  /// One step, not past t_stop (t_stop > time()); the wall time is added to stats().
  Real step(Real t_stop);
  /// Steps until time() == t_out (check_step_budget(t_out) first).
  void advance_to(Real t_out);
  /// @brief Throws SolverError, before any work, when reaching t_end from time() is known to
  /// need more steps than the budget left: fixed-step methods, whose step count is
  /// (t_end - t) / h. Does nothing for adaptive methods (their budget is checked as they step).
  virtual void check_step_budget(Real t_end) const { (void)t_end; }
  virtual Real time() const = 0;
  virtual const Vector& state() const = 0;
  virtual IntegrationStats stats() const = 0;

  /// @name Dense output
  ///@{
  /// @brief The order q of the continuous extension: interpolate() within one step of size h
  /// has local error O(h^{q+1}); at most the method's order (min(p, 3) for the cubic Hermite
  /// interpolant of the hand-written methods; the largest order of a variable-order one).
  virtual int dense_output_order() const = 0;
  /// Where the last step began (time() after init() or restart(), before any step).
  virtual Real step_start() const = 0;
  /// @brief y(t) for t in [step_start(), time()] (the state itself at either end).
  /// @throws std::invalid_argument for a t outside; SolverError from the solver.
  virtual void interpolate(Real t, VectorRef y) = 0;
  ///@}

  /// @name Events and restarts
  ///@{
  /// @brief Continues from (t, y) as from init(), on the same system and with the same options,
  /// but counting on (stats() and the step budget are kept): after a reset event, or to stop at
  /// a terminal one. Fixed-step methods restart their grid at t; step doubling estimates a new
  /// first step; SUNDIALS methods reinitialise (CVodeReInit, ARKStepReset), keeping their root
  /// functions. t must lie in [step_start(), time()].
  virtual void restart(Real t, ConstVectorRef y) = 0;
  /// True when the integrator locates events itself (SUNDIALS' root finding); run_to then
  /// calls attach_events() and reads events_found() after every step.
  virtual bool locates_events() const { return false; }
  /// @brief Hands the event functions to the integrator's own root finding (after init(); the
  /// functions must outlive the run). Only where locates_events().
  virtual void attach_events(const Events& events);
  /// @brief The events at time() when the last step() returned at a root (its own root
  /// finding), with their crossing directions (+1, -1); empty otherwise.
  virtual std::vector<std::pair<std::size_t, int>> events_found() const { return {}; }
  ///@}

  /// @brief Every setting that shapes the run, as (key, value) text in a fixed order, so that a
  /// report can state how a result was obtained and it can be reproduced elsewhere.
  ///
  /// - Before init(): the settings as configured (from the options); settings that depend on the
  ///   system (the linear solver when options.linsol is "", the Jacobian source) are given as
  ///   requested ("default") or left out.
  /// - After init(): the settings in use, e.g. "linsol" = the resolved solver ("reduced-klu",
  ///   "klu", "gmres", "dense", ...), and "klu_ordering" wherever a KLU factorisation is used.
  /// - Keys are snake_case and stable; values are plain text (numbers in the shortest form that
  ///   reads back to the same double, booleans "true"/"false"). The SUNDIALS adapters report
  ///   every solver option they set (docs/methods.md, "SUNDIALS solver settings"), the
  ///   fixed-step and step-doubling integrators their few own.
  /// The default (for integrators that report nothing) is empty.
  virtual std::vector<std::pair<std::string, std::string>> settings() const { return {}; }

 protected:
  /// The step itself; implementations count everything but wall time.
  virtual Real do_step(Real t_stop) = 0;
  double wall_s_ = 0.0;
};

}  // namespace ordo
