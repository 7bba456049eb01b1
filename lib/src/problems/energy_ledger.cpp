// SPDX-License-Identifier: BSD-3-Clause
// EnergyLedgerSystem and with_energy_ledger(): the dissipated energies as extra components.
#include "ordo/problems/energy_ledger.hpp"

#include <string>
#include <utility>
#include <vector>

#include "ordo/core/errors.hpp"

namespace ordo {

EnergyLedgerSystem::EnergyLedgerSystem(std::shared_ptr<const OdeSystem> system)
    : system_(std::move(system)) {
  const std::string name(system_->name());
  if (!system_->has_energy())
    throw InputError("--energy-ledger: system " + name + " has no energy to account for");
  mechanisms_ = system_->dissipation_mechanisms();
  if (mechanisms_.empty())
    throw InputError("--energy-ledger: system " + name +
                     " dissipates nothing (no damping, drag or viscosity): its energy is "
                     "conserved as it is");
  name_ = name + "+ledger";
  n_ = system_->size();
}

void EnergyLedgerSystem::rhs(Real t, ConstVectorRef y, VectorRef ydot) const {
  system_->rhs(t, y.head(n_), ydot.head(n_));
  system_->dissipation_rates(t, y.head(n_), ydot.tail(mechanisms()));
}

void EnergyLedgerSystem::embed(const SparseMatrix& Js, SparseMatrix& J) const {
  // Js's columns, then m empty ones (allocating: patterns are built rarely).
  const Index n = size();
  std::vector<SparseMatrix::StorageIndex> outer(static_cast<std::size_t>(n) + 1);
  std::copy(Js.outerIndexPtr(), Js.outerIndexPtr() + n_ + 1, outer.begin());
  std::fill(outer.begin() + n_ + 1, outer.end(), outer[static_cast<std::size_t>(n_)]);
  J = Eigen::Map<const SparseMatrix>(n, n, Js.nonZeros(), outer.data(), Js.innerIndexPtr(),
                                     Js.valuePtr());
}

void EnergyLedgerSystem::jacobian_pattern(SparseMatrix& J) const {
  SparseMatrix Js;
  system_->jacobian_pattern(Js);
  Js.makeCompressed();
  embed(Js, J);
}

void EnergyLedgerSystem::jacobian_pattern_at(Real t, ConstVectorRef y, SparseMatrix& J) const {
  SparseMatrix Js;
  system_->jacobian_pattern_at(t, y.head(n_), Js);
  Js.makeCompressed();
  embed(Js, J);
}

std::uint64_t EnergyLedgerSystem::jacobian_pattern_key(Real t, ConstVectorRef y) const {
  return system_->jacobian_pattern_key(t, y.head(n_));
}

void EnergyLedgerSystem::jacobian(Real t, ConstVectorRef y, SparseMatrix& J) const {
  // The system refills its own matrix, on the pattern at (t, y) (J has that pattern: contract).
  const bool varies = system_->jacobian_pattern_varies();
  const std::uint64_t key = varies ? system_->jacobian_pattern_key(t, y.head(n_)) : 0;
  if (!inner_built_ || (varies && key != inner_key_)) {
    if (varies) {
      system_->jacobian_pattern_at(t, y.head(n_), inner_);
    } else {
      system_->jacobian_pattern(inner_);
    }
    inner_.makeCompressed();
    inner_built_ = true;
    inner_key_ = key;
  }
  system_->jacobian(t, y.head(n_), inner_);
  if (inner_.nonZeros() != J.nonZeros() || J.rows() != size() || !J.isCompressed())
    throw SolverError("system " + name_ + ": jacobian() on a matrix of another pattern");
  std::copy(inner_.valuePtr(), inner_.valuePtr() + inner_.nonZeros(), J.valuePtr());
}

Real EnergyLedgerSystem::energy(Real t, ConstVectorRef y) const {
  return system_->energy(t, y.head(n_)) + y.tail(mechanisms()).sum();
}

Problem with_energy_ledger(const Problem& problem) {
  auto ledger = std::make_shared<EnergyLedgerSystem>(problem.system);
  Problem p = problem;
  const Index n = problem.system->size();
  const Index m = ledger->mechanisms();
  p.y0 = Vector::Zero(n + m);
  p.y0.head(n) = problem.y0;
  p.measured_size = problem.measured_size > 0 ? problem.measured_size : n;
  if (!p.component_names.empty()) {
    for (const std::string& mechanism : ledger->mechanism_names())
      p.component_names.push_back("dissipated_" + mechanism);
  }
  if (p.default_atol.size() > 0) {
    Vector atol(n + m);
    atol.head(n) = p.default_atol;
    atol.tail(m).setConstant(p.default_atol.maxCoeff());
    p.default_atol = atol;
  }
  p.exact = nullptr;  // the exact flow of the ledger's W is not known in closed form
  p.system = std::move(ledger);
  if (problem.rebuild)
    p.rebuild = [rebuild = problem.rebuild] { return with_energy_ledger(rebuild()); };
  return p;
}

}  // namespace ordo
