// SPDX-License-Identifier: BSD-3-Clause
// ArkodeIntegrator: ARKODE's ERKStep (explicit) and ARKStep (DIRK, IMEX) behind ordo's
// Integrator, one internal step per do_step() with the stop time set to t_stop.
#include "ordo/sundials/arkode_integrator.hpp"

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <sundials/sundials_context.hpp>

#include "ordo/core/errors.hpp"
#include "sundials/detail/check.hpp"
#include "sundials/detail/compat.hpp"
#include "sundials/detail/linear_system.hpp"
#include "sundials/detail/nvector_eigen.hpp"
#include "sundials/detail/system_bridge.hpp"

namespace ordo {
namespace sd = sundials_detail;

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
    throw InputError("--table " + std::string(name) + ": has no embedded method, which " +
                     std::string(method) + "'s adaptive steps need");
  }
  std::string valid;
  for (const auto& n : usable_names(entries)) valid += (valid.empty() ? "" : ", ") + n;
  throw InputError("--table " + std::string(name) + ": unknown " + std::string(kind) +
                   " table for " + std::string(method) + " (valid: " + valid + ")");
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
};

ArkodeIntegrator::ArkodeIntegrator(ArkodeMethod method, const IntegratorOptions& options)
    : impl_(std::make_unique<Impl>(method, options)) {
  Impl& m = *impl_;
  switch (method) {
    case ArkodeMethod::erk:
      if (!options.linsol.empty()) {
        throw InputError("--linsol " + options.linsol +
                         ": arkode-erk is explicit and takes no linear solver");
      }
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
        throw InputError("--table " + options.table +
                         ": arkode-imex uses the ARK4(3)6L pair and takes no table");
      }
      m.table = imex_tables;
      m.erk_id = imex_explicit_table;
      m.dirk_id = imex_implicit_table;
      break;
  }
  if (method != ArkodeMethod::erk) sd::validate_linsol_name(options.linsol, m.name);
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
  sd::Linsol linsol = sd::Linsol::dense;
  if (!m.is_erk()) linsol = sd::resolve_linsol(m.options.linsol, sys, m.name);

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

    m.bridge.linear.create(linsol, sys, imex ? sd::JacobianOf::f_implicit : sd::JacobianOf::f,
                           m.y_nv.get(), m.context, m.name);
    m.check_ls(ARKStepSetLinearSolver(mem, m.bridge.linear.solver(), m.bridge.linear.matrix()),
               "ARKStepSetLinearSolver");
    if (m.bridge.linear.analytic()) {
      m.check_ls(ARKStepSetJacFn(mem, sd::SystemBridge::jacobian), "ARKStepSetJacFn");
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

std::string_view ArkodeIntegrator::linsol() const {
  return impl_->mem && !impl_->is_erk() ? sd::to_string(impl_->bridge.linear.kind())
                                        : std::string_view();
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
  return s;
}

std::vector<std::string> arkode_erk_table_names() { return usable_names(sd::erk_tables); }

std::vector<std::string> arkode_dirk_table_names() { return usable_names(sd::dirk_tables); }

}  // namespace ordo
