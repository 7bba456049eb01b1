// SPDX-License-Identifier: BSD-3-Clause
// The global error of a fixed-step run of a table method on a problem with an exact solution:
// the measurement behind the order tests of the implicit methods.
#pragma once

#include <cstdint>
#include <string>

#include "ordo/integrate/fixed_step_integrator.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"

namespace ordo::test {

/// measure_error() at p.t_end after n steps of h = (t_end - t0) / n of `method`.
inline Real fixed_step_error(const std::string& method, const Problem& p, std::int64_t n,
                             const IntegratorOptions& options = {}) {
  FixedStepIntegrator integrator(make_stepper(method, options),
                                 (p.t_end - p.t0) / static_cast<Real>(n));
  integrator.init(*p.system, p.t0, p.y0);
  integrator.advance_to(p.t_end);
  Vector exact(p.y0.size());
  p.exact->exact(p.t_end, exact);
  return measure_error(p, integrator.state(), exact);
}

}  // namespace ordo::test
