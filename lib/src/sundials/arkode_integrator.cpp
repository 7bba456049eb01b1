// SPDX-License-Identifier: BSD-3-Clause
// ArkodeIntegrator: ARKODE's ERKStep (explicit) and ARKStep (DIRK, IMEX) behind ordo's
// Integrator, one internal step per do_step() with the stop time set to t_stop.
#include "ordo/sundials/arkode_integrator.hpp"

#include <algorithm>
#include <iterator>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <arkode/arkode.h>
#include <arkode/arkode_butcher.h>

#include "ordo/core/errors.hpp"
#include "sundials/detail/arkode_calls.hpp"
#include "sundials/detail/compat.hpp"
#include "sundials/detail/settings_table.hpp"
#include "sundials/detail/solver_core.hpp"
#include "sundials/detail/system_bridge.hpp"
#include "sundials/detail/vector_options.hpp"

namespace ordo {
namespace sd = sundials_detail;

namespace {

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

/// *SetInterpolantType's interpolation modules.
enum class Interpolant { hermite = ARK_INTERP_HERMITE, lagrange = ARK_INTERP_LAGRANGE };
std::string value_text(Interpolant i) { return i == Interpolant::hermite ? "hermite" : "lagrange"; }
bool parse_value(std::string_view text, Interpolant& i) {
  if (text != "hermite" && text != "lagrange") return false;
  i = text == "hermite" ? Interpolant::hermite : Interpolant::lagrange;
  return true;
}
/// *SetAdaptivityMethod's controllers: ARK_ADAPT_PID ... ARK_ADAPT_IMEX_GUS, in the order of
/// AdaptivityController.
using Controller = AdaptivityController;
static_assert(static_cast<int>(Controller::pid) == ARK_ADAPT_PID &&
              static_cast<int>(Controller::pi) == ARK_ADAPT_PI &&
              static_cast<int>(Controller::i) == ARK_ADAPT_I &&
              static_cast<int>(Controller::explicit_gustafsson) == ARK_ADAPT_EXP_GUS &&
              static_cast<int>(Controller::implicit_gustafsson) == ARK_ADAPT_IMP_GUS &&
              static_cast<int>(Controller::imex_gustafsson) == ARK_ADAPT_IMEX_GUS);

/// *SetAdaptivityMethod's pq: the order the controller assumes, the embedding's or the method's.
enum class AdaptivityOrder { embedding = 0, method = 1 };
std::string value_text(AdaptivityOrder o) {
  return o == AdaptivityOrder::embedding ? "embedding" : "method";
}

/// A time-step controller of ARKODE 6.4 with its parameters.
struct ArkodeController {
  Controller method;
  Real k1, k2, k3;        ///< the controller's parameters (k3: PID only)
  AdaptivityOrder order;  ///< *SetAdaptivityMethod's pq
  Real safety_factor;     ///< *SetSafetyFactor
  Real error_bias;        ///< *SetErrorBias
  Real max_growth;        ///< *SetMaxGrowth
};
/// ARKStep's default: the PID controller k1 = 0.58, k2 = 0.21, k3 = 0.1 with safety 0.96, bias
/// 1.5, growth 20 ...
constexpr ArkodeController arkstep_controller{
    Controller::pid, 0.58, 0.21, 0.1, AdaptivityOrder::embedding, 0.96, 1.5, 20};
/// ... and ERKStep's (ERKStepSetDefaults): the PI controller k1 = 0.8, k2 = 0.31 with safety 0.99,
/// bias 1.2, growth 25 (k3 = 0.1 is kept but unused).
constexpr ArkodeController erkstep_controller{
    Controller::pi, 0.8, 0.31, 0.1, AdaptivityOrder::embedding, 0.99, 1.2, 25};

/// @brief The controller of options.sundials.controller with SUNDIALS 6.4's parameters for it
/// (arkode_impl.h, AD0_K1 ... AD5_K3; k's a controller does not use are 0), and the stepper's
/// own safety factor, bias and growth (`stepper`).
ArkodeController chosen_controller(AdaptivityController method, const ArkodeController& stepper) {
  struct Gains {
    Real k1, k2, k3;
  };
  constexpr Gains gains[] = {{0.58, 0.21, 0.1}, {0.8, 0.31, 0},  {1.0, 0, 0},
                             {0.367, 0.268, 0}, {0.98, 0.95, 0}, {0.367, 0.268, 0.95}};
  ArkodeController c = stepper;
  if (method == stepper.method) return c;  // the stepper's own (ERKStep's PI keeps k3 = 0.1)
  const Gains& g = gains[static_cast<int>(method)];
  c.method = method;
  c.k1 = g.k1;
  c.k2 = g.k2;
  c.k3 = g.k3;
  return c;
}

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

/// What ARKODE's settings depend on: the method, its options and the tables they choose.
struct ArkodeConfig {
  ArkodeConfig(ArkodeMethod m, const IntegratorOptions& o) : method(m), options(o) {}

  ArkodeMethod method;
  IntegratorOptions options;
  std::string table;  // the table name(s), for reports
  ARKODE_ERKTableID erk_id = ARKODE_ERK_NONE;
  ARKODE_DIRKTableID dirk_id = ARKODE_DIRK_NONE;
  bool reset_before_each_step = false;  // works around ERKStep's FSAL bug, see compat.hpp

  bool is_erk() const { return method == ArkodeMethod::erk; }
  std::string_view name() const;
  /// ERKStep's calls for arkode-erk, ARKStep's for the others.
  const sd::ArkodeCalls& calls() const { return is_erk() ? sd::erkstep_calls : sd::arkstep_calls; }
  /// The stepper's default controller, or the one options.sundials.controller names.
  ArkodeController controller() const {
    const ArkodeController& own = is_erk() ? erkstep_controller : arkstep_controller;
    const auto& chosen = options.sundials.controller;
    return chosen ? chosen_controller(*chosen, own) : own;
  }
  /// *Create's fe and fi: f explicitly (ERK), implicitly (DIRK), or the split (IMEX).
  ARKRhsFn explicit_rhs() const;
  ARKRhsFn implicit_rhs() const;
};

std::string_view ArkodeConfig::name() const {
  switch (method) {
    case ArkodeMethod::erk:
      return "arkode-erk";
    case ArkodeMethod::dirk:
      return "arkode-dirk";
    case ArkodeMethod::imex:
      break;
  }
  return "arkode-imex";
}

ARKRhsFn ArkodeConfig::explicit_rhs() const {
  if (method == ArkodeMethod::imex) return sd::SystemBridge::rhs_explicit;
  return is_erk() ? sd::SystemBridge::rhs : nullptr;
}

ARKRhsFn ArkodeConfig::implicit_rhs() const {
  if (method == ArkodeMethod::imex) return sd::SystemBridge::rhs_implicit;
  return is_erk() ? nullptr : sd::SystemBridge::rhs;
}

/// The configuration of a method: its table(s), checked against the options.
/// @throws OptionError for a table or linear solver the method does not take.
ArkodeConfig make_config(ArkodeMethod method, const IntegratorOptions& options) {
  ArkodeConfig c(method, options);
  switch (method) {
    case ArkodeMethod::erk:
      if (options.linsol != LinearSolver::automatic)
        throw OptionError("linsol", "arkode-erk is explicit and takes no linear solver");
      c.table = options.table.empty() ? std::string(default_erk_table) : options.table;
      c.erk_id = find_table(sd::erk_tables, c.table, "explicit", c.name());
      c.reset_before_each_step = sd::hit_by_erkstep_fsal_bug(load(c.erk_id).get());
      break;
    case ArkodeMethod::dirk:
      c.table = options.table.empty() ? std::string(default_dirk_table) : options.table;
      c.dirk_id = find_table(sd::dirk_tables, c.table, "diagonally implicit", c.name());
      break;
    case ArkodeMethod::imex:
      if (!options.table.empty()) {
        throw OptionError("table", "arkode-imex uses the ARK4(3)6L pair and takes no table");
      }
      c.table = imex_tables;
      c.erk_id = imex_explicit_table;
      c.dirk_id = imex_implicit_table;
      break;
  }
  return c;
}

std::string_view time_stepper(const ArkodeConfig& c) { return c.is_erk() ? "ERKStep" : "ARKStep"; }
bool is_arkstep(const ArkodeConfig& c) { return !c.is_erk(); }
/// True when the controller uses k2 (all but the I controller) and k3 (PID, ImEx Gustafsson).
bool uses_k2(const ArkodeConfig& c) { return c.controller().method != Controller::i; }
bool uses_k3(const ArkodeConfig& c) {
  const Controller m = c.controller().method;
  return m == Controller::pid || m == Controller::imex_gustafsson;
}
/// A parameter of the method's controller.
template <auto Field>
auto controller(const ArkodeConfig& c) {
  return c.controller().*Field;
}

using ArkodeSetting = sd::Setting<ArkodeConfig>;
/// The stepper's call Member (ERKStep's or ARKStep's) sets the setting to Values.
template <auto Member, auto... Values>
constexpr ArkodeSetting arkode(std::string_view key, std::string_view note = {},
                               sd::Interface interface = sd::Interface::integrator,
                               bool (*applies)(const ArkodeConfig&) = nullptr) {
  return sd::setting<ArkodeConfig, sd::MemberCall<Member>, Values...>(key, note, interface,
                                                                      applies);
}
/// ... ARKStep's only (arkode-dirk, arkode-imex).
template <auto Member, auto... Values>
constexpr ArkodeSetting arkstep(std::string_view key, std::string_view note = {},
                                sd::Interface interface = sd::Interface::integrator) {
  return arkode<Member, Values...>(key, note, interface, &is_arkstep);
}
/// Reported only: set by the call Member in another entry.
template <auto Member, auto... Values>
constexpr ArkodeSetting set_by(std::string_view key, std::string_view note = {},
                               bool (*applies)(const ArkodeConfig&) = nullptr) {
  return sd::reported<ArkodeConfig, sd::MemberCall<Member>, Values...>(key, note, applies);
}

using sd::ArkodeCalls;
using Ctl = ArkodeController;

/// @brief Every ARKStep and ERKStep option that shapes the step sequence: from the options, or at
/// SUNDIALS 6.4.1's default value.
///
/// init() sets each one explicitly, so that a run does not depend on the defaults of whichever
/// SUNDIALS it is linked with, and settings() reports them in this order (docs/methods.md,
/// "SUNDIALS solver settings", is made from this table). The sections are those of the ARKODE
/// User Guide of SUNDIALS v6.4, "ARKStep User-callable functions" and "ERKStep User-callable
/// functions", section "Optional input functions"; each value was also checked against the
/// installed 6.4.1 library (ARKStep and ERKStep memory with these options set is identical, field
/// for field, to memory left at its defaults, and *WriteParameters prints the same). The keys
/// follow the option names of SUNDIALS' own key-value interface (ARKodeSetOptions, newer
/// releases). ARKStepSetLSNormFactor (iterative solvers: sqrt(N)) and
/// ARKStepSetLinearSolutionScaling follow the linear solver (SolverCore::finish_linear_solver()).
constexpr ArkodeSetting arkode_settings[] = {
    set_by<&ArkodeCalls::create, &time_stepper>("time_stepper"),
    sd::typed(
        "table",
        sd::shown_as<ArkodeConfig, &ArkodeConfig::table>(
            arkode<&ArkodeCalls::set_table_num, &ArkodeConfig::dirk_id, &ArkodeConfig::erk_id>(
                "table", "options.table, or the method's default"))),
    sd::typed(
        "rtol",
        sd::shown_as<ArkodeConfig, &IntegratorOptions::rtol>(
            arkode<&ArkodeCalls::sstolerances, &IntegratorOptions::rtol, &IntegratorOptions::atol>(
                "rtol", "options.rtol"))),
    sd::typed("atol", set_by<&ArkodeCalls::sstolerances, &IntegratorOptions::atol_text>(
                          "atol",
                          "options.atol; options.atol_components (comma-separated): "
                          "*SVtolerances")),
    sd::typed("nvector",
              sd::reported<ArkodeConfig, void, &sd::nvector_text>(
                  "nvector", "options.nvector: ordo's own N_Vector, or serial (NVECTOR_SERIAL)")),
    sd::typed("h_init", arkode<&ArkodeCalls::set_init_step, &IntegratorOptions::h_init>(
                            "h_init", "options.h_init; 0: ARKODE estimates it")),
    sd::typed("h_max", arkode<&ArkodeCalls::set_max_step, &IntegratorOptions::h_max>(
                           "h_max", "options.h_max; 0: unbounded")),
    sd::typed("max_steps",
              sd::reported<ArkodeConfig, void, &IntegratorOptions::max_steps>(
                  "max_steps",
                  "options.max_steps: ordo's budget of accepted + failed steps per integration")),
    // "Optional inputs for ARKStep" / "Optional inputs for ERKStep"
    sd::typed("sundials.h_min",
              arkode<&ArkodeCalls::set_min_step, &sd::typed_or<&SundialsOptions::h_min, 0.0>>(
                  "min_step", "options.sundials.h_min; unset: no lower bound")),
    arkode<&ArkodeCalls::set_max_num_steps, 500L>("max_num_steps",
                                                  "per *Evolve() call, i.e. per step here"),
    arkode<&ArkodeCalls::set_max_hnil_warns, 10>("max_hnil_warns",
                                                 "`t + h == t` warnings (not printed)"),
    sd::typed("sundials.max_err_test_fails",
              arkode<&ArkodeCalls::set_max_err_test_fails,
                     &sd::typed_or<&SundialsOptions::max_err_test_fails, 7>>(
                  "max_err_test_fails", "options.sundials.max_err_test_fails; per step")),
    // Used for the output at the stop time (which the last step lands on, so it returns that
    // step's solution) and by predictor methods other than 0.
    arkode<&ArkodeCalls::set_interpolant_type, Interpolant::hermite>("interpolant_type"),
    arkode<&ArkodeCalls::set_interpolant_degree, ARK_INTERP_MAX_DEGREE>(
        "interpolant_degree", "ARKODE lowers it to the method's order - 1"),
    // "Optional inputs for time step adaptivity" (eta = h_new / h)
    sd::typed("sundials.controller",
              sd::shown_as<ArkodeConfig, &controller<&Ctl::method>>(
                  arkode<&ArkodeCalls::set_adaptivity_method, &controller<&Ctl::method>, 0,
                         &controller<&Ctl::order>, &controller<&Ctl::k1>, &controller<&Ctl::k2>,
                         &controller<&Ctl::k3>>(
                      "controller", "options.sundials.controller; unset: the stepper's own"))),
    set_by<&ArkodeCalls::set_adaptivity_method, &controller<&Ctl::k1>>(
        "controller_k1", "the controller's (SUNDIALS 6.4's parameters for it)"),
    set_by<&ArkodeCalls::set_adaptivity_method, &controller<&Ctl::k2>>(
        "controller_k2", "all but the I controller", &uses_k2),
    set_by<&ArkodeCalls::set_adaptivity_method, &controller<&Ctl::k3>>(
        "controller_k3", "PID and ImEx Gustafsson only (ERKStep's PI keeps 0.1, unused)", &uses_k3),
    set_by<&ArkodeCalls::set_adaptivity_method, &controller<&Ctl::order>>("adaptivity_order",
                                                                          "pq = 0"),
    arkode<&ArkodeCalls::set_safety_factor, &controller<&Ctl::safety_factor>>("safety_factor"),
    arkode<&ArkodeCalls::set_error_bias, &controller<&Ctl::error_bias>>("error_bias"),
    arkode<&ArkodeCalls::set_max_growth, &controller<&Ctl::max_growth>>("max_growth"),
    arkode<&ArkodeCalls::set_min_reduction, 0.1>("min_reduction",
                                                 "smallest eta after an error-test failure"),
    arkode<&ArkodeCalls::set_fixed_step_bounds, 1.0, 1.5>("fixed_step_bounds",
                                                          "h kept for 1 <= eta <= 1.5"),
    arkode<&ArkodeCalls::set_max_first_growth, 1e4>("max_first_growth",
                                                    "largest eta on the first step"),
    arkode<&ArkodeCalls::set_max_efail_growth, 0.3>("max_efail_growth",
                                                    "largest eta after error-test failures ..."),
    arkode<&ArkodeCalls::set_small_num_efails, 2>("small_num_efails", "... from 2 on"),
    arkode<&ArkodeCalls::set_cfl_fraction, 0.5>("cfl_fraction", "no stability function is given"),
    arkstep<&ArkodeCalls::set_max_cfail_growth, 0.25>("max_cfail_growth",
                                                      "largest eta after a convergence failure"),
    // "Optional inputs for implicit stage solves"
    sd::shown_as<ArkodeConfig, sd::FixedString{"nonlinear"}>(arkstep<&ArkodeCalls::set_nonlinear>(
        "implicit_rhs", "f_I is nonlinear; set first, since it resets delta_gamma_max")),
    sd::reported<ArkodeConfig, void, sd::FixedString{"newton"}>(
        "nonlinear_solver", "ARKStep's default Newton solver", &is_arkstep),
    sd::typed("sundials.predictor",
              arkstep<&ArkodeCalls::set_predictor_method,
                      &sd::typed_or<&SundialsOptions::predictor, ImplicitPredictor::trivial>>(
                  "predictor_method", "options.sundials.predictor (codes 0-5)")),
    sd::typed(
        "sundials.max_nonlin_iters",
        arkstep<&ArkodeCalls::set_max_nonlin_iters,
                &sd::typed_or<&SundialsOptions::max_nonlin_iters, 3>>(
            "max_nonlin_iters", "options.sundials.max_nonlin_iters; Newton iterations per stage")),
    sd::typed("sundials.nonlin_conv_coef",
              arkstep<&ArkodeCalls::set_nonlin_conv_coef,
                      &sd::typed_or<&SundialsOptions::nonlin_conv_coef, 0.1>>(
                  "nonlin_conv_coef", "options.sundials.nonlin_conv_coef")),
    arkstep<&ArkodeCalls::set_nonlin_crdown, 0.3>("nonlin_crdown"),
    arkstep<&ArkodeCalls::set_nonlin_rdiv, 2.3>("nonlin_rdiv",
                                                "divergence when the ratio exceeds 2.3"),
    arkstep<&ArkodeCalls::set_delta_gamma_max, 0.2>("delta_gamma_max",
                                                    "a setup when gamma changed by more than 20 %"),
    arkstep<&ArkodeCalls::set_lsetup_frequency, 20>("lsetup_frequency",
                                                    "a setup at least every 20 steps"),
    sd::typed("sundials.max_conv_fails",
              arkstep<&ArkodeCalls::set_max_conv_fails,
                      &sd::typed_or<&SundialsOptions::max_conv_fails, 10>>(
                  "max_conv_fails", "options.sundials.max_conv_fails; per step")),
    arkstep<&ArkodeCalls::set_deduce_implicit_rhs, false>("deduce_implicit_rhs",
                                                          "off: f_I is evaluated"),
    // "Linear solver interface optional input functions"
    arkstep<&ArkodeCalls::set_jac_eval_frequency, 51L>(
        "jac_eval_frequency", "a Jacobian at least every 51 steps", sd::Interface::linear_solver),
    arkstep<&ArkodeCalls::set_eps_lin, 0.05>(
        "eps_lin", "linear tolerance 0.05 x nonlinear (iterative solvers)",
        sd::Interface::linear_solver),
};

}  // namespace

struct ArkodeIntegrator::Impl {
  ArkodeConfig config;
  sd::SolverCore core;

  explicit Impl(ArkodeConfig c)
      : config(std::move(c)), core(config.name(), config.calls().solver) {}
};

ArkodeIntegrator::ArkodeIntegrator(ArkodeMethod method, const IntegratorOptions& options)
    : impl_(std::make_unique<Impl>(make_config(method, options))) {
  sd::check_pass_through<ArkodeConfig>(arkode_settings, impl_->config, impl_->config.name());
}

ArkodeIntegrator::~ArkodeIntegrator() = default;
ArkodeIntegrator::ArkodeIntegrator(ArkodeIntegrator&&) noexcept = default;
ArkodeIntegrator& ArkodeIntegrator::operator=(ArkodeIntegrator&&) noexcept = default;

std::string_view ArkodeIntegrator::name() const { return impl_->config.name(); }

void ArkodeIntegrator::init(const OdeSystem& sys, Real t0, ConstVectorRef y0) {
  const ArkodeConfig& c = impl_->config;
  sd::SolverCore& core = impl_->core;
  core.check_size(sys, y0);
  if (c.method == ArkodeMethod::imex && !sys.has_split()) {
    throw InputError("arkode-imex needs a system with an explicit/implicit split; system " +
                     std::string(sys.name()) + " has none");
  }
  LinearSolver linsol = LinearSolver::dense;
  if (!c.is_erk()) linsol = resolve_linear_solver(c.options.linsol, sys);
  // IMEX needs the Jacobian of f_I, which only a sparse Jacobian gives (implicit_jacobian()):
  // with a dense one only, the default is dense LU on difference quotients.
  const bool no_implicit_jacobian = c.method == ArkodeMethod::imex && !sys.has_jacobian();
  if (no_implicit_jacobian && c.options.linsol == LinearSolver::automatic)
    linsol = LinearSolver::dense;
  core.restart(sys, t0, y0, c.options.nvector);
  wall_s_ = 0.0;
  // Two stage vectors per stage (explicit and implicit parts, up to 8 stages), work vectors and
  // the linear solver's.
  sd::check_work_vector_memory(sys.size(), 40, core.name);
  const sd::ArkodeCalls& calls = c.calls();
  core.build([&] {
    core.own(calls.create.fn(c.explicit_rhs(), c.implicit_rhs(), t0, core.y_nv.get(), core.context),
             calls.create.name);
    core.call(calls.solver.set_user_data, static_cast<void*>(&core.bridge));
    core.apply<ArkodeConfig>(arkode_settings, sd::Interface::integrator, c);
    sd::set_vector_tolerances(core, calls.svtolerances, c.options);
    if (c.is_erk()) return;  // explicit: no stage solves, no linear algebra
    // ARKODE scales direct solutions for a changed gamma; reduced-klu does too.
    const bool imex = c.method == ArkodeMethod::imex;
    core.attach_linear_solver(linsol, imex ? sd::JacobianOf::f_implicit : sd::JacobianOf::f,
                              c.options.klu_ordering(), true, c.options.sundials.preconditioner);
    core.apply<ArkodeConfig>(arkode_settings, sd::Interface::linear_solver, c);
    core.finish_linear_solver(true);
  });
}

Real ArkodeIntegrator::do_step(Real t_stop) {
  const ArkodeConfig& c = impl_->config;
  sd::SolverCore& core = impl_->core;
  if (!core.begin_step(t_stop, c.options.max_steps)) return core.t;
  if (c.reset_before_each_step && core.steps() > 0) {
    // evaluate the first stage afresh instead of ERKStep's wrong reuse of the last one
    core.call(c.calls().reset, core.t, core.y_nv.get());
  }
  return core.evolve_to(t_stop);
}

Real ArkodeIntegrator::time() const { return impl_->core.t; }

int ArkodeIntegrator::dense_output_order() const {
  const ArkodeConfig& c = impl_->config;
  const ButcherTablePtr table = c.dirk_id != ARKODE_DIRK_NONE ? load(c.dirk_id) : load(c.erk_id);
  // ARKODE lowers the Hermite interpolant's degree to the method's order - 1 (settings table).
  return table ? std::clamp(table->q - 1, 1, ARK_INTERP_MAX_DEGREE) : 1;
}

Real ArkodeIntegrator::step_start() const { return impl_->core.t_start; }

void ArkodeIntegrator::interpolate(Real t, VectorRef y) { impl_->core.interpolate(t, y); }

void ArkodeIntegrator::restart(Real t, ConstVectorRef y) { impl_->core.restart_at(t, y); }

void ArkodeIntegrator::attach_events(const Events& events) { impl_->core.attach_events(events); }

std::vector<std::pair<std::size_t, int>> ArkodeIntegrator::events_found() const {
  return impl_->core.events_found();
}

const Vector& ArkodeIntegrator::state() const { return impl_->core.y; }

std::string_view ArkodeIntegrator::table() const { return impl_->config.table; }

LinearSolver ArkodeIntegrator::linsol() const {
  const bool in_use = impl_->core.mem && !impl_->config.is_erk();
  return in_use ? impl_->core.bridge.linear.kind() : LinearSolver::automatic;
}

std::vector<std::pair<std::string, std::string>> ArkodeIntegrator::settings() const {
  const ArkodeConfig& c = impl_->config;
  sd::Settings s = sd::identity_settings(c.name());
  sd::append<ArkodeConfig>(arkode_settings, c, s);
  // explicit: no stage solves, no linear algebra
  if (!c.is_erk()) impl_->core.append_linear_settings(s, c.options, true);
  return s;
}

IntegrationStats ArkodeIntegrator::stats() const {
  sd::SolverCore& core = impl_->core;
  IntegrationStats s;
  if (core.mem) {
    long nfe = 0;
    long nfi = 0;
    core.call(impl_->config.calls().get_num_rhs_evals, &nfe, &nfi);
    // An f_E and an f_I evaluation at the same stage count as one evaluation of f.
    s = core.stats(std::max(nfe, nfi));
  }
  s.wall_s = wall_s_;
  return s;
}

std::string sd::arkode_settings_markdown() {
  const ArkodeConfig configs[] = {make_config(ArkodeMethod::erk, {}),
                                  make_config(ArkodeMethod::dirk, {}),
                                  make_config(ArkodeMethod::imex, {})};
  std::vector<std::string> columns;
  for (const ArkodeConfig& c : configs) columns.emplace_back(c.name());
  return settings_markdown(columns, setting_rows<ArkodeConfig>(arkode_settings, configs));
}

std::vector<std::string> arkode_erk_table_names() { return usable_names(sd::erk_tables); }

std::vector<std::string> arkode_dirk_table_names() { return usable_names(sd::dirk_tables); }

}  // namespace ordo
