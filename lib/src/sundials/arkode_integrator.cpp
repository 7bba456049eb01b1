// SPDX-License-Identifier: BSD-3-Clause
// ArkodeIntegrator: ARKODE's ERKStep (explicit) and ARKStep (DIRK, IMEX) behind ordo's
// Integrator, one internal step per do_step() with the stop time set to t_stop.
#include "ordo/sundials/arkode_integrator.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <sundials/sundials_version.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sundials/sundials_context.hpp>

#include "core/setting_text.hpp"
#include "ordo/core/errors.hpp"
#include "sundials/detail/check.hpp"
#include "sundials/detail/compat.hpp"
#include "sundials/detail/linear_system.hpp"
#include "sundials/detail/nvector_eigen.hpp"
#include "sundials/detail/system_bridge.hpp"

namespace ordo {
namespace sd = sundials_detail;
using detail::setting_text;

namespace {

/// Frees ERKStep or ARKStep memory (the two have separate free functions).
struct ArkodeMemDeleter {
  void (*free_memory)(void**) = nullptr;
  void operator()(void* mem) const noexcept { free_memory(&mem); }
};
using ArkodeMemPtr = std::unique_ptr<void, ArkodeMemDeleter>;

struct ButcherTableDeleter {
  void operator()(ARKodeButcherTable table) const noexcept { ARKodeButcherTable_Free(table); }
};
using ButcherTablePtr =
    std::unique_ptr<std::remove_pointer_t<ARKodeButcherTable>, ButcherTableDeleter>;

constexpr std::string_view default_erk_table = "ARKODE_ZONNEVELD_5_3_4";  // ERKSTEP_DEFAULT_4
constexpr std::string_view default_dirk_table = "ARKODE_SDIRK_5_3_4";     // ARKSTEP_DEFAULT_DIRK_4
constexpr ARKODE_ERKTableID imex_explicit_table = ARKODE_ARK436L2SA_ERK_6_3_4;  // ARK4(3)6L
constexpr ARKODE_DIRKTableID imex_implicit_table = ARKODE_ARK436L2SA_DIRK_6_3_4;
constexpr std::string_view imex_tables =
    "ARKODE_ARK436L2SA_ERK_6_3_4 + ARKODE_ARK436L2SA_DIRK_6_3_4";

/// A time-step controller of ARKODE 6.4 with its parameters.
struct ArkodeController {
  int method;             ///< ARK_ADAPT_PID, ARK_ADAPT_PI
  std::string_view name;  ///< "pid", "pi"
  Real k1, k2, k3;        ///< the controller's parameters (k3: PID only)
  Real safety_factor;     ///< *SetSafetyFactor
  Real error_bias;        ///< *SetErrorBias
  Real max_growth;        ///< *SetMaxGrowth
};

/// @brief Every ARKStep and ERKStep option that shapes the step sequence, at SUNDIALS 6.4.1's
/// default value.
///
/// init() sets each one explicitly, so that a run does not depend on the defaults of whichever
/// SUNDIALS it is linked with, and settings() reports them (docs/methods.md, "SUNDIALS solver
/// settings"). The sections are those of the ARKODE User Guide of SUNDIALS v6.4, "ARKStep
/// User-callable functions" and "ERKStep User-callable functions", section "Optional input
/// functions"; each value was also checked against the installed 6.4.1 library (ARKStep and
/// ERKStep memory with these options set is identical, field for field, to memory left at its
/// defaults, and *WriteParameters prints the same). The members are named like the keys of
/// settings(), which follow the option names of SUNDIALS' own key-value interface
/// (ARKodeSetOptions, newer releases).
struct ArkodeSettings {
  // "Optional inputs for ARKStep" / "Optional inputs for ERKStep"
  Real min_step = 0;           ///< *SetMinStep: 0, no lower bound
  long max_num_steps = 500;    ///< *SetMaxNumSteps: 500 per *Evolve() call, i.e. per step here
  int max_hnil_warns = 10;     ///< *SetMaxHnilWarns: 10 "t + h == t" warnings (not printed)
  int max_err_test_fails = 7;  ///< *SetMaxErrTestFails: 7 per step
  /// *SetInterpolantType Hermite and *SetInterpolantDegree 5 (ARK_INTERP_MAX_DEGREE; ARKODE
  /// lowers it to the method's order - 1). Used for the output at the stop time (which the last
  /// step lands on, so it returns that step's solution) and by predictor methods other than 0.
  int interpolant_type = ARK_INTERP_HERMITE;
  int interpolant_degree = ARK_INTERP_MAX_DEGREE;
  // "Optional inputs for time step adaptivity"
  /// *SetAdaptivityMethod: ARKStep's default, the PID controller k1 = 0.58, k2 = 0.21, k3 = 0.1
  /// with safety 0.96, bias 1.5, growth 20 ...
  ArkodeController arkstep_controller{ARK_ADAPT_PID, "pid", 0.58, 0.21, 0.1, 0.96, 1.5, 20};
  /// ... and ERKStep's (ERKStepSetDefaults), the PI controller k1 = 0.8, k2 = 0.31 with safety
  /// 0.99, bias 1.2, growth 25 (k3 = 0.1 is kept but unused).
  ArkodeController erkstep_controller{ARK_ADAPT_PI, "pi", 0.8, 0.31, 0.1, 0.99, 1.2, 25};
  int adaptivity_pq = 0;         ///< the pq flag of *SetAdaptivityMethod: 0, the embedding order
  Real min_reduction = 0.1;      ///< *SetMinReduction: eta >= 0.1 after an error-test failure
  Real fixed_step_lower = 1.0;   ///< *SetFixedStepBounds: h kept for 1 <= eta <= 1.5
  Real fixed_step_upper = 1.5;   ///< (the upper bound of the same call)
  Real max_first_growth = 1e4;   ///< *SetMaxFirstGrowth: eta <= 10^4 on the first step
  Real max_efail_growth = 0.3;   ///< *SetMaxEFailGrowth: eta <= 0.3 ...
  int small_num_efails = 2;      ///< *SetSmallNumEFails: ... from 2 error-test failures on
  Real cfl_fraction = 0.5;       ///< *SetCFLFraction: 0.5 (no stability function is given)
  Real max_cfail_growth = 0.25;  ///< ARKStepSetMaxCFailGrowth: eta <= 0.25 after a conv. failure
  // "Optional inputs for implicit stage solves" (ARKStep; ARKStepSetNonlinear: f_I is nonlinear)
  int predictor_method = 0;          ///< ARKStepSetPredictorMethod: 0, the trivial predictor
  int max_nonlin_iters = 3;          ///< ARKStepSetMaxNonlinIters: 3 Newton iterations per stage
  Real nonlin_conv_coef = 0.1;       ///< ARKStepSetNonlinConvCoef: 0.1
  Real nonlin_crdown = 0.3;          ///< ARKStepSetNonlinCRDown: 0.3
  Real nonlin_rdiv = 2.3;            ///< ARKStepSetNonlinRDiv: divergence when the ratio > 2.3
  Real delta_gamma_max = 0.2;        ///< ARKStepSetDeltaGammaMax: a setup when gamma changed > 20 %
  int lsetup_frequency = 20;         ///< ARKStepSetLSetupFrequency: a setup at least every 20 steps
  int max_conv_fails = 10;           ///< ARKStepSetMaxConvFails: 10 per step
  bool deduce_implicit_rhs = false;  ///< ARKStepSetDeduceImplicitRhs: off, f_I is evaluated
  // "Linear solver interface optional input functions" (ARKStep)
  long jac_eval_frequency = 51;  ///< ARKStepSetJacEvalFrequency: a Jacobian at least every 51 steps
  Real eps_lin = 0.05;  ///< ARKStepSetEpsLin: linear tolerance 0.05 x nonlinear (iterative)
  /// ARKStepSetLinearSolutionScaling: on, with a matrix-based solver (the only case that accepts
  /// it). ordo's reduced-klu scales likewise.
  bool linear_solution_scaling = true;
  // ARKStepSetLSNormFactor (iterative solvers only): sqrt(N), set as that number.
};
constexpr ArkodeSettings arkode_settings{};

ButcherTablePtr load(ARKODE_ERKTableID id) {
  return ButcherTablePtr(ARKodeButcherTable_LoadERK(id));
}
ButcherTablePtr load(ARKODE_DIRKTableID id) {
  return ButcherTablePtr(ARKodeButcherTable_LoadDIRK(id));
}

/// Names of the tables in the list that have an embedding (adaptive steps need one).
template <class Entries>
std::vector<std::string> usable_names(const Entries& entries) {
  std::vector<std::string> names;
  for (const auto& entry : entries) {
    const ButcherTablePtr table = load(entry.id);
    if (table && table->d != nullptr) names.emplace_back(entry.name);
  }
  return names;
}

/// The id of a table by name; InputError listing the usable ones otherwise.
template <class Entries>
auto find_table(const Entries& entries, std::string_view name, std::string_view kind,
                std::string_view method) {
  const auto* it = std::find_if(std::begin(entries), std::end(entries),
                                [&](const auto& entry) { return entry.name == name; });
  if (it != std::end(entries)) {
    const ButcherTablePtr table = load(it->id);
    if (table && table->d != nullptr) return it->id;
    throw OptionError("table", std::string(name) + " has no embedded method, which " +
                                   std::string(method) + "'s adaptive steps need");
  }
  std::string valid;
  for (const auto& n : usable_names(entries)) valid += (valid.empty() ? "" : ", ") + n;
  throw OptionError("table", "unknown " + std::string(kind) + " table '" + std::string(name) +
                                 "' for " + std::string(method) + " (valid: " + valid + ")");
}

}  // namespace

struct ArkodeIntegrator::Impl {
  ::sundials::Context context;  // declared first: destroyed last, after everything using it
  ArkodeMethod method;
  IntegratorOptions options;
  std::string_view name;
  std::string table;  // the table name(s), for reports
  ARKODE_ERKTableID erk_id = ARKODE_ERK_NONE;
  ARKODE_DIRKTableID dirk_id = ARKODE_DIRK_NONE;
  bool reset_before_each_step = false;  // works around ERKStep's FSAL bug, see compat.hpp
  Vector y;  // the state; y_nv is a view of its memory, ARKODE writes its solution here
  sd::NVectorPtr y_nv;
  sd::SystemBridge bridge;  // user_data of every callback; owns matrix and linear solver
  ArkodeMemPtr mem;         // declared last: freed first (it uses the linear solver)
  Real t = 0;

  Impl(ArkodeMethod m, const IntegratorOptions& o) : method(m), options(o) {
    switch (m) {
      case ArkodeMethod::erk:
        name = "arkode-erk";
        break;
      case ArkodeMethod::dirk:
        name = "arkode-dirk";
        break;
      case ArkodeMethod::imex:
        name = "arkode-imex";
        break;
    }
  }

  bool is_erk() const { return method == ArkodeMethod::erk; }

  void check(int flag, const char* function, sd::FlagNameFn flag_name = sd::arkode_flag_name) {
    sd::check(flag, function, name, flag_name, bridge.diag);
  }
  void check_ls(int flag, const char* function) { check(flag, function, sd::arkode_ls_flag_name); }

  long counter(int (*get)(void*, long*), const char* function, bool linear_solver = false) {
    long value = 0;
    const int flag = get(mem.get(), &value);
    if (linear_solver) {
      check_ls(flag, function);
    } else {
      check(flag, function);
    }
    return value;
  }
  std::int64_t steps() {
    return is_erk() ? counter(ERKStepGetNumSteps, "ERKStepGetNumSteps")
                    : counter(ARKStepGetNumSteps, "ARKStepGetNumSteps");
  }
  std::int64_t attempts_failed() {
    if (is_erk()) return counter(ERKStepGetNumErrTestFails, "ERKStepGetNumErrTestFails");
    return counter(ARKStepGetNumErrTestFails, "ARKStepGetNumErrTestFails") +
           counter(ARKStepGetNumStepSolveFails, "ARKStepGetNumStepSolveFails");
  }

  const ArkodeController& controller() const {
    return is_erk() ? arkode_settings.erkstep_controller : arkode_settings.arkstep_controller;
  }
  /// ARKStepSetLinearSolutionScaling applies (and is on) with a matrix-based solver; ordo's
  /// reduced-klu scales likewise.
  static bool solution_scaling(LinearSolver kind) {
    return arkode_settings.linear_solution_scaling &&
           (kind == LinearSolver::dense || kind == LinearSolver::band ||
            kind == LinearSolver::klu || kind == LinearSolver::reduced_klu);
  }
};

ArkodeIntegrator::ArkodeIntegrator(ArkodeMethod method, const IntegratorOptions& options)
    : impl_(std::make_unique<Impl>(method, options)) {
  Impl& m = *impl_;
  switch (method) {
    case ArkodeMethod::erk:
      if (options.linsol != LinearSolver::automatic)
        throw OptionError("linsol", "arkode-erk is explicit and takes no linear solver");
      m.table = options.table.empty() ? std::string(default_erk_table) : options.table;
      m.erk_id = find_table(sd::erk_tables, m.table, "explicit", m.name);
      m.reset_before_each_step = sd::hit_by_erkstep_fsal_bug(load(m.erk_id).get());
      break;
    case ArkodeMethod::dirk:
      m.table = options.table.empty() ? std::string(default_dirk_table) : options.table;
      m.dirk_id = find_table(sd::dirk_tables, m.table, "diagonally implicit", m.name);
      break;
    case ArkodeMethod::imex:
      if (!options.table.empty()) {
        throw OptionError("table", "arkode-imex uses the ARK4(3)6L pair and takes no table");
      }
      m.table = imex_tables;
      m.erk_id = imex_explicit_table;
      m.dirk_id = imex_implicit_table;
      break;
  }
}

ArkodeIntegrator::~ArkodeIntegrator() = default;
ArkodeIntegrator::ArkodeIntegrator(ArkodeIntegrator&&) noexcept = default;
ArkodeIntegrator& ArkodeIntegrator::operator=(ArkodeIntegrator&&) noexcept = default;

std::string_view ArkodeIntegrator::name() const { return impl_->name; }

void ArkodeIntegrator::init(const OdeSystem& sys, Real t0, ConstVectorRef y0) {
  Impl& m = *impl_;
  if (y0.size() != sys.size()) {
    throw InputError(std::string(m.name) + ": initial state has size " + std::to_string(y0.size()) +
                     ", system " + std::string(sys.name()) + " has size " +
                     std::to_string(sys.size()));
  }
  if (m.method == ArkodeMethod::imex && !sys.has_split()) {
    throw InputError("arkode-imex needs a system with an explicit/implicit split; system " +
                     std::string(sys.name()) + " has none");
  }
  LinearSolver linsol = LinearSolver::dense;
  if (!m.is_erk()) linsol = resolve_linear_solver(m.options.linsol, sys);

  // Tear down in dependency order, then build afresh: a re-init gives the same run as a first init.
  m.mem.reset();
  m.bridge.linear.reset();
  m.y_nv.reset();
  m.bridge.diag.clear();
  m.bridge.sys = &sys;
  m.y = y0;
  m.t = t0;
  wall_s_ = 0.0;
  try {
    m.y_nv = sd::make_nvector(m.y, m.context);

    if (m.is_erk()) {
      m.mem = ArkodeMemPtr(ERKStepCreate(sd::SystemBridge::rhs, t0, m.y_nv.get(), m.context),
                           ArkodeMemDeleter{ERKStepFree});
      sd::check_created(m.mem.get(), "ERKStepCreate", m.name);
      void* mem = m.mem.get();
      m.check(sd::erkstep_set_error_handler(mem, sd::Diagnostics::error_handler, &m.bridge.diag),
              "ERKStepSetErrHandlerFn");
      m.check(ERKStepSetUserData(mem, &m.bridge), "ERKStepSetUserData");
      m.check(ERKStepSStolerances(mem, m.options.rtol, m.options.atol), "ERKStepSStolerances");
      m.check(ERKStepSetTableNum(mem, m.erk_id), "ERKStepSetTableNum");
      m.check(ERKStepSetInitStep(mem, m.options.h_init), "ERKStepSetInitStep");  // 0: estimate
      m.check(ERKStepSetMaxStep(mem, m.options.h_max), "ERKStepSetMaxStep");     // 0: unbounded

      // Everything else that shapes the steps, at 6.4.1's defaults (ArkodeSettings).
      const ArkodeSettings& a = arkode_settings;
      const ArkodeController& ctl = m.controller();
      m.check(ERKStepSetMinStep(mem, a.min_step), "ERKStepSetMinStep");
      m.check(ERKStepSetMaxNumSteps(mem, a.max_num_steps), "ERKStepSetMaxNumSteps");
      m.check(ERKStepSetMaxHnilWarns(mem, a.max_hnil_warns), "ERKStepSetMaxHnilWarns");
      m.check(ERKStepSetMaxErrTestFails(mem, a.max_err_test_fails), "ERKStepSetMaxErrTestFails");
      m.check(ERKStepSetInterpolantType(mem, a.interpolant_type), "ERKStepSetInterpolantType");
      m.check(ERKStepSetInterpolantDegree(mem, a.interpolant_degree),
              "ERKStepSetInterpolantDegree");
      sunrealtype k[3] = {ctl.k1, ctl.k2, ctl.k3};
      m.check(ERKStepSetAdaptivityMethod(mem, ctl.method, 0, a.adaptivity_pq, k),
              "ERKStepSetAdaptivityMethod");
      m.check(ERKStepSetSafetyFactor(mem, ctl.safety_factor), "ERKStepSetSafetyFactor");
      m.check(ERKStepSetErrorBias(mem, ctl.error_bias), "ERKStepSetErrorBias");
      m.check(ERKStepSetMaxGrowth(mem, ctl.max_growth), "ERKStepSetMaxGrowth");
      m.check(ERKStepSetMinReduction(mem, a.min_reduction), "ERKStepSetMinReduction");
      m.check(ERKStepSetFixedStepBounds(mem, a.fixed_step_lower, a.fixed_step_upper),
              "ERKStepSetFixedStepBounds");
      m.check(ERKStepSetMaxFirstGrowth(mem, a.max_first_growth), "ERKStepSetMaxFirstGrowth");
      m.check(ERKStepSetMaxEFailGrowth(mem, a.max_efail_growth), "ERKStepSetMaxEFailGrowth");
      m.check(ERKStepSetSmallNumEFails(mem, a.small_num_efails), "ERKStepSetSmallNumEFails");
      m.check(ERKStepSetCFLFraction(mem, a.cfl_fraction), "ERKStepSetCFLFraction");
      return;
    }

    const bool imex = m.method == ArkodeMethod::imex;
    m.mem = ArkodeMemPtr(
        imex ? ARKStepCreate(sd::SystemBridge::rhs_explicit, sd::SystemBridge::rhs_implicit, t0,
                             m.y_nv.get(), m.context)
             : ARKStepCreate(nullptr, sd::SystemBridge::rhs, t0, m.y_nv.get(), m.context),
        ArkodeMemDeleter{ARKStepFree});
    sd::check_created(m.mem.get(), "ARKStepCreate", m.name);
    void* mem = m.mem.get();
    m.check(sd::arkstep_set_error_handler(mem, sd::Diagnostics::error_handler, &m.bridge.diag),
            "ARKStepSetErrHandlerFn");
    m.check(ARKStepSetUserData(mem, &m.bridge), "ARKStepSetUserData");
    m.check(ARKStepSStolerances(mem, m.options.rtol, m.options.atol), "ARKStepSStolerances");
    m.check(ARKStepSetTableNum(mem, m.dirk_id, imex ? m.erk_id : ARKODE_ERK_NONE),
            "ARKStepSetTableNum");
    m.check(ARKStepSetInitStep(mem, m.options.h_init), "ARKStepSetInitStep");  // 0: estimate
    m.check(ARKStepSetMaxStep(mem, m.options.h_max), "ARKStepSetMaxStep");     // 0: unbounded

    // Everything else that shapes the steps, at 6.4.1's defaults (ArkodeSettings).
    const ArkodeSettings& a = arkode_settings;
    const ArkodeController& ctl = m.controller();
    m.check(ARKStepSetMinStep(mem, a.min_step), "ARKStepSetMinStep");
    m.check(ARKStepSetMaxNumSteps(mem, a.max_num_steps), "ARKStepSetMaxNumSteps");
    m.check(ARKStepSetMaxHnilWarns(mem, a.max_hnil_warns), "ARKStepSetMaxHnilWarns");
    m.check(ARKStepSetMaxErrTestFails(mem, a.max_err_test_fails), "ARKStepSetMaxErrTestFails");
    m.check(ARKStepSetInterpolantType(mem, a.interpolant_type), "ARKStepSetInterpolantType");
    m.check(ARKStepSetInterpolantDegree(mem, a.interpolant_degree), "ARKStepSetInterpolantDegree");
    sunrealtype k[3] = {ctl.k1, ctl.k2, ctl.k3};
    m.check(ARKStepSetAdaptivityMethod(mem, ctl.method, 0, a.adaptivity_pq, k),
            "ARKStepSetAdaptivityMethod");
    m.check(ARKStepSetSafetyFactor(mem, ctl.safety_factor), "ARKStepSetSafetyFactor");
    m.check(ARKStepSetErrorBias(mem, ctl.error_bias), "ARKStepSetErrorBias");
    m.check(ARKStepSetMaxGrowth(mem, ctl.max_growth), "ARKStepSetMaxGrowth");
    m.check(ARKStepSetMinReduction(mem, a.min_reduction), "ARKStepSetMinReduction");
    m.check(ARKStepSetFixedStepBounds(mem, a.fixed_step_lower, a.fixed_step_upper),
            "ARKStepSetFixedStepBounds");
    m.check(ARKStepSetMaxFirstGrowth(mem, a.max_first_growth), "ARKStepSetMaxFirstGrowth");
    m.check(ARKStepSetMaxEFailGrowth(mem, a.max_efail_growth), "ARKStepSetMaxEFailGrowth");
    m.check(ARKStepSetSmallNumEFails(mem, a.small_num_efails), "ARKStepSetSmallNumEFails");
    m.check(ARKStepSetCFLFraction(mem, a.cfl_fraction), "ARKStepSetCFLFraction");
    m.check(ARKStepSetMaxCFailGrowth(mem, a.max_cfail_growth), "ARKStepSetMaxCFailGrowth");
    // ARKStepSetNonlinear first: it resets delta_gamma_max.
    m.check(ARKStepSetNonlinear(mem), "ARKStepSetNonlinear");
    m.check(ARKStepSetPredictorMethod(mem, a.predictor_method), "ARKStepSetPredictorMethod");
    m.check(ARKStepSetMaxNonlinIters(mem, a.max_nonlin_iters), "ARKStepSetMaxNonlinIters");
    m.check(ARKStepSetNonlinConvCoef(mem, a.nonlin_conv_coef), "ARKStepSetNonlinConvCoef");
    m.check(ARKStepSetNonlinCRDown(mem, a.nonlin_crdown), "ARKStepSetNonlinCRDown");
    m.check(ARKStepSetNonlinRDiv(mem, a.nonlin_rdiv), "ARKStepSetNonlinRDiv");
    m.check(ARKStepSetDeltaGammaMax(mem, a.delta_gamma_max), "ARKStepSetDeltaGammaMax");
    m.check(ARKStepSetLSetupFrequency(mem, a.lsetup_frequency), "ARKStepSetLSetupFrequency");
    m.check(ARKStepSetMaxConvFails(mem, a.max_conv_fails), "ARKStepSetMaxConvFails");
    m.check(ARKStepSetDeduceImplicitRhs(mem, a.deduce_implicit_rhs ? SUNTRUE : SUNFALSE),
            "ARKStepSetDeduceImplicitRhs");

    // ARKODE scales direct solutions for a changed gamma; reduced-klu does too.
    m.bridge.linear.create(linsol, sys, imex ? sd::JacobianOf::f_implicit : sd::JacobianOf::f,
                           m.y_nv.get(), m.context, m.name, m.options.klu_ordering(), true);
    m.check_ls(ARKStepSetLinearSolver(mem, m.bridge.linear.solver(), m.bridge.linear.matrix()),
               "ARKStepSetLinearSolver");
    if (m.bridge.linear.analytic()) {
      m.check_ls(ARKStepSetJacFn(mem, sd::SystemBridge::jacobian), "ARKStepSetJacFn");
    }
    if (m.bridge.linear.reduced()) {
      m.check_ls(ARKStepSetPreconditioner(mem, sd::SystemBridge::reduced_setup,
                                          sd::SystemBridge::reduced_solve),
                 "ARKStepSetPreconditioner");
    }
    // The linear-solver interface options (ARKStepSetLinearSolver has just reset them).
    m.check_ls(ARKStepSetJacEvalFrequency(mem, a.jac_eval_frequency), "ARKStepSetJacEvalFrequency");
    m.check_ls(ARKStepSetEpsLin(mem, a.eps_lin), "ARKStepSetEpsLin");
    if (sd::is_iterative(linsol)) {  // sqrt(N), as SUNDIALS computes it (the sum of N ones)
      m.check_ls(ARKStepSetLSNormFactor(mem, std::sqrt(static_cast<Real>(sys.size()))),
                 "ARKStepSetLSNormFactor");
    }
    if (m.bridge.linear.matrix() != nullptr) {
      m.check_ls(
          ARKStepSetLinearSolutionScaling(mem, Impl::solution_scaling(linsol) ? SUNTRUE : SUNFALSE),
          "ARKStepSetLinearSolutionScaling");
    }
  } catch (...) {
    // a half-built solver is unusable: drop it, so that step() asks for init() again
    m.mem.reset();
    m.bridge.linear.reset();
    throw;
  }
}

Real ArkodeIntegrator::do_step(Real t_stop) {
  Impl& m = *impl_;
  if (!m.mem) throw SolverError(std::string(m.name) + ": step() before init()");
  sd::check_stop_time(t_stop, m.t, m.name);
  if (t_stop == m.t) return m.t;
  sd::check_budget(m.steps() + m.attempts_failed(), m.options.max_steps, m.t, m.name);
  // 6.4.1 clears the stop time once reached, so it is set before every step.
  sunrealtype t_reached = m.t;
  if (m.is_erk()) {
    if (m.reset_before_each_step && m.steps() > 0) {
      // evaluate the first stage afresh instead of ERKStep's wrong reuse of the last one
      m.check(ERKStepReset(m.mem.get(), m.t, m.y_nv.get()), "ERKStepReset");
    }
    m.check(ERKStepSetStopTime(m.mem.get(), t_stop), "ERKStepSetStopTime");
    const int flag = ERKStepEvolve(m.mem.get(), t_stop, m.y_nv.get(), &t_reached, ARK_ONE_STEP);
    m.check(flag, "ERKStepEvolve");
  } else {
    m.check(ARKStepSetStopTime(m.mem.get(), t_stop), "ARKStepSetStopTime");
    const int flag = ARKStepEvolve(m.mem.get(), t_stop, m.y_nv.get(), &t_reached, ARK_ONE_STEP);
    m.check(flag, "ARKStepEvolve");
  }
  m.t = t_reached;
  return m.t;
}

Real ArkodeIntegrator::time() const { return impl_->t; }

const Vector& ArkodeIntegrator::state() const { return impl_->y; }

std::string_view ArkodeIntegrator::table() const { return impl_->table; }

LinearSolver ArkodeIntegrator::linsol() const {
  return impl_->mem && !impl_->is_erk() ? impl_->bridge.linear.kind() : LinearSolver::automatic;
}

std::vector<std::pair<std::string, std::string>> ArkodeIntegrator::settings() const {
  const Impl& m = *impl_;
  const ArkodeSettings& a = arkode_settings;
  const ArkodeController& ctl = m.controller();
  const bool initialized = m.mem != nullptr;
  std::vector<std::pair<std::string, std::string>> s;
  auto add = [&s](std::string key, std::string value) {
    s.emplace_back(std::move(key), std::move(value));
  };
  char version[32] = "";
  SUNDIALSGetVersion(version, sizeof version);
  add("method", std::string(m.name));
  add("sundials_version", version);
  add("time_stepper", m.is_erk() ? "ERKStep" : "ARKStep");
  add("table", m.table);
  add("rtol", setting_text(m.options.rtol));
  add("atol", setting_text(m.options.atol));
  add("h_init", setting_text(m.options.h_init));
  add("h_max", setting_text(m.options.h_max));
  add("max_steps", std::to_string(m.options.max_steps));
  add("min_step", setting_text(a.min_step));
  add("max_num_steps", setting_text(a.max_num_steps));
  add("max_hnil_warns", setting_text(a.max_hnil_warns));
  add("max_err_test_fails", setting_text(a.max_err_test_fails));
  add("interpolant_type", a.interpolant_type == ARK_INTERP_HERMITE ? "hermite" : "lagrange");
  add("interpolant_degree", setting_text(a.interpolant_degree));
  add("controller", std::string(ctl.name));
  add("controller_k1", setting_text(ctl.k1));
  add("controller_k2", setting_text(ctl.k2));
  if (ctl.method == ARK_ADAPT_PID) add("controller_k3", setting_text(ctl.k3));
  add("adaptivity_order", a.adaptivity_pq == 0 ? "embedding" : "method");
  add("safety_factor", setting_text(ctl.safety_factor));
  add("error_bias", setting_text(ctl.error_bias));
  add("max_growth", setting_text(ctl.max_growth));
  add("min_reduction", setting_text(a.min_reduction));
  add("fixed_step_bounds",
      setting_text(a.fixed_step_lower) + " " + setting_text(a.fixed_step_upper));
  add("max_first_growth", setting_text(a.max_first_growth));
  add("max_efail_growth", setting_text(a.max_efail_growth));
  add("small_num_efails", setting_text(a.small_num_efails));
  add("cfl_fraction", setting_text(a.cfl_fraction));
  if (m.is_erk()) return s;  // explicit: no stage solves, no linear algebra
  add("max_cfail_growth", setting_text(a.max_cfail_growth));
  add("implicit_rhs", "nonlinear");
  add("nonlinear_solver", "newton");
  add("predictor_method", setting_text(a.predictor_method));
  add("max_nonlin_iters", setting_text(a.max_nonlin_iters));
  add("nonlin_conv_coef", setting_text(a.nonlin_conv_coef));
  add("nonlin_crdown", setting_text(a.nonlin_crdown));
  add("nonlin_rdiv", setting_text(a.nonlin_rdiv));
  add("delta_gamma_max", setting_text(a.delta_gamma_max));
  add("lsetup_frequency", setting_text(a.lsetup_frequency));
  add("max_conv_fails", setting_text(a.max_conv_fails));
  add("deduce_implicit_rhs", setting_text(a.deduce_implicit_rhs));
  add("jac_eval_frequency", setting_text(a.jac_eval_frequency));
  add("eps_lin", setting_text(a.eps_lin));
  if (!initialized) {
    sd::append_requested_linear_solver_settings(s, m.options.linsol, m.options.klu_ordering());
    return s;
  }
  const LinearSolver kind = m.bridge.linear.kind();
  m.bridge.linear.append_settings(s, Impl::solution_scaling(kind));
  return s;
}

IntegrationStats ArkodeIntegrator::stats() const {
  IntegrationStats s;
  s.wall_s = wall_s_;
  Impl& m = *impl_;
  if (!m.mem) return s;
  s.steps = m.steps();
  s.failed_steps = m.attempts_failed();
  if (m.is_erk()) {
    s.rhs_evals = m.counter(ERKStepGetNumRhsEvals, "ERKStepGetNumRhsEvals");
    return s;  // explicit: no Jacobian, no linear algebra
  }
  long nfe = 0;
  long nfi = 0;
  m.check(ARKStepGetNumRhsEvals(m.mem.get(), &nfe, &nfi), "ARKStepGetNumRhsEvals");
  // An f_E and an f_I evaluation at the same stage count as one evaluation of f.
  s.rhs_evals =
      std::max(nfe, nfi) + m.counter(ARKStepGetNumLinRhsEvals, "ARKStepGetNumLinRhsEvals", true);
  s.jac_evals = m.counter(ARKStepGetNumJacEvals, "ARKStepGetNumJacEvals", true);
  s.lin_setups = m.counter(ARKStepGetNumLinSolvSetups, "ARKStepGetNumLinSolvSetups");
  s.lin_solves = m.counter(ARKStepGetNumNonlinSolvIters, "ARKStepGetNumNonlinSolvIters");
  s.lin_iters = m.counter(ARKStepGetNumLinIters, "ARKStepGetNumLinIters", true);
  m.bridge.linear.add_stats(s, static_cast<long>(s.lin_setups));
  return s;
}

std::vector<std::string> arkode_erk_table_names() { return usable_names(sd::erk_tables); }

std::vector<std::string> arkode_dirk_table_names() { return usable_names(sd::dirk_tables); }

}  // namespace ordo
