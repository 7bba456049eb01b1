// SPDX-License-Identifier: BSD-3-Clause
// Stability functions against the steppers' own steps, the known stability limits, predicted
// limits, the growth criterion, the measured limit on `harmonic` (k = 1e4) and sweep parsing.
#define BOOST_TEST_MODULE stability
#include "ordo/studies/stability.hpp"

#include <algorithm>
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <complex>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ordo/core/errors.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/steppers/explicit_rk.hpp"

using ordo::Real;
using ordo::Vector;
namespace tt = boost::test_tools;

namespace {

/// y' = [[a, -b], [b, a]] y: the real form of y' = lambda y, lambda = a + i b.
class ComplexDecay final : public ordo::OdeSystem {
 public:
  explicit ComplexDecay(std::complex<Real> lambda) : l_(lambda) {}
  ordo::Index size() const override { return 2; }
  std::string_view name() const override { return "complex-decay"; }
  void rhs(Real, ordo::ConstVectorRef y, ordo::VectorRef ydot) const override {
    ydot[0] = l_.real() * y[0] - l_.imag() * y[1];
    ydot[1] = l_.imag() * y[0] + l_.real() * y[1];
  }

 private:
  std::complex<Real> l_;
};

const char* const oscillator_methods[] = {"symplectic-euler", "const-accel", "verlet", "yoshida4",
                                          "yoshida6",         "blanes-moan", "rkn4"};

/// Every explicit method with a Dahlquist-model R(z) and its tableau (the tableau-driven methods
/// run on theirs; the hand-written ones must agree with theirs). A copy: a tableau stepper's own
/// tableau dies with the stepper. nullopt where none is known.
std::vector<std::pair<std::string, std::optional<ordo::ButcherTableau>>> dahlquist_methods() {
  const std::pair<std::string, const ordo::ButcherTableau*> hand_written[] = {
      {"euler", &ordo::euler_1_1()},
      {"midpoint", &ordo::midpoint_2_2()},
      {"rk4", &ordo::rk4_4_4()}};
  std::vector<std::pair<std::string, std::optional<ordo::ButcherTableau>>> methods;
  for (const std::string& name : ordo::stepper_names()) {
    const auto stepper = ordo::make_stepper(name);
    if (stepper->stability_model() != ordo::Stepper::StabilityModel::dahlquist) continue;
    std::optional<ordo::ButcherTableau> tableau;
    if (const auto* rk = dynamic_cast<const ordo::ExplicitRk*>(stepper.get()))
      tableau = rk->tableau();
    for (const auto& [hand_name, t] : hand_written)
      if (hand_name == name) tableau = *t;
    methods.emplace_back(name, std::move(tableau));
  }
  return methods;
}

}  // namespace

// R(z) as declared equals one step of the method on y' = lambda y, and the tableau's R(z), for
// every explicit method with a Dahlquist model (the others declare an oscillator model, below).
BOOST_AUTO_TEST_CASE(stability_function_is_the_step) {
  const std::complex<Real> zs[] = {{-0.3, 0.0}, {-1.2, 0.7}, {0.0, 2.5}, {-2.7, -0.1}, {0.4, 1e-3}};
  const auto methods = dahlquist_methods();
  for (const auto& [name, tableau] : methods) {
    BOOST_REQUIRE_MESSAGE(tableau.has_value(), name << " has no tableau to compare R(z) with");
    auto stepper = ordo::make_stepper(name);
    const ordo::ExplicitRk generic(*tableau);
    BOOST_TEST((stepper->stability_model() == ordo::Stepper::StabilityModel::dahlquist));
    for (const auto z : zs) {
      const Real h = 0.1;
      const ComplexDecay sys(z / h);
      stepper->init(sys);
      Vector y(2), y1(2);
      y << 1, 0;
      stepper->step(sys, 0, h, y, y1);
      const std::complex<Real> r = stepper->stability_function(z);
      // Rounding in the step grows with the tableau's cancellation: R(|z|) of the tableau with
      // |A| and |b| over e^|z| (1 for positive coefficients, ~1e5 for Verner's, whose weights
      // reach 176 and a_ij 200) scales the tolerance.
      ordo::ButcherTableau magnitudes = *tableau;
      magnitudes.A = magnitudes.A.cwiseAbs();
      magnitudes.b = magnitudes.b.cwiseAbs();
      const Real cancellation = std::max(
          Real(1), std::abs(Real(1) + ordo::butcher_stability_increment(magnitudes, std::abs(z))) /
                       std::exp(std::abs(z)));
      BOOST_TEST_CONTEXT(name << " z = " << z) {
        BOOST_TEST(std::abs(r - std::complex<Real>(y1[0], y1[1])) <=
                   1e-14 * cancellation * std::abs(r));
        BOOST_TEST(std::abs(generic.stability_function(z) - r) <=
                   1e-15 * cancellation * std::abs(r));
      }
    }
    // Near z = 0 the increment keeps its digits: R(z) - 1 ~ z.
    BOOST_TEST(std::abs(stepper->stability_increment({0, 1e-12}) - std::complex<Real>(0, 1e-12)) <=
               1e-24);
  }
}

// The oscillator amplification matrix equals one step on x'' = -w^2 x - 2 zeta w x', both for
// the damped problem (velocity-dependent path) and harmonic (velocity-independent, Verlet's
// cached end acceleration).
BOOST_AUTO_TEST_CASE(amplification_matrix_is_the_step) {
  const Real w = 3.0;
  for (const char* name : oscillator_methods) {
    auto stepper = ordo::make_stepper(name);
    BOOST_TEST((stepper->stability_model() == ordo::Stepper::StabilityModel::oscillator));
    for (const Real zeta : {0.0, 0.05, 0.7, 2.0}) {
      for (const bool damped_form : {true, false}) {
        if (!damped_form && zeta != 0) continue;
        const auto p =
            damped_form
                ? ordo::make_problem("damped", {{"k", "9"}, {"c", std::to_string(2 * zeta * w)}})
                : ordo::make_problem("harmonic", {{"k", "9"}});
        for (const Real h : {0.05, 0.4, 0.66}) {
          Eigen::Matrix2d stepped;
          for (int col = 0; col < 2; ++col) {
            stepper->init(*p.system);
            Vector y(2), y1(2);
            y << (col == 0 ? 1.0 : 0.0), (col == 1 ? w : 0.0);
            stepper->step(*p.system, 0, h, y, y1);
            stepped.col(col) << y1[0], y1[1] / w;
          }
          const Eigen::Matrix2d m = stepper->amplification_matrix(h * w, zeta);
          BOOST_TEST_CONTEXT(name << " zeta " << zeta << " h " << h << " damped " << damped_form) {
            // Round-off relative to the entries: the compositions' negative substeps give M
            // entries of 10-100 at zeta = 2.
            BOOST_TEST((m - stepped).cwiseAbs().maxCoeff() <=
                       1e-14 * std::max(1.0, m.cwiseAbs().maxCoeff()));
          }
        }
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(undeclared_model_throws) {
  BOOST_CHECK_THROW(ordo::make_stepper("rk4")->oscillator_increment(1, 0), std::logic_error);
  BOOST_CHECK_THROW(ordo::make_stepper("verlet")->stability_increment(1.0), std::logic_error);
}

// The known limits (docs/methods.md, Hairer & Wanner II, IV.2); the bisection resolves the
// boundary to a few ulps, the round-off tolerance of the test allows 1e-13.
BOOST_AUTO_TEST_CASE(known_limits) {
  const std::complex<Real> real_axis(-1, 0), imag_axis(0, 1);
  BOOST_TEST(ordo::ray_limit(*ordo::make_stepper("euler"), real_axis) == 2.0, tt::tolerance(1e-13));
  BOOST_TEST(ordo::ray_limit(*ordo::make_stepper("midpoint"), real_axis) == 2.0,
             tt::tolerance(1e-13));
  BOOST_TEST(ordo::ray_limit(*ordo::make_stepper("rk4"), real_axis) == 2.785293563405282,
             tt::tolerance(1e-13));
  BOOST_TEST(ordo::ray_limit(*ordo::make_stepper("rk4"), imag_axis) == 2 * std::sqrt(2.0),
             tt::tolerance(1e-13));
  BOOST_TEST(ordo::ray_limit(*ordo::make_stepper("euler"), imag_axis) == 0.0);
  BOOST_TEST(ordo::ray_limit(*ordo::make_stepper("midpoint"), imag_axis) == 0.0);
  // Ralston's method has the midpoint rule's R(z) (every two-stage second-order method does), and
  // SSPRK3 that of every three-stage third-order method: 1 + z + z^2/2 + z^3/6, real root of
  // x^3 + 3 x^2 + 6 x + 12 at -2.5127453266183286, |R(iy)|^2 = 1 - y^4/12 + y^6/36 <= 1 for
  // |y| <= sqrt 3.
  BOOST_TEST(ordo::ray_limit(*ordo::make_stepper("ralston"), real_axis) == 2.0,
             tt::tolerance(1e-13));
  BOOST_TEST(ordo::ray_limit(*ordo::make_stepper("ralston"), imag_axis) == 0.0);
  BOOST_TEST(ordo::ray_limit(*ordo::make_stepper("ssprk3"), real_axis) == 2.5127453266183286,
             tt::tolerance(1e-13));
  BOOST_TEST(ordo::ray_limit(*ordo::make_stepper("ssprk3"), imag_axis) == std::sqrt(3.0),
             tt::tolerance(1e-13));
  // The tableau-driven RK4 has the same region.
  BOOST_TEST(ordo::ray_limit(ordo::ExplicitRk(ordo::rk4_4_4()), real_axis) == 2.785293563405282,
             tt::tolerance(1e-13));
  // Euler's disc |1 + z| <= 1 along the ray at 135 degrees: s = sqrt(2).
  BOOST_TEST(ordo::ray_limit(*ordo::make_stepper("euler"), {-1, 1}) == std::sqrt(2.0),
             tt::tolerance(1e-13));

  BOOST_TEST(ordo::oscillator_limit(*ordo::make_stepper("symplectic-euler"), 0) == 2.0,
             tt::tolerance(1e-13));
  BOOST_TEST(ordo::oscillator_limit(*ordo::make_stepper("verlet"), 0) == 2.0, tt::tolerance(1e-13));
  BOOST_TEST(ordo::oscillator_limit(*ordo::make_stepper("const-accel"), 0) == 0.0);
  // Symplectic Euler, damped: 4 + 2 tr E + det E = 4 - s^2 - 4 zeta s >= 0.
  for (const Real zeta : {0.01, 0.3, 1.0, 3.0})
    BOOST_TEST(ordo::oscillator_limit(*ordo::make_stepper("symplectic-euler"), zeta) ==
                   2 * (std::sqrt(zeta * zeta + 1) - zeta),
               tt::tolerance(1e-12));
  // Constant acceleration, damped: det M = 1 - 2 zeta s + s^2/2 <= 1 for s <= 4 zeta.
  BOOST_TEST(ordo::oscillator_limit(*ordo::make_stepper("const-accel"), 0.1) == 0.4,
             tt::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(prediction_from_a_spectrum) {
  ordo::Spectrum s;
  s.eigenvalues = {{0, 100}, {0, -100}, {-5, 0}, {3, 0}};  // Re > 0 is left out
  s.modes = {{-1e4, 0.0}, {9.0, 0.0}};                     // kappa > 0 is left out
  const auto rk4 = ordo::predict_h_max(*ordo::make_stepper("rk4"), s);
  BOOST_TEST(rk4.applicable);
  BOOST_TEST(*rk4.h_max == 2 * std::sqrt(2.0) / 100, tt::tolerance(1e-12));
  const auto euler = ordo::predict_h_max(*ordo::make_stepper("euler"), s);
  BOOST_TEST(euler.unstable_for_every_h);
  BOOST_TEST(!euler.h_max);
  const auto verlet = ordo::predict_h_max(*ordo::make_stepper("verlet"), s);
  BOOST_TEST(*verlet.h_max == 0.02, tt::tolerance(1e-12));
  s.modes.clear();
  BOOST_TEST(!ordo::predict_h_max(*ordo::make_stepper("verlet"), s).applicable);
  s.eigenvalues = {{0, 0}};  // nothing limits h
  const auto none = ordo::predict_h_max(*ordo::make_stepper("rk4"), s);
  BOOST_TEST(!none.h_max);
  BOOST_TEST(!none.unstable_for_every_h);
}

BOOST_AUTO_TEST_CASE(criteria) {
  // harmonic: |y| reaches w = sqrt(k) (v = -w sin(w t)).
  const auto h = ordo::make_problem("harmonic", {{"k", "1e4"}});
  const auto c = ordo::make_criterion(h, 10, h.t_end);
  BOOST_TEST(c.kind_name() == "norm");
  BOOST_TEST(c.scale == 100.0, tt::tolerance(1e-6));
  BOOST_TEST(c.bound() == 1000.0, tt::tolerance(1e-6));
  // cloth at rest: no kinetic or spring energy; scale = M_free |g| D, D = sqrt(2).
  const auto cloth = ordo::make_problem("cloth", {{"N", "4"}});
  const auto e = ordo::make_criterion(cloth, 10, 1.0);
  BOOST_TEST(e.kind_name() == "energy");
  BOOST_TEST(e.scale == 14.0 / 16 * 9.81 * std::sqrt(2.0), tt::tolerance(1e-12));
  BOOST_TEST(e.bound() == e.e0 + 10 * e.scale, tt::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(trial_runs) {
  const auto p = ordo::make_problem("stiff-decay");
  const auto c = ordo::make_criterion(p, 10, p.t_end);
  ordo::IntegratorOptions o;
  o.h = 1e-2;
  const auto bad = ordo::run_trial(p, "euler", o, c, p.t_end);
  BOOST_TEST(!bad.stable);
  BOOST_TEST(!bad.message.empty());
  BOOST_TEST(bad.t < p.t_end);
  o.h = 1e-4;
  BOOST_TEST(ordo::run_trial(p, "euler", o, c, p.t_end).stable);
  // an exhausted step budget is a solver failure, not stable
  ordo::IntegratorOptions a;
  a.max_steps = 3;
  const auto budget = ordo::run_trial(p, "rk4-adaptive", a, c, p.t_end);
  BOOST_TEST(budget.solver_failed);
  BOOST_TEST(!budget.stable);
}

// Measured on harmonic, k = 1e4 (w = 100), t in [0, 10]: within 2% of 2 sqrt 2, 2, 2. Past the
// limit the growth per step is at least ~ 7 delta (rk4) or sqrt(8 delta) (symplectic), so over
// 350-500 steps the bound is crossed within delta < 0.2%; below it, the symplectic methods'
// invariant ellipse stretches by 1/sqrt(1 - (h w / 2)^2), which crosses the factor 10 bound only
// within 0.5% of h w = 2.
BOOST_AUTO_TEST_CASE(measured_on_harmonic) {
  const auto p = ordo::make_problem("harmonic", {{"k", "1e4"}});
  ordo::StabilityOptions options;
  const auto r = ordo::study_stability(p, {"rk4", "symplectic-euler", "verlet", "euler"}, options);
  const Real expected[] = {2 * std::sqrt(2.0), 2, 2};
  for (int i = 0; i < 3; ++i) {
    const auto& m = r.methods[static_cast<std::size_t>(i)];
    BOOST_TEST_CONTEXT(m.method) {
      BOOST_TEST(*m.measured_h_max * 100 == expected[i], tt::tolerance(0.02));
      BOOST_TEST(*m.predicted_h_max * 100 == expected[i], tt::tolerance(1e-12));
      BOOST_TEST(m.runs <= 20);
    }
  }
  BOOST_TEST(r.methods[3].unstable_for_every_h);
  BOOST_TEST(!r.methods[3].predicted_h_max);
}

BOOST_AUTO_TEST_CASE(method_checks) {
  const auto p = ordo::make_problem("stiff-decay");
  BOOST_CHECK_THROW(ordo::study_methods({"verlet"}, *p.system, {}), ordo::OptionError);
  BOOST_CHECK_THROW(ordo::study_methods({"rk5"}, *p.system, {}), ordo::OptionError);
  BOOST_CHECK_NO_THROW(ordo::study_methods({"rk4", "cvode-bdf"}, *p.system, {}));
}

BOOST_AUTO_TEST_CASE(sweeps) {
  const auto s = ordo::parse_sweep("k=1e2:1e5:4");
  BOOST_TEST(s.key == "k");
  const std::vector<Real> expected = {100, 1000, 10000, 100000};
  BOOST_TEST(s.values() == expected, tt::per_element());
  const std::vector<Real> n = {8, 16, 32};
  BOOST_TEST(ordo::parse_sweep("N=8:32:3").values() == n, tt::per_element());
  BOOST_TEST(ordo::parse_sweep("lambda=-1e2:-1e4:3").values()[1] == -1000.0);
  for (const char* bad : {"k", "=1:2:3", "k=1:2", "k=1:2:3:4", "k=0:1:3", "k=-1:1:3", "k=1:2:0",
                          "k=1:2:2.5", "k=a:2:3", "k=1:inf:3"})
    BOOST_CHECK_THROW(ordo::parse_sweep(bad), ordo::InputError);
  BOOST_TEST(ordo::format_param_value(1e4) == "10000");
  BOOST_TEST(ordo::format_param_value(0.1) == "0.1");
}
