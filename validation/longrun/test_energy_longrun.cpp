// SPDX-License-Identifier: BSD-3-Clause
// Acceptance point 2 of issue 17: over 1000 periods of the Kepler orbit with e = 0.6 the energy
// error of the symplectic methods stays bounded (no trend) while that of the non-symplectic ones
// grows. docs/methods.md ("Energy over long runs") shows the same study as a plot
// (validation/scripts/plot_energy_drift.py).
//
// Study: a = 1 (H0 = -1/2, period T = 2 pi), h = T / 200 (the same step for every method, so the
// comparison is at equal h, not equal work), 200,000 fixed steps from the perihelion; |H - H0|
// after every step, and its largest value within each period, m_k (k = 1..1000).
// Criteria, for each method:
// - ratio = max(m_901..m_1000) / max(m_1..m_100). A bounded, quasi-periodic error (symplectic:
//   backward error analysis gives |H - H0| = O(h^p) for exponentially long times, HLW IX.8) has
//   ratio ~ 1; a linear drift c k has ratio ~ 10 (the measured rk4 and rkn4: 9.9). Symplectic:
//   ratio < 2; non-symplectic: ratio > 5, each threshold a factor >= 2 from both expectations.
// - trend = slope of the least-squares line through m_k, times 1000, over the mean of m_k: 0 for
//   a bounded error (measured |trend| < 0.01), 2 for a drift from zero (measured 1.99).
//   Symplectic: |trend| < 0.5; non-symplectic: trend > 1.
// To add a method (dopri5 at a fixed step, ...): one line in `methods` below. gauss6's error
// (1e-9) is near its Newton tolerance's accumulation (1e-12 per step): ratio 1.13, trend 0.14.
#define BOOST_TEST_MODULE energy_longrun
#include <algorithm>
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/steppers/stepper.hpp"

using ordo::Real;
using ordo::Vector;

namespace {

struct LongRunMethod {
  const char* name;
  bool symplectic;
};
const LongRunMethod methods[] = {
    {"verlet", true},      {"yoshida4", true},          {"yoshida6", true},
    {"blanes-moan", true}, {"implicit-midpoint", true}, {"gauss4", true},
    {"gauss6", true},      {"radau5-fixed", false},     {"rk4", false},
    {"rkn4", false},       {"dopri5-fixed", false},
};

constexpr int periods = 1000;
constexpr int steps_per_period = 200;
constexpr int window = 100;  ///< periods compared at the start and at the end

/// The largest |H - H0| within each period.
std::vector<Real> per_period_energy_error(const std::string& method) {
  const ordo::Problem p = ordo::make_problem("kepler", {{"e", "0.6"}});
  const auto stepper = ordo::make_stepper(method);
  stepper->init(*p.system);
  const Real h = 2 * std::numbers::pi / steps_per_period;
  const Real e0 = p.system->energy(p.t0, p.y0);
  Vector y = p.y0, y_next(y.size());
  std::vector<Real> worst(periods, 0);
  for (std::int64_t n = 0; n < std::int64_t{periods} * steps_per_period; ++n) {
    const Real t = p.t0 + static_cast<Real>(n) * h;  // t0 + n h, never t += h
    stepper->step(*p.system, t, h, y, y_next);
    y.swap(y_next);
    Real& w = worst[static_cast<std::size_t>(n / steps_per_period)];
    w = std::max(w, std::abs(p.system->energy(t + h, y) - e0));
  }
  return worst;
}

/// Least-squares slope of m_k against k, times the number of periods, over the mean of m_k.
Real relative_trend(const std::vector<Real>& m) {
  const Real n = static_cast<Real>(m.size());
  const Real k_mean = (n - 1) / 2;
  const Real m_mean = std::accumulate(m.begin(), m.end(), Real(0)) / n;
  Real num = 0, den = 0;
  for (std::size_t k = 0; k < m.size(); ++k) {
    num += (static_cast<Real>(k) - k_mean) * (m[k] - m_mean);
    den += (static_cast<Real>(k) - k_mean) * (static_cast<Real>(k) - k_mean);
  }
  return num / den * n / m_mean;
}

}  // namespace

BOOST_AUTO_TEST_CASE(energy_error_over_1000_kepler_periods) {
  for (const auto& [name, symplectic] : methods) {
    const std::vector<Real> m = per_period_energy_error(name);
    const Real first = *std::max_element(m.begin(), m.begin() + window);
    const Real last = *std::max_element(m.end() - window, m.end());
    const Real ratio = last / first, trend = relative_trend(m);
    BOOST_TEST_MESSAGE(name << ": max |H - H0| first " << window << " periods " << first
                            << ", last " << window << " " << last << ", ratio " << ratio
                            << ", trend " << trend);
    BOOST_TEST_CONTEXT(name << " (ratio " << ratio << ", trend " << trend << ")") {
      BOOST_TEST(std::isfinite(ratio));
      if (symplectic) {
        BOOST_TEST(ratio < 2.0);
        BOOST_TEST(std::abs(trend) < 0.5);
      } else {
        BOOST_TEST(ratio > 5.0);
        BOOST_TEST(trend > 1.0);
      }
    }
  }
}
