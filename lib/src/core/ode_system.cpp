// SPDX-License-Identifier: BSD-3-Clause
// Default implementations of OdeSystem's optional capabilities: absent, so calling one throws.
#include "ordo/core/ode_system.hpp"

#include <stdexcept>
#include <string>

#include "ordo/core/format.hpp"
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
void OdeSystem::dense_jacobian(Real, ConstVectorRef, DenseMatrixRef) const {
  absent(*this, "dense analytic Jacobian");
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
std::vector<DistanceConstraint> OdeSystem::distance_constraints() const {
  absent(*this, "distance constraints");
}
Real OdeSystem::energy(Real, ConstVectorRef) const { absent(*this, "energy"); }
void OdeSystem::dissipation_rates(Real, ConstVectorRef, VectorRef) const {
  absent(*this, "dissipation rates");
}
void OdeSystem::jacobian_pattern_at(Real, ConstVectorRef, SparseMatrix& J) const {
  jacobian_pattern(J);
}
void OdeSystem::acceleration_jacobian_pattern_at(Real, ConstVectorRef, SparseMatrix& K,
                                                 SparseMatrix& C) const {
  acceleration_jacobian_pattern(K, C);
}
bool OdeSystem::preconditioner_setup(Real, ConstVectorRef, Real) const {
  absent(*this, "preconditioner");
}
void OdeSystem::preconditioner_solve(Real, ConstVectorRef, ConstVectorRef, VectorRef, Real) const {
  absent(*this, "preconditioner");
}

void SecondOrderSystem::rhs(Real t, ConstVectorRef y, VectorRef ydot) const {
  const Index n = dofs();
  ydot.head(n) = y.tail(n);
  acceleration(t, y.head(n), y.tail(n), ydot.tail(n));
}

std::string IntegrationStats::brief_report() const {
  using std::to_string;
  std::string s = "steps " + to_string(steps) + ", failed " + to_string(failed_steps) + ", rhs " +
                  to_string(rhs_evals) + ", jac " + to_string(jac_evals) + ", setups " +
                  to_string(lin_setups) + ", solves " + to_string(lin_solves);
  if (factorizations > 0 || lin_iters > 0)
    s += ", factorizations " + to_string(factorizations) + ", lin iters " + to_string(lin_iters) +
         ", fallbacks " + to_string(lin_fallbacks);
  if (pattern_changes > 0) s += ", pattern changes " + to_string(pattern_changes);
  return s + ", " + format_scientific(wall_s, 3) + " s";
}

}  // namespace ordo
