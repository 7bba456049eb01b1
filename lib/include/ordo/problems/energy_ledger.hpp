// SPDX-License-Identifier: BSD-3-Clause
// The energy ledger: a problem's dissipated energies, one per mechanism (contact damping, drag,
// viscosity), integrated beside its state, so that the ledger's energy E + sum_m W_m is conserved
// by the exact flow and its drift measures the integrator alone (docs/energy_ledger.md).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ordo/core/ode_system.hpp"
#include "ordo/problems/problem.hpp"

namespace ordo {

/// @brief y = [u; W]: u the state of a system with dissipation rates P_m(t, u)
/// (OdeSystem::dissipation_rates()), W_m' = P_m(t, u) the energy mechanism m took out since t0.
///
/// - energy(t, y) = E(t, u) + sum_m W_m (E the system's energy): constant along the exact flow.
/// - Not second order (the W components break y = [x; v]): the methods that need that structure
///   (verlet, the reduced solvers) refuse it; every other method runs it.
/// - Jacobian: the system's J in the u block (its pattern, varying with the state if the
///   system's does); the W rows are left out (zero), so a Newton iteration treats W' = P(u) as
///   explicit: W does not feed back into u, and its components converge with u's.
/// - No split, no preconditioner, no distance constraints (the ledger is for the energy study,
///   not for the methods that need those).
class EnergyLedgerSystem final : public OdeSystem {
 public:
  /// @throws InputError if the system has no energy or no dissipation mechanisms.
  explicit EnergyLedgerSystem(std::shared_ptr<const OdeSystem> system);

  Index size() const override { return n_ + mechanisms(); }
  void rhs(Real t, ConstVectorRef y, VectorRef ydot) const override;
  std::string_view name() const override { return name_; }

  bool has_jacobian() const override { return system_->has_jacobian(); }
  void jacobian_pattern(SparseMatrix& J) const override;
  void jacobian(Real t, ConstVectorRef y, SparseMatrix& J) const override;
  bool jacobian_pattern_varies() const override { return system_->jacobian_pattern_varies(); }
  std::uint64_t jacobian_pattern_key(Real t, ConstVectorRef y) const override;
  void jacobian_pattern_at(Real t, ConstVectorRef y, SparseMatrix& J) const override;

  bool has_energy() const override { return true; }
  Real energy(Real t, ConstVectorRef y) const override;

  /// The wrapped system and its state size.
  const OdeSystem& system() const { return *system_; }
  Index system_size() const { return n_; }
  Index mechanisms() const { return static_cast<Index>(mechanisms_.size()); }
  const std::vector<std::string>& mechanism_names() const { return mechanisms_; }

 private:
  /// J (n + m square) with the entries of the system's Js (n square), the W rows and columns
  /// empty.
  void embed(const SparseMatrix& Js, SparseMatrix& J) const;

  std::shared_ptr<const OdeSystem> system_;
  std::string name_;
  Index n_ = 0;
  std::vector<std::string> mechanisms_;
  // The system's J, refilled and copied into the ledger's (the same CSC value order), with the
  // key of its pattern (a pattern that follows the state).
  mutable SparseMatrix inner_;
  mutable bool inner_built_ = false;
  mutable std::uint64_t inner_key_ = 0;
};

/// @brief The problem with its energy ledger: system EnergyLedgerSystem, y0 = [y0; 0], the
/// error measured on the problem's own state (Problem::measured_size), component names
/// extended by "dissipated_<mechanism>", events and invariants kept (they read the leading
/// components), rebuild wrapping a rebuild of the problem.
/// @throws InputError naming the problem if its system has no energy or dissipates nothing.
Problem with_energy_ledger(const Problem& problem);

}  // namespace ordo
