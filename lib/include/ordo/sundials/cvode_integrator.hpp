// SPDX-License-Identifier: BSD-3-Clause
// CVODE (variable-order, variable-step BDF and Adams-Moulton, SUNDIALS) behind ordo's Integrator
// interface. No SUNDIALS type appears here: the solver lives behind a pimpl in
// lib/src/sundials/cvode_integrator.cpp.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ordo/integrate/integrator.hpp"

namespace ordo {

enum class CvodeMethod {
  bdf,   ///< "cvode-bdf": BDF of orders 1-5, for stiff problems
  adams  ///< "cvode-adams": Adams-Moulton of orders 1-12, for non-stiff problems
};

/// @brief CVODE as an ordo Integrator ("cvode-bdf", "cvode-adams").
///
/// Both methods solve their implicit corrector equations by Newton iteration with the linear
/// solver options.linsol (see sundials_linear_solvers()):
/// - "dense": SUNDIALS' dense LU; the analytic Jacobian (copied from the sparse one, or written
///   straight into the matrix by sys.dense_jacobian()) when the system has one, otherwise
///   SUNDIALS' difference quotient.
/// - "band": band LU with bandwidths read from sys.jacobian_pattern() (full bandwidth without a
///   Jacobian); analytic Jacobian or difference quotient likewise.
/// - "klu": sparse LU (KLU; ordering options.ordering, default AMD) on the pattern of
///   sys.jacobian_pattern(), or on the full n x n pattern of a dense Jacobian; needs an analytic
///   Jacobian (OptionError otherwise).
/// - "gmres": matrix-free restarted GMRES (maxl 5), Jacobian-vector products by difference
///   quotients; left-preconditioned by options.sundials.preconditioner (the system's own, or
///   ordo's block-Jacobi), unpreconditioned by default.
/// - "reduced-klu", "reduced-cg": ordo's solvers of the reduced 3n x 3n Newton system of a
///   second-order system, (I - gamma C - gamma^2 K) dv = r2 + gamma K r1 (ordo::NewtonSystem,
///   docs/linear_solvers.md), by KLU or block-Jacobi preconditioned CG; need is_second_order()
///   and an analytic Jacobian (InputError otherwise).
/// - "" (default): default_linear_solver(sys): "dense" for small systems (n <= 4, or n <= 8 with
///   only a dense Jacobian) and without an analytic Jacobian, else "reduced-klu" for a
///   second-order system, "klu" otherwise (measured, docs/linear_solvers.md).
/// - options.sundials: the typed options and the pass-through of the settings table, checked
///   by the constructor (OptionError naming the field).
///
/// Settings, set explicitly so that a run is reproducible from its options on any SUNDIALS
/// version: scalar rtol and atol, maximum order 5 (BDF) / 12 (Adams), h_init (0: CVODE's
/// estimate), h_max (0: unbounded), and every other option that shapes the steps (step-size
/// bounds, error-test and convergence-failure limits, Newton iteration, linear-solver setup and
/// Jacobian frequencies, ...) at SUNDIALS 6.4.1's default value. settings() lists them all; the
/// table is in docs/methods.md, "SUNDIALS solver settings".
///
/// Contract (in addition to Integrator's):
/// - step(t_stop) is one internal CVODE step (CV_ONE_STEP) with the stop time t_stop: it never
///   passes t_stop, and when it reaches t_stop, time() == t_stop exactly and state() is CVODE's
///   own solution there (CVODE 6.4 lands the step on the stop time; nothing is interpolated).
///   step(time()) is a no-op; a t_stop behind time() throws InputError.
/// - state() is the vector CVODE writes its solution into (no copies).
/// - options.max_steps bounds accepted + failed steps since init(); step() throws SolverError
///   "... step budget of N steps exhausted at t = ..." when it is used up.
/// - An exception thrown by the system's rhs() or jacobian() stops the solver and is rethrown as
///   SolverError with the original message; SUNDIALS failures throw SolverError naming the
///   function, the flag (CV_...) and SUNDIALS' message. SUNDIALS prints nothing itself.
/// - stats(): steps = accepted steps; failed_steps = error-test failures + steps failed by
///   nonlinear (Newton) convergence failures; rhs_evals = evaluations of f including those spent
///   in difference-quotient Jacobians and Jacobian-vector products; jac_evals = Jacobian
///   evaluations (analytic or difference quotient; 0 with gmres); lin_setups = linear-solver
///   setups (factorisations for dense, band, klu); lin_solves = Newton iterations, i.e. linear
///   systems solved (GMRES inner iterations are not counted).
class CvodeIntegrator final : public Integrator {
 public:
  /// @throws InputError when options.table is set (CVODE has no tables) or options.linsol is not
  ///         one of sundials_linear_solvers().
  CvodeIntegrator(CvodeMethod method, const IntegratorOptions& options);
  ~CvodeIntegrator() override;
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;
  /// Movable (the solver stays where it is, behind the pimpl); a moved-from integrator may only
  /// be destroyed or assigned to.
  CvodeIntegrator(CvodeIntegrator&&) noexcept;
  CvodeIntegrator& operator=(CvodeIntegrator&&) noexcept;

  std::string_view name() const override;
  /// @throws InputError for a linear solver the system cannot use (klu without a Jacobian).
  void init(const OdeSystem& sys, Real t0, ConstVectorRef y0) override;
  Real time() const override;
  const Vector& state() const override;
  IntegrationStats stats() const override;
  /// @brief Every setting as (key, value) text (see Integrator::settings()): method, SUNDIALS
  /// version, tolerances, h_init, h_max, max order, the step-size controller's bounds, failure
  /// limits, Newton and linear-solver interface options; after init() also the resolved "linsol",
  /// "klu_ordering" (klu, reduced-klu), the Jacobian source and the linear solver's own options.
  std::vector<std::pair<std::string, std::string>> settings() const override;

  /// @name Dense output, events, restarts (Integrator): SUNDIALS' own interpolant and root
  /// finding; restart() reinitialises the solver at (t, y) with every option kept.
  ///@{
  /// CVODE's interpolant is the Nordsieck polynomial of the order in use: up to max_order.
  int dense_output_order() const override;
  Real step_start() const override;
  void interpolate(Real t, VectorRef y) override;
  void restart(Real t, ConstVectorRef y) override;
  bool locates_events() const override { return true; }
  void attach_events(const Events& events) override;
  std::vector<std::pair<std::size_t, int>> events_found() const override;
  ///@}

  /// The linear solver in use since the last init() (one of sundials_linear_solvers();
  /// `automatic` before).
  LinearSolver linsol() const;

 protected:
  Real do_step(Real t_stop) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Linear solvers accepted by implicit SUNDIALS methods: dense, band, klu, gmres, reduced-klu,
/// reduced-cg. (Declared identically in arkode_integrator.hpp.)
std::vector<LinearSolver> sundials_linear_solvers();

}  // namespace ordo
