// SPDX-License-Identifier: BSD-3-Clause
// SolverCore: the part of the CVODE and ARKODE adapters that is the same for both, driven
// through a solver's table of calls.
#include "sundials/detail/solver_core.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <arkode/arkode.h>
#include <cvode/cvode.h>
#include <sundials/sundials_version.h>

#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"

namespace ordo::sundials_detail {

bool solution_scaling(LinearSolver kind, bool method_scales) {
  return method_scales && (kind == LinearSolver::dense || kind == LinearSolver::band ||
                           kind == LinearSolver::klu || kind == LinearSolver::reduced_klu);
}

Settings identity_settings(std::string_view method) {
  char version[32] = "";
  SUNDIALSGetVersion(version, sizeof version);
  return {{"method", std::string(method)}, {"sundials_version", version}};
}

void SolverCore::check(int flag, const char* function) {
  sundials_detail::check(flag, function, name, calls->flag_name, bridge.diag);
}

void SolverCore::check_ls(int flag, const char* function) {
  sundials_detail::check(flag, function, name, calls->ls_flag_name, bridge.diag);
}

long SolverCore::counter(const Call<CounterFn>& get, bool linear_solver) {
  long value = 0;
  const int flag = get.fn(mem.get(), &value);
  if (linear_solver) {
    check_ls(flag, get.name);
  } else {
    check(flag, get.name);
  }
  return value;
}

void SolverCore::check_size(const OdeSystem& sys, ConstVectorRef y0) const {
  if (y0.size() == sys.size()) return;
  throw InputError(std::string(name) + ": initial state has size " + std::to_string(y0.size()) +
                   ", system " + std::string(sys.name()) + " has size " +
                   std::to_string(sys.size()));
}

void SolverCore::restart(const OdeSystem& sys, Real t0, ConstVectorRef y0, NVectorKind kind) {
  mem.reset();
  bridge.linear.reset();
  y_nv.reset();
  dky_nv.reset();
  bridge.diag.clear();
  bridge.sys = &sys;
  bridge.events = nullptr;
  y = y0;
  t = t_start = t0;
  at_root = false;
  carried = IntegrationStats{};
  root_flags.clear();
  y_nv = make_nvector(y, context, kind);
  dky.resize(y.size());
  dky_nv = make_nvector(dky, context, kind);
}

void SolverCore::own(void* created, const char* function) {
  mem = SolverMemoryPtr(created, SolverMemoryDeleter{calls->free});
  check_created(mem.get(), function, name);
  call(calls->set_error_handler, Diagnostics::error_handler, static_cast<void*>(&bridge.diag));
}

void SolverCore::attach_linear_solver(LinearSolver kind, JacobianOf which, KluOrdering ordering,
                                      bool scale_for_gamma, Preconditioner preconditioner) {
  LinearSystem& linear = bridge.linear;
  linear.create(kind, *bridge.sys, which, y_nv.get(), context, name, ordering, scale_for_gamma,
                preconditioner);
  call_ls(calls->set_linear_solver, linear.solver(), linear.matrix());
  if (linear.analytic()) call_ls(calls->set_jac_fn, &SystemBridge::jacobian);
  if (linear.reduced()) {
    call_ls(calls->set_preconditioner, &SystemBridge::reduced_setup, &SystemBridge::reduced_solve);
  }
  if (linear.preconditioner() != Preconditioner::none) {
    call_ls(calls->set_preconditioner, &SystemBridge::preconditioner_setup,
            &SystemBridge::preconditioner_solve);
  }
}

void SolverCore::finish_linear_solver(bool method_scales) {
  const LinearSolver kind = bridge.linear.kind();
  if (is_iterative(kind)) {  // sqrt(N), as SUNDIALS computes it (the sum of N ones)
    call_ls(calls->set_ls_norm_factor, std::sqrt(static_cast<Real>(bridge.sys->size())));
  }
  if (bridge.linear.matrix() != nullptr && method_scales) {
    call_ls(calls->set_linear_solution_scaling,
            solution_scaling(kind, method_scales) ? SUNTRUE : SUNFALSE);
  }
}

bool SolverCore::begin_step(Real t_stop, std::int64_t max_steps) {
  if (!mem) throw SolverError(std::string(name) + ": step() before init()");
  check_stop_time(t_stop, t, name);
  if (t_stop == t) return false;
  check_budget(steps() + attempts_failed(), max_steps, t, name);
  return true;
}

namespace {
constexpr int root_return = 2;
static_assert(CV_ROOT_RETURN == root_return && ARK_ROOT_RETURN == root_return);
}  // namespace

Real SolverCore::evolve_to(Real t_stop) {
  // 6.4.1 clears the stop time once reached, so it is set before every step.
  call(calls->set_stop_time, t_stop);
  sunrealtype t_reached = t;
  const int flag = calls->evolve.fn(mem.get(), t_stop, y_nv.get(), &t_reached, calls->one_step);
  check(flag, calls->evolve.name);
  at_root = flag == root_return;  // CV_ROOT_RETURN == ARK_ROOT_RETURN == 2
  t_start = t;
  t = t_reached;
  return t;
}

std::int64_t SolverCore::steps() { return carried.steps + counter(calls->get_num_steps); }

std::int64_t SolverCore::attempts_failed() {
  std::int64_t failed = carried.failed_steps + counter(calls->get_num_err_test_fails);
  if (calls->implicit()) failed += counter(calls->get_num_step_solve_fails);
  return failed;
}

void SolverCore::interpolate(Real at, VectorRef out) {
  if (!mem) throw SolverError(std::string(name) + ": interpolate() before init()");
  if (!(at >= t_start && at <= t)) {
    throw std::invalid_argument(std::string(name) + ": interpolate(" + format_number(at, 17) +
                                ") outside the last step [" + format_number(t_start, 17) + ", " +
                                format_number(t, 17) + "]");
  }
  if (at == t) {
    out = y;
    return;
  }
  call(calls->get_dky, at, 0, dky_nv.get());
  out = dky;
}

void SolverCore::restart_at(Real t0, ConstVectorRef y0) {
  if (!mem) throw SolverError(std::string(name) + ": restart() before init()");
  if (calls->reinit_zeroes_counters) carried = stats(0);
  y = y0;
  call(calls->reinit, t0, y_nv.get());
  t = t_start = t0;
  at_root = false;
}

void SolverCore::attach_events(const Events& events) {
  if (!mem) throw SolverError(std::string(name) + ": attach_events() before init()");
  events.validate();
  bridge.events = &events;
  const int n = static_cast<int>(events.size());
  call(calls->root_init, n, &SystemBridge::roots);
  if (n == 0) return;
  std::vector<int> directions;
  for (const EventSpec& spec : events.specs) directions.push_back(spec.direction);
  call(calls->set_root_direction, directions.data());
  call(calls->set_no_inactive_root_warn);
  root_flags.assign(events.size(), 0);
}

std::vector<std::pair<std::size_t, int>> SolverCore::events_found() {
  std::vector<std::pair<std::size_t, int>> found;
  if (!at_root || root_flags.empty()) return found;
  call(calls->get_root_info, root_flags.data());
  for (std::size_t i = 0; i < root_flags.size(); ++i)
    if (root_flags[i] != 0) found.emplace_back(i, root_flags[i] > 0 ? 1 : -1);
  return found;
}

IntegrationStats SolverCore::stats(long rhs_evals) {
  IntegrationStats s;
  s.steps = steps();
  s.failed_steps = attempts_failed();
  s.rhs_evals = carried.rhs_evals + rhs_evals;
  if (!calls->implicit()) return s;  // explicit: no Jacobian, no linear algebra
  s.rhs_evals += counter(calls->get_num_lin_rhs_evals, true);
  s.jac_evals = carried.jac_evals + counter(calls->get_num_jac_evals, true);
  s.lin_setups = carried.lin_setups + counter(calls->get_num_lin_solv_setups);
  s.lin_solves = carried.lin_solves + counter(calls->get_num_nonlin_solv_iters);
  s.lin_iters = carried.lin_iters + counter(calls->get_num_lin_iters, true);
  // The linear system outlives a reinit: its own counters, and setups in total, run on.
  bridge.linear.add_stats(s, static_cast<long>(s.lin_setups));
  return s;
}

void SolverCore::append_linear_settings(Settings& s, const IntegratorOptions& options,
                                        bool method_scales) const {
  if (!mem) {
    append_requested_linear_solver_settings(s, options.linsol, options.klu_ordering());
    return;
  }
  bridge.linear.append_settings(s, solution_scaling(bridge.linear.kind(), method_scales));
}

}  // namespace ordo::sundials_detail
