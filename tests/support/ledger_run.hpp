// SPDX-License-Identifier: BSD-3-Clause
// One run of a problem wrapped by with_energy_ledger(): the drift of the ledger's first integral
// E + sum W beside the change of the plain energy E, the measurement behind the ledger tests.
#pragma once

#include <string>

#include "ordo/integrate/run.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/energy_ledger.hpp"
#include "ordo/problems/problem.hpp"

namespace ordo::test {

/// The ledger's energy at t_end minus at t0, and the plain energy's change, for one run.
struct LedgerDrifts {
  Real ledger = 0;    ///< (E + sum W)(t_end) - (E + sum W)(t0): numerical error only
  Real physical = 0;  ///< E(t_end) - E(t0): the physics' loss plus that error
  Vector end;         ///< the ledger system's state at t_end (the W's last)
};

/// Integrates p (whose system must be an EnergyLedgerSystem) from t0 to t_end with `method`.
inline LedgerDrifts ledger_run(const Problem& p, const std::string& method,
                               const IntegratorOptions& options) {
  auto integrator = make_integrator(method, options);
  integrator->init(*p.system, p.t0, p.y0);
  run_to(*integrator, p.t_end);
  const auto& ledger = dynamic_cast<const EnergyLedgerSystem&>(*p.system);
  const Vector& y = integrator->state();
  const Index n = ledger.system_size();
  LedgerDrifts d;
  d.ledger = p.system->energy(p.t_end, y) - p.system->energy(p.t0, p.y0);
  d.physical =
      ledger.system().energy(p.t_end, y.head(n)) - ledger.system().energy(p.t0, p.y0.head(n));
  d.end = y;
  return d;
}

}  // namespace ordo::test
