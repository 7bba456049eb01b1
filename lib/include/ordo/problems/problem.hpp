// SPDX-License-Identifier: BSD-3-Clause
// A problem: a system with its initial state, interval, exact solution (if known) and error
// measure. Built-in problems are those of docs/problems.md (the project's standard problems);
// scene files give problems too.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ordo/core/ode_system.hpp"
#include "ordo/integrate/events.hpp"

namespace ordo {

/// How the error of a final state against a reference is measured.
enum class ErrorMeasure {
  max_norm,          ///< max_i |y_i - y_ref_i| over the whole state
  particle_position  ///< largest Euclidean distance of a free particle's position (scenes)
};

/// @brief A quantity the exact flow conserves besides the energy, e.g. a momentum.
///
/// Its drift at (t, y) is |I(t, y) - I(t0, y0)| (2-norm over its components); `ordo run`
/// reports it at t_end ("<name>_drift"), the studies its largest value over their output times
/// ("<name>_drift_max"), and the bench may use that as its accuracy axis.
struct Invariant {
  std::string name{};  ///< letters, digits, - _ . (a JSON key and CSV column stem): "momentum"
  Index size = 1;      ///< number of components of the value (>= 1)
  /// value = I(t, y), value.size() == size. Called from several threads at once by the studies:
  /// it must not write to shared state (capture constants, compute into value).
  std::function<void(Real t, ConstVectorRef y, VectorRef value)> value{};
};

/// Parameters as given by the user: key -> value text ("N" -> "32").
using ParamMap = std::map<std::string, std::string>;

struct Problem {
  std::string name;
  std::shared_ptr<const OdeSystem> system;
  Vector y0;
  Real t0 = 0;
  Real t_end = 1;
  std::shared_ptr<const ExactSolution> exact;  ///< null when no exact solution is known
  ErrorMeasure measure = ErrorMeasure::max_norm;
  /// The error is measured on y.head(measured_size) (0: the whole state). The energy ledger
  /// (with_energy_ledger()) sets it to the size of the state without its ledger components.
  Index measured_size = 0;
  std::map<std::string, Real> params;  ///< every parameter with its resolved value
  /// @brief Builds a fresh, independent instance of this problem: the same parameters, new
  /// system and exact-solution objects. Studies call it once per worker thread, so that no system
  /// object is ever shared between threads. Null when the problem cannot be rebuilt; a study then
  /// refuses jobs > 1 (OptionError on "jobs").
  std::function<Problem()> rebuild;
  /// Per-component absolute tolerances the problem recommends (state size; empty: none). Front
  /// ends use them when the user gives no absolute tolerance.
  Vector default_atol;
  /// Names of the state's components (state size; empty: none), used as CSV columns.
  std::vector<std::string> component_names;
  /// @brief The system's events (null: none): `ordo run` locates and reports them, terminal ones
  /// stop it, resetting ones (a bounce) restart it (RunOptions::events). Built by the factory
  /// with the system, so a rebuild has its own.
  std::shared_ptr<const Events> events;
  /// @brief Invariants beyond the energy (empty: none), in report order, names unique. Declared
  /// only where the problem conserves them: the scenes with no pinned particle, no gravity and
  /// no drag (momentum, angular_momentum), kepler (angular_momentum).
  std::vector<Invariant> invariants;
};

/// @brief The drifts |I(t, y) - I(t0, y0)| of a problem's invariants, I(t0, y0) computed once,
/// and their largest values over the states seen. One per thread (it keeps workspace).
class InvariantDrifts {
 public:
  InvariantDrifts() = default;
  /// @param[in] invariants must outlive this object
  InvariantDrifts(const std::vector<Invariant>& invariants, Real t0, ConstVectorRef y0);
  /// Number of invariants.
  std::size_t size() const { return initial_.size(); }
  /// @brief The drift of every invariant at (t, y), in declaration order; max() is raised to
  /// them. Non-finite states give NaN drifts (max() ignores them).
  const std::vector<Real>& update(Real t, ConstVectorRef y);
  /// Per invariant the largest drift over update() calls (NaN before any).
  const std::vector<Real>& max() const { return max_; }

 private:
  const std::vector<Invariant>* invariants_ = nullptr;
  std::vector<Vector> initial_, value_;
  std::vector<Real> current_, max_;
};

/// @brief The first defect of a problem's invariants ("" when none): an empty or unusable name,
/// a name given twice or "energy", size < 1, no value function, or a value at (t0, y0) that
/// throws or is not finite. Plugin problems are checked with it when built.
std::string invariants_defect(const Problem& problem);

/// @brief The index of the invariant called name in problem.invariants, or -1.
Index find_invariant(const Problem& problem, const std::string& name);

/// @brief The error of y against y_ref under the problem's measure.
Real measure_error(const Problem& problem, ConstVectorRef y, ConstVectorRef y_ref);

/// @brief Builds a built-in problem.
/// @param[in] name one of problem_names()
/// @param[in] params overrides of the defaults
/// @throws OptionError on field "problem" for an unknown name, "params.<key>" for an unknown key
///         or a bad value
Problem make_problem(const std::string& name, const ParamMap& params = {});

/// Names of the built-in problems, in a stable order.
std::vector<std::string> problem_names();

}  // namespace ordo
