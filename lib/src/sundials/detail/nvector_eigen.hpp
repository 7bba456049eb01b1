// SPDX-License-Identifier: BSD-3-Clause
// N_Vector <-> Eigen: the one function that creates ordo's N_Vectors (a view of an ordo::Vector,
// no copy), Eigen maps over SUNDIALS vectors, and unique_ptr owners of SUNDIALS objects.
// To replace Debian's -O0 NVECTOR_SERIAL by ordo's own N_Vector, change make_nvector() only.
#pragma once

#include <memory>
#include <type_traits>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>
#include <sundials/sundials_types.h>
#include <Eigen/Core>

#include "ordo/core/errors.hpp"
#include "ordo/core/types.hpp"

namespace ordo::sundials_detail {

static_assert(std::is_same_v<sunrealtype, Real>, "SUNDIALS must be built with double precision");
static_assert(std::is_same_v<sunindextype, SparseMatrix::StorageIndex>,
              "ordo::SparseMatrix indices must have the width of SUNDIALS' sunindextype");

struct NVectorDeleter {
  void operator()(N_Vector v) const noexcept { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix a) const noexcept { SUNMatDestroy(a); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver s) const noexcept { SUNLinSolFree(s); }
};
using NVectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, NVectorDeleter>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using LinearSolverPtr =
    std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;

/// @brief An N_Vector over v's memory (no copy, v keeps ownership).
/// v must neither be resized nor destroyed while the N_Vector lives.
inline NVectorPtr make_nvector(Vector& v, SUNContext ctx) {
  NVectorPtr nv(N_VMake_Serial(static_cast<sunindextype>(v.size()), v.data(), ctx));
  if (!nv) throw SolverError("N_VMake_Serial failed (out of memory?)");
  return nv;
}

/// An Eigen view of a SUNDIALS vector (any vector with N_VGetArrayPointer).
inline Eigen::Map<Vector> as_eigen(N_Vector v) {
  return {N_VGetArrayPointer(v), static_cast<Index>(N_VGetLength(v))};
}
inline Eigen::Map<const Vector> as_const_eigen(N_Vector v) {
  return {N_VGetArrayPointer(v), static_cast<Index>(N_VGetLength(v))};
}

}  // namespace ordo::sundials_detail
