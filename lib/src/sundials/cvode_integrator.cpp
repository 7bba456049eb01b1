// SPDX-License-Identifier: BSD-3-Clause
// CvodeIntegrator: CVODE (BDF / Adams-Moulton with Newton iteration) behind ordo's Integrator,
// one internal step per do_step() with the stop time set to t_stop.
#include "ordo/sundials/cvode_integrator.hpp"

#include <algorithm>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>

#include "ordo/core/errors.hpp"
#include "sundials/detail/compat.hpp"
#include "sundials/detail/settings_table.hpp"
#include "sundials/detail/solver_core.hpp"
#include "sundials/detail/system_bridge.hpp"
#include "sundials/detail/vector_options.hpp"

namespace ordo {
namespace sd = sundials_detail;

namespace {

/// What CVODE's settings depend on: the method and the options.
struct CvodeConfig {
  CvodeMethod method;
  IntegratorOptions options;

  bool bdf() const { return method == CvodeMethod::bdf; }
  std::string_view name() const { return bdf() ? "cvode-bdf" : "cvode-adams"; }
};

/// CVodeSetMaxOrd: the method's largest order (BDF 5, Adams-Moulton 12) unless options.max_order
/// lowers it.
int max_order(const CvodeConfig& c) {
  const int largest = c.bdf() ? 5 : 12;
  return c.options.max_order > 0 ? std::min(c.options.max_order, largest) : largest;
}
std::string_view linear_multistep_method(const CvodeConfig& c) { return c.bdf() ? "bdf" : "adams"; }

using CvodeSetting = sd::Setting<CvodeConfig>;
/// The CVODE function Fn (named Name) sets the setting to Values.
template <auto Fn, sd::FixedString Name, auto... Values>
constexpr CvodeSetting cvode(std::string_view key, std::string_view note = {},
                             sd::Interface interface = sd::Interface::integrator) {
  return sd::setting<CvodeConfig, sd::Function<Fn, Name>, Values...>(key, note, interface);
}
/// ... a function of CVODE's linear-solver interface (CVodeSetLinearSolver resets these).
template <auto Fn, sd::FixedString Name, auto... Values>
constexpr CvodeSetting cvode_ls(std::string_view key, std::string_view note = {}) {
  return cvode<Fn, Name, Values...>(key, note, sd::Interface::linear_solver);
}

/// @brief Every CVODE option that shapes the step sequence: from the options, or at SUNDIALS
/// 6.4.1's default value.
///
/// init() sets each one explicitly, so that a run does not depend on the defaults of whichever
/// SUNDIALS it is linked with, and settings() reports them in this order (docs/methods.md,
/// "SUNDIALS solver settings", is made from this table). The sections are those of the CVODE
/// User Guide of SUNDIALS v6.4, chapter "Using CVODE for IVP Solution", section "Optional input
/// functions"; each value was also checked against the installed 6.4.1 library (a solver with
/// these options set is identical, field for field, to one left at its defaults). The keys follow
/// the option names of SUNDIALS' own key-value interface (CVodeSetOptions, newer releases).
/// CVodeSetLSNormFactor (iterative solvers: sqrt(N)) and CVodeSetLinearSolutionScaling follow
/// the linear solver (SolverCore::finish_linear_solver()).
constexpr CvodeSetting cvode_settings[] = {
    sd::reported<CvodeConfig, sd::Function<ORDO_SUNDIALS_CALL(CVodeCreate)>,
                 &linear_multistep_method>("linear_multistep_method"),
    sd::typed("rtol", sd::shown_as<CvodeConfig, &IntegratorOptions::rtol>(
                          cvode<ORDO_SUNDIALS_CALL(CVodeSStolerances), &IntegratorOptions::rtol,
                                &IntegratorOptions::atol>("rtol", "options.rtol"))),
    sd::typed(
        "atol",
        sd::reported<CvodeConfig, sd::Function<ORDO_SUNDIALS_CALL(CVodeSStolerances)>,
                     &IntegratorOptions::atol_text>(
            "atol", "options.atol; options.atol_components (comma-separated): CVodeSVtolerances")),
    sd::typed("nvector",
              sd::reported<CvodeConfig, void, &sd::nvector_text>(
                  "nvector", "options.nvector: ordo's own N_Vector, or serial (NVECTOR_SERIAL)")),
    sd::typed("h_init", cvode<ORDO_SUNDIALS_CALL(CVodeSetInitStep), &IntegratorOptions::h_init>(
                            "h_init", "options.h_init; 0: CVODE estimates it")),
    sd::typed("h_max", cvode<ORDO_SUNDIALS_CALL(CVodeSetMaxStep), &IntegratorOptions::h_max>(
                           "h_max", "options.h_max; 0: unbounded")),
    sd::typed("max_steps",
              sd::reported<CvodeConfig, void, &IntegratorOptions::max_steps>(
                  "max_steps",
                  "options.max_steps: ordo's budget of accepted + failed steps per integration")),
    sd::typed("max_order",
              cvode<ORDO_SUNDIALS_CALL(CVodeSetMaxOrd), &max_order>(
                  "max_order", "the method's largest order, or options.max_order if lower")),
    // "Main solver optional input functions"
    sd::typed(
        "sundials.h_min",
        cvode<ORDO_SUNDIALS_CALL(CVodeSetMinStep), &sd::typed_or<&SundialsOptions::h_min, 0.0>>(
            "min_step", "options.sundials.h_min; unset: no lower bound")),
    cvode<ORDO_SUNDIALS_CALL(CVodeSetMaxNumSteps), 500L>("max_num_steps",
                                                         "per CVode() call, i.e. per step here"),
    cvode<ORDO_SUNDIALS_CALL(CVodeSetMaxHnilWarns), 10>("max_hnil_warns",
                                                        "`t + h == t` warnings (not printed)"),
    sd::typed("sundials.stab_lim_det",
              cvode<ORDO_SUNDIALS_CALL(CVodeSetStabLimDet),
                    &sd::typed_or<&SundialsOptions::stab_lim_det, false>>(
                  "stab_lim_det", "options.sundials.stab_lim_det: BDF stability limit detection")),
    sd::typed("sundials.max_err_test_fails",
              cvode<ORDO_SUNDIALS_CALL(CVodeSetMaxErrTestFails),
                    &sd::typed_or<&SundialsOptions::max_err_test_fails, 7>>(
                  "max_err_test_fails", "options.sundials.max_err_test_fails; per step")),
    // "Time step adaptivity optional input functions" (eta = h_new / h)
    cvode<ORDO_SUNDIALS_CALL(CVodeSetEtaFixedStepBounds), 0.0, 1.5>("eta_fixed_step_bounds",
                                                                    "h kept for 0 < eta < 1.5"),
    cvode<ORDO_SUNDIALS_CALL(CVodeSetEtaMaxFirstStep), 1e4>("eta_max_first_step",
                                                            "largest eta on the first step"),
    cvode<ORDO_SUNDIALS_CALL(CVodeSetEtaMaxEarlyStep), 10.0>("eta_max_early_step",
                                                             "largest eta on early steps ..."),
    cvode<ORDO_SUNDIALS_CALL(CVodeSetNumStepsEtaMaxEarlyStep), 10L>("num_steps_eta_max_early_step",
                                                                    "... the first 10"),
    cvode<ORDO_SUNDIALS_CALL(CVodeSetEtaMax), 10.0>("eta_max", "largest eta on a general step"),
    cvode<ORDO_SUNDIALS_CALL(CVodeSetEtaMin), 0.1>("eta_min", "smallest eta on a general step"),
    cvode<ORDO_SUNDIALS_CALL(CVodeSetEtaMinErrFail), 0.1>(
        "eta_min_err_fail", "smallest eta after an error-test failure"),
    cvode<ORDO_SUNDIALS_CALL(CVodeSetEtaMaxErrFail), 0.2>(
        "eta_max_err_fail", "largest eta after an error-test failure ..."),
    cvode<ORDO_SUNDIALS_CALL(CVodeSetNumFailsEtaMaxErrFail), 2>("num_fails_eta_max_err_fail",
                                                                "... from 2 failures on"),
    cvode<ORDO_SUNDIALS_CALL(CVodeSetEtaConvFail), 0.25>("eta_conv_fail",
                                                         "eta after a convergence failure"),
    // "Nonlinear solver interface optional input functions"
    sd::reported<CvodeConfig, void, sd::FixedString{"newton"}>("nonlinear_solver",
                                                               "CVODE's default Newton solver"),
    sd::typed(
        "sundials.max_nonlin_iters",
        cvode<ORDO_SUNDIALS_CALL(CVodeSetMaxNonlinIters),
              &sd::typed_or<&SundialsOptions::max_nonlin_iters, 3>>(
            "max_nonlin_iters", "options.sundials.max_nonlin_iters; Newton iterations per solve")),
    sd::typed("sundials.max_conv_fails",
              cvode<ORDO_SUNDIALS_CALL(CVodeSetMaxConvFails),
                    &sd::typed_or<&SundialsOptions::max_conv_fails, 10>>(
                  "max_conv_fails", "options.sundials.max_conv_fails; per step")),
    sd::typed("sundials.nonlin_conv_coef",
              cvode<ORDO_SUNDIALS_CALL(CVodeSetNonlinConvCoef),
                    &sd::typed_or<&SundialsOptions::nonlin_conv_coef, 0.1>>(
                  "nonlin_conv_coef", "options.sundials.nonlin_conv_coef")),
    // "Linear solver interface optional input functions"
    cvode<ORDO_SUNDIALS_CALL(CVodeSetLSetupFrequency), 20L>("lsetup_frequency",
                                                            "a setup at least every 20 steps"),
    cvode<ORDO_SUNDIALS_CALL(CVodeSetDeltaGammaMaxLSetup), 0.3>(
        "delta_gamma_max_lsetup", "a setup when gamma changed by more than 30 %"),
    cvode_ls<ORDO_SUNDIALS_CALL(CVodeSetJacEvalFrequency), 51L>(
        "jac_eval_frequency", "a Jacobian at least every 51 steps"),
    cvode_ls<ORDO_SUNDIALS_CALL(CVodeSetDeltaGammaMaxBadJac), 0.2>(
        "delta_gamma_max_bad_jac",
        "after a convergence failure, a new Jacobian when gamma changed by more than 20 %"),
    cvode_ls<ORDO_SUNDIALS_CALL(CVodeSetEpsLin), 0.05>(
        "eps_lin", "linear tolerance 0.05 x nonlinear (iterative solvers)"),
};

static_assert(std::is_same_v<sd::LsJacFn, CVLsJacFn> &&
              std::is_same_v<sd::LsPrecSetupFn, CVLsPrecSetupFn> &&
              std::is_same_v<sd::LsPrecSolveFn, CVLsPrecSolveFn>);

/// The calls through which SolverCore drives CVODE.
constexpr sd::SolverCalls cvode_calls{
    .free = CVodeFree,
    .flag_name = sd::cvode_flag_name,
    .ls_flag_name = sd::cvode_ls_flag_name,
    .one_step = CV_ONE_STEP,
    .set_error_handler = {sd::cvode_set_error_handler, "CVodeSetErrHandlerFn"},
    .set_user_data = {ORDO_SUNDIALS_CALL(CVodeSetUserData)},
    .set_stop_time = {ORDO_SUNDIALS_CALL(CVodeSetStopTime)},
    .evolve = {ORDO_SUNDIALS_CALL(CVode)},
    .get_num_steps = {ORDO_SUNDIALS_CALL(CVodeGetNumSteps)},
    .get_num_err_test_fails = {ORDO_SUNDIALS_CALL(CVodeGetNumErrTestFails)},
    .get_dky = {ORDO_SUNDIALS_CALL(CVodeGetDky)},
    .root_init = {ORDO_SUNDIALS_CALL(CVodeRootInit)},
    .set_root_direction = {ORDO_SUNDIALS_CALL(CVodeSetRootDirection)},
    .set_no_inactive_root_warn = {ORDO_SUNDIALS_CALL(CVodeSetNoInactiveRootWarn)},
    .get_root_info = {ORDO_SUNDIALS_CALL(CVodeGetRootInfo)},
    .reinit = {ORDO_SUNDIALS_CALL(CVodeReInit)},
    .reinit_zeroes_counters = true,
    .get_num_step_solve_fails = {ORDO_SUNDIALS_CALL(CVodeGetNumStepSolveFails)},
    .set_linear_solver = {ORDO_SUNDIALS_CALL(CVodeSetLinearSolver)},
    .set_jac_fn = {ORDO_SUNDIALS_CALL(CVodeSetJacFn)},
    .set_preconditioner = {ORDO_SUNDIALS_CALL(CVodeSetPreconditioner)},
    .set_ls_norm_factor = {ORDO_SUNDIALS_CALL(CVodeSetLSNormFactor)},
    .set_linear_solution_scaling = {ORDO_SUNDIALS_CALL(CVodeSetLinearSolutionScaling)},
    .get_num_lin_rhs_evals = {ORDO_SUNDIALS_CALL(CVodeGetNumLinRhsEvals)},
    .get_num_jac_evals = {ORDO_SUNDIALS_CALL(CVodeGetNumJacEvals)},
    .get_num_lin_solv_setups = {ORDO_SUNDIALS_CALL(CVodeGetNumLinSolvSetups)},
    .get_num_nonlin_solv_iters = {ORDO_SUNDIALS_CALL(CVodeGetNumNonlinSolvIters)},
    .get_num_lin_iters = {ORDO_SUNDIALS_CALL(CVodeGetNumLinIters)},
};

}  // namespace

struct CvodeIntegrator::Impl {
  CvodeConfig config;
  sd::SolverCore core;

  explicit Impl(const CvodeConfig& c) : config(c), core(config.name(), cvode_calls) {}
};

CvodeIntegrator::CvodeIntegrator(CvodeMethod method, const IntegratorOptions& options)
    : impl_(std::make_unique<Impl>(CvodeConfig{method, options})) {
  if (!options.table.empty())
    throw OptionError("table", std::string(impl_->config.name()) + " has no Butcher tables");
  sd::check_pass_through<CvodeConfig>(cvode_settings, impl_->config, impl_->config.name());
}

CvodeIntegrator::~CvodeIntegrator() = default;
CvodeIntegrator::CvodeIntegrator(CvodeIntegrator&&) noexcept = default;
CvodeIntegrator& CvodeIntegrator::operator=(CvodeIntegrator&&) noexcept = default;

std::string_view CvodeIntegrator::name() const { return impl_->config.name(); }

void CvodeIntegrator::init(const OdeSystem& sys, Real t0, ConstVectorRef y0) {
  const CvodeConfig& c = impl_->config;
  sd::SolverCore& core = impl_->core;
  core.check_size(sys, y0);
  const LinearSolver linsol = resolve_linear_solver(c.options.linsol, sys);
  core.restart(sys, t0, y0, c.options.nvector);
  wall_s_ = 0.0;
  // zn[0..qmax] (6 BDF, 13 Adams), 7 work vectors, Newton and linear-solver vectors (GMRES 6+).
  sd::check_work_vector_memory(sys.size(), c.bdf() ? 24 : 32, core.name);
  core.build([&] {
    core.own(CVodeCreate(c.bdf() ? CV_BDF : CV_ADAMS, core.context), "CVodeCreate");
    core.check(CVodeInit(core.mem.get(), sd::SystemBridge::rhs, t0, core.y_nv.get()), "CVodeInit");
    core.call(cvode_calls.set_user_data, static_cast<void*>(&core.bridge));
    core.apply<CvodeConfig>(cvode_settings, sd::Interface::integrator, c);
    sd::set_vector_tolerances(
        core, sd::Call<decltype(CVodeSVtolerances)>{ORDO_SUNDIALS_CALL(CVodeSVtolerances)},
        c.options);
    // SUNDIALS scales direct solutions for a changed gamma with BDF only; reduced-klu does too.
    core.attach_linear_solver(linsol, sd::JacobianOf::f, c.options.klu_ordering(), c.bdf(),
                              c.options.sundials.preconditioner);
    core.apply<CvodeConfig>(cvode_settings, sd::Interface::linear_solver, c);
    core.finish_linear_solver(c.bdf());
  });
}

Real CvodeIntegrator::do_step(Real t_stop) {
  sd::SolverCore& core = impl_->core;
  if (!core.begin_step(t_stop, impl_->config.options.max_steps)) return core.t;
  return core.evolve_to(t_stop);
}

Real CvodeIntegrator::time() const { return impl_->core.t; }

int CvodeIntegrator::dense_output_order() const { return max_order(impl_->config); }

Real CvodeIntegrator::step_start() const { return impl_->core.t_start; }

void CvodeIntegrator::interpolate(Real t, VectorRef y) { impl_->core.interpolate(t, y); }

void CvodeIntegrator::restart(Real t, ConstVectorRef y) { impl_->core.restart_at(t, y); }

void CvodeIntegrator::attach_events(const Events& events) { impl_->core.attach_events(events); }

std::vector<std::pair<std::size_t, int>> CvodeIntegrator::events_found() const {
  return impl_->core.events_found();
}

const Vector& CvodeIntegrator::state() const { return impl_->core.y; }

LinearSolver CvodeIntegrator::linsol() const {
  return impl_->core.mem ? impl_->core.bridge.linear.kind() : LinearSolver::automatic;
}

std::vector<std::pair<std::string, std::string>> CvodeIntegrator::settings() const {
  const CvodeConfig& c = impl_->config;
  sd::Settings s = sd::identity_settings(c.name());
  sd::append<CvodeConfig>(cvode_settings, c, s);
  impl_->core.append_linear_settings(s, c.options, c.bdf());
  return s;
}

IntegrationStats CvodeIntegrator::stats() const {
  sd::SolverCore& core = impl_->core;
  IntegrationStats s;
  if (core.mem) s = core.stats(core.counter({ORDO_SUNDIALS_CALL(CVodeGetNumRhsEvals)}));
  s.wall_s = wall_s_;
  return s;
}

std::string sd::cvode_settings_markdown() {
  const CvodeConfig configs[] = {{CvodeMethod::bdf, {}}, {CvodeMethod::adams, {}}};
  std::vector<std::string> columns;
  for (const CvodeConfig& c : configs) columns.emplace_back(c.name());
  return settings_markdown(columns, setting_rows<CvodeConfig>(cvode_settings, configs));
}

std::vector<LinearSolver> sundials_linear_solvers() {
  return {LinearSolver::dense, LinearSolver::band,        LinearSolver::klu,
          LinearSolver::gmres, LinearSolver::reduced_klu, LinearSolver::reduced_cg};
}

}  // namespace ordo
