// SPDX-License-Identifier: BSD-3-Clause
// The typed options of every integrator: tolerances and steps, the linear solver and KLU
// ordering of implicit methods, the Newton settings of the hand-written implicit methods.
// Text is parsed into these types once, at the edge (CLI, scene file); the library only ever
// sees the enums. Errors name the option's field (OptionError), not a front end's flag.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ordo/core/ode_system.hpp"

namespace ordo {

/// @brief The linear solver of an implicit method's Newton iteration.
enum class LinearSolver {
  automatic,    ///< the method's default for the system (default_linear_solver())
  dense,        ///< dense LU (SUNDIALS' or, hand-written methods, Eigen's; J analytic or by DQ)
  band,         ///< SUNDIALS band LU on the Jacobian's bandwidth
  klu,          ///< sparse LU (KLU) of I - gamma J (needs an analytic Jacobian, sparse or dense)
  gmres,        ///< SUNDIALS SPGMR, matrix-free (difference-quotient J v), no preconditioner
  reduced_klu,  ///< second-order systems: KLU of the 3n x 3n reduced matrix (ordo NewtonSystem)
  reduced_cg    ///< second-order systems: block-Jacobi CG on the reduced matrix, KLU fallback
};

/// "automatic", "dense", "band", "klu", "gmres", "reduced-klu", "reduced-cg".
std::string_view to_string(LinearSolver solver);
/// @brief The solver of a name (every name of to_string() but "automatic").
/// @throws OptionError on field "linsol" for any other text, listing the valid names.
LinearSolver parse_linear_solver(std::string_view text);
/// True for reduced_klu and reduced_cg (second-order systems only).
bool is_reduced(LinearSolver solver);
/// True for the solvers that factor with KLU: klu, reduced_klu, and reduced_cg's fallback.
bool uses_klu(LinearSolver solver);
/// Whose dense LU a method uses: SUNDIALS' (CVODE, ARKODE; unblocked) or Eigen's (the
/// hand-written implicit methods' NewtonSystem; blocked, 3-5x faster at n = 16).
enum class DenseFactorization { sundials, eigen };
/// @brief The solver `automatic` stands for, chosen by size and structure where it was measured
/// faster (docs/linear_solvers.md, "The default linear solver"): dense without an analytic
/// Jacobian; dense up to n = 4 (SUNDIALS) / 16 (Eigen) for a sparse Jacobian, and up to n = 8
/// (SUNDIALS) / any n (Eigen) for a system with only a dense Jacobian; above, reduced_klu for a
/// second-order system and klu for another.
LinearSolver default_linear_solver(const OdeSystem& sys,
                                   DenseFactorization lu = DenseFactorization::sundials);
/// @brief Resolves `automatic` (default_linear_solver(sys, lu)) and checks that sys can use the
/// solver.
/// @throws OptionError on field "linsol": klu without an analytic Jacobian; a reduced solver on a
///         system that is not second order or has no analytic Jacobian.
LinearSolver resolve_linear_solver(LinearSolver requested, const OdeSystem& sys,
                                   DenseFactorization lu = DenseFactorization::sundials);

/// KLU's fill-reducing ordering.
enum class KluOrdering {
  amd,  ///< AMD on A + A^T (ordo's default: measured faster on ordo's sheets, docs/performance.md)
  colamd  ///< COLAMD on A (SUNDIALS' default)
};
/// "amd" or "colamd".
std::string_view to_string(KluOrdering ordering);
/// @throws OptionError on field "ordering" unless text is "amd" or "colamd".
KluOrdering parse_klu_ordering(std::string_view text);

/// @brief The simplified Newton iteration of the hand-written implicit methods
/// (NewtonStepper; Hairer, Wanner, Solving ODEs II, sec. IV.8).
struct NewtonOptions {
  /// Converged when the correction's max norm is <= tol * (1 + |y|_inf).
  Real tol = 1e-12;
  int max_iterations = 30;       ///< give up (SolverError) after this many iterations
  int iterations_per_setup = 8;  ///< a fresh Jacobian and matrix after this many on one matrix
  Real max_contraction = 0.5;    ///< a fresh Jacobian when theta = |dz_k| / |dz_k-1| exceeds it

  bool operator==(const NewtonOptions&) const = default;
};

/// The N_Vector implementation of the SUNDIALS methods (docs/methods.md, "Bit for bit").
enum class NVectorKind {
  ordo,   ///< ordo's own (default): compiled with ordo's flags; reductions in partial sums
  serial  ///< SUNDIALS' NVECTOR_SERIAL: the steps of a raw SUNDIALS program, to the bit
};
/// "ordo" or "serial".
std::string_view to_string(NVectorKind kind);
/// @throws OptionError on field "nvector" unless text is "ordo" or "serial".
NVectorKind parse_nvector_kind(std::string_view text);
/// ARKODE's time-step controller (*SetAdaptivityMethod), each with SUNDIALS 6.4's parameters.
enum class AdaptivityController {
  pid,                  ///< k1 0.58, k2 0.21, k3 0.1 (ARKStep's default)
  pi,                   ///< k1 0.8, k2 0.31 (ERKStep's default)
  i,                    ///< k1 1
  explicit_gustafsson,  ///< k1 0.367, k2 0.268
  implicit_gustafsson,  ///< k1 0.98, k2 0.95
  imex_gustafsson       ///< k1 0.367, k2 0.268, k3 0.95
};
/// "pid", "pi", "i", "explicit-gustafsson", "implicit-gustafsson", "imex-gustafsson".
std::string_view to_string(AdaptivityController controller);
/// @throws OptionError on field "sundials.controller" for another text, listing the valid ones.
AdaptivityController parse_adaptivity_controller(std::string_view text);

/// ARKStep's predictor of the implicit stages (ARKStepSetPredictorMethod 0-5).
enum class ImplicitPredictor {
  trivial,            ///< 0: the last step's solution (ARKStep's default)
  maximum_order,      ///< 1: the interpolant of the last step at its maximum order
  variable_order,     ///< 2: the interpolant's order lowered further from the last step
  cutoff,             ///< 3: maximum order close to the last step, first order further away
  bootstrap,          ///< 4: a second-order predictor from the stage's own data
  minimum_correction  ///< 5: the last step's solution plus a minimal correction
};
/// "trivial", "maximum-order", "variable-order", "cutoff", "bootstrap", "minimum-correction".
std::string_view to_string(ImplicitPredictor predictor);
/// @throws OptionError on field "sundials.predictor" for another text, listing the valid ones.
ImplicitPredictor parse_implicit_predictor(std::string_view text);

/// The preconditioner of SUNDIALS' GMRES (left preconditioning in SPGMR).
enum class Preconditioner {
  none,         ///< unpreconditioned (the default)
  system,       ///< the system's own (OdeSystem::preconditioner_setup/solve)
  block_jacobi  ///< ordo's block-Jacobi on I - gamma J (6x6 per particle of y = [x; v], else 1x1)
};
/// "none", "system", "block-jacobi".
std::string_view to_string(Preconditioner preconditioner);
/// @throws OptionError on field "sundials.preconditioner" for another text.
Preconditioner parse_preconditioner(std::string_view text);

/// @brief The SUNDIALS options people reach for when a solver fails, typed; unset (nullopt)
/// means the value of docs/methods.md's settings tables (SUNDIALS 6.4.1's default). The method
/// table rejects one set for a method that does not take it (MethodInfo::sundials_options).
struct SundialsOptions {
  std::optional<Real> h_min;              ///< min_step: smallest step, >= 0 (every method)
  std::optional<int> max_err_test_fails;  ///< error-test failures per step, >= 1 (every method)
  std::optional<int> max_conv_fails;      ///< convergence failures per step (implicit methods)
  std::optional<int> max_nonlin_iters;    ///< Newton iterations per solve (implicit methods)
  std::optional<Real> nonlin_conv_coef;   ///< Newton's safety factor on the tolerance, > 0
  std::optional<bool> stab_lim_det;       ///< BDF stability-limit detection (cvode-bdf)
  std::optional<AdaptivityController> controller;        ///< arkode-*: the step controller
  std::optional<ImplicitPredictor> predictor;            ///< arkode-dirk, arkode-imex
  Preconditioner preconditioner = Preconditioner::none;  ///< linsol gmres only
  /// @brief The pass-through: (key, value) of any other setting of the adapter's settings table,
  /// keys as settings() prints them, values as text (several numbers separated by blanks). The
  /// adapter checks each when it is made: an unknown key, a bad value, a key of a typed option.
  std::vector<std::pair<std::string, std::string>> settings;

  /// The fields set away from their defaults, as named after "sundials." in OptionError.
  std::vector<std::string> set_fields() const;
  bool operator==(const SundialsOptions&) const = default;
};

/// @brief Options of every integrator. Each integrator reads the fields that apply to it; the
/// method table (methods/registry.hpp) rejects a field set for a method that does not take it.
struct IntegratorOptions {
  Real h = 0;        ///< fixed step size (fixed-step methods; required there)
  Real rtol = 1e-6;  ///< relative tolerance (adaptive methods)
  Real atol = 1e-9;  ///< absolute tolerance (adaptive methods), > 0, for every component ...
  /// ... unless this is not empty: one absolute tolerance per state component (each finite and
  /// > 0; its size is checked against the system by the integrator's init(), OptionError on
  /// "atol"). The error weights are then 1 / (rtol |y_i| + atol_components_i).
  Vector atol_components;
  Real h_init = 0;  ///< initial step of adaptive methods; 0 lets the method estimate it
  Real h_max = 0;   ///< largest step of adaptive methods; 0 means unbounded
  std::int64_t max_steps = 10'000'000;  ///< budget of accepted + failed steps per integration
  /// Implicit methods: the linear solver; each method lists the ones it accepts
  /// (MethodInfo::linsols).
  LinearSolver linsol = LinearSolver::automatic;
  /// KLU's ordering for the KLU-based solvers (uses_klu()); unset means amd.
  std::optional<KluOrdering> ordering;
  NewtonOptions newton;  ///< the hand-written implicit methods (MethodInfo::takes_newton)
  std::string table;     ///< arkode-erk / arkode-dirk: an ARKODE Butcher table name ("" = default)
  /// cvode-bdf (1..5) and cvode-adams (1..12): the largest order CVODE may use (0 = the
  /// method's largest). BDF2 is A-stable, orders 3-5 are not stable on the whole imaginary axis.
  int max_order = 0;
  /// xpbd: substeps per step (0 = the method's default, 10); each substep is one predict step
  /// and one constraint sweep at h / substeps.
  int substeps = 0;
  /// SUNDIALS methods: the N_Vector implementation (ordo's own, or NVECTOR_SERIAL).
  NVectorKind nvector = NVectorKind::ordo;
  SundialsOptions sundials;  ///< the SUNDIALS methods' typed options and pass-through

  /// KLU's ordering in effect: *ordering, or amd.
  KluOrdering klu_ordering() const { return ordering.value_or(KluOrdering::amd); }
  /// True when atol_components gives one absolute tolerance per component.
  bool per_component_atol() const { return atol_components.size() > 0; }
  /// @brief The absolute tolerances in effect on a state of n components: atol_components, or
  /// atol n times.
  /// @throws OptionError on "atol" when atol_components is set and has not n entries.
  Vector atol_vector(Index n) const;
  /// @brief The absolute tolerance in effect as settings() reports it: setting_text(atol), or
  /// the components' texts separated by commas ("1e-08,1e-14,1e-06").
  std::string atol_text() const;
  /// @brief Checks the values on their own (not against a method).
  /// atol and each of atol_components: finite and > 0.
  /// @throws OptionError naming the first bad field ("h", "rtol", "newton.tol", ...).
  void validate() const;
  /// @return true when validate() would not throw; otherwise false with its message in *why.
  bool is_valid(std::string* why) const;
};

/// @brief The field names of IntegratorOptions as OptionError gives them, in declaration order
/// ("h", "rtol", ..., "newton.tol", "newton.max_iterations", ...): front ends map each to their
/// own name for it.
const std::vector<std::string>& integrator_option_fields();

}  // namespace ordo
