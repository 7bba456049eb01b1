// SPDX-License-Identifier: BSD-3-Clause
// CvodeIntegrator: CVODE (BDF / Adams-Moulton with Newton iteration) behind ordo's Integrator,
// one internal step per do_step() with the stop time set to t_stop.
#include "ordo/sundials/cvode_integrator.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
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

struct CvodeMemDeleter {
  void operator()(void* mem) const noexcept { CVodeFree(&mem); }
};
using CvodeMemPtr = std::unique_ptr<void, CvodeMemDeleter>;

/// @brief Every CVODE option that shapes the step sequence, at SUNDIALS 6.4.1's default value.
///
/// init() sets each one explicitly, so that a run does not depend on the defaults of whichever
/// SUNDIALS it is linked with, and settings() reports them (docs/methods.md, "SUNDIALS solver
/// settings"). The sections are those of the CVODE User Guide of SUNDIALS v6.4, chapter "Using
/// CVODE for IVP Solution", section "Optional input functions"; each value was also checked
/// against the installed 6.4.1 library (a solver with these options set is identical, field for
/// field, to one left at its defaults). The members are named like the keys of settings(), which
/// follow the option names of SUNDIALS' own key-value interface (CVodeSetOptions, newer releases).
struct CvodeSettings {
  // "Main solver optional input functions"
  int bdf_max_order = 5;       ///< CVodeSetMaxOrd, BDF: 5 (also the largest BDF order)
  int adams_max_order = 12;    ///< CVodeSetMaxOrd, Adams-Moulton: 12 (also the largest)
  Real min_step = 0;           ///< CVodeSetMinStep: 0, no lower bound
  long max_num_steps = 500;    ///< CVodeSetMaxNumSteps: 500 per CVode() call, i.e. per step here
  int max_hnil_warns = 10;     ///< CVodeSetMaxHnilWarns: 10 "t + h == t" warnings (not printed)
  bool stab_lim_det = false;   ///< CVodeSetStabLimDet: off (BDF stability limit detection)
  int max_err_test_fails = 7;  ///< CVodeSetMaxErrTestFails: 7 per step
  // "Linear solver interface optional input functions"
  long lsetup_frequency = 20;    ///< CVodeSetLSetupFrequency: a setup at least every 20 steps
  long jac_eval_frequency = 51;  ///< CVodeSetJacEvalFrequency: a Jacobian at least every 51 steps
  /// CVodeSetDeltaGammaMaxLSetup: a setup when gamma changed by more than 30 %
  Real delta_gamma_max_lsetup = 0.3;
  /// CVodeSetDeltaGammaMaxBadJac: after a convergence failure, a new Jacobian when gamma changed
  /// by more than 20 %
  Real delta_gamma_max_bad_jac = 0.2;
  Real eps_lin = 0.05;  ///< CVodeSetEpsLin: linear tolerance 0.05 x nonlinear (iterative)
  /// CVodeSetLinearSolutionScaling: on, for BDF with a matrix-based solver (the only case that
  /// accepts it; there is no scaling otherwise). ordo's reduced-klu follows the same rule.
  bool linear_solution_scaling = true;
  // CVodeSetLSNormFactor (iterative solvers only): sqrt(N), set as that number.
  // "Nonlinear solver interface optional input functions"
  int max_nonlin_iters = 3;     ///< CVodeSetMaxNonlinIters: 3 Newton iterations per solve
  int max_conv_fails = 10;      ///< CVodeSetMaxConvFails: 10 per step
  Real nonlin_conv_coef = 0.1;  ///< CVodeSetNonlinConvCoef: 0.1
  // "Time step adaptivity optional input functions" (eta = h_new / h)
  Real eta_min_fx = 0;            ///< CVodeSetEtaFixedStepBounds: h kept for 0 < eta < 1.5
  Real eta_max_fx = 1.5;          ///< (the upper bound of the same call)
  Real eta_max_first_step = 1e4;  ///< CVodeSetEtaMaxFirstStep: eta <= 10^4 on the first step
  Real eta_max_early_step = 10;   ///< CVodeSetEtaMaxEarlyStep: eta <= 10 on early steps ...
  long num_steps_eta_max_early_step = 10;  ///< CVodeSetNumStepsEtaMaxEarlyStep: ... the first 10
  Real eta_max = 10;                       ///< CVodeSetEtaMax: eta <= 10 on a general step
  Real eta_min = 0.1;                      ///< CVodeSetEtaMin: eta >= 0.1 on a general step
  Real eta_min_err_fail = 0.1;  ///< CVodeSetEtaMinErrFail: eta >= 0.1 after an error-test failure
  Real eta_max_err_fail = 0.2;  ///< CVodeSetEtaMaxErrFail: eta <= 0.2 ...
  int num_fails_eta_max_err_fail = 2;  ///< CVodeSetNumFailsEtaMaxErrFail: ... from 2 failures on
  Real eta_conv_fail = 0.25;  ///< CVodeSetEtaConvFail: eta = 0.25 after a convergence failure
};
constexpr CvodeSettings cvode_settings{};

}  // namespace

struct CvodeIntegrator::Impl {
  ::sundials::Context context;  // declared first: destroyed last, after everything using it
  CvodeMethod method;
  IntegratorOptions options;
  std::string_view name;
  Vector y;  // the state; y_nv is a view of its memory, CVODE writes its solution here
  sd::NVectorPtr y_nv;
  sd::SystemBridge bridge;  // user_data of every callback; owns matrix and linear solver
  CvodeMemPtr mem;          // declared last: freed first (it uses the linear solver)
  Real t = 0;

  Impl(CvodeMethod m, const IntegratorOptions& o)
      : method(m), options(o), name(m == CvodeMethod::bdf ? "cvode-bdf" : "cvode-adams") {}

  void check(int flag, const char* function, sd::FlagNameFn flag_name = sd::cvode_flag_name) {
    sd::check(flag, function, name, flag_name, bridge.diag);
  }
  void check_ls(int flag, const char* function) { check(flag, function, sd::cvode_ls_flag_name); }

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
  std::int64_t attempts_failed() {
    return counter(CVodeGetNumErrTestFails, "CVodeGetNumErrTestFails") +
           counter(CVodeGetNumStepSolveFails, "CVodeGetNumStepSolveFails");
  }

  /// CVodeSetMaxOrd: the method's largest order unless options.max_order lowers it.
  int max_order() const {
    const int largest =
        method == CvodeMethod::bdf ? cvode_settings.bdf_max_order : cvode_settings.adams_max_order;
    return options.max_order > 0 ? std::min(options.max_order, largest) : largest;
  }
  /// CVodeSetLinearSolutionScaling applies (and is on) for BDF with a matrix-based solver.
  bool solution_scaling(LinearSolver kind) const {
    return cvode_settings.linear_solution_scaling && method == CvodeMethod::bdf &&
           (kind == LinearSolver::dense || kind == LinearSolver::band ||
            kind == LinearSolver::klu || kind == LinearSolver::reduced_klu);
  }
};

CvodeIntegrator::CvodeIntegrator(CvodeMethod method, const IntegratorOptions& options)
    : impl_(std::make_unique<Impl>(method, options)) {
  if (!options.table.empty())
    throw OptionError("table", std::string(impl_->name) + " has no Butcher tables");
}

CvodeIntegrator::~CvodeIntegrator() = default;
CvodeIntegrator::CvodeIntegrator(CvodeIntegrator&&) noexcept = default;
CvodeIntegrator& CvodeIntegrator::operator=(CvodeIntegrator&&) noexcept = default;

std::string_view CvodeIntegrator::name() const { return impl_->name; }

void CvodeIntegrator::init(const OdeSystem& sys, Real t0, ConstVectorRef y0) {
  Impl& m = *impl_;
  if (y0.size() != sys.size()) {
    throw InputError(std::string(m.name) + ": initial state has size " + std::to_string(y0.size()) +
                     ", system " + std::string(sys.name()) + " has size " +
                     std::to_string(sys.size()));
  }
  const LinearSolver linsol = resolve_linear_solver(m.options.linsol, sys);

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

    m.mem.reset(CVodeCreate(m.method == CvodeMethod::bdf ? CV_BDF : CV_ADAMS, m.context));
    sd::check_created(m.mem.get(), "CVodeCreate", m.name);
    void* mem = m.mem.get();
    m.check(sd::cvode_set_error_handler(mem, sd::Diagnostics::error_handler, &m.bridge.diag),
            "CVodeSetErrHandlerFn");
    m.check(CVodeInit(mem, sd::SystemBridge::rhs, t0, m.y_nv.get()), "CVodeInit");
    m.check(CVodeSetUserData(mem, &m.bridge), "CVodeSetUserData");
    m.check(CVodeSStolerances(mem, m.options.rtol, m.options.atol), "CVodeSStolerances");
    m.check(CVodeSetMaxOrd(mem, m.max_order()), "CVodeSetMaxOrd");
    m.check(CVodeSetInitStep(mem, m.options.h_init), "CVodeSetInitStep");  // 0: CVODE estimates
    m.check(CVodeSetMaxStep(mem, m.options.h_max), "CVodeSetMaxStep");     // 0: unbounded

    // Everything else that shapes the steps, at 6.4.1's defaults (CvodeSettings).
    const CvodeSettings& c = cvode_settings;
    m.check(CVodeSetMinStep(mem, c.min_step), "CVodeSetMinStep");
    m.check(CVodeSetMaxNumSteps(mem, c.max_num_steps), "CVodeSetMaxNumSteps");
    m.check(CVodeSetMaxHnilWarns(mem, c.max_hnil_warns), "CVodeSetMaxHnilWarns");
    m.check(CVodeSetStabLimDet(mem, c.stab_lim_det ? SUNTRUE : SUNFALSE), "CVodeSetStabLimDet");
    m.check(CVodeSetMaxErrTestFails(mem, c.max_err_test_fails), "CVodeSetMaxErrTestFails");
    m.check(CVodeSetMaxNonlinIters(mem, c.max_nonlin_iters), "CVodeSetMaxNonlinIters");
    m.check(CVodeSetMaxConvFails(mem, c.max_conv_fails), "CVodeSetMaxConvFails");
    m.check(CVodeSetNonlinConvCoef(mem, c.nonlin_conv_coef), "CVodeSetNonlinConvCoef");
    m.check(CVodeSetLSetupFrequency(mem, c.lsetup_frequency), "CVodeSetLSetupFrequency");
    m.check(CVodeSetDeltaGammaMaxLSetup(mem, c.delta_gamma_max_lsetup),
            "CVodeSetDeltaGammaMaxLSetup");
    m.check(CVodeSetEtaFixedStepBounds(mem, c.eta_min_fx, c.eta_max_fx),
            "CVodeSetEtaFixedStepBounds");
    m.check(CVodeSetEtaMaxFirstStep(mem, c.eta_max_first_step), "CVodeSetEtaMaxFirstStep");
    m.check(CVodeSetEtaMaxEarlyStep(mem, c.eta_max_early_step), "CVodeSetEtaMaxEarlyStep");
    m.check(CVodeSetNumStepsEtaMaxEarlyStep(mem, c.num_steps_eta_max_early_step),
            "CVodeSetNumStepsEtaMaxEarlyStep");
    m.check(CVodeSetEtaMax(mem, c.eta_max), "CVodeSetEtaMax");
    m.check(CVodeSetEtaMin(mem, c.eta_min), "CVodeSetEtaMin");
    m.check(CVodeSetEtaMinErrFail(mem, c.eta_min_err_fail), "CVodeSetEtaMinErrFail");
    m.check(CVodeSetEtaMaxErrFail(mem, c.eta_max_err_fail), "CVodeSetEtaMaxErrFail");
    m.check(CVodeSetNumFailsEtaMaxErrFail(mem, c.num_fails_eta_max_err_fail),
            "CVodeSetNumFailsEtaMaxErrFail");
    m.check(CVodeSetEtaConvFail(mem, c.eta_conv_fail), "CVodeSetEtaConvFail");

    // SUNDIALS scales direct solutions for a changed gamma with BDF only; reduced-klu does too.
    m.bridge.linear.create(linsol, sys, sd::JacobianOf::f, m.y_nv.get(), m.context, m.name,
                           m.options.klu_ordering(), m.method == CvodeMethod::bdf);
    m.check_ls(CVodeSetLinearSolver(mem, m.bridge.linear.solver(), m.bridge.linear.matrix()),
               "CVodeSetLinearSolver");
    if (m.bridge.linear.analytic()) {
      m.check_ls(CVodeSetJacFn(mem, sd::SystemBridge::jacobian), "CVodeSetJacFn");
    }
    if (m.bridge.linear.reduced()) {
      m.check_ls(CVodeSetPreconditioner(mem, sd::SystemBridge::reduced_setup,
                                        sd::SystemBridge::reduced_solve),
                 "CVodeSetPreconditioner");
    }
    // The linear-solver interface options (CVodeSetLinearSolver has just reset them).
    m.check_ls(CVodeSetJacEvalFrequency(mem, c.jac_eval_frequency), "CVodeSetJacEvalFrequency");
    m.check_ls(CVodeSetDeltaGammaMaxBadJac(mem, c.delta_gamma_max_bad_jac),
               "CVodeSetDeltaGammaMaxBadJac");
    m.check_ls(CVodeSetEpsLin(mem, c.eps_lin), "CVodeSetEpsLin");
    if (sd::is_iterative(linsol)) {  // sqrt(N), as SUNDIALS computes it (the sum of N ones)
      m.check_ls(CVodeSetLSNormFactor(mem, std::sqrt(static_cast<Real>(sys.size()))),
                 "CVodeSetLSNormFactor");
    }
    if (m.bridge.linear.matrix() != nullptr && m.method == CvodeMethod::bdf) {
      m.check_ls(
          CVodeSetLinearSolutionScaling(mem, m.solution_scaling(linsol) ? SUNTRUE : SUNFALSE),
          "CVodeSetLinearSolutionScaling");
    }
  } catch (...) {
    // a half-built solver is unusable: drop it, so that step() asks for init() again
    m.mem.reset();
    m.bridge.linear.reset();
    throw;
  }
}

Real CvodeIntegrator::do_step(Real t_stop) {
  Impl& m = *impl_;
  if (!m.mem) throw SolverError(std::string(m.name) + ": step() before init()");
  sd::check_stop_time(t_stop, m.t, m.name);
  if (t_stop == m.t) return m.t;
  sd::check_budget(m.counter(CVodeGetNumSteps, "CVodeGetNumSteps") + m.attempts_failed(),
                   m.options.max_steps, m.t, m.name);
  // 6.4.1 clears the stop time once reached, so it is set before every step.
  m.check(CVodeSetStopTime(m.mem.get(), t_stop), "CVodeSetStopTime");
  sunrealtype t_reached = m.t;
  const int flag = CVode(m.mem.get(), t_stop, m.y_nv.get(), &t_reached, CV_ONE_STEP);
  m.check(flag, "CVode");
  m.t = t_reached;
  return m.t;
}

Real CvodeIntegrator::time() const { return impl_->t; }

const Vector& CvodeIntegrator::state() const { return impl_->y; }

LinearSolver CvodeIntegrator::linsol() const {
  return impl_->mem ? impl_->bridge.linear.kind() : LinearSolver::automatic;
}

std::vector<std::pair<std::string, std::string>> CvodeIntegrator::settings() const {
  const Impl& m = *impl_;
  const CvodeSettings& c = cvode_settings;
  const bool initialized = m.mem != nullptr;
  std::vector<std::pair<std::string, std::string>> s;
  auto add = [&s](std::string key, std::string value) {
    s.emplace_back(std::move(key), std::move(value));
  };
  char version[32] = "";
  SUNDIALSGetVersion(version, sizeof version);
  add("method", std::string(m.name));
  add("sundials_version", version);
  add("linear_multistep_method", m.method == CvodeMethod::bdf ? "bdf" : "adams");
  add("rtol", setting_text(m.options.rtol));
  add("atol", setting_text(m.options.atol));
  add("h_init", setting_text(m.options.h_init));
  add("h_max", setting_text(m.options.h_max));
  add("max_steps", std::to_string(m.options.max_steps));
  add("max_order", setting_text(m.max_order()));
  add("min_step", setting_text(c.min_step));
  add("max_num_steps", setting_text(c.max_num_steps));
  add("max_hnil_warns", setting_text(c.max_hnil_warns));
  add("stab_lim_det", setting_text(c.stab_lim_det));
  add("max_err_test_fails", setting_text(c.max_err_test_fails));
  add("eta_fixed_step_bounds", setting_text(c.eta_min_fx) + " " + setting_text(c.eta_max_fx));
  add("eta_max_first_step", setting_text(c.eta_max_first_step));
  add("eta_max_early_step", setting_text(c.eta_max_early_step));
  add("num_steps_eta_max_early_step", setting_text(c.num_steps_eta_max_early_step));
  add("eta_max", setting_text(c.eta_max));
  add("eta_min", setting_text(c.eta_min));
  add("eta_min_err_fail", setting_text(c.eta_min_err_fail));
  add("eta_max_err_fail", setting_text(c.eta_max_err_fail));
  add("num_fails_eta_max_err_fail", setting_text(c.num_fails_eta_max_err_fail));
  add("eta_conv_fail", setting_text(c.eta_conv_fail));
  add("nonlinear_solver", "newton");
  add("max_nonlin_iters", setting_text(c.max_nonlin_iters));
  add("max_conv_fails", setting_text(c.max_conv_fails));
  add("nonlin_conv_coef", setting_text(c.nonlin_conv_coef));
  add("lsetup_frequency", setting_text(c.lsetup_frequency));
  add("delta_gamma_max_lsetup", setting_text(c.delta_gamma_max_lsetup));
  add("jac_eval_frequency", setting_text(c.jac_eval_frequency));
  add("delta_gamma_max_bad_jac", setting_text(c.delta_gamma_max_bad_jac));
  add("eps_lin", setting_text(c.eps_lin));
  if (!initialized) {
    sd::append_requested_linear_solver_settings(s, m.options.linsol, m.options.klu_ordering());
    return s;
  }
  const LinearSolver kind = m.bridge.linear.kind();
  m.bridge.linear.append_settings(s, m.solution_scaling(kind));
  return s;
}

IntegrationStats CvodeIntegrator::stats() const {
  IntegrationStats s;
  s.wall_s = wall_s_;
  Impl& m = *impl_;
  if (!m.mem) return s;
  s.steps = m.counter(CVodeGetNumSteps, "CVodeGetNumSteps");
  s.failed_steps = m.attempts_failed();
  s.rhs_evals = m.counter(CVodeGetNumRhsEvals, "CVodeGetNumRhsEvals") +
                m.counter(CVodeGetNumLinRhsEvals, "CVodeGetNumLinRhsEvals", true);
  s.jac_evals = m.counter(CVodeGetNumJacEvals, "CVodeGetNumJacEvals", true);
  s.lin_setups = m.counter(CVodeGetNumLinSolvSetups, "CVodeGetNumLinSolvSetups");
  s.lin_solves = m.counter(CVodeGetNumNonlinSolvIters, "CVodeGetNumNonlinSolvIters");
  s.lin_iters = m.counter(CVodeGetNumLinIters, "CVodeGetNumLinIters", true);
  m.bridge.linear.add_stats(s, static_cast<long>(s.lin_setups));
  return s;
}

std::vector<LinearSolver> sundials_linear_solvers() {
  return {LinearSolver::dense, LinearSolver::band,        LinearSolver::klu,
          LinearSolver::gmres, LinearSolver::reduced_klu, LinearSolver::reduced_cg};
}

}  // namespace ordo
