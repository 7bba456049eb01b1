// SPDX-License-Identifier: BSD-3-Clause
// A user-written right-hand side integrated with ordo's rk4 and cvode-bdf: the Lotka-Volterra
// predator-prey system, whose invariant V = c x - d ln x + b y - a ln y both must conserve.
// Exits non-zero when either result is off.
#include <cmath>
#include <cstdio>

#include <ordo/ordo.hpp>

// [user_rhs]
class LotkaVolterra final : public ordo::OdeSystem {
 public:
  ordo::Index size() const override { return 2; }
  std::string_view name() const override { return "lotka-volterra"; }
  void rhs(ordo::Real, ordo::ConstVectorRef y, ordo::VectorRef ydot) const override {
    ydot[0] = a * y[0] - b * y[0] * y[1];
    ydot[1] = c * y[0] * y[1] - d * y[1];
  }
  double invariant(ordo::ConstVectorRef y) const {
    return c * y[0] - d * std::log(y[0]) + b * y[1] - a * std::log(y[1]);
  }
  static constexpr double a = 1.5, b = 1.0, c = 1.0, d = 3.0;
};

int main() {
  const LotkaVolterra system;
  ordo::Vector y0(2);
  y0 << 1.0, 1.0;
  int failures = 0;
  for (const char* method : {"rk4", "cvode-bdf"}) {
    ordo::IntegratorOptions options;
    options.h = 1e-3;     // used by the fixed-step rk4
    options.rtol = 1e-8;  // used by the adaptive cvode-bdf
    options.atol = 1e-10;
    auto integrator = ordo::make_integrator(method, options);
    integrator->init(system, 0.0, y0);
    integrator->advance_to(10.0);
    const double drift = std::abs(system.invariant(integrator->state()) - system.invariant(y0));
    std::printf("%-10s y(10) = (%.10f, %.10f)  invariant drift %.2e  %s\n", method,
                integrator->state()[0], integrator->state()[1], drift,
                integrator->stats().brief_report().c_str());
    // rk4 at h = 1e-3: local error ~1e-13 per step, drift ~1e-10; BDF at rtol 1e-8: ~1e-6
    if (!(drift < (method[0] == 'r' ? 1e-9 : 1e-5))) ++failures;
  }
  // [user_rhs]
  return failures;
}
