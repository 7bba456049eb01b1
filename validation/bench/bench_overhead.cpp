// SPDX-License-Identifier: BSD-3-Clause
// Overhead of ordo's drivers on membrane N=64 (23 064 unknowns):
//  - rk4: ordo's FixedStepIntegrator + Rk4 against a bare loop of four RHS calls and vector
//    updates on the same RHS (target: within 1.10x);
//  - cvode-bdf + klu: ordo's CvodeIntegrator against CVODE called through its C API with the
//    same RHS, Jacobian, linear solver and settings (target: within 1.05x, same step counts);
//    the like-for-like raw version uses ordo's KLU settings (AMD ordering, diagonal in the
//    pattern); raw versions without them are listed for information.
// Ratios: validation/bench/overhead_ratios.py runs this with repetitions and prints medians.
#include <benchmark/benchmark.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "ordo/integrate/fixed_step_integrator.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/steppers/stepper_registry.hpp"

namespace {

using ordo::Real;
using ordo::Vector;

const ordo::Problem& membrane() {
  static const ordo::Problem p = ordo::make_problem("membrane", {{"N", "64"}});
  return p;
}

constexpr int rk4_steps = 20;
constexpr Real rk4_h = 1e-4;  // below rk4's limit 2.8 / omega_max ~ 3.5e-4 for k N^2 = 4e6

void rk4_ordo(benchmark::State& state) {
  const auto& p = membrane();
  ordo::FixedStepIntegrator integrator(ordo::make_stepper("rk4"), rk4_h);
  for (auto _ : state) {
    integrator.init(*p.system, 0.0, p.y0);
    integrator.advance_to(rk4_steps * rk4_h);
    benchmark::DoNotOptimize(integrator.state().data());
  }
  state.counters["steps"] = static_cast<double>(integrator.stats().steps);
}

void rk4_bare_loop(benchmark::State& state) {
  const auto& p = membrane();
  const auto& sys = *p.system;
  const ordo::Index n = sys.size();
  Vector y(n), k1(n), k2(n), k3(n), k4(n), tmp(n);
  for (auto _ : state) {
    y = p.y0;
    for (int i = 0; i < rk4_steps; ++i) {
      const Real t = i * rk4_h, h = rk4_h;
      sys.rhs(t, y, k1);
      tmp = y + (h / 2) * k1;
      sys.rhs(t + h / 2, tmp, k2);
      tmp = y + (h / 2) * k2;
      sys.rhs(t + h / 2, tmp, k3);
      tmp = y + h * k3;
      sys.rhs(t + h, tmp, k4);
      y += (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    benchmark::DoNotOptimize(y.data());
  }
  state.counters["steps"] = rk4_steps;
}

// ---------------------------------------------------------------- CVODE

constexpr Real cvode_t_end = 0.002;
constexpr Real cvode_rtol = 1e-6, cvode_atol = 1e-9;

void cvode_ordo(benchmark::State& state) {
  const auto& p = membrane();
  ordo::IntegratorOptions options;
  options.rtol = cvode_rtol;
  options.atol = cvode_atol;
  options.linsol = "klu";
  auto integrator = ordo::make_integrator("cvode-bdf", options);
  for (auto _ : state) {
    integrator->init(*p.system, 0.0, p.y0);
    integrator->advance_to(cvode_t_end);
    benchmark::DoNotOptimize(integrator->state().data());
  }
  const auto stats = integrator->stats();
  state.counters["steps"] = static_cast<double>(stats.steps);
  state.counters["rhs"] = static_cast<double>(stats.rhs_evals);
  state.counters["jac"] = static_cast<double>(stats.jac_evals);
}

// The raw C-API version: the same OdeSystem callbacks, the same Jacobian copy into CSC.
struct RawUserData {
  const ordo::OdeSystem* sys;
  ordo::SparseMatrix J;            ///< the system's pattern, refilled by jacobian()
  ordo::SparseMatrix J_diag;       ///< J's pattern plus the full diagonal (empty: not used)
  std::vector<std::int64_t> slot;  ///< position of J's k-th entry in J_diag
};

/// J's pattern with every diagonal entry present, so that CVODE's I - gamma J keeps the pattern
/// (without it SUNDIALS reallocates the matrix in every setup).
void add_diagonal(RawUserData& d) {
  const ordo::Index n = d.J.rows();
  ordo::SparseMatrix I(n, n);
  I.setIdentity();
  d.J_diag = d.J + 0.0 * I;
  d.J_diag.makeCompressed();
  d.slot.resize(static_cast<std::size_t>(d.J.nonZeros()));
  for (ordo::Index j = 0; j < n; ++j) {
    auto k2 = d.J_diag.outerIndexPtr()[j];
    for (auto k = d.J.outerIndexPtr()[j]; k < d.J.outerIndexPtr()[j + 1]; ++k) {
      while (d.J_diag.innerIndexPtr()[k2] != d.J.innerIndexPtr()[k]) ++k2;
      d.slot[static_cast<std::size_t>(k)] = k2;
    }
  }
}

int raw_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* d = static_cast<RawUserData*>(user_data);
  const ordo::Index n = d->sys->size();
  d->sys->rhs(t, Eigen::Map<const Vector>(N_VGetArrayPointer(y), n),
              Eigen::Map<Vector>(N_VGetArrayPointer(ydot), n));
  return 0;
}

int raw_jac(sunrealtype t, N_Vector y, N_Vector, SUNMatrix J, void* user_data, N_Vector, N_Vector,
            N_Vector) {
  auto* d = static_cast<RawUserData*>(user_data);
  const ordo::Index n = d->sys->size();
  d->sys->jacobian(t, Eigen::Map<const Vector>(N_VGetArrayPointer(y), n), d->J);
  const bool diag = d->J_diag.nonZeros() > 0;
  const ordo::SparseMatrix& P = diag ? d->J_diag : d->J;
  const auto nnz = static_cast<std::size_t>(P.nonZeros());
  std::memcpy(SUNSparseMatrix_IndexPointers(J), P.outerIndexPtr(),
              sizeof(sunindextype) * static_cast<std::size_t>(n + 1));
  std::memcpy(SUNSparseMatrix_IndexValues(J), P.innerIndexPtr(), sizeof(sunindextype) * nnz);
  sunrealtype* data = SUNSparseMatrix_Data(J);
  if (diag) {
    std::fill(data, data + nnz, 0.0);
    for (std::size_t k = 0; k < d->slot.size(); ++k) data[d->slot[k]] = d->J.valuePtr()[k];
  } else {
    std::memcpy(data, d->J.valuePtr(), sizeof(sunrealtype) * nnz);
  }
  return 0;
}

void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string(what) + " failed");
}

void cvode_raw_c_api(benchmark::State& state, int klu_ordering, bool with_diagonal) {
  const auto& p = membrane();
  const sunindextype n = p.system->size();
  SUNContext ctx = nullptr;
  check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
  RawUserData data{p.system.get(), {}, {}, {}};
  p.system->jacobian_pattern(data.J);
  if (with_diagonal) add_diagonal(data);
  Vector y = p.y0;
  N_Vector nv = N_VMake_Serial(n, y.data(), ctx);
  SUNMatrix A = SUNSparseMatrix(n, n, with_diagonal ? data.J_diag.nonZeros() : data.J.nonZeros(),
                                CSC_MAT, ctx);
  SUNLinearSolver LS = SUNLinSol_KLU(nv, A, ctx);
  check(SUNLinSol_KLUSetOrdering(LS, klu_ordering), "SUNLinSol_KLUSetOrdering");
  void* mem = CVodeCreate(CV_BDF, ctx);
  check(CVodeInit(mem, raw_rhs, 0.0, nv), "CVodeInit");
  check(CVodeSStolerances(mem, cvode_rtol, cvode_atol), "CVodeSStolerances");
  check(CVodeSetUserData(mem, &data), "CVodeSetUserData");
  check(CVodeSetLinearSolver(mem, LS, A), "CVodeSetLinearSolver");
  check(CVodeSetJacFn(mem, raw_jac), "CVodeSetJacFn");
  check(CVodeSetMaxNumSteps(mem, 1000000), "CVodeSetMaxNumSteps");
  long steps = 0, rhs = 0, jac = 0;
  for (auto _ : state) {
    y = p.y0;
    check(CVodeReInit(mem, 0.0, nv), "CVodeReInit");
    check(CVodeSetStopTime(mem, cvode_t_end), "CVodeSetStopTime");
    Real t = 0;
    check(CVode(mem, cvode_t_end, nv, &t, CV_NORMAL), "CVode");
    benchmark::DoNotOptimize(y.data());
  }
  CVodeGetNumSteps(mem, &steps);
  CVodeGetNumRhsEvals(mem, &rhs);
  CVodeGetNumJacEvals(mem, &jac);
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["rhs"] = static_cast<double>(rhs);
  state.counters["jac"] = static_cast<double>(jac);
  CVodeFree(&mem);
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(nv);
  SUNContext_Free(&ctx);
}

}  // namespace

BENCHMARK(rk4_ordo)->Unit(benchmark::kMillisecond);
BENCHMARK(rk4_bare_loop)->Unit(benchmark::kMillisecond);
BENCHMARK(cvode_ordo)->Unit(benchmark::kMillisecond);
// ordo sets KLU's ordering to AMD (0; SUNDIALS' default is COLAMD, 1) and gives KLU a pattern
// that includes the diagonal. Like for like is amd_diagonal; the others show what each costs.
BENCHMARK_CAPTURE(cvode_raw_c_api, amd_diagonal, 0, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cvode_raw_c_api, amd, 0, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cvode_raw_c_api, colamd_default, 1, false)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
