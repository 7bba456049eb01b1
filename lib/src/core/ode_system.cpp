// SPDX-License-Identifier: BSD-3-Clause
// Default implementations of OdeSystem's optional capabilities: absent, so calling one throws.
#include "ordo/core/ode_system.hpp"

#include <cstdio>
#include <stdexcept>
#include <string>

#include "ordo/core/stats.hpp"

namespace ordo {
namespace {
[[noreturn]] void absent(const OdeSystem& sys, const char* what) {
  throw std::logic_error("system '" + std::string(sys.name()) + "' has no " + what);
}
}  // namespace

void OdeSystem::jacobian_pattern(SparseMatrix&) const { absent(*this, "analytic Jacobian"); }
void OdeSystem::jacobian(Real, ConstVectorRef, SparseMatrix&) const {
  absent(*this, "analytic Jacobian");
}
void OdeSystem::rhs_explicit(Real, ConstVectorRef, VectorRef) const {
  absent(*this, "explicit/implicit split");
}
void OdeSystem::rhs_implicit(Real, ConstVectorRef, VectorRef) const {
  absent(*this, "explicit/implicit split");
}
void OdeSystem::implicit_jacobian(Real, ConstVectorRef, SparseMatrix&) const {
  absent(*this, "Jacobian of the implicit part");
}
void OdeSystem::acceleration(Real, ConstVectorRef, ConstVectorRef, VectorRef) const {
  absent(*this, "second-order structure");
}
void OdeSystem::acceleration_jacobian_pattern(SparseMatrix&, SparseMatrix&) const {
  absent(*this, "acceleration Jacobian blocks");
}
void OdeSystem::acceleration_jacobian(Real, ConstVectorRef, SparseMatrix&, SparseMatrix&) const {
  absent(*this, "acceleration Jacobian blocks");
}
void OdeSystem::implicit_acceleration_jacobian(Real, ConstVectorRef, SparseMatrix&,
                                               SparseMatrix&) const {
  absent(*this, "acceleration Jacobian blocks of the implicit part");
}
Real OdeSystem::energy(Real, ConstVectorRef) const { absent(*this, "energy"); }

void SecondOrderSystem::rhs(Real t, ConstVectorRef y, VectorRef ydot) const {
  const Index n = dofs();
  ydot.head(n) = y.tail(n);
  acceleration(t, y.head(n), y.tail(n), ydot.tail(n));
}

std::string IntegrationStats::brief_report() const {
  char buf[320];
  int n = std::snprintf(buf, sizeof buf,
                        "steps %lld, failed %lld, rhs %lld, jac %lld, setups %lld, solves %lld",
                        static_cast<long long>(steps), static_cast<long long>(failed_steps),
                        static_cast<long long>(rhs_evals), static_cast<long long>(jac_evals),
                        static_cast<long long>(lin_setups), static_cast<long long>(lin_solves));
  if (factorizations > 0 || lin_iters > 0) {
    n += std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n),
                       ", factorizations %lld, lin iters %lld, fallbacks %lld",
                       static_cast<long long>(factorizations), static_cast<long long>(lin_iters),
                       static_cast<long long>(lin_fallbacks));
  }
  std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), ", %.3e s", wall_s);
  return buf;
}

}  // namespace ordo
