// SPDX-License-Identifier: BSD-3-Clause
// The hand-written implicit one-step methods: backward Euler and the implicit midpoint rule,
// solved by a simplified Newton iteration, and the linearly implicit Euler step of Baraff and
// Witkin (one Newton step per step). Their linear systems (I - gamma J) dy = r go through
// ordo::NewtonSystem (KLU, or the reduced 3n x 3n systems of second-order systems).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ordo/linear/newton_system.hpp"
#include "ordo/steppers/stepper.hpp"

namespace ordo {

/// @brief The Newton machinery shared by the implicit steppers: the NewtonSystem built by
/// init(), the workspace, and the solver counters.
///
/// Contract (in addition to Stepper's):
/// - The constructor reads options.linsol (automatic: default_linear_solver(sys,
///   DenseFactorization::eigen), dense LU up to n = 16 or for a dense-only Jacobian, else
///   reduced-klu for a second-order system and klu otherwise), options.klu_ordering() and
///   options.newton, and checks them (OptionError naming "linsol" for a solver other than dense,
///   klu, reduced-klu, reduced-cg, or the bad newton.* field): bad options fail before any
///   system is seen.
/// - init(sys) builds the NewtonSystem for sys (InputError when the system has no analytic
///   Jacobian, or a reduced solver is asked for a system without second-order structure); step()
///   then allocates nothing except in KLU's first factorisation (and a first CG fallback).
/// - rhs_evals() counts every evaluation of f, one per Newton iteration; stages() is the number
///   of stages of the formula (1), not a bound on the evaluations of a step.
/// - step() throws SolverError when Newton does not converge in newton.max_iterations, when an
///   iterate is not finite, or when the Newton matrix is singular (a fixed-step method cannot
///   reduce its step; the driver reports the failure).
class NewtonStepper : public Stepper {
 public:
  /// The round-off floor of solve_stage(): 1e3 eps (1 + max(|y + scale z|_inf, scale |z|_inf)).
  static constexpr Real roundoff_ulps = 1e3;

  explicit NewtonStepper(const IntegratorOptions& options);
  ~NewtonStepper() override;

  void init(const OdeSystem& sys) override;
  /// Jacobian evaluations, setups, solves and the linear solver's counters since init().
  void linear_stats(IntegrationStats& stats) const override;
  bool is_implicit() const override { return true; }
  /// linsol (resolved after init(), else as requested), klu_ordering, and for the iterating
  /// methods newton_tol, newton_max_iterations, newton_iterations_per_setup,
  /// newton_max_contraction.
  std::vector<std::pair<std::string, std::string>> settings() const override;

  const NewtonOptions& newton_options() const { return newton_options_; }
  /// The linear solver in use (dense, klu, reduced_klu, reduced_cg); `automatic` before init().
  LinearSolver linsol() const;
  /// Newton iterations since init() (equal to rhs_evals() for the Newton methods when no step
  /// was damped: each backtrack costs one more f evaluation).
  std::int64_t newton_iterations() const { return newton_iterations_; }
  /// Halvings of the Newton step by the line search since init().
  std::int64_t newton_backtracks() const { return backtracks_; }
  /// Newton steps taken damped (lambda < 1) since init().
  std::int64_t newton_damped_steps() const { return damped_steps_; }
  /// The most halvings of one Newton step (lambda >= 2^-max_backtracks).
  static constexpr int max_backtracks = 8;

 protected:
  /// @brief Solves z = gamma f(t_f, y + z) by simplified Newton and returns with z_ holding z.
  /// @param[in] scale the solution is y + scale z: its correction, scale |dz|_inf, is tested
  /// @param[in] stage the stage's index in the step (0 for a one-stage method): its predictor
  /// Contract:
  /// - Predictor: the iteration starts from the z this stage converged to in the previous step,
  ///   times h / h_previous (z ~ gamma f is proportional to h; its error is O(h^2) where z = 0's
  ///   is O(h)); from z = 0 on the first step after init().
  /// - The Newton matrix I - gamma J is set up at the predicted stage (t_f, y + z_0) and re-set
  ///   up at the current iterate (and the correction solved again) when the contraction
  ///   theta = |dz_k| / |dz_{k-1}| exceeds newton.max_contraction, after iterations_per_setup
  ///   solves on one matrix, or after a damped step.
  /// - Damping (Deuflhard's natural monotonicity test, affine invariant): a step dz above
  ///   sqrt(newton.tol) (1 + |y|) is taken in full only when the next simplified Newton
  ///   correction shrinks, scale |M^{-1} r(z + lambda dz)|_inf <= (1 - lambda/4) scale |dz|_inf
  ///   with r(z) = gamma f(t_f, y + z) - z and M the current matrix; otherwise lambda halves, at
  ///   most max_backtracks times (each trial costs one f evaluation and one solve; the last
  ///   trial is taken), and the matrix is re-set up at the damped iterate. The trial correction
  ///   of lambda = 1 is the next iteration's, so where the full steps contract (every easy
  ///   problem) the iterates, iterations and f evaluations are those of the undamped
  ///   iteration from the same start.
  /// - Converged when scale |dz|_inf <= newton.tol (1 + |y + scale z|_inf), or when a correction
  ///   below the round-off floor no longer contracts.
  void solve_stage(const OdeSystem& sys, Real t, Real h, Real t_f, Real gamma, ConstVectorRef y,
                   Real scale, int stage);
  /// Sets up I - gamma J with J at (t_jac, y_jac) (reuse_jacobian: the J of the last setup);
  /// SolverError naming (t, h) when it is singular.
  void setup(Real t_jac, ConstVectorRef y_jac, Real gamma, Real t, Real h,
             bool reuse_jacobian = false);
  /// The linear solve of one Newton step: (I - gamma J) dz_ = r_, J of the last setup.
  void linear_solve(Real gamma, Real y_norm);

  NewtonSystem& newton() { return *newton_; }
  /// r = gamma f(t_f, y + z) - z, with f_ and y_stage_ = y + z at z (one f evaluation).
  void residual_at(const OdeSystem& sys, Real t_f, Real gamma, ConstVectorRef y, ConstVectorRef z,
                   VectorRef r);
  /// False for a method that takes one linearised step instead of iterating (its Newton
  /// settings then do not apply and are not reported).
  virtual bool iterates() const { return true; }

  LinearSolver requested_linsol_ = LinearSolver::automatic;
  KluOrdering ordering_ = KluOrdering::amd;
  NewtonOptions newton_options_;
  std::unique_ptr<NewtonSystem> newton_;
  Vector z_, dz_, r_, f_, y_stage_;
  std::int64_t newton_iterations_ = 0;

 private:
  /// z_ = the predictor of the stage (see solve_stage()).
  void predict(int stage, Real h);
  /// Stores the converged z_ of the stage for the next step's predictor.
  void remember(int stage, Real h);
  /// Moves z_ to z_ + lambda dz_ (the damping of solve_stage()), with r_, f_, y_stage_ at the
  /// new iterate and dz_ its correction on the same matrix. @return the contraction
  /// |dz_new| / |dz_old|, negated when the step was damped (lambda < 1).
  Real damped_step(const OdeSystem& sys, Real t_f, Real gamma, ConstVectorRef y, Real scale,
                   Real y_norm);
  /// dz = the solve of (I - gamma J) dz = r_ (linear_solve() into another vector).
  void linear_solve_into(Real gamma, Real y_norm, Vector& dz);

  Vector z_trial_, dz_trial_;
  Eigen::MatrixXd last_z_;    ///< n x stages(): each stage's converged z of the last step
  std::vector<Real> last_h_;  ///< the step of last_z_'s columns (0: none)
  std::int64_t backtracks_ = 0;
  std::int64_t damped_steps_ = 0;
};

/// @brief Backward (implicit) Euler: y_{n+1} = y_n + h f(t_n + h, y_{n+1}).
///
/// Order 1, 1 stage, no embedded method. Solved for z = y_{n+1} - y_n by simplified Newton
/// (NewtonStepper::solve_stage, gamma = h, the matrix at (t_n + h, y_n)); each iteration costs
/// one f evaluation and one linear solve. R(z) = 1 / (1 - z): A-stable and L-stable (stable for
/// every h on y' = lambda y, Re lambda <= 0; stiff components are damped, R(-inf) = 0), so it
/// also damps undamped oscillations (|R(i w h)| < 1: energy decays).
/// Reference: Hairer, Wanner, Solving ODEs II, sec. IV.3 and IV.8 (simplified Newton).
class ImplicitEuler final : public NewtonStepper {
 public:
  explicit ImplicitEuler(const IntegratorOptions& options = {}) : NewtonStepper(options) {}
  std::string_view name() const override { return "implicit-euler"; }
  int order() const override { return 1; }
  int stages() const override { return 1; }
  void step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) override;
  StabilityModel stability_model() const override { return StabilityModel::dahlquist; }
  /// R(z) - 1 = z / (1 - z).
  std::complex<Real> stability_increment(std::complex<Real> z) const override;
};

/// @brief Linearly implicit Euler, one Newton step of backward Euler per step:
/// y_{n+1} = y_n + (I - h J(t_n, y_n))^{-1} h f(t_n, y_n).
///
/// Order 1, 1 stage, exactly 1 f evaluation, 1 Jacobian, 1 setup and 1 linear solve per step.
/// For a second-order system it is the large-step cloth scheme of Baraff and Witkin:
/// dv = (I - h C - h^2 K)^{-1} (h a_n + h^2 K v_n), v_{n+1} = v_n + dv, x_{n+1} = x_n + h v_{n+1},
/// K = da/dx, C = da/dv at (t_n, x_n, v_n). On a linear autonomous system it equals backward Euler.
/// R(z) = 1 / (1 - z): A- and L-stable on linear problems. The linear solve is accurate to
/// newton.tol (1 + |y_n|_inf) for the iterative solver (reduced-cg), exact for the direct ones.
/// Reference: D. Baraff, A. Witkin, Large steps in cloth simulation, SIGGRAPH 1998, sec. 4-5;
/// Hairer, Wanner, Solving ODEs II, sec. IV.9 (linearly implicit Euler, Rosenbrock order 1).
class LinearlyImplicitEuler final : public NewtonStepper {
 public:
  explicit LinearlyImplicitEuler(const IntegratorOptions& options = {}) : NewtonStepper(options) {}
  std::string_view name() const override { return "implicit-euler-1"; }
  int order() const override { return 1; }
  int stages() const override { return 1; }
  void step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) override;
  StabilityModel stability_model() const override { return StabilityModel::dahlquist; }
  /// R(z) - 1 = z / (1 - z).
  std::complex<Real> stability_increment(std::complex<Real> z) const override;

 protected:
  bool iterates() const override { return false; }
};

/// @brief The implicit midpoint rule: y_{n+1} = y_n + h f(t_n + h/2, (y_n + y_{n+1}) / 2).
///
/// Order 2, 1 stage (the Gauss method with s = 1), no embedded method. Solved for the stage
/// Y = y_n + (h/2) f(t_n + h/2, Y) by simplified Newton (gamma = h/2, the matrix at
/// (t_n + h/2, y_n)); then y_{n+1} = 2 Y - y_n. R(z) = (1 + z/2) / (1 - z/2): A-stable, |R| = 1
/// on the imaginary axis (no damping of undamped oscillations; R(-inf) = -1, stiff components
/// are not damped either). Symplectic and symmetric; it conserves every quadratic invariant
/// (the energy of a linear oscillator, the angular momentum of Kepler's problem) up to the
/// Newton tolerance.
/// Reference: Hairer, Lubich, Wanner, Geometric Numerical Integration, sec. IV.2 and VI.4.
class ImplicitMidpoint final : public NewtonStepper {
 public:
  explicit ImplicitMidpoint(const IntegratorOptions& options = {}) : NewtonStepper(options) {}
  std::string_view name() const override { return "implicit-midpoint"; }
  int order() const override { return 2; }
  int stages() const override { return 1; }
  void step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) override;
  StabilityModel stability_model() const override { return StabilityModel::dahlquist; }
  /// R(z) - 1 = z / (1 - z/2).
  std::complex<Real> stability_increment(std::complex<Real> z) const override;
};

}  // namespace ordo
