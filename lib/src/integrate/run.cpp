// SPDX-License-Identifier: BSD-3-Clause
// The integration loop with observers, output times, events and divergence detection.
#include "ordo/integrate/run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <boost/math/tools/toms748_solve.hpp>

#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"

namespace ordo {
namespace {
/// Index of the first component that is not finite or exceeds bound; -1 when none.
Index first_diverged(const Vector& y, Real bound) {
  const Index n = y.size();
  for (Index i = 0; i < n; ++i)
    if (!(std::abs(y[i]) <= bound)) return i;  // NaN fails the comparison too
  return -1;
}

int sign_of(Real v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); }

/// Throws SolverError when an event function's value at t is not finite (its sign would mean
/// nothing: a NaN would read as a root at every step).
void check_event_values(const Events& events, ConstVectorRef g, Real t) {
  for (Index i = 0; i < g.size(); ++i) {
    if (std::isfinite(g[i])) continue;
    throw SolverError("event '" + events.specs[static_cast<std::size_t>(i)].name + "' is " +
                      (std::isnan(g[i]) ? std::string("NaN") : format_number(g[i], 6)) +
                      " at t = " + format_number(t, 6) + " (event functions must be finite)");
  }
}

/// A crossing located within the last step.
struct Crossing {
  Real t;
  std::size_t index;
  int direction;
};

/// @brief Finds the events of a step on the integrator's dense output, for integrators without
/// root finding of their own.
///
/// Each function keeps the sign of its last nonzero value (last_sign_). A step whose end value
/// has the other sign, or is zero, holds a crossing; TOMS 748 (Boost.Math) brackets the root to
/// round-off in t, and the event is placed at the bracket's end on the far side of the root, so
/// that the state there has crossed (a reset then starts on the new side and the function is not
/// found again at once). A function that starts a run at zero counts once it has left zero.
class EventLocator {
 public:
  EventLocator(const Events& events, Index n)
      : events_(events),
        g_(static_cast<Index>(events.size())),
        g_end_(static_cast<Index>(events.size())),
        y_(n) {}

  /// Signs at the start of the run, or after a reset at (t, y).
  void start(Real t, ConstVectorRef y) {
    events_.values(t, y, g_);
    check_event_values(events_, g_, t);
    last_sign_.resize(events_.size(), 0);
    for (std::size_t i = 0; i < events_.size(); ++i) {
      const int s = sign_of(g_[static_cast<Index>(i)]);
      if (s != 0) last_sign_[i] = s;
    }
  }

  /// The crossings of the last step that count (direction), in time order; the signs move on to
  /// the step's end.
  std::vector<Crossing> crossings(Integrator& integrator) {
    const Real t_a = integrator.step_start(), t_b = integrator.time();
    events_.values(t_b, integrator.state(), g_end_);
    check_event_values(events_, g_end_, t_b);
    std::vector<Crossing> found;
    for (std::size_t i = 0; i < events_.size(); ++i) {
      const int before = last_sign_[i];
      const int after = sign_of(g_end_[static_cast<Index>(i)]);
      if (before == 0 || after == before) {
        if (after != 0) last_sign_[i] = after;
        continue;
      }
      last_sign_[i] = -before;  // crossed (reaching zero counts as crossing)
      const int direction = -before;
      const int wanted = events_.specs[i].direction;
      if (wanted != 0 && wanted != direction) continue;
      const Real t = after == 0 ? t_b : locate(integrator, i, t_a, t_b);
      found.push_back({t, i, direction});
    }
    std::stable_sort(found.begin(), found.end(),
                     [](const Crossing& a, const Crossing& b) { return a.t < b.t; });
    return found;
  }

  /// The sign of function i after its event (its far side), whatever the value there.
  void crossed(std::size_t i, int direction) { last_sign_[i] = direction; }

 private:
  Real value(Integrator& integrator, std::size_t i, Real t) {
    integrator.interpolate(t, y_);
    events_.values(t, y_, g_);
    check_event_values(events_, g_, t);
    return g_[static_cast<Index>(i)];
  }

  Real locate(Integrator& integrator, std::size_t i, Real t_a, Real t_b) {
    const Real g_a = value(integrator, i, t_a), g_b = value(integrator, i, t_b);
    if (g_a == 0) return t_a;
    if (sign_of(g_a) == sign_of(g_b)) return t_b;  // the interpolant disagrees: the step's end
    const Real eps = std::numeric_limits<Real>::epsilon();
    const Real scale = std::max(std::abs(t_a), std::abs(t_b));
    auto tolerance = [&](Real a, Real b) { return std::abs(b - a) <= 4 * eps * scale; };
    std::uintmax_t max_iterations = 200;
    const auto bracket =
        boost::math::tools::toms748_solve([&](Real t) { return value(integrator, i, t); }, t_a, t_b,
                                          g_a, g_b, tolerance, max_iterations);
    return bracket.second;
  }

  const Events& events_;
  Vector g_, g_end_, y_;  // g at any time (root finding), g at the step's end; a state
  std::vector<int> last_sign_;
};

/// Checks the output times and events of options against the run from t0 to t_end.
void check_run_options(const RunOptions& options, Real t0, Real t_end) {
  const std::vector<Real>& times = options.output_times;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const Real t = times[k];
    if (!(t >= t0 && t <= t_end)) {
      throw std::invalid_argument("output time " + format_number(t, 17) + " lies outside [" +
                                  format_number(t0, 17) + ", " + format_number(t_end, 17) + "]");
    }
    if (k > 0 && !(t > times[k - 1]))
      throw std::invalid_argument("output times must increase strictly");
  }
  if (options.events) options.events->validate();
}

/// The loop's state: the integrator, the observer and what has been reported.
class Run {
 public:
  Run(Integrator& integrator, Real t_end, Observer* observer, const RunOptions& options)
      : integrator_(integrator), t_end_(t_end), observer_(observer), options_(options) {
    const Vector& y = integrator.state();
    const Real scale = std::max<Real>(1, y.size() ? y.cwiseAbs().maxCoeff() : 0);
    bound_ = options.divergence_factor * scale;
    output_y_.resize(y.size());
  }

  RunResult execute();

 private:
  bool observe(Real t, const Vector& y) {
    if (observer_ && !observer_->observe(result_.steps, t, y)) {
      result_.stopped_by_observer = true;
      return false;
    }
    return true;
  }
  bool every_step() const { return options_.output_times.empty(); }
  /// Observes the output times up to t (inclusive) that the last step covers.
  bool emit_outputs(Real t);
  bool check_divergence();
  /// Records and answers the events of the last step; false when the run ends here.
  bool handle_events();
  bool answer(std::size_t index, int direction, Real t, bool native);

  Integrator& integrator_;
  Real t_end_;
  Observer* observer_;
  const RunOptions& options_;
  Real bound_ = 0;
  std::size_t next_output_ = 0;
  Vector output_y_;
  std::optional<EventLocator> locator_;
  bool restarted_ = false;  // an event restarted the integrator in this step
  RunResult result_;
};

bool Run::emit_outputs(Real t) {
  const std::vector<Real>& times = options_.output_times;
  while (next_output_ < times.size() && times[next_output_] <= t) {
    const Real t_k = times[next_output_++];
    const bool interpolated = t_k != integrator_.time();
    if (interpolated) {
      integrator_.interpolate(t_k, output_y_);
    } else {
      output_y_ = integrator_.state();
    }
    ++result_.outputs;
    if (interpolated) ++result_.interpolated;
    if (!observe(t_k, output_y_)) return false;
  }
  return true;
}

bool Run::check_divergence() {
  const Vector& y = integrator_.state();
  const Index i = first_diverged(y, bound_);
  if (i < 0) return false;
  const std::string component = "y[" + std::to_string(i) + "]";
  std::string what = component + " is not finite";
  if (std::isfinite(y[i]))
    what = "|" + component + "| = " + format_number(std::abs(y[i]), 6) + " exceeds the bound " +
           format_number(bound_, 6) + " (" + format_number(options_.divergence_factor, 6) +
           " x max(1, |y0|))";
  result_.message = "diverged at t = " + format_number(result_.t, 6) + ", step " +
                    std::to_string(result_.steps) + ": " + what;
  result_.diverged = true;
  return true;
}

bool Run::answer(std::size_t index, int direction, Real t, bool native) {
  const EventSpec& spec = options_.events->specs[index];
  if (static_cast<std::int64_t>(result_.events.size()) >= options_.max_events) {
    throw SolverError(
        std::string(integrator_.name()) + ": more than " + std::to_string(options_.max_events) +
        " events by t = " + format_number(t, 6) + " (a Zeno sequence? RunOptions::max_events)");
  }
  EventRecord record{t, index, direction, Vector(output_y_.size()), native};
  if (native || t == integrator_.time()) {
    record.y = integrator_.state();
  } else {
    integrator_.interpolate(t, record.y);
  }
  // The output times up to the event see the state before it.
  if (!emit_outputs(t)) return false;
  result_.events.push_back(record);
  if (!spec.terminal && !spec.resets) return true;
  Vector y = record.y;
  if (spec.resets) options_.events->reset(index, t, y);
  if (!native || spec.resets) integrator_.restart(t, y);
  restarted_ = true;
  result_.t = t;
  if (every_step() && !observe(t, record.y)) return false;
  if (spec.terminal) {
    result_.stopped_by_event = true;
    return false;
  }
  if (locator_) {
    locator_->start(t, integrator_.state());
    locator_->crossed(index, direction);
  }
  return !every_step() || observe(t, integrator_.state());
}

bool Run::handle_events() {
  restarted_ = false;
  if (!options_.events) return true;
  if (!locator_) {  // SUNDIALS' root finding reports what it found at time()
    for (const auto& [index, direction] : integrator_.events_found()) {
      if (!answer(index, direction, integrator_.time(), true)) return false;
      if (restarted_) break;  // simultaneous roots after a reset are found again, or not
    }
    return true;
  }
  for (const Crossing& c : locator_->crossings(integrator_)) {
    if (!answer(c.index, c.direction, c.t, false)) return false;
    if (restarted_) break;  // later crossings of this step belong to the old trajectory
  }
  return true;
}

RunResult Run::execute() {
  result_.t = integrator_.time();
  check_run_options(options_, result_.t, t_end_);
  integrator_.check_step_budget(t_end_);
  if (options_.events) {
    if (integrator_.locates_events()) {
      integrator_.attach_events(*options_.events);
    } else {
      locator_.emplace(*options_.events, integrator_.state().size());
      locator_->start(result_.t, integrator_.state());
    }
  }
  if (every_step() ? !observe(result_.t, integrator_.state()) : !emit_outputs(result_.t))
    return result_;
  while (integrator_.time() < t_end_) {
    result_.t = integrator_.step(t_end_);
    ++result_.steps;
    if (check_divergence()) return result_;
    if (!handle_events()) return result_;
    if (restarted_) continue;  // the state at the event has been observed
    if (every_step() ? !observe(result_.t, integrator_.state()) : !emit_outputs(result_.t))
      return result_;
  }
  return result_;
}
}  // namespace

RunResult run_to(Integrator& integrator, Real t_end, Observer* observer,
                 const RunOptions& options) {
  return Run(integrator, t_end, observer, options).execute();
}

}  // namespace ordo
