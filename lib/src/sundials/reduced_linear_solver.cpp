// SPDX-License-Identifier: BSD-3-Clause
// The shell SUNLinearSolver of the reduced Newton solvers (see detail/reduced_linear_solver.hpp).
#include "sundials/detail/reduced_linear_solver.hpp"

#include "ordo/core/errors.hpp"

namespace ordo::sundials_detail {
namespace {

struct ShellContent {
  void* p_data = nullptr;
  SUNPSetupFn p_setup = nullptr;
  SUNPSolveFn p_solve = nullptr;
  N_Vector scaling = nullptr;
  const int* iterations = nullptr;
  sunindextype last_flag = SUNLS_SUCCESS;
};

ShellContent& content(SUNLinearSolver s) { return *static_cast<ShellContent*>(s->content); }

SUNLinearSolver_Type get_type(SUNLinearSolver) { return SUNLINEARSOLVER_ITERATIVE; }
SUNLinearSolver_ID get_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }

int set_atimes(SUNLinearSolver, void*, SUNATimesFn) {
  return SUNLS_SUCCESS;  // the Newton matrix is applied by ordo, never through J v products
}

int set_preconditioner(SUNLinearSolver s, void* p_data, SUNPSetupFn setup, SUNPSolveFn solve) {
  ShellContent& c = content(s);
  c.p_data = p_data;
  c.p_setup = setup;
  c.p_solve = solve;
  return SUNLS_SUCCESS;
}

int set_scaling_vectors(SUNLinearSolver s, N_Vector s1, N_Vector) {
  content(s).scaling = s1;
  return SUNLS_SUCCESS;
}

int initialize(SUNLinearSolver s) {
  content(s).last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

int setup(SUNLinearSolver s, SUNMatrix) {
  ShellContent& c = content(s);
  if (c.p_setup == nullptr) return c.last_flag = SUNLS_PSET_FAIL_UNREC;
  const int flag = c.p_setup(c.p_data);
  c.last_flag =
      flag == 0 ? SUNLS_SUCCESS : (flag > 0 ? SUNLS_PSET_FAIL_REC : SUNLS_PSET_FAIL_UNREC);
  return static_cast<int>(c.last_flag);
}

int solve(SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, sunrealtype tol) {
  ShellContent& c = content(s);
  if (c.p_solve == nullptr) return c.last_flag = SUNLS_PSOLVE_NULL;
  const int flag = c.p_solve(c.p_data, b, x, tol, SUN_PREC_LEFT);
  c.last_flag =
      flag == 0 ? SUNLS_SUCCESS : (flag > 0 ? SUNLS_PSOLVE_FAIL_REC : SUNLS_PSOLVE_FAIL_UNREC);
  return static_cast<int>(c.last_flag);
}

int num_iters(SUNLinearSolver s) { return *content(s).iterations; }

sunindextype last_flag(SUNLinearSolver s) { return content(s).last_flag; }

int free_solver(SUNLinearSolver s) {
  if (s == nullptr) return SUNLS_SUCCESS;
  delete static_cast<ShellContent*>(s->content);
  s->content = nullptr;
  SUNLinSolFreeEmpty(s);
  return SUNLS_SUCCESS;
}

}  // namespace

LinearSolverPtr make_shell_linear_solver(SUNContext ctx, const int* iterations) {
  SUNLinearSolver s = SUNLinSolNewEmpty(ctx);
  if (s == nullptr) throw SolverError("SUNLinSolNewEmpty failed (out of memory)");
  LinearSolverPtr owner(s);
  s->content = new ShellContent{nullptr, nullptr, nullptr, nullptr, iterations, SUNLS_SUCCESS};
  s->ops->gettype = get_type;
  s->ops->getid = get_id;
  s->ops->setatimes = set_atimes;
  s->ops->setpreconditioner = set_preconditioner;
  s->ops->setscalingvectors = set_scaling_vectors;
  s->ops->initialize = initialize;
  s->ops->setup = setup;
  s->ops->solve = solve;
  s->ops->numiters = num_iters;
  s->ops->lastflag = last_flag;
  s->ops->free = free_solver;
  return owner;
}

N_Vector shell_scaling_vector(SUNLinearSolver solver) { return content(solver).scaling; }

}  // namespace ordo::sundials_detail
