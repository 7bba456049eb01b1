// SPDX-License-Identifier: BSD-3-Clause
// What the tests that call ARKODE directly with ordo's tableaux share: an owner of ARKODE's
// tables (vectors: the library's NVectorPtr), ordo's tableau as an ARKODE table, and an ARKRhsFn
// over an ordo::OdeSystem.
#pragma once

#include <memory>
#include <type_traits>
#include <vector>

#include <arkode/arkode_butcher.h>
#include <nvector/nvector_serial.h>

#include "ordo/core/ode_system.hpp"
#include "ordo/steppers/butcher_tableau.hpp"
#include "sundials/detail/nvector_eigen.hpp"

namespace ordo::sundials_test {

struct TableDeleter {
  void operator()(ARKodeButcherTable table) const noexcept { ARKodeButcherTable_Free(table); }
};
using TablePtr = std::unique_ptr<std::remove_pointer_t<ARKodeButcherTable>, TableDeleter>;
using VectorPtr = sundials_detail::NVectorPtr;

/// ordo's tableau as an ARKODE table without embedding (p = 0), claiming order `claimed`.
inline TablePtr to_arkode(const ButcherTableau& tableau, int claimed) {
  const int s = tableau.stages();
  std::vector<sunrealtype> A(static_cast<std::size_t>(s * s));  // row-major, as ARKODE wants
  for (int i = 0; i < s; ++i)
    for (int j = 0; j < s; ++j) A[static_cast<std::size_t>(i * s + j)] = tableau.A(i, j);
  std::vector<sunrealtype> b(tableau.b.data(), tableau.b.data() + s);
  std::vector<sunrealtype> c(tableau.c.data(), tableau.c.data() + s);
  return TablePtr(ARKodeButcherTable_Create(s, claimed, 0, c.data(), A.data(), b.data(), nullptr));
}

/// ARKRhsFn: ydot = f(t, y) of the OdeSystem user_data points to.
inline int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
  const auto* sys = static_cast<const OdeSystem*>(user_data);
  const Index n = static_cast<Index>(N_VGetLength(y));
  sys->rhs(t, Eigen::Map<const Vector>(N_VGetArrayPointer(y), n),
           Eigen::Map<Vector>(N_VGetArrayPointer(ydot), n));
  return 0;
}

}  // namespace ordo::sundials_test
