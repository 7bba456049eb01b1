// SPDX-License-Identifier: BSD-3-Clause
// CVODE BDF + KLU called through its C API the way the SUNDIALS examples do, on an ordo system's
// rhs() and jacobian(): NVECTOR_SERIAL over the state (N_VMake_Serial), a CSC SUNSparseMatrix
// with the Jacobian's pattern, SUNLinSol_KLU, a Jacobian callback that copies the CSC arrays.
// The benchmarks' baseline (bench_overhead, stiff_sheet_speedup): the few settings they vary are
// in RawCvodeSettings, everything else is SUNDIALS' default. Header-only; benchmarks only.
#pragma once

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ordo/core/ode_system.hpp"

namespace ordo::bench {

/// What a raw CVODE run sets; the defaults are SUNDIALS' own.
struct RawCvodeSettings {
  Real rtol = 1e-6;
  Real atol = 1e-9;
  /// KLU's ordering (0 AMD, 1 COLAMD, 2 user); empty: not set (SUNDIALS' default, COLAMD).
  std::optional<int> klu_ordering;
  /// Give KLU J's pattern plus the full diagonal (as ordo does), so that CVODE's I - gamma J
  /// keeps the pattern; false: J's own pattern, which SUNDIALS widens by reallocating in setups.
  bool with_diagonal = false;
  /// Set the output time as CVODE's stop time (no step past it, nothing interpolated); false:
  /// CVODE steps past it and interpolates (its default).
  bool stop_time = false;
  /// CVodeSetMaxNumSteps; empty: CVODE's default (500 steps per CVode call).
  std::optional<long> max_steps;
};

/// CVODE's counters after a run.
struct RawCvodeStats {
  long steps = 0, failed_steps = 0, rhs_evals = 0, jac_evals = 0, lin_setups = 0, nonlin_iters = 0;
  std::int64_t matrix_nonzeros = 0;  ///< nonzeros of the SUNMatrix (I - gamma J) after the run
  std::int64_t factor_nonzeros = 0;  ///< KLU's L + U + off-diagonal blocks, last factorisation
};

/// @brief CVODE BDF + KLU on an ordo system, built with the C API.
///
/// Contract:
/// - the constructor builds everything (context, vector over an own copy of y0, matrix, KLU,
///   CVodeCreate/CVodeInit/tolerances/Jacobian callback) and calls jacobian_pattern() once;
/// - run(t_end) restarts from (t0, y0) (CVodeReInit) and makes a single CVode(t_end, CV_NORMAL)
///   call; state() is then y(t_end) (interpolated unless settings.stop_time);
/// - a CVODE failure throws std::runtime_error naming the function and the flag; exceptions of
///   the system's callbacks do not cross CVODE (the callback returns -1, CVODE fails).
class RawCvode {
 public:
  RawCvode(const OdeSystem& sys, Real t0, ConstVectorRef y0, const RawCvodeSettings& settings)
      : sys_(sys), t0_(t0), y0_(y0), y_(y0), settings_(settings) {
    try {
      build();
    } catch (...) {
      release();
      throw;
    }
  }
  RawCvode(const RawCvode&) = delete;
  RawCvode& operator=(const RawCvode&) = delete;
  ~RawCvode() { release(); }

  /// From (t0, y0) to t_end in one CVode call.
  void run(Real t_end) {
    y_ = y0_;
    check(CVodeReInit(mem_, t0_, nv_), "CVodeReInit");
    if (settings_.stop_time) check(CVodeSetStopTime(mem_, t_end), "CVodeSetStopTime");
    sunrealtype t = t0_;
    check(CVode(mem_, t_end, nv_, &t, CV_NORMAL), "CVode");
  }

  const Vector& state() const { return y_; }

  RawCvodeStats stats() const {
    RawCvodeStats s;
    long conv_fails = 0;
    CVodeGetNumSteps(mem_, &s.steps);
    CVodeGetNumErrTestFails(mem_, &s.failed_steps);
    CVodeGetNumStepSolveFails(mem_, &conv_fails);
    s.failed_steps += conv_fails;
    CVodeGetNumRhsEvals(mem_, &s.rhs_evals);
    CVodeGetNumJacEvals(mem_, &s.jac_evals);
    CVodeGetNumLinSolvSetups(mem_, &s.lin_setups);
    CVodeGetNumNonlinSolvIters(mem_, &s.nonlin_iters);
    s.matrix_nonzeros = SUNSparseMatrix_IndexPointers(A_)[SUNSparseMatrix_NP(A_)];
    if (const auto* numeric = SUNLinSol_KLUGetNumeric(LS_))
      s.factor_nonzeros = numeric->lnz + numeric->unz + numeric->nzoff;
    return s;
  }

 private:
  void build() {
    const auto n = static_cast<sunindextype>(sys_.size());
    check(SUNContext_Create(nullptr, &ctx_), "SUNContext_Create");
    sys_.jacobian_pattern(J_);
    if (settings_.with_diagonal) add_diagonal();
    nv_ = N_VMake_Serial(n, y_.data(), ctx_);
    A_ = SUNSparseMatrix(n, n, pattern().nonZeros(), CSC_MAT, ctx_);
    LS_ = SUNLinSol_KLU(nv_, A_, ctx_);
    if (!nv_ || !A_ || !LS_) throw std::runtime_error("raw CVODE: allocation failed");
    if (settings_.klu_ordering)
      check(SUNLinSol_KLUSetOrdering(LS_, *settings_.klu_ordering), "SUNLinSol_KLUSetOrdering");
    mem_ = CVodeCreate(CV_BDF, ctx_);
    if (!mem_) throw std::runtime_error("raw CVODE: CVodeCreate failed");
    check(CVodeInit(mem_, rhs, t0_, nv_), "CVodeInit");
    check(CVodeSStolerances(mem_, settings_.rtol, settings_.atol), "CVodeSStolerances");
    check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
    check(CVodeSetLinearSolver(mem_, LS_, A_), "CVodeSetLinearSolver");
    check(CVodeSetJacFn(mem_, jacobian), "CVodeSetJacFn");
    if (settings_.max_steps)
      check(CVodeSetMaxNumSteps(mem_, *settings_.max_steps), "CVodeSetMaxNumSteps");
  }

  void release() {
    if (mem_) CVodeFree(&mem_);
    if (LS_) SUNLinSolFree(LS_);
    if (A_) SUNMatDestroy(A_);
    if (nv_) N_VDestroy(nv_);
    if (ctx_) SUNContext_Free(&ctx_);
    LS_ = nullptr;
    A_ = nullptr;
    nv_ = nullptr;
  }

  static void check(int flag, const char* what) {
    if (flag < 0)
      throw std::runtime_error(std::string("raw CVODE: ") + what + " failed (flag " +
                               std::to_string(flag) + ")");
  }

  const SparseMatrix& pattern() const { return J_diag_.nonZeros() > 0 ? J_diag_ : J_; }

  /// J_diag_: J's pattern with every diagonal entry; slot_[k]: where J's k-th entry goes.
  void add_diagonal() {
    const Index n = J_.rows();
    SparseMatrix I(n, n);
    I.setIdentity();
    J_diag_ = J_ + 0.0 * I;
    J_diag_.makeCompressed();
    slot_.resize(static_cast<std::size_t>(J_.nonZeros()));
    for (Index j = 0; j < n; ++j) {
      auto k2 = J_diag_.outerIndexPtr()[j];
      for (auto k = J_.outerIndexPtr()[j]; k < J_.outerIndexPtr()[j + 1]; ++k) {
        while (J_diag_.innerIndexPtr()[k2] != J_.innerIndexPtr()[k]) ++k2;
        slot_[static_cast<std::size_t>(k)] = k2;
      }
    }
  }

  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
    auto* self = static_cast<RawCvode*>(user_data);
    const Index n = self->sys_.size();
    try {
      self->sys_.rhs(t, Eigen::Map<const Vector>(N_VGetArrayPointer(y), n),
                     Eigen::Map<Vector>(N_VGetArrayPointer(ydot), n));
    } catch (...) {
      return -1;
    }
    return 0;
  }

  static int jacobian(sunrealtype t, N_Vector y, N_Vector, SUNMatrix J, void* user_data, N_Vector,
                      N_Vector, N_Vector) {
    auto* self = static_cast<RawCvode*>(user_data);
    const Index n = self->sys_.size();
    try {
      self->sys_.jacobian(t, Eigen::Map<const Vector>(N_VGetArrayPointer(y), n), self->J_);
    } catch (...) {
      return -1;
    }
    const SparseMatrix& P = self->pattern();
    const auto nnz = static_cast<std::size_t>(P.nonZeros());
    if (static_cast<std::size_t>(SUNSparseMatrix_NNZ(J)) < nnz &&
        SUNSparseMatrix_Reallocate(J, static_cast<sunindextype>(nnz)) != 0)
      return -1;
    std::memcpy(SUNSparseMatrix_IndexPointers(J), P.outerIndexPtr(),
                sizeof(sunindextype) * static_cast<std::size_t>(n + 1));
    std::memcpy(SUNSparseMatrix_IndexValues(J), P.innerIndexPtr(), sizeof(sunindextype) * nnz);
    sunrealtype* data = SUNSparseMatrix_Data(J);
    if (&P == &self->J_diag_) {
      std::fill(data, data + nnz, 0.0);
      for (std::size_t k = 0; k < self->slot_.size(); ++k)
        data[self->slot_[k]] = self->J_.valuePtr()[k];
    } else {
      std::memcpy(data, self->J_.valuePtr(), sizeof(sunrealtype) * nnz);
    }
    return 0;
  }

  const OdeSystem& sys_;
  Real t0_;
  Vector y0_, y_;  ///< y_ is the N_Vector's memory
  RawCvodeSettings settings_;
  SparseMatrix J_;                  ///< the system's pattern, refilled by jacobian()
  SparseMatrix J_diag_;             ///< J's pattern plus the full diagonal (empty: not used)
  std::vector<std::int64_t> slot_;  ///< position of J's k-th entry in J_diag_
  SUNContext ctx_ = nullptr;
  N_Vector nv_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver LS_ = nullptr;
  void* mem_ = nullptr;
};

}  // namespace ordo::bench
