// SPDX-License-Identifier: BSD-3-Clause
// CvodeIntegrator: CVODE (BDF / Adams-Moulton with Newton iteration) behind ordo's Integrator,
// one internal step per do_step() with the stop time set to t_stop.
#include "ordo/sundials/cvode_integrator.hpp"

#include <cstdint>
#include <memory>
#include <string>

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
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

struct CvodeMemDeleter {
  void operator()(void* mem) const noexcept { CVodeFree(&mem); }
};
using CvodeMemPtr = std::unique_ptr<void, CvodeMemDeleter>;

constexpr int bdf_max_order = 5;     // CVODE's maximum (and default) for BDF
constexpr int adams_max_order = 12;  // CVODE's maximum (and default) for Adams-Moulton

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
};

CvodeIntegrator::CvodeIntegrator(CvodeMethod method, const IntegratorOptions& options)
    : impl_(std::make_unique<Impl>(method, options)) {
  if (!options.table.empty()) {
    throw InputError("--table " + options.table + ": " + std::string(impl_->name) +
                     " has no Butcher tables");
  }
  sd::validate_linsol_name(options.linsol, impl_->name);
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
  const sd::Linsol linsol = sd::resolve_linsol(m.options.linsol, sys, m.name);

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
    m.check(CVodeSetMaxOrd(mem, m.method == CvodeMethod::bdf ? bdf_max_order : adams_max_order),
            "CVodeSetMaxOrd");
    m.check(CVodeSetInitStep(mem, m.options.h_init), "CVodeSetInitStep");  // 0: CVODE estimates
    m.check(CVodeSetMaxStep(mem, m.options.h_max), "CVodeSetMaxStep");     // 0: unbounded

    m.bridge.linear.create(linsol, sys, sd::JacobianOf::f, m.y_nv.get(), m.context, m.name);
    m.check_ls(CVodeSetLinearSolver(mem, m.bridge.linear.solver(), m.bridge.linear.matrix()),
               "CVodeSetLinearSolver");
    if (m.bridge.linear.analytic()) {
      m.check_ls(CVodeSetJacFn(mem, sd::SystemBridge::jacobian), "CVodeSetJacFn");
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

std::string_view CvodeIntegrator::linsol() const {
  return impl_->mem ? sd::to_string(impl_->bridge.linear.kind()) : std::string_view();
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
  return s;
}

std::vector<std::string> sundials_linsol_names() { return sd::linsol_names(); }

}  // namespace ordo
