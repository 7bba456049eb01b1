// SPDX-License-Identifier: BSD-3-Clause
// The method table: one entry per method (designated initialisers), holding its factory and
// what only the table can say (its description; for SUNDIALS methods their kind, order and
// options). Hand-written entries read order, stages, FSAL, kind and needs off their stepper.
#include <algorithm>
#include <cstddef>
#include <stdexcept>

#include "core/fixed_string.hpp"
#include "ordo/core/errors.hpp"
#include "ordo/integrate/adaptive_integrator.hpp"
#include "ordo/integrate/fixed_step_integrator.hpp"
#include "ordo/integrate/step_doubling_integrator.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/steppers/collocation.hpp"
#include "ordo/steppers/composition.hpp"
#include "ordo/steppers/constant_acceleration.hpp"
#include "ordo/steppers/dirk.hpp"
#include "ordo/steppers/explicit_euler.hpp"
#include "ordo/steppers/explicit_midpoint.hpp"
#include "ordo/steppers/explicit_rk.hpp"
#include "ordo/steppers/implicit_steppers.hpp"
#include "ordo/steppers/rk4.hpp"
#include "ordo/steppers/rkn.hpp"
#include "ordo/steppers/rosenbrock.hpp"
#include "ordo/steppers/symplectic_euler.hpp"
#include "ordo/steppers/velocity_verlet.hpp"
#include "ordo/steppers/xpbd.hpp"
#include "ordo/sundials/arkode_integrator.hpp"
#include "ordo/sundials/arkode_tables.hpp"
#include "ordo/sundials/cvode_integrator.hpp"

namespace ordo {
namespace {

using StepperFactory = std::unique_ptr<Stepper> (*)(const IntegratorOptions&);
using IntegratorFactory = std::unique_ptr<Integrator> (*)(const IntegratorOptions&);

/// How a hand-written method controls its step: a fixed step, step doubling around any method,
/// or the method's own error estimate (an embedded pair, AdaptiveIntegrator).
enum class Control { fixed_step, step_doubling, embedded };

/// @brief One method. A hand-written method names its stepper (and its control); a SUNDIALS
/// method names its integrator and declares what cannot be read off an adapter.
struct MethodEntry {
  const char* name;
  const char* description;
  StepperFactory stepper = nullptr;  ///< hand-written methods
  Control control = Control::fixed_step;
  bool takes_substeps = false;             ///< hand-written: reads IntegratorOptions::substeps
  IntegratorFactory integrator = nullptr;  ///< SUNDIALS methods; the fields below are theirs
  MethodKind kind = MethodKind::explicit_method;
  int order = 0;
  std::vector<LinearSolver> linsols = {};
  bool needs_split = false;
  bool takes_table = false;  ///< also for hand-written methods whose stepper reads options.table
  bool takes_max_order = false;
  std::vector<std::string> sundials_options = {};
};

template <class S>
std::unique_ptr<Stepper> stepper(const IntegratorOptions&) {
  return std::make_unique<S>();
}
/// A stepper that reads its options: the implicit ones (linsol, newton), xpbd (substeps).
template <class S>
std::unique_ptr<Stepper> configured_stepper(const IntegratorOptions& options) {
  return std::make_unique<S>(options);
}
template <class S>
constexpr StepperFactory newton_stepper = configured_stepper<S>;
/// A registry id as a template argument: explicit_rk<ralston_2_2, "ralston">.
using detail::FixedString;
/// The generic explicit RK stepper on a tableau, reporting the entry's name.
template <const ButcherTableau& (*T)(), FixedString name>
std::unique_ptr<Stepper> explicit_rk(const IntegratorOptions&) {
  return std::make_unique<ExplicitRk>(T(), name.c_str());
}
/// The generic DIRK stepper on a tableau, reporting the entry's name.
template <const ButcherTableau& (*T)(), FixedString name>
std::unique_ptr<Stepper> dirk(const IntegratorOptions& options) {
  return std::make_unique<Dirk>(T(), name.c_str(), options);
}
/// The generic splitting stepper on a coefficient list (its name is the list's).
template <const SplittingCoefficients& (*C)()>
std::unique_ptr<Stepper> composition(const IntegratorOptions&) {
  return std::make_unique<CompositionStepper>(C());
}
/// The generic Rosenbrock stepper on a table, reporting the entry's name.
template <const RosenbrockTableau& (*T)(), FixedString name>
std::unique_ptr<Stepper> rosenbrock(const IntegratorOptions& options) {
  return std::make_unique<Rosenbrock>(T(), name.c_str(), options);
}
/// The collocation stepper on a tableau, reporting the entry's name.
template <const CollocationTableau& (*T)(), FixedString name>
std::unique_ptr<Stepper> collocation(const IntegratorOptions& options) {
  return std::make_unique<CollocationStepper>(T(), name.c_str(), options);
}
/// The tables erk and dirk run without --table: arkode-erk's and arkode-dirk's defaults, so that
/// the hand-written and the ARKODE method compare on the same formula.
constexpr const char* default_erk_table = "ARKODE_ZONNEVELD_5_3_4";
constexpr const char* default_dirk_table = "ARKODE_SDIRK_5_3_4";
/// The generic explicit RK stepper on the table options.table names (ordo's or ARKODE's).
std::unique_ptr<Stepper> erk_on_table(const IntegratorOptions& options) {
  return std::make_unique<ExplicitRk>(
      named_tableau(options.table.empty() ? default_erk_table : options.table,
                    TableKind::explicit_table, "erk"),
      "erk");
}
/// The generic explicit RK stepper, with its embedding, on the table options.table names.
std::unique_ptr<Stepper> embedded_erk_on_table(const IntegratorOptions& options) {
  return std::make_unique<ExplicitRk>(
      named_tableau(options.table.empty() ? default_erk_table : options.table,
                    TableKind::embedded_explicit_table, "erk-adaptive"),
      "erk-adaptive");
}
/// The generic DIRK stepper on the table options.table names.
std::unique_ptr<Stepper> dirk_on_table(const IntegratorOptions& options) {
  return std::make_unique<Dirk>(
      named_tableau(options.table.empty() ? default_dirk_table : options.table,
                    TableKind::dirk_table, "dirk"),
      "dirk", options);
}
template <CvodeMethod M>
std::unique_ptr<Integrator> cvode(const IntegratorOptions& options) {
  return std::make_unique<CvodeIntegrator>(M, options);
}
template <ArkodeMethod M>
std::unique_ptr<Integrator> arkode(const IntegratorOptions& options) {
  return std::make_unique<ArkodeIntegrator>(M, options);
}

constexpr auto implicit = MethodKind::implicit_method;

/// The typed SUNDIALS options (SundialsOptions::set_fields()) of each adapter's methods.
const std::vector<std::string> cvode_bdf_options = {
    "h_min",        "max_err_test_fails", "max_conv_fails", "max_nonlin_iters", "nonlin_conv_coef",
    "stab_lim_det", "preconditioner",     "settings"};
const std::vector<std::string> cvode_adams_options = {"h_min",
                                                      "max_err_test_fails",
                                                      "max_conv_fails",
                                                      "max_nonlin_iters",
                                                      "nonlin_conv_coef",
                                                      "preconditioner",
                                                      "settings"};
const std::vector<std::string> arkode_erk_options = {"h_min", "max_err_test_fails", "controller",
                                                     "settings"};
const std::vector<std::string> arkstep_options = {
    "h_min",      "max_err_test_fails", "max_conv_fails", "max_nonlin_iters", "nonlin_conv_coef",
    "controller", "predictor",          "preconditioner", "settings"};

// clang-format off
const std::vector<MethodEntry>& method_entries() {
  static const std::vector<MethodEntry> entries = {
      {.name = "euler", .description = "explicit (forward) Euler",
       .stepper = stepper<ExplicitEuler>},
      {.name = "symplectic-euler", .description = "symplectic Euler: v += h a(x, v), then x += h v",
       .stepper = stepper<SymplecticEuler>},
      {.name = "const-accel", .description = "constant acceleration: x += h v + h^2/2 a, v += h a",
       .stepper = stepper<ConstantAcceleration>},
      {.name = "midpoint", .description = "explicit midpoint rule",
       .stepper = stepper<ExplicitMidpoint>},
      {.name = "ralston", .description = "Ralston's second-order Runge-Kutta (a21 = 2/3)",
       .stepper = explicit_rk<ralston_2_2, "ralston">},
      {.name = "ssprk3", .description = "Shu-Osher strong-stability-preserving RK3 (3 stages)",
       .stepper = explicit_rk<ssprk3_3_3, "ssprk3">},
      {.name = "rk4", .description = "classical fourth-order Runge-Kutta",
       .stepper = stepper<Rk4>},
      {.name = "verlet", .description = "velocity Verlet (Stormer-Verlet)",
       .stepper = stepper<VelocityVerlet>},
      {.name = "implicit-euler", .description = "backward Euler, simplified Newton to newton.tol",
       .stepper = newton_stepper<ImplicitEuler>},
      {.name = "implicit-euler-1",
       .description = "linearly implicit Euler, one Newton step per step (Baraff-Witkin cloth step)",
       .stepper = newton_stepper<LinearlyImplicitEuler>},
      {.name = "implicit-midpoint",
       .description = "implicit midpoint rule (symplectic), simplified Newton to newton.tol",
       .stepper = newton_stepper<ImplicitMidpoint>},
      {.name = "trbdf2",
       .description = "TR-BDF2, L-stable 3-stage ESDIRK (ARKODE_TRBDF2_3_3_2), simplified Newton",
       .stepper = dirk<trbdf2_3_2, "trbdf2">},
      {.name = "euler-adaptive", .description = "explicit Euler with step-doubling error control",
       .stepper = stepper<ExplicitEuler>, .control = Control::step_doubling},
      {.name = "midpoint-adaptive",
       .description = "explicit midpoint with step-doubling error control",
       .stepper = stepper<ExplicitMidpoint>, .control = Control::step_doubling},
      {.name = "rk4-adaptive", .description = "classical RK4 with step-doubling error control",
       .stepper = stepper<Rk4>, .control = Control::step_doubling},
      {.name = "bs3",
       .description = "Bogacki-Shampine 3(2) pair, FSAL, PI step control (ode23, RK23)",
       .stepper = explicit_rk<bogacki_shampine_4_3_2, "bs3">, .control = Control::embedded},
      {.name = "bs3-fixed", .description = "Bogacki-Shampine third-order method at a fixed step",
       .stepper = explicit_rk<bogacki_shampine_4_3_2, "bs3-fixed">},
      {.name = "yoshida4",
       .description = "Forest-Ruth / Yoshida triple jump of velocity Verlet (symplectic, order 4)",
       .stepper = composition<yoshida4_coefficients>},
      {.name = "yoshida6",
       .description = "Yoshida's 7-substep composition of velocity Verlet, solution A (order 6)",
       .stepper = composition<yoshida6_coefficients>},
      {.name = "blanes-moan",
       .description = "Blanes-Moan optimised 6-stage splitting S6 (symplectic, order 4)",
       .stepper = composition<blanes_moan_coefficients>},
      {.name = "rkn4",
       .description = "Nystrom's 3-stage fourth-order Runge-Kutta-Nystrom method for x'' = a",
       .stepper = stepper<Rkn4>},
      {.name = "ros34pw2",
       .description = "ROS34PW2 Rosenbrock W-method 3(2), one LU per step, PI step control",
       .stepper = rosenbrock<ros34pw2_tableau, "ros34pw2">, .control = Control::embedded},
      {.name = "rodas4",
       .description = "RODAS4 Rosenbrock method 4(3), 6 stages, one LU per step, PI step control",
       .stepper = rosenbrock<rodas4_tableau, "rodas4">, .control = Control::embedded},
      {.name = "ros34pw2-fixed",
       .description = "ROS34PW2 Rosenbrock W-method, order 3, at a fixed step (one LU per step)",
       .stepper = rosenbrock<ros34pw2_tableau, "ros34pw2-fixed">},
      {.name = "rodas4-fixed",
       .description = "RODAS4 Rosenbrock method, order 4, 6 stages, at a fixed step (one LU per step)",
       .stepper = rosenbrock<rodas4_tableau, "rodas4-fixed">},
      {.name = "xpbd",
       .description = "XPBD: springs as compliant constraints, --substeps (10) with one sweep each",
       .stepper = configured_stepper<Xpbd>, .takes_substeps = true},
      {.name = "radau5",
       .description = "Radau IIA order 5 (RADAU5): L-stable, own error estimate, PI step control",
       .stepper = collocation<radau_iia_3_5, "radau5">, .control = Control::embedded},
      {.name = "radau5-fixed",
       .description = "Radau IIA order 5 (3 stages, L-stable) at fixed step, RADAU5's transformed Newton",
       .stepper = collocation<radau_iia_3_5, "radau5-fixed">},
      {.name = "gauss2",
       .description = "Gauss-Legendre collocation order 2 (1 stage, symplectic, A-stable)",
       .stepper = collocation<gauss_legendre_1_2, "gauss2">},
      {.name = "gauss4",
       .description = "Gauss-Legendre collocation order 4 (2 stages, symplectic, A-stable)",
       .stepper = collocation<gauss_legendre_2_4, "gauss4">},
      {.name = "gauss6",
       .description = "Gauss-Legendre collocation order 6 (3 stages, symplectic, A-stable)",
       .stepper = collocation<gauss_legendre_3_6, "gauss6">},
      {.name = "erk",
       .description = "explicit Runge-Kutta on any table (--table: ARKODE's ERK tables or ordo's; "
                      "default ARKODE_ZONNEVELD_5_3_4)",
       .stepper = erk_on_table, .takes_table = true},
      {.name = "erk-adaptive",
       .description = "explicit Runge-Kutta pair on any table with an embedding (--table, default "
                      "ARKODE_ZONNEVELD_5_3_4), PI step control",
       .stepper = embedded_erk_on_table, .control = Control::embedded, .takes_table = true},
      {.name = "dirk",
       .description = "diagonally implicit Runge-Kutta on any table (--table: ARKODE's DIRK tables "
                      "or ordo's; default ARKODE_SDIRK_5_3_4), simplified Newton",
       .stepper = dirk_on_table, .takes_table = true},
      {.name = "dopri5",
       .description = "Dormand-Prince 5(4), FSAL, PI step control, Shampine's dense output "
                      "(ode45, scipy RK45, DP5)",
       .stepper = explicit_rk<dopri5_7_5, "dopri5">, .control = Control::embedded},
      {.name = "dopri5-fixed", .description = "Dormand-Prince fifth-order method at a fixed step",
       .stepper = explicit_rk<dopri5_7_5, "dopri5-fixed">},
      {.name = "tsit5",
       .description = "Tsitouras 5(4), FSAL, PI step control, its own dense output (Tsit5)",
       .stepper = explicit_rk<tsit5_7_5, "tsit5">, .control = Control::embedded},
      {.name = "tsit5-fixed", .description = "Tsitouras fifth-order method at a fixed step",
       .stepper = explicit_rk<tsit5_7_5, "tsit5-fixed">},
      {.name = "vern6",
       .description = "Verner's efficient 6(5), 9 stages, FSAL, PI step control (Vern6)",
       .stepper = explicit_rk<vern6_9_6, "vern6">, .control = Control::embedded},
      {.name = "vern6-fixed", .description = "Verner's sixth-order method at a fixed step",
       .stepper = explicit_rk<vern6_9_6, "vern6-fixed">},
      {.name = "vern8",
       .description = "Verner's efficient 8(7), 13 stages, PI step control (Vern8)",
       .stepper = explicit_rk<vern8_13_8, "vern8">, .control = Control::embedded},
      {.name = "vern8-fixed", .description = "Verner's eighth-order method at a fixed step",
       .stepper = explicit_rk<vern8_13_8, "vern8-fixed">},
      {.name = "cvode-bdf",
       .description = "CVODE variable-order BDF (orders 1-5), Newton iteration",
       .integrator = cvode<CvodeMethod::bdf>, .kind = implicit, .order = 5,
       .linsols = sundials_linear_solvers(), .takes_max_order = true,
       .sundials_options = cvode_bdf_options},
      {.name = "cvode-adams",
       .description = "CVODE variable-order Adams-Moulton (orders 1-12), Newton iteration",
       .integrator = cvode<CvodeMethod::adams>, .kind = implicit, .order = 12,
       .linsols = sundials_linear_solvers(), .takes_max_order = true,
       .sundials_options = cvode_adams_options},
      {.name = "arkode-erk",
       .description = "ARKODE ERKStep explicit Runge-Kutta (default order 4; --table for any ERK table)",
       .integrator = arkode<ArkodeMethod::erk>, .order = 4, .takes_table = true,
       .sundials_options = arkode_erk_options},
      {.name = "arkode-dirk",
       .description = "ARKODE ARKStep diagonally implicit Runge-Kutta (default order 4)",
       .integrator = arkode<ArkodeMethod::dirk>, .kind = implicit, .order = 4,
       .linsols = sundials_linear_solvers(), .takes_table = true,
       .sundials_options = arkstep_options},
      {.name = "arkode-imex",
       .description = "ARKODE ARKStep additive (IMEX) Runge-Kutta ARK4(3)6L on the system's split",
       .integrator = arkode<ArkodeMethod::imex>, .kind = MethodKind::imex_method, .order = 4,
       .linsols = sundials_linear_solvers(), .needs_split = true,
       .sundials_options = arkstep_options},
  };
  return entries;
}
// clang-format on

/// The entry's info; for a hand-written method read off a default-constructed stepper.
MethodInfo info_of(const MethodEntry& e) {
  MethodInfo info;
  info.name = e.name;
  info.description = e.description;
  if (!e.stepper) {
    info.provider = Provider::sundials;
    info.kind = e.kind;
    info.adaptive = true;
    info.order = e.order;
    info.linsols = e.linsols;
    info.needs_split = e.needs_split;
    info.takes_table = e.takes_table;
    info.takes_max_order = e.takes_max_order;
    info.sundials_options = e.sundials_options;
    info.dense_output_order = e.integrator(IntegratorOptions{})->dense_output_order();
    return info;
  }
  // The fixed-step and the step-doubling integrator interpolate alike (cubic Hermite).
  info.dense_output_order =
      FixedStepIntegrator(e.stepper(IntegratorOptions{}), 1.0).dense_output_order();
  const std::unique_ptr<Stepper> s = e.stepper(IntegratorOptions{});
  info.provider = Provider::ordo;
  info.adaptive = e.control != Control::fixed_step;
  info.own_error_estimate = e.control == Control::embedded;
  info.order = s->order();
  info.stages = s->stages();
  info.fsal = s->fsal();
  info.needs_second_order = s->needs_second_order();
  info.needs_distance_constraints = s->needs_distance_constraints();
  info.takes_substeps = e.takes_substeps;
  info.takes_table = e.takes_table;
  if (s->is_implicit()) {
    info.kind = implicit;
    info.needs_jacobian = true;
    info.takes_newton = true;
    info.linsols = {LinearSolver::dense, LinearSolver::klu, LinearSolver::reduced_klu,
                    LinearSolver::reduced_cg};
  }
  return info;
}

bool takes(const MethodInfo& info, const std::string& sundials_field) {
  const auto& fields = info.sundials_options;
  return std::find(fields.begin(), fields.end(), sundials_field) != fields.end();
}

/// @brief Checks the SUNDIALS options for one method: each set field must be one it takes, and a
/// preconditioner needs linsol gmres.
void check_sundials_options(const MethodInfo& info, const IntegratorOptions& options) {
  for (const std::string& f : options.sundials.set_fields()) {
    if (!takes(info, f)) {
      throw OptionError("sundials." + f,
                        info.name + (info.sundials_options.empty() ? " is not a SUNDIALS method"
                                                                   : " does not take this option"));
    }
  }
  if (options.sundials.preconditioner != Preconditioner::none &&
      options.linsol != LinearSolver::gmres)
    throw OptionError("sundials.preconditioner", "a preconditioner needs linear solver gmres");
}

const MethodEntry& entry_of(const MethodInfo& info) {
  return method_entries()[static_cast<std::size_t>(&info - methods().data())];
}

std::string known_names() {
  std::string s;
  for (const auto& info : methods()) s += (s.empty() ? "" : ", ") + info.name;
  return s;
}

std::string accepted_solvers(const MethodInfo& info) {
  std::string s;
  for (LinearSolver l : info.linsols) s += (s.empty() ? "" : ", ") + std::string(to_string(l));
  return s;
}

/// The field of the first Newton setting away from its default ("newton.tol", ...), or nullptr.
const char* changed_newton_field(const NewtonOptions& n) {
  const NewtonOptions d;
  if (n.tol != d.tol) return "newton.tol";
  if (n.max_iterations != d.max_iterations) return "newton.max_iterations";
  if (n.iterations_per_setup != d.iterations_per_setup) return "newton.iterations_per_setup";
  if (n.max_contraction != d.max_contraction) return "newton.max_contraction";
  return nullptr;
}

/// The SUNDIALS options of `options` that info takes (the others at their defaults).
SundialsOptions reduced_sundials_options(const MethodInfo& info, const IntegratorOptions& options) {
  SundialsOptions s = options.sundials;
  const SundialsOptions d;
  const auto keep = [&](const char* field, auto member) {
    if (!takes(info, field)) s.*member = d.*member;
  };
  keep("h_min", &SundialsOptions::h_min);
  keep("max_err_test_fails", &SundialsOptions::max_err_test_fails);
  keep("max_conv_fails", &SundialsOptions::max_conv_fails);
  keep("max_nonlin_iters", &SundialsOptions::max_nonlin_iters);
  keep("nonlin_conv_coef", &SundialsOptions::nonlin_conv_coef);
  keep("stab_lim_det", &SundialsOptions::stab_lim_det);
  keep("controller", &SundialsOptions::controller);
  keep("predictor", &SundialsOptions::predictor);
  keep("settings", &SundialsOptions::settings);
  if (!takes(info, "preconditioner") || options.linsol != LinearSolver::gmres)
    s.preconditioner = d.preconditioner;
  return s;
}

std::vector<std::string> hand_written_fixed_step(MethodKind kind) {
  std::vector<std::string> names;
  for (const auto& info : methods())
    if (info.provider == Provider::ordo && !info.adaptive && info.kind == kind &&
        !info.needs_distance_constraints)
      names.push_back(info.name);
  return names;
}

}  // namespace

std::string_view to_string(Provider provider) {
  return provider == Provider::ordo ? "ordo" : "sundials";
}

std::string_view to_string(MethodKind kind) {
  switch (kind) {
    case MethodKind::explicit_method:
      return "explicit";
    case MethodKind::implicit_method:
      return "implicit";
    case MethodKind::imex_method:
      return "imex";
  }
  return "unknown";
}

bool MethodInfo::accepts(LinearSolver solver) const {
  for (LinearSolver l : linsols)
    if (l == solver) return true;
  return false;
}

const std::vector<MethodInfo>& methods() {
  static const std::vector<MethodInfo> table = [] {
    std::vector<MethodInfo> infos;
    for (const auto& e : method_entries()) infos.push_back(info_of(e));
    return infos;
  }();
  return table;
}

const MethodInfo& method_info(std::string_view name) {
  for (const auto& info : methods())
    if (info.name == name) return info;
  throw OptionError("method",
                    "unknown method '" + std::string(name) + "' (known: " + known_names() + ")");
}

int method_order(const MethodInfo& info, const IntegratorOptions& options) {
  if (!info.takes_table || options.table.empty()) return info.order;
  if (info.provider == Provider::ordo) return entry_of(info).stepper(options)->order();
  const auto table = arkode_tableau(options.table);
  return table ? table->order : info.order;
}

bool applies_to(const MethodInfo& info, const OdeSystem& sys, std::string* why) {
  const auto fail = [&](const std::string& what) {
    if (why) *why = info.name + " needs " + what + "; " + std::string(sys.name()) + " has none";
    return false;
  };
  if (info.needs_second_order && !sys.is_second_order())
    return fail("a second-order system x'' = a(t, x, v)");
  if (info.needs_split && !sys.has_split()) return fail("an explicit/implicit split of f");
  if (info.needs_distance_constraints && !sys.has_distance_constraints())
    return fail("a mass-spring scene (springs as constraints)");
  if (info.needs_jacobian && !has_analytic_jacobian(sys)) return fail("an analytic Jacobian");
  return true;
}

void check_options(const MethodInfo& info, const IntegratorOptions& options) {
  options.validate();
  const std::string& m = info.name;
  if (options.linsol != LinearSolver::automatic && !info.accepts(options.linsol))
    throw OptionError("linsol", info.linsols.empty()
                                    ? m + " takes no linear solver"
                                    : m + " does not accept linear solver " +
                                          std::string(to_string(options.linsol)) +
                                          " (valid: " + accepted_solvers(info) + ")");
  if (options.ordering) {
    // KLU's ordering applies to the KLU-based solvers; a method's default may be one of them.
    if (info.linsols.empty()) throw OptionError("ordering", m + " takes no linear solver");
    if (options.linsol != LinearSolver::automatic && !uses_klu(options.linsol))
      throw OptionError("ordering", "linear solver " + std::string(to_string(options.linsol)) +
                                        " uses no KLU (only klu, reduced-klu and reduced-cg do)");
  }
  if (const char* field = changed_newton_field(options.newton); field && !info.takes_newton)
    throw OptionError(field, m + " has no Newton settings of ordo's (only the hand-written "
                                 "implicit methods do)");
  if (!options.table.empty() && !info.takes_table)
    throw OptionError("table", m + " takes no Butcher table");
  // A hand-written method finds its table when its stepper is made (cheap, before any work).
  if (!options.table.empty() && info.provider == Provider::ordo) entry_of(info).stepper(options);
  if (options.max_order != 0) {
    if (!info.takes_max_order) throw OptionError("max_order", m + " has no order to limit");
    if (options.max_order > info.order)
      throw OptionError("max_order", m + " has orders 1 to " + std::to_string(info.order) +
                                         " (got " + std::to_string(options.max_order) + ")");
  }
  if (options.nvector != NVectorKind::ordo && info.provider != Provider::sundials)
    throw OptionError("nvector", m + " uses no N_Vector (only the SUNDIALS methods do)");
  if (options.substeps != 0 && !info.takes_substeps)
    throw OptionError("substeps", m + " takes no substeps (only xpbd does)");
  check_sundials_options(info, options);
  // The adapter checks what only it knows (its tables' names, its settings' keys and values):
  // made here, before any work, and dropped (no SUNDIALS memory exists before init()).
  if (!options.sundials.settings.empty()) entry_of(info).integrator(options);
}

IntegratorOptions options_for(const MethodInfo& info, const IntegratorOptions& options) {
  IntegratorOptions o = options;
  const IntegratorOptions defaults;
  if (!info.accepts(o.linsol)) o.linsol = defaults.linsol;
  if (info.linsols.empty() || (o.linsol != LinearSolver::automatic && !uses_klu(o.linsol)))
    o.ordering = defaults.ordering;
  if (!info.takes_newton) o.newton = defaults.newton;
  if (!info.takes_table) o.table = defaults.table;
  if (!info.takes_max_order) o.max_order = defaults.max_order;
  if (!info.takes_substeps) o.substeps = defaults.substeps;
  if (info.provider != Provider::sundials) o.nvector = defaults.nvector;
  o.sundials = reduced_sundials_options(info, o);
  return o;
}

std::vector<std::pair<std::string, std::string>> method_settings(const MethodInfo& info,
                                                                 const IntegratorOptions& shared,
                                                                 const OdeSystem& sys, Real t0,
                                                                 ConstVectorRef y0) {
  IntegratorOptions o = options_for(info, shared);
  if (!info.adaptive && !(o.h > 0)) o.h = 1;  // any step: the study chooses it per run
  const std::unique_ptr<Integrator> integrator = make_integrator(info.name, o);
  integrator->init(sys, t0, y0);
  std::vector<std::pair<std::string, std::string>> out;
  for (auto& [key, value] : integrator->settings())
    if (key != "h" && key != "rtol" && key != "atol") out.emplace_back(key, value);
  return out;
}

std::vector<const MethodInfo*> study_methods(const std::vector<std::string>& names,
                                             const OdeSystem& sys,
                                             const IntegratorOptions& shared) {
  std::vector<const MethodInfo*> infos;
  for (const auto& name : names) {
    const MethodInfo* info = nullptr;
    try {
      info = &method_info(name);
    } catch (const OptionError& e) {
      throw OptionError("methods", e.message());
    }
    std::string why;
    if (!applies_to(*info, sys, &why)) throw OptionError("methods", why);
    check_options(*info, options_for(*info, shared));
    infos.push_back(info);
  }
  const auto any = [&](auto&& takes) {
    for (const MethodInfo* info : infos)
      if (takes(*info)) return true;
    return false;
  };
  const auto unused = [](const char* field, const std::string& what) {
    throw OptionError(field, "none of the listed methods " + what);
  };
  if (shared.linsol != LinearSolver::automatic &&
      !any([&](const MethodInfo& i) { return i.accepts(shared.linsol); }))
    unused("linsol", "accepts linear solver " + std::string(to_string(shared.linsol)));
  if (shared.ordering) {
    if (shared.linsol != LinearSolver::automatic && !uses_klu(shared.linsol))
      throw OptionError("ordering", "linear solver " + std::string(to_string(shared.linsol)) +
                                        " uses no KLU (only klu, reduced-klu and reduced-cg do)");
    if (!any([](const MethodInfo& i) { return !i.linsols.empty(); }))
      unused("ordering", "uses a linear solver");
  }
  if (const char* field = changed_newton_field(shared.newton);
      field && !any([](const MethodInfo& i) { return i.takes_newton; }))
    unused(field, "is a hand-written implicit method");
  if (!shared.table.empty() && !any([](const MethodInfo& i) { return i.takes_table; }))
    unused("table", "takes a Butcher table (erk, erk-adaptive, dirk, arkode-erk, arkode-dirk)");
  if (shared.max_order != 0 && !any([](const MethodInfo& i) { return i.takes_max_order; }))
    unused("max_order", "has an order to limit (cvode-bdf, cvode-adams)");
  if (shared.nvector != NVectorKind::ordo &&
      !any([](const MethodInfo& i) { return i.provider == Provider::sundials; }))
    unused("nvector", "is a SUNDIALS method");
  if (shared.substeps != 0 && !any([](const MethodInfo& i) { return i.takes_substeps; }))
    unused("substeps", "takes substeps (xpbd)");
  if (shared.sundials.preconditioner != Preconditioner::none &&
      shared.linsol != LinearSolver::gmres)
    throw OptionError("sundials.preconditioner", "a preconditioner needs linear solver gmres");
  for (const std::string& f : shared.sundials.set_fields())
    if (!any([&](const MethodInfo& i) { return takes(i, f); }))
      unused(("sundials." + f).c_str(), "takes this option");
  return infos;
}

std::unique_ptr<Integrator> make_integrator(std::string_view name,
                                            const IntegratorOptions& options) {
  const MethodInfo& info = method_info(name);
  check_options(info, options);
  const MethodEntry& e = entry_of(info);
  if (e.integrator) return e.integrator(options);
  if (e.control == Control::step_doubling)
    return std::make_unique<StepDoublingIntegrator>(e.stepper(options), options);
  if (e.control == Control::embedded)
    return std::make_unique<AdaptiveIntegrator>(e.stepper(options), options);
  return std::make_unique<FixedStepIntegrator>(e.stepper(options), options.h, options.max_steps);
}

std::unique_ptr<Stepper> make_stepper(std::string_view name, const IntegratorOptions& options) {
  const MethodInfo& info = method_info(name);
  const MethodEntry& e = entry_of(info);
  if (!e.stepper || e.control == Control::step_doubling)
    throw OptionError("method", info.name + " is not a hand-written fixed-step method");
  return e.stepper(options);
}

std::vector<std::string> stepper_names() {
  return hand_written_fixed_step(MethodKind::explicit_method);
}

std::vector<std::string> implicit_stepper_names() {
  return hand_written_fixed_step(MethodKind::implicit_method);
}

}  // namespace ordo
