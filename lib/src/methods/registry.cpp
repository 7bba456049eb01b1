// SPDX-License-Identifier: BSD-3-Clause
// The method registry: every method with its properties, and construction by name.
#include "ordo/methods/registry.hpp"

#include "ordo/core/errors.hpp"
#include "ordo/integrate/fixed_step_integrator.hpp"
#include "ordo/integrate/step_doubling_integrator.hpp"
#include "ordo/steppers/stepper_registry.hpp"
#include "ordo/sundials/arkode_integrator.hpp"
#include "ordo/sundials/cvode_integrator.hpp"

namespace ordo {
namespace {

std::vector<MethodInfo> build_registry() {
  const std::vector<std::string> linsols = {"dense", "band",        "klu",
                                            "gmres", "reduced-klu", "reduced-cg"};
  const std::vector<std::string> newton_linsols = {"klu", "reduced-klu", "reduced-cg"};
  std::vector<MethodInfo> m;
  auto add = [&m](MethodInfo info) { m.push_back(std::move(info)); };
  constexpr auto ex = MethodKind::explicit_method;
  constexpr auto im = MethodKind::implicit_method;
  add({"euler", "ordo", ex, false, 1, false, false, {}, "explicit (forward) Euler"});
  add({"symplectic-euler",
       "ordo",
       ex,
       false,
       1,
       true,
       false,
       {},
       "symplectic Euler: v += h a(x, v), then x += h v"});
  add({"const-accel",
       "ordo",
       ex,
       false,
       1,
       true,
       false,
       {},
       "constant acceleration: x += h v + h^2/2 a, v += h a"});
  add({"midpoint", "ordo", ex, false, 2, false, false, {}, "explicit midpoint rule"});
  add({"rk4", "ordo", ex, false, 4, false, false, {}, "classical fourth-order Runge-Kutta"});
  add({"verlet", "ordo", ex, false, 2, true, false, {}, "velocity Verlet (Stormer-Verlet)"});
  add({"implicit-euler", "ordo", im, false, 1, false, false, newton_linsols,
       "backward Euler, simplified Newton to newton_tol"});
  add({"implicit-euler-1", "ordo", im, false, 1, false, false, newton_linsols,
       "linearly implicit Euler, one Newton step per step (Baraff-Witkin cloth step)"});
  add({"implicit-midpoint", "ordo", im, false, 2, false, false, newton_linsols,
       "implicit midpoint rule (symplectic), simplified Newton to newton_tol"});
  add({"euler-adaptive",
       "ordo",
       ex,
       true,
       1,
       false,
       false,
       {},
       "explicit Euler with step-doubling error control"});
  add({"midpoint-adaptive",
       "ordo",
       ex,
       true,
       2,
       false,
       false,
       {},
       "explicit midpoint with step-doubling error control"});
  add({"rk4-adaptive",
       "ordo",
       ex,
       true,
       4,
       false,
       false,
       {},
       "classical RK4 with step-doubling error control"});
  add({"cvode-bdf", "sundials", im, true, 5, false, false, linsols,
       "CVODE variable-order BDF (orders 1-5), Newton iteration"});
  add({"cvode-adams", "sundials", im, true, 12, false, false, linsols,
       "CVODE variable-order Adams-Moulton (orders 1-12), Newton iteration"});
  add({"arkode-erk",
       "sundials",
       ex,
       true,
       4,
       false,
       false,
       {},
       "ARKODE ERKStep explicit Runge-Kutta (default order 4; --table for any ERK table)"});
  add({"arkode-dirk", "sundials", im, true, 4, false, false, linsols,
       "ARKODE ARKStep diagonally implicit Runge-Kutta (default order 4)"});
  add({"arkode-imex", "sundials", MethodKind::imex_method, true, 4, false, true, linsols,
       "ARKODE ARKStep additive (IMEX) Runge-Kutta ARK4(3)6L on the system's split"});
  return m;
}

std::string known_names() {
  std::string s;
  for (const auto& info : methods()) s += (s.empty() ? "" : ", ") + info.name;
  return s;
}

}  // namespace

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

const std::vector<MethodInfo>& methods() {
  static const std::vector<MethodInfo> registry = build_registry();
  return registry;
}

bool takes_max_order(const MethodInfo& info) {
  return info.name == "cvode-bdf" || info.name == "cvode-adams";
}

const MethodInfo& method_info(std::string_view name) {
  for (const auto& info : methods())
    if (info.name == name) return info;
  throw InputError("unknown method '" + std::string(name) + "' (known: " + known_names() + ")");
}

std::unique_ptr<Integrator> make_integrator(std::string_view name,
                                            const IntegratorOptions& options) {
  const MethodInfo& info = method_info(name);
  std::string why;
  if (!options.is_valid(&why)) throw InputError("method '" + info.name + "': " + why);
  if (!options.linsol.empty()) {
    bool accepted = false;
    for (const auto& l : info.linsols) accepted = accepted || l == options.linsol;
    if (!accepted)
      throw InputError("method '" + info.name + "' " +
                       (info.linsols.empty()
                            ? std::string("takes no linear solver")
                            : "does not accept linear solver '" + options.linsol + "'") +
                       " (--linsol)");
  }
  if (!options.ordering.empty()) {
    // KLU's ordering applies to the KLU-based solvers: klu, reduced-klu, and reduced-cg's
    // direct fallback; the default solver of a method with linear solvers may be one of them.
    const std::string& l = options.linsol;
    if (info.linsols.empty() || l == "dense" || l == "band" || l == "gmres")
      throw InputError("method '" + info.name + "' " +
                       (info.linsols.empty() ? std::string("takes no linear solver")
                                             : "with linear solver '" + l + "' uses no KLU") +
                       " (--ordering)");
  }
  if (options.max_order != 0) {
    if (!takes_max_order(info))
      throw InputError("--max-order: method '" + info.name +
                       "' has no order to limit (only cvode-bdf and cvode-adams)");
    if (options.max_order > info.order)
      throw InputError("--max-order: " + info.name + " has orders 1 to " +
                       std::to_string(info.order) + " (got " + std::to_string(options.max_order) +
                       ")");
  }
  if (!options.table.empty() && name != "arkode-erk" && name != "arkode-dirk")
    throw InputError("method '" + info.name + "' takes no Butcher table (--table)");

  if (info.provider == "ordo") {
    if (!info.adaptive) {
      const NewtonOptions newton{options.linsol, options.ordering, options.newton_tol};
      return std::make_unique<FixedStepIntegrator>(make_stepper(name, newton), options.h);
    }
    const std::string base(name.substr(0, name.size() - std::string_view("-adaptive").size()));
    return std::make_unique<StepDoublingIntegrator>(make_stepper(base), options);
  }
  if (name == "cvode-bdf") return std::make_unique<CvodeIntegrator>(CvodeMethod::bdf, options);
  if (name == "cvode-adams") return std::make_unique<CvodeIntegrator>(CvodeMethod::adams, options);
  if (name == "arkode-erk") return std::make_unique<ArkodeIntegrator>(ArkodeMethod::erk, options);
  if (name == "arkode-dirk") return std::make_unique<ArkodeIntegrator>(ArkodeMethod::dirk, options);
  return std::make_unique<ArkodeIntegrator>(ArkodeMethod::imex, options);
}

}  // namespace ordo
