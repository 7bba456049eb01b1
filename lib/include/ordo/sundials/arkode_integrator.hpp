// SPDX-License-Identifier: BSD-3-Clause
// ARKODE (adaptive explicit, diagonally implicit and IMEX Runge-Kutta methods, SUNDIALS) behind
// ordo's Integrator interface. No SUNDIALS type appears here: the solver lives behind a pimpl in
// lib/src/sundials/arkode_integrator.cpp.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ordo/integrate/integrator.hpp"

namespace ordo {

enum class ArkodeMethod {
  erk,   ///< "arkode-erk": ERKStep; default ARKODE_ZONNEVELD_5_3_4 (order 4, embedded 3)
  dirk,  ///< "arkode-dirk": ARKStep implicit; default ARKODE_SDIRK_5_3_4 (order 4, embedded 3)
  imex   ///< "arkode-imex": ARKStep ImEx; ARK4(3)6L (ARKODE_ARK436L2SA_ERK_6_3_4 + _DIRK_6_3_4)
};

/// @brief ARKODE as an ordo Integrator ("arkode-erk", "arkode-dirk", "arkode-imex").
///
/// - arkode-erk calls only sys.rhs(); it builds no matrix and never asks for a Jacobian.
///   options.table picks any table of arkode_erk_table_names(); options.linsol must be automatic.
///   SUNDIALS 6.4's ERKStep wrongly reuses the last stage of every table with c_s = 1 as the next
///   step's first stage (llnl/sundials#311), which changes non-FSAL tables such as Heun-Euler,
///   Verner 8(5)6, Fehlberg 7(8), Sayfy-Aburub and the ARK*_ERK tables into lower-order methods.
///   For those tables the adapter resets ERKStep to its own solution before each step, so the
///   first stage is evaluated afresh: the correct method at its correct cost (s evaluations per
///   step); the step sequence is otherwise unchanged. The default table (c_5 = 3/4) is unaffected.
/// - arkode-dirk treats all of f implicitly (Jacobian df/dy); options.table picks any table of
///   arkode_dirk_table_names().
/// - arkode-imex needs sys.has_split(): f_E = sys.rhs_explicit() explicitly, f_I =
///   sys.rhs_implicit() implicitly with the Jacobian sys.implicit_jacobian(); options.table must
///   be empty.
/// - Implicit stages are solved by Newton iteration with options.linsol, exactly as for
///   CvodeIntegrator (sundials_linear_solvers(); default default_linear_solver(sys), and dense for
///   IMEX on a system without a sparse Jacobian). For IMEX the reduced solvers use the
///   blocks of f_I's Jacobian (sys.implicit_acceleration_jacobian(), or cut out of
///   sys.implicit_jacobian()).
///
/// Settings, set explicitly so that a run is reproducible from its options on any SUNDIALS
/// version: the table (by name, see table()), scalar rtol and atol, h_init (0: ARKODE's
/// estimate), h_max (0: unbounded), and every other option that shapes the steps at SUNDIALS
/// 6.4.1's default value: the step controller (ARKStep: PID k1 = 0.58, k2 = 0.21, k3 = 0.1,
/// safety 0.96, bias 1.5, growth 20; ERKStep: PI k1 = 0.8, k2 = 0.31, safety 0.99, bias 1.2,
/// growth 25) and its bounds, failure limits, the Newton iteration and the linear-solver
/// interface. settings() lists them all; the table is in docs/methods.md, "SUNDIALS solver
/// settings".
/// Note: with those defaults (linear-solver setups lagged up to 20 steps, a convergence-rate
/// estimate carried across stages) arkode-dirk can be much less accurate than rtol on undamped
/// oscillatory problems (measured on a harmonic oscillator: 6-40000 rtol, against ~1.5 rtol with
/// a setup every step); on damped problems it stays well below rtol.
///
/// Contract (in addition to Integrator's): as CvodeIntegrator's, with ARK_ONE_STEP, ARK_... flag
/// names, and stats() counted the same way; rhs_evals counts an f_E and an f_I evaluation at the
/// same stage as one (it is max(#f_E, #f_I) plus the evaluations spent in difference quotients);
/// lin_solves = Newton iterations (0 for arkode-erk).
class ArkodeIntegrator final : public Integrator {
 public:
  /// @throws InputError for an unknown options.table (the message lists the valid ones), a table
  ///         or linear solver the method does not take.
  ArkodeIntegrator(ArkodeMethod method, const IntegratorOptions& options);
  ~ArkodeIntegrator() override;
  ArkodeIntegrator(const ArkodeIntegrator&) = delete;
  ArkodeIntegrator& operator=(const ArkodeIntegrator&) = delete;
  /// Movable (the solver stays where it is, behind the pimpl); a moved-from integrator may only
  /// be destroyed or assigned to.
  ArkodeIntegrator(ArkodeIntegrator&&) noexcept;
  ArkodeIntegrator& operator=(ArkodeIntegrator&&) noexcept;

  std::string_view name() const override;
  /// @throws InputError when the system lacks what the method needs (a split for arkode-imex, a
  ///         Jacobian for klu).
  void init(const OdeSystem& sys, Real t0, ConstVectorRef y0) override;
  Real time() const override;
  const Vector& state() const override;
  IntegrationStats stats() const override;
  /// @brief Every setting as (key, value) text (see Integrator::settings()): method, SUNDIALS
  /// version, table, tolerances, h_init, h_max, the controller and its parameters, failure
  /// limits; for arkode-dirk and arkode-imex also the Newton and linear-solver interface
  /// options, and after init() the resolved "linsol", "klu_ordering" (klu, reduced-klu), the
  /// Jacobian source and the linear solver's own options.
  std::vector<std::pair<std::string, std::string>> settings() const override;

  /// The Butcher table(s) in use, e.g. "ARKODE_ZONNEVELD_5_3_4" or, for arkode-imex,
  /// "ARKODE_ARK436L2SA_ERK_6_3_4 + ARKODE_ARK436L2SA_DIRK_6_3_4".
  std::string_view table() const;
  /// @name Dense output, events, restarts (Integrator): SUNDIALS' own interpolant and root
  /// finding; restart() reinitialises the solver at (t, y) with every option kept.
  ///@{
  /// ARKODE's Hermite interpolant of degree min(5, q - 1), q the table's order (at least 1).
  int dense_output_order() const override;
  Real step_start() const override;
  void interpolate(Real t, VectorRef y) override;
  void restart(Real t, ConstVectorRef y) override;
  bool locates_events() const override { return true; }
  void attach_events(const Events& events) override;
  std::vector<std::pair<std::size_t, int>> events_found() const override;
  ///@}

  /// The linear solver in use since the last init() ("" for arkode-erk and before init()).
  LinearSolver linsol() const;

 protected:
  Real do_step(Real t_stop) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Names of ARKODE's explicit Butcher tables usable with options.table for arkode-erk (those
/// with an embedded method, which adaptive stepping needs), e.g. "ARKODE_DORMAND_PRINCE_7_4_5".
std::vector<std::string> arkode_erk_table_names();
/// Names of ARKODE's diagonally implicit Butcher tables usable with options.table for
/// arkode-dirk, e.g. "ARKODE_SDIRK_5_3_4".
std::vector<std::string> arkode_dirk_table_names();

/// Linear solvers accepted by implicit SUNDIALS methods: {"dense", "band", "klu", "gmres",
/// "reduced-klu", "reduced-cg"}.
/// (Declared identically in cvode_integrator.hpp.)
std::vector<LinearSolver> sundials_linear_solvers();

}  // namespace ordo
