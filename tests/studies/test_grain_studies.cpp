// SPDX-License-Identifier: BSD-3-Clause
// The studies on grains (docs/grains.md, "Studies"): the contact-stiffness stability limit of a
// grain resting on the ground (h < c / omega, omega = sqrt(k/m)) and of a column of grains (the
// highest mode of the contact chain sets it, so it falls with the number of contacts), and the
// energy ledger on a settling pile (E + W is conserved up to the integrator's error).
#define BOOST_TEST_MODULE grain_studies
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "ordo/problems/energy_ledger.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/scenes/grains.hpp"
#include "ordo/scenes/scene_file.hpp"
#include "ordo/studies/stability.hpp"

#include "ledger_run.hpp"

using ordo::Real;
using ordo::Vector;
namespace tt = boost::test_tools;

namespace {

const Real pi = std::acos(-1.0);

/// The explicit methods studied and their stability limits in h omega on the undamped
/// oscillator: symplectic Euler and velocity Verlet 2; rk4's interval on the imaginary axis,
/// 2 sqrt 2 (the eigenvalues are +-i omega: its real-axis 2.785 does not apply), from
/// |R(iy)|^2 = 1 - y^6/72 + y^8/576 (docs/stability.md).
struct LimitedMethod {
  const char* name;
  Real c;
};
const LimitedMethod methods[] = {
    {"verlet", 2}, {"symplectic-euler", 2}, {"rk4", 2 * std::sqrt(2.0)}};

std::vector<std::string> method_names() {
  std::vector<std::string> names;
  for (const auto& m : methods) names.emplace_back(m.name);
  return names;
}

/// Measured over c / omega: the bisection stops within rel_tol = 1e-3 above the limit, and rk4
/// grows fast enough just past it to be seen by t_end (|R(iy)|^2 - 1 = 14 d at y = 2 sqrt 2
/// (1 + d): the bound is crossed within 400 steps at d = 1e-3). Below it, stable runs of the
/// symplectic methods cross the norm bound close to h omega = c: a mode's invariant ellipse
/// stretches by up to 1 / sqrt(1 - (h omega / 2)^2), and the bound asks for a stretch of 10 (the
/// single grain: bound 10 |y0|, |y0| its velocity) or of 4.7 to 8.7 (the columns: 2 |y0| = 1.4
/// and 2.6 at n = 2 and 3 against a kick of 0.3), reached at 0.995 c and 0.977 c to 0.993 c at
/// the earliest. Measured: verlet 0.99865, symplectic-euler 0.99460, rk4 1.00000 (single grain);
/// 0.9912 to 1 (columns).
constexpr Real measured_low = 0.97;
constexpr Real measured_high = 1.002;

/// A vertical column of n grains (radius 1/2, mass 1) on the ground at their equilibrium
/// overlaps under g = 1000 (the contact below grain i carries the n - i grains above it: overlap
/// (n - i) m g / k, 0.1 for the top contact), centred on z = 0 so that |y0| is about the
/// positions' spread; the top grain moves down at 0.3, an amplitude of 3e-3 per mode at most,
/// far from lifting off, so the motion stays linear. x and y are exactly 0: the lateral forces
/// vanish exactly (the normals are exactly vertical), and the unstable lateral modes of a
/// frictionless column (Re lambda > 0, left out of the prediction) are never excited.
ordo::Problem grain_column(int n, Real k) {
  constexpr Real r = 0.5, m = 1, g = 1000;
  ordo::GrainScene scene;
  scene.contact.stiffness = k;
  scene.contact.damping_ratio = 0;
  scene.gravity = {0, 0, -g};
  std::vector<Real> z(static_cast<std::size_t>(n));
  z[0] = r - n * m * g / k;
  for (int i = 1; i < n; ++i) z[i] = z[i - 1] + 2 * r - (n - i) * m * g / k;
  const Real centre = (z.front() + z.back()) / 2;
  for (int i = 0; i < n; ++i) {
    ordo::Grain grain;
    grain.radius = r;
    grain.mass = m;
    grain.position = {0, 0, z[i] - centre};
    scene.grains.push_back(grain);
  }
  scene.grains.back().velocity = {0, 0, -0.3};
  scene.planes.push_back({{0, 0, -centre}, {0, 0, 1}});
  return ordo::make_grain_problem("grain-column-rest", scene, 20);
}

/// The highest frequency of the chain grain-grain-...-ground: M x'' = -k T x with T tridiagonal
/// (2 on the diagonal, 1 for the top grain, -1 beside), whose eigenvalues are
/// 4 sin^2((2j - 1) pi / (2 (2n + 1))), j = 1..n: omega_max = 2 sqrt(k/m) sin((2n - 1) pi /
/// (4n + 2)), 1 at n = 1, 1.618 at n = 2, rising towards 2.
Real chain_omega_max(int n, Real k) {
  return 2 * std::sqrt(k) * std::sin((2 * n - 1) * pi / (4 * n + 2));
}

}  // namespace

BOOST_AUTO_TEST_SUITE(grain_studies)

// One grain at rest on the ground (apps/ordo/samples/grain_rest.toml: k = 1e4, m = 1, omega =
// 100): measured and predicted limits at c / omega. The predicted one comes from the exact
// diagonal-mode spectrum (lambda_max 100 to round-off) through the stability functions' limits,
// which ray_limit / oscillator_limit bisect to 80 halvings: 1e-9 covers both.
BOOST_AUTO_TEST_CASE(resting_grain_limit_is_c_over_omega) {
  const ordo::Problem p =
      ordo::load_scene_file(std::string(ORDO_SOURCE_DIR) + "/apps/ordo/samples/grain_rest.toml");
  const Real omega = 100;
  const auto r = ordo::study_stability(p, method_names(), ordo::StabilityOptions{});
  BOOST_TEST_REQUIRE(r.methods.size() == std::size(methods));
  for (std::size_t i = 0; i < std::size(methods); ++i) {
    const auto& m = r.methods[i];
    BOOST_TEST_CONTEXT(m.method) {
      const Real limit = methods[i].c / omega;
      BOOST_TEST_REQUIRE(m.measured_h_max.has_value());
      BOOST_TEST_REQUIRE(m.predicted_h_max.has_value());
      BOOST_TEST(*m.predicted_h_max / limit == 1.0, tt::tolerance(1e-9));
      BOOST_TEST(*m.measured_h_max / limit >= measured_low);
      BOOST_TEST(*m.measured_h_max / limit <= measured_high);
    }
  }
}

// Columns of 2 and 3 grains: the highest mode of the contact chain, 1.618 and 1.802 times
// sqrt(k/m), sets the limit. What theory bounds for any pile: the limit is at most that of one
// grain on the ground (the largest eigenvalue of K is at least its largest diagonal entry,
// 2 k / m for a grain with two contacts); for the chain it is c / omega_max exactly, with the
// band of the single grain (measured_low, measured_high) and the prediction from the estimated
// spectrum within 1e-3 of it (a dense eigen-decomposition of a 6 n matrix: round-off only, and
// the trajectory states move the overlaps by 3e-3 of 0.1 at most, which the linear law ignores).
BOOST_AUTO_TEST_CASE(column_limit_falls_with_the_number_of_contacts) {
  const Real k = 1e4;
  ordo::StabilityOptions options;
  options.growth = 2;  // |y| > 2 |y0|: a velocity of about 2, far below lift-off (see grain_column)
  for (const int n : {2, 3}) {
    const auto r = ordo::study_stability(grain_column(n, k), method_names(), options);
    for (std::size_t i = 0; i < std::size(methods); ++i) {
      const auto& m = r.methods[i];
      BOOST_TEST_CONTEXT(m.method << ", n = " << n) {
        BOOST_TEST_REQUIRE(m.measured_h_max.has_value());
        BOOST_TEST_REQUIRE(m.predicted_h_max.has_value());
        const Real single = methods[i].c / std::sqrt(k);
        const Real chain = methods[i].c / chain_omega_max(n, k);
        BOOST_TEST(*m.measured_h_max <= single * (1 + options.measure.rel_tol));
        BOOST_TEST(*m.measured_h_max / chain >= measured_low);
        BOOST_TEST(*m.measured_h_max / chain <= measured_high);
        BOOST_TEST(*m.predicted_h_max / chain == 1.0, tt::tolerance(1e-3));
        BOOST_TEST_MESSAGE(m.method << " n = " << n << ": measured / single-grain limit "
                                    << *m.measured_h_max / single << ", / chain limit "
                                    << *m.measured_h_max / chain);
      }
    }
  }
}

// A settling pile of 8 grains with damped contacts (zeta 0.5) and drag, rk4 at h = 1e-4 and
// 5e-5 (h omega = 0.14 and 0.07 on a pair contact). The pile comes to rest, so E falls by the
// physics (0.0477 J: the potential energy of settling), the same at both h to 1e-3; E + W
// drifts by the integrator's error only: below 1e-3 of the loss at 5e-5 (measured 1.2e-4) and
// falling with h. With damped contacts rk4 is a first-order method (a jump of the damping force
// at every contact onset, "Orders of rk4 at a contact"), so the drift must fall at least 1.5x
// per halving (2x asymptotically, less margin for the scatter of where contacts fall in a step)
// and at most 32x (order 5: more than rk4's best). Measured: 2.16e-5 and 5.9e-6, 3.7x.
BOOST_AUTO_TEST_CASE(ledger_on_a_pile_keeps_the_dissipated_energy) {
  const ordo::Problem p = ordo::with_energy_ledger(
      ordo::make_problem("grain-pile", {{"N", "8"}, {"zeta", "0.5"}, {"drag", "0.005"}}));
  ordo::IntegratorOptions o;
  o.h = 1e-4;
  const ordo::test::LedgerDrifts coarse = ordo::test::ledger_run(p, "rk4", o);
  o.h = 5e-5;
  const ordo::test::LedgerDrifts fine = ordo::test::ledger_run(p, "rk4", o);
  BOOST_TEST_MESSAGE("E change " << coarse.physical << ", " << fine.physical << "; E + W drift "
                                 << coarse.ledger << ", " << fine.ledger << "; W "
                                 << fine.end.tail(2).transpose());
  BOOST_TEST(fine.physical < -0.01);
  BOOST_TEST(std::abs(coarse.physical - fine.physical) <= 1e-3 * std::abs(fine.physical));
  BOOST_TEST(std::abs(fine.ledger) <= 1e-3 * std::abs(fine.physical));
  const Real ratio = std::abs(coarse.ledger / fine.ledger);
  BOOST_TEST(ratio >= 1.5);
  BOOST_TEST(ratio <= 32);
  // Both mechanisms took energy out, and together they account for the loss up to the drift.
  const Vector dissipated = fine.end.tail(fine.end.size() - p.measured_size);
  BOOST_TEST_REQUIRE(dissipated.size() == 2);
  BOOST_TEST(dissipated[0] > 0);  // contact_damping
  BOOST_TEST(dissipated[1] > 0);  // drag
  BOOST_TEST(std::abs(dissipated.sum() + fine.physical) <= std::abs(fine.ledger) * 1.0001);
}

BOOST_AUTO_TEST_SUITE_END()
