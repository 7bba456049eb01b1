// SPDX-License-Identifier: BSD-3-Clause
// The typed integrator options: names of the linear solvers and orderings, the default linear
// solver of a system, and the checks of the values, each naming the option's field.
#include "ordo/integrate/options.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"

namespace ordo {
namespace {

constexpr std::array<std::pair<LinearSolver, std::string_view>, 7> linear_solver_names = {{
    {LinearSolver::automatic, "automatic"},
    {LinearSolver::dense, "dense"},
    {LinearSolver::band, "band"},
    {LinearSolver::klu, "klu"},
    {LinearSolver::gmres, "gmres"},
    {LinearSolver::reduced_klu, "reduced-klu"},
    {LinearSolver::reduced_cg, "reduced-cg"},
}};

constexpr std::array<std::pair<AdaptivityController, std::string_view>, 6> controller_names = {{
    {AdaptivityController::pid, "pid"},
    {AdaptivityController::pi, "pi"},
    {AdaptivityController::i, "i"},
    {AdaptivityController::explicit_gustafsson, "explicit-gustafsson"},
    {AdaptivityController::implicit_gustafsson, "implicit-gustafsson"},
    {AdaptivityController::imex_gustafsson, "imex-gustafsson"},
}};

constexpr std::array<std::pair<ImplicitPredictor, std::string_view>, 6> predictor_names = {{
    {ImplicitPredictor::trivial, "trivial"},
    {ImplicitPredictor::maximum_order, "maximum-order"},
    {ImplicitPredictor::variable_order, "variable-order"},
    {ImplicitPredictor::cutoff, "cutoff"},
    {ImplicitPredictor::bootstrap, "bootstrap"},
    {ImplicitPredictor::minimum_correction, "minimum-correction"},
}};

constexpr std::array<std::pair<Preconditioner, std::string_view>, 3> preconditioner_names = {{
    {Preconditioner::none, "none"},
    {Preconditioner::system, "system"},
    {Preconditioner::block_jacobi, "block-jacobi"},
}};

template <class E, std::size_t N>
std::string_view name_in(const std::array<std::pair<E, std::string_view>, N>& names, E value) {
  for (const auto& [v, name] : names)
    if (v == value) return name;
  return "unknown";
}

/// The value named text; OptionError on field listing the names otherwise.
template <class E, std::size_t N>
E value_in(const std::array<std::pair<E, std::string_view>, N>& names, std::string_view text,
           const char* field, const char* what) {
  std::string valid;
  for (const auto& [v, name] : names) {
    if (name == text) return v;
    valid += (valid.empty() ? "" : ", ") + std::string(name);
  }
  throw OptionError(field, "unknown " + std::string(what) + " '" + std::string(text) +
                               "' (valid: " + valid + ")");
}

}  // namespace

std::string_view to_string(AdaptivityController c) { return name_in(controller_names, c); }
AdaptivityController parse_adaptivity_controller(std::string_view text) {
  return value_in(controller_names, text, "sundials.controller", "controller");
}
std::string_view to_string(ImplicitPredictor p) { return name_in(predictor_names, p); }
ImplicitPredictor parse_implicit_predictor(std::string_view text) {
  return value_in(predictor_names, text, "sundials.predictor", "predictor");
}
std::string_view to_string(Preconditioner p) { return name_in(preconditioner_names, p); }
Preconditioner parse_preconditioner(std::string_view text) {
  return value_in(preconditioner_names, text, "sundials.preconditioner", "preconditioner");
}

std::vector<std::string> SundialsOptions::set_fields() const {
  std::vector<std::string> fields;
  const auto add = [&fields](bool set, const char* name) {
    if (set) fields.emplace_back(name);
  };
  add(h_min.has_value(), "h_min");
  add(max_err_test_fails.has_value(), "max_err_test_fails");
  add(max_conv_fails.has_value(), "max_conv_fails");
  add(max_nonlin_iters.has_value(), "max_nonlin_iters");
  add(nonlin_conv_coef.has_value(), "nonlin_conv_coef");
  add(stab_lim_det.has_value(), "stab_lim_det");
  add(controller.has_value(), "controller");
  add(predictor.has_value(), "predictor");
  add(preconditioner != Preconditioner::none, "preconditioner");
  add(!settings.empty(), "settings");
  return fields;
}

std::string_view to_string(LinearSolver solver) {
  for (const auto& [value, name] : linear_solver_names)
    if (value == solver) return name;
  return "unknown";
}

LinearSolver parse_linear_solver(std::string_view text) {
  std::string valid;
  for (const auto& [value, name] : linear_solver_names) {
    if (value == LinearSolver::automatic) continue;
    if (name == text) return value;
    valid += (valid.empty() ? "" : ", ") + std::string(name);
  }
  throw OptionError("linsol",
                    "unknown linear solver '" + std::string(text) + "' (valid: " + valid + ")");
}

bool is_reduced(LinearSolver solver) {
  return solver == LinearSolver::reduced_klu || solver == LinearSolver::reduced_cg;
}

bool uses_klu(LinearSolver solver) { return solver == LinearSolver::klu || is_reduced(solver); }

LinearSolver default_linear_solver(const OdeSystem& sys, DenseFactorization lu) {
  // The largest n at which dense LU of I - gamma J was faster than KLU's refactorisation plus a
  // solve, for a sparse (tridiagonal) and a dense J (validation/bench/bench_dense_vs_klu.cpp;
  // figures and command in docs/linear_solvers.md, "The default linear solver").
  struct Limits {
    Index sparse_jacobian, dense_jacobian;
  };
  constexpr Limits sundials_lu{4, 8};  // SUNDIALS' unblocked LU: KLU wins from n = 8 / 16
  constexpr Limits eigen_lu{16, std::numeric_limits<Index>::max()};  // KLU from 32 / never
  const Limits& limit = lu == DenseFactorization::sundials ? sundials_lu : eigen_lu;
  if (!has_analytic_jacobian(sys)) return LinearSolver::dense;
  const bool dense_only =
      sys.has_dense_jacobian() && !sys.has_jacobian() && !sys.has_acceleration_jacobian();
  if (sys.size() <= (dense_only ? limit.dense_jacobian : limit.sparse_jacobian))
    return LinearSolver::dense;
  return sys.is_second_order() && !dense_only ? LinearSolver::reduced_klu : LinearSolver::klu;
}

LinearSolver resolve_linear_solver(LinearSolver requested, const OdeSystem& sys,
                                   DenseFactorization lu) {
  const LinearSolver solver =
      requested == LinearSolver::automatic ? default_linear_solver(sys, lu) : requested;
  const std::string system(sys.name());
  if (solver == LinearSolver::klu && !has_full_jacobian(sys))
    throw OptionError("linsol", "klu needs an analytic Jacobian; system " + system + " has none");
  // The reduced solvers cut K and C out of a sparse J (a dense one has no [[0, I], [K, C]]
  // pattern) or take them from acceleration_jacobian().
  const bool sparse_jacobian = sys.has_jacobian() || sys.has_acceleration_jacobian();
  if (is_reduced(solver) && !(sys.is_second_order() && sparse_jacobian))
    throw OptionError("linsol", std::string(to_string(solver)) +
                                    " needs a second-order system x'' = a(t, x, v) with a "
                                    "sparse analytic Jacobian; system " +
                                    system + " is not one");
  return solver;
}

std::string_view to_string(KluOrdering ordering) {
  return ordering == KluOrdering::amd ? "amd" : "colamd";
}

KluOrdering parse_klu_ordering(std::string_view text) {
  if (text == "amd") return KluOrdering::amd;
  if (text == "colamd") return KluOrdering::colamd;
  throw OptionError("ordering",
                    "unknown KLU ordering '" + std::string(text) + "' (valid: amd, colamd)");
}

std::string_view to_string(NVectorKind kind) {
  return kind == NVectorKind::ordo ? "ordo" : "serial";
}

NVectorKind parse_nvector_kind(std::string_view text) {
  if (text == "ordo") return NVectorKind::ordo;
  if (text == "serial") return NVectorKind::serial;
  throw OptionError("nvector",
                    "unknown N_Vector '" + std::string(text) + "' (valid: ordo, serial)");
}

Vector IntegratorOptions::atol_vector(Index n) const {
  if (!per_component_atol()) return Vector::Constant(n, atol);
  if (atol_components.size() != n)
    throw OptionError("atol", "has " + std::to_string(atol_components.size()) +
                                  " components, the system has " + std::to_string(n));
  return atol_components;
}

std::string IntegratorOptions::atol_text() const {
  if (!per_component_atol()) return setting_text(atol);
  std::string text;
  for (Index i = 0; i < atol_components.size(); ++i) {
    if (i > 0) text += ',';
    text += setting_text(atol_components[i]);
  }
  return text;
}

namespace {

void validate_sundials(const SundialsOptions& o, Real h_max) {
  const auto require = [](bool ok, const char* field, const std::string& what, Real value) {
    if (!ok) throw OptionError(field, what + " (got " + setting_text(value) + ")");
  };
  if (o.h_min) {
    require(std::isfinite(*o.h_min) && *o.h_min >= 0, "sundials.h_min",
            "the smallest step must be >= 0 and finite", *o.h_min);
    require(h_max == 0 || *o.h_min <= h_max, "sundials.h_min",
            "the smallest step must not exceed h_max = " + setting_text(h_max), *o.h_min);
  }
  // SUNDIALS reads a count <= 0 as "the default" and would not say so: refused here.
  const auto count = [&](const std::optional<int>& v, const char* field) {
    if (v) require(*v >= 1, field, "must be >= 1", *v);
  };
  count(o.max_err_test_fails, "sundials.max_err_test_fails");
  count(o.max_conv_fails, "sundials.max_conv_fails");
  count(o.max_nonlin_iters, "sundials.max_nonlin_iters");
  if (o.nonlin_conv_coef)
    require(std::isfinite(*o.nonlin_conv_coef) && *o.nonlin_conv_coef > 0,
            "sundials.nonlin_conv_coef", "must be > 0 and finite", *o.nonlin_conv_coef);
  for (std::size_t i = 0; i < o.settings.size(); ++i) {
    const std::string& key = o.settings[i].first;
    if (key.empty()) throw OptionError("sundials.settings", "a setting needs a key (KEY=VALUE)");
    for (std::size_t j = 0; j < i; ++j)
      if (o.settings[j].first == key)
        throw OptionError("sundials.settings", "key " + key + " is given twice");
  }
}

}  // namespace

void IntegratorOptions::validate() const {
  const auto require = [](bool ok, const char* field, const std::string& what, Real value) {
    if (!ok) throw OptionError(field, what + " (got " + setting_text(value) + ")");
  };
  const auto nonnegative = [](Real x) { return std::isfinite(x) && x >= 0; };
  require(nonnegative(h), "h", "the step size must be >= 0 and finite", h);
  require(nonnegative(rtol), "rtol", "must be >= 0 and finite", rtol);
  require(nonnegative(atol), "atol", "must be >= 0 and finite", atol);
  // atol = 0 leaves the error weight 1 / (rtol |y_i|) infinite wherever a component is 0, as at
  // the start of most problems (SUNDIALS rejects it there, step doubling cannot size a step).
  if (per_component_atol()) {
    for (Index i = 0; i < atol_components.size(); ++i) {
      const Real a = atol_components[i];
      if (!(std::isfinite(a) && a > 0))
        throw OptionError("atol", "component " + std::to_string(i + 1) +
                                      " must be > 0 and finite (got " + setting_text(a) + ")");
    }
  } else {
    require(atol > 0, "atol",
            "must be > 0: with atol = 0 the error weight 1/(rtol |y_i|) is infinite wherever a "
            "component is 0",
            atol);
  }
  require(nonnegative(h_init), "h_init", "the initial step must be >= 0 and finite", h_init);
  require(nonnegative(h_max), "h_max", "the largest step must be >= 0 and finite", h_max);
  require(max_steps > 0, "max_steps", "must be > 0", static_cast<Real>(max_steps));
  require(std::isfinite(newton.tol) && newton.tol > 0, "newton.tol", "must be > 0 and finite",
          newton.tol);
  require(newton.max_iterations >= 1, "newton.max_iterations", "must be >= 1",
          newton.max_iterations);
  require(newton.iterations_per_setup >= 1, "newton.iterations_per_setup", "must be >= 1",
          newton.iterations_per_setup);
  require(newton.max_contraction > 0 && newton.max_contraction < 1, "newton.max_contraction",
          "must be in (0, 1)", newton.max_contraction);
  require(max_order >= 0, "max_order", "must be >= 1", max_order);
  require(substeps >= 0, "substeps", "must be >= 1 (or 0: the method's default)", substeps);
  validate_sundials(sundials, h_max);
}

bool IntegratorOptions::is_valid(std::string* why) const {
  try {
    validate();
    return true;
  } catch (const OptionError& e) {
    if (why) *why = e.what();
    return false;
  }
}

const std::vector<std::string>& integrator_option_fields() {
  static const std::vector<std::string> fields = {"h",
                                                  "rtol",
                                                  "atol",
                                                  "h_init",
                                                  "h_max",
                                                  "max_steps",
                                                  "linsol",
                                                  "ordering",
                                                  "newton.tol",
                                                  "newton.max_iterations",
                                                  "newton.iterations_per_setup",
                                                  "newton.max_contraction",
                                                  "table",
                                                  "max_order",
                                                  "substeps",
                                                  "nvector",

                                                  "sundials.h_min",
                                                  "sundials.max_err_test_fails",
                                                  "sundials.max_conv_fails",
                                                  "sundials.max_nonlin_iters",
                                                  "sundials.nonlin_conv_coef",
                                                  "sundials.stab_lim_det",
                                                  "sundials.controller",
                                                  "sundials.predictor",
                                                  "sundials.preconditioner",
                                                  "sundials.settings"};
  return fields;
}

}  // namespace ordo
