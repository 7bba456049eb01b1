// SPDX-License-Identifier: BSD-3-Clause
// The one-step interface of the hand-written fixed-step methods.
#pragma once

#include <complex>
#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ordo/core/ode_system.hpp"
#include "ordo/core/stats.hpp"

namespace ordo {

/// @brief A one-step method y_{n+1} = Phi(t_n, y_n, h).
///
/// Contract:
/// - init(sys) sizes the workspace for sys and must be called before step() and again whenever
///   the system changes; step() then does not allocate.
/// - step() reads y (size n) and writes y_next (size n); they must not alias.
/// - An explicit step costs at most stages() evaluations of f (or of the acceleration, for
///   methods that need second-order structure); rhs_evals() counts those actually made since
///   init(). An implicit method (implicit_steppers.hpp) evaluates f once per Newton iteration:
///   stages() is then the number of stages of its formula, rhs_evals() still counts every
///   evaluation.
/// - A step that cannot be taken (Newton does not converge) throws SolverError.
/// - Methods with needs_second_order() require sys.is_second_order(); init() throws
///   std::invalid_argument otherwise.
///
/// Linear stability (docs/stability.md). A method declares one of two models:
/// - StabilityModel::dahlquist: on y' = lambda y one step multiplies y by R(z), z = h lambda.
///   stability_increment(z) returns R(z) - 1, computed without cancellation near z = 0 (so that
///   |R|^2 - 1 = 2 Re(R - 1) + |R - 1|^2 keeps its sign for small z).
/// - StabilityModel::oscillator (the second-order methods): on x'' = -w^2 x - 2 zeta w x' one step
///   maps (x, v/w) by the amplification matrix M(h w, zeta) = I + E; oscillator_increment()
///   returns E. The step is stable when the spectral radius of M is <= 1.
/// Calling the capability a method does not declare throws std::logic_error.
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
  /// True for the methods that solve a nonlinear system per step (NewtonStepper).
  virtual bool is_implicit() const { return false; }
  /// True when the last stage's evaluation is the next step's first (first same as last).
  virtual bool fsal() const { return false; }
  virtual void init(const OdeSystem& sys) = 0;
  virtual void step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) = 0;
  /// Evaluations of f (or of the acceleration) since the last init().
  std::int64_t rhs_evals() const { return rhs_evals_; }
  /// @brief Adds the method's Jacobian and linear-solver counters since the last init() to
  /// stats (jac_evals, lin_setups, lin_solves, factorizations, ...). Explicit methods have none:
  /// the default does nothing.
  /// The method's own settings beyond the step, as (key, value) text (implicit methods: the
  /// linear solver, KLU ordering and Newton parameters); empty by default.
  virtual std::vector<std::pair<std::string, std::string>> settings() const { return {}; }
  virtual void linear_stats(IntegrationStats& stats) const;

  /// @name Linear stability
  ///@{
  enum class StabilityModel { none, dahlquist, oscillator };
  virtual StabilityModel stability_model() const { return StabilityModel::none; }
  /// @brief R(z) - 1 on y' = lambda y, z = h lambda (dahlquist model only).
  virtual std::complex<Real> stability_increment(std::complex<Real> z) const;
  /// @brief The stability function R(z) = 1 + stability_increment(z).
  std::complex<Real> stability_function(std::complex<Real> z) const {
    return Real(1) + stability_increment(z);
  }
  /// @brief E = M - I for one step on x'' = -w^2 x - 2 zeta w x' in the variables (x, v/w)
  /// (oscillator model only).
  /// @param[in] hw the step times the undamped frequency, h w >= 0
  /// @param[in] zeta the damping ratio, >= 0
  virtual Eigen::Matrix2d oscillator_increment(Real hw, Real zeta) const;
  /// @brief The amplification matrix M(h w, zeta) = I + oscillator_increment(hw, zeta).
  Eigen::Matrix2d amplification_matrix(Real hw, Real zeta) const {
    return Eigen::Matrix2d::Identity() + oscillator_increment(hw, zeta);
  }
  ///@}

  /// @name Error estimate and own interpolant (the adaptive methods, AdaptiveIntegrator)
  /// A method with an error estimate (an embedded pair, Rosenbrock, Radau) declares
  /// error_order() > 0 and implements step_with_error(); AdaptiveIntegrator then controls its
  /// step. A method with a continuous extension of its own declares interpolant_order() > 0 and
  /// implements interpolate(theta); the drivers use it instead of the cubic Hermite one.
  ///@{
  /// @brief The order q of the error estimate: the estimate of a step of size h is O(h^{q+1})
  /// (per step) or O(h^q) (per unit step, error_per_unit_step()). 0: the method has none.
  virtual int error_order() const { return 0; }
  /// True when the estimate is of the error per unit step (divided by h); false: per step.
  virtual bool error_per_unit_step() const { return false; }
  /// @brief One step that also estimates its local error.
  /// @param[in] f0 f(t, y), supplied by the driver (the method does not evaluate it again)
  /// @param[out] y_next the solution of the method (the higher-order one: local extrapolation)
  /// @param[out] f_next when fsal(): f(t + h, y_next), the next step's f0; else untouched
  /// @param[out] error the local error estimate, a vector whose weighted norm the driver takes
  /// y, f0, y_next, f_next and error must not alias; no allocation. SolverError as step().
  /// The default throws std::logic_error (no estimate).
  virtual void step_with_error(const OdeSystem& sys, Real t, Real h, ConstVectorRef y,
                               ConstVectorRef f0, VectorRef y_next, VectorRef f_next,
                               VectorRef error);
  /// @brief The order of the method's own continuous extension (0: none; the drivers then use
  /// the cubic Hermite interpolant).
  virtual int interpolant_order() const { return 0; }
  /// @brief y(t + theta h) of the last step taken (step() or step_with_error()), theta in
  /// [0, 1]. Only where interpolant_order() > 0; the default throws std::logic_error.
  virtual void interpolate(Real theta, VectorRef y) const;
  ///@}

 protected:
  std::int64_t rhs_evals_ = 0;
};

}  // namespace ordo
