// SPDX-License-Identifier: BSD-3-Clause
// The built-in problems: exact solutions against their ODEs and invariants, the three damping
// regimes, analytic Jacobians against finite differences, the IMEX split, parameters and errors.
#define BOOST_TEST_MODULE problems
#include "ordo/problems/problem.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <boost/test/unit_test.hpp>

#include "ordo/core/errors.hpp"
#include "ordo/problems/builtin.hpp"
#include "scene_checks.hpp"

namespace {

using ordo::Index;
using ordo::Real;
using ordo::Vector;
constexpr Real eps = std::numeric_limits<Real>::epsilon();

const std::vector<std::string> small_problems{"harmonic", "damped", "projectile", "kepler",
                                              "stiff-decay"};
/// Generic times (not multiples of a period), one past the Kepler period 2 pi.
const std::vector<Real> times{0.3, 1.7, 2.5, 4.2, 7.0, 9.1};

Vector exact_at(const ordo::Problem& p, Real t) {
  Vector y(p.system->size());
  p.exact->exact(t, y);
  return y;
}

/// max_i |central difference of exact(t) - f(t, exact(t))|_i / max(1, |f|_inf).
/// h = 1e-4: the truncation error h^2 |y'''| / 6 is below 2e-7 for these problems (|y'''| <=
/// 1e3 at the tested times, the largest being kepler near periapsis and the fast mode of the
/// over-damped cases); the round-off eps |y| / h is about 1e-11. Tolerance 1e-6.
Real ode_residual(const ordo::Problem& p, Real t) {
  constexpr Real h = 1e-4;
  const Vector yp = exact_at(p, t + h);
  const Vector ym = exact_at(p, t - h);
  const Vector y = exact_at(p, t);
  Vector f(y.size());
  p.system->rhs(t, y, f);
  const Vector fd = (yp - ym) / (2 * h);
  return (fd - f).cwiseAbs().maxCoeff() / std::max(Real(1), f.cwiseAbs().maxCoeff());
}

ordo::Problem damped(Real c, Real m = 1, Real k = 1) {
  auto fmt = [](Real x) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return std::string(buf);
  };
  return ordo::make_problem("damped", {{"m", fmt(m)}, {"k", fmt(k)}, {"c", fmt(c)}});
}

std::string input_error_of(const std::string& name, const ordo::ParamMap& params) {
  try {
    ordo::make_problem(name, params);
  } catch (const ordo::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

BOOST_AUTO_TEST_SUITE(problems)

BOOST_AUTO_TEST_CASE(names_are_the_standard_problems_in_order) {
  const std::vector<std::string> expected{
      "harmonic",   "damped",       "projectile", "bouncing-ball", "kepler",   "stiff-decay",
      "robertson",  "rope",         "cloth",      "membrane",      "softbody", "grain-collision",
      "grain-pile", "grain-column", "sph-column", "dam-break"};
  BOOST_TEST(ordo::problem_names() == expected, boost::test_tools::per_element());
}

BOOST_AUTO_TEST_CASE(defaults_and_intervals_are_those_of_problems_md) {
  const auto harmonic = ordo::make_problem("harmonic");
  BOOST_TEST((harmonic.params == std::map<std::string, Real>{{"m", 1.0}, {"k", 1.0}}));
  BOOST_TEST(harmonic.t0 == 0.0);
  BOOST_TEST(harmonic.t_end == 10.0);
  BOOST_TEST(ordo::make_problem("damped").params.at("c") == 0.2);
  BOOST_TEST(ordo::make_problem("damped").t_end == 10.0);
  BOOST_TEST(ordo::make_problem("projectile").params.at("g") == -9.81);
  BOOST_TEST(ordo::make_problem("projectile").t_end == 2.0);
  BOOST_TEST(ordo::make_problem("kepler").params.at("e") == 0.5);
  BOOST_TEST(ordo::make_problem("kepler").t_end == 2.5);
  BOOST_TEST(ordo::make_problem("stiff-decay").params.at("lambda") == -1e4);
  BOOST_TEST(ordo::make_problem("stiff-decay").t_end == 1.0);
  for (const std::string& name : small_problems) {
    const auto p = ordo::make_problem(name);
    BOOST_TEST_CONTEXT(name) {
      BOOST_TEST(p.name == name);
      BOOST_TEST(std::string(p.system->name()) == name);
      BOOST_TEST((p.measure == ordo::ErrorMeasure::max_norm));
      BOOST_TEST((p.exact != nullptr));
      BOOST_TEST(p.y0.size() == p.system->size());
    }
  }
}

BOOST_AUTO_TEST_CASE(initial_states_are_those_of_problems_md) {
  BOOST_TEST(ordo::make_problem("harmonic").y0 == (Vector{{1.0, 0.0}}));
  BOOST_TEST(ordo::make_problem("damped").y0 == (Vector{{1.0, 0.0}}));
  BOOST_TEST(ordo::make_problem("projectile").y0 == (Vector{{0.0, 0.0, 0.0, 1.0, 0.0, 10.0}}));
  const Real e = 0.5;
  BOOST_TEST(ordo::make_problem("kepler").y0 ==
             (Vector{{1 - e, 0.0, 0.0, std::sqrt((1 + e) / (1 - e))}}));
  BOOST_TEST(ordo::make_problem("stiff-decay").y0 == (Vector{{1.0}}));
}

BOOST_AUTO_TEST_CASE(exact_solutions_start_at_the_initial_state) {
  // Equal up to the rounding of the closed forms at t = 0 (kepler: sqrt(1-e^2)/(1-e)).
  for (const std::string& name : small_problems) {
    const auto p = ordo::make_problem(name);
    BOOST_TEST_CONTEXT(name) {
      BOOST_TEST((exact_at(p, 0) - p.y0).cwiseAbs().maxCoeff() <= 4 * eps);
    }
  }
}

BOOST_AUTO_TEST_CASE(exact_solutions_satisfy_their_odes) {
  for (const std::string& name : small_problems) {
    const auto p = ordo::make_problem(name);
    for (const Real t : times) {
      BOOST_TEST_CONTEXT(name << " at t = " << t) { BOOST_TEST(ode_residual(p, t) <= 1e-6); }
    }
  }
}

BOOST_AUTO_TEST_CASE(exact_solutions_satisfy_their_odes_off_default_parameters) {
  const std::vector<std::pair<std::string, ordo::ParamMap>> cases{
      {"harmonic", {{"m", "2"}, {"k", "8"}}},
      {"projectile", {{"g", "-1.62"}}},
      {"kepler", {{"e", "0"}}},
      {"kepler", {{"e", "0.9"}}},
      {"stiff-decay", {{"lambda", "-3"}}}};
  for (const auto& [name, params] : cases) {
    const auto p = ordo::make_problem(name, params);
    for (const Real t : times) {
      // kepler e = 0.9 reaches |q| = 0.1 at periapsis (t = 2 pi): |q'''| ~ |p|/|q|^3 ~ 4e3 there,
      // so h^2 |y'''|/6 stays below 1e-5 relative to |f| ~ 1e2.
      BOOST_TEST_CONTEXT(name << " at t = " << t) { BOOST_TEST(ode_residual(p, t) <= 1e-6); }
    }
  }
}

BOOST_AUTO_TEST_CASE(kepler_exact_solution_conserves_energy_and_angular_momentum) {
  // H = -1/2 and L = sqrt(1-e^2) hold to round-off when E solves Kepler's equation to round-off.
  for (const Real e : {0.0, 0.5, 0.9, 0.99}) {
    const ordo::KeplerProblem kepler(e);
    Vector y(4);
    for (Real t = -3.0; t <= 20.0; t += 0.37) {
      kepler.exact(t, y);
      BOOST_TEST_CONTEXT("e = " << e << ", t = " << t) {
        // |p|^2 ~ (1+e)/(1-e) = 199 at e = 0.99: H has absolute rounding ~ 1e2 eps there.
        BOOST_TEST(std::abs(kepler.energy(t, y) + 0.5) <= 1e3 * eps);
        BOOST_TEST(std::abs(ordo::KeplerProblem::angular_momentum(y) - std::sqrt(1 - e * e)) <=
                   1e2 * eps);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(kepler_equation_is_solved_to_round_off) {
  for (const Real e : {0.0, 0.3, 0.9, 0.999}) {
    for (Real M = -10.0; M <= 10.0; M += 0.173) {
      const Real E = ordo::solve_kepler(e, M);
      BOOST_TEST_CONTEXT("e = " << e << ", M = " << M) {
        BOOST_TEST(std::abs(E - e * std::sin(E) - M) <= 8 * eps * std::max(1.0, std::abs(M)));
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(kepler_exact_solution_has_period_two_pi) {
  const auto p = ordo::make_problem("kepler");
  for (const Real t : {0.4, 1.3, 2.5}) {
    // The reduction of t + 2 pi modulo 2 pi rounds at ~eps |t + 2 pi|; |y'| <= 2 near periapsis.
    BOOST_TEST((exact_at(p, t + 2 * std::numbers::pi) - exact_at(p, t)).cwiseAbs().maxCoeff() <=
               64 * eps);
  }
}

BOOST_AUTO_TEST_CASE(conservative_exact_solutions_keep_their_energy) {
  for (const std::string name : {"harmonic", "projectile", "kepler"}) {
    const auto p = ordo::make_problem(name);
    const Real e0 = p.system->energy(0, p.y0);
    for (const Real t : times) {
      BOOST_TEST_CONTEXT(name << " at t = " << t) {
        // Projectile: E = v^2/2 - g z ~ 1e2 with terms up to 1e2: rounding ~ 1e2 eps.
        BOOST_TEST(std::abs(p.system->energy(t, exact_at(p, t)) - e0) <=
                   256 * eps * std::max(1.0, std::abs(e0)));
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(damped_energy_decays_at_rate_c_v_squared) {
  // E' = -c v^2 along the exact solution; central difference with h = 1e-4 (error ~h^2 |E'''|).
  for (const Real c : {0.2, 2.0, 5.0}) {
    const auto p = damped(c);
    for (const Real t : {0.5, 1.5, 3.0}) {
      constexpr Real h = 1e-4;
      const Real dE = (p.system->energy(t + h, exact_at(p, t + h)) -
                       p.system->energy(t - h, exact_at(p, t - h))) /
                      (2 * h);
      const Real v = exact_at(p, t)[1];
      BOOST_TEST_CONTEXT("c = " << c << ", t = " << t) {
        BOOST_TEST(std::abs(dE + c * v * v) <= 1e-7);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(damped_regime_follows_the_damping_ratio) {
  using Regime = ordo::DampedOscillator::Regime;
  BOOST_TEST((ordo::DampedOscillator(1, 1, 0.2).regime() == Regime::under));
  BOOST_TEST((ordo::DampedOscillator(1, 1, 0.0).regime() == Regime::under));
  BOOST_TEST((ordo::DampedOscillator(1, 1, 2.0).regime() == Regime::critical));
  BOOST_TEST((ordo::DampedOscillator(4, 1, 4.0).regime() == Regime::critical));
  BOOST_TEST((ordo::DampedOscillator(1, 1, 5.0).regime() == Regime::over));
}

BOOST_AUTO_TEST_CASE(damped_closed_forms_match_textbook_formulas_in_all_regimes) {
  // Independent forms (m = k = 1): under x = e^{-g t}(cos wd t + g/wd sin wd t); critical
  // x = (1 + t) e^{-t}, v = -t e^{-t}; over x = (r2 e^{r1 t} - r1 e^{r2 t})/(r2 - r1),
  // v = r1 r2 (e^{r1 t} - e^{r2 t})/(r2 - r1). Agreement to a few ulps times the terms' size.
  for (const Real t : {0.25, 1.3, 6.0}) {
    {
      const Real g = 0.1;
      const Real wd = std::sqrt(1 - g * g);
      const Vector y = exact_at(damped(0.2), t);
      BOOST_TEST(std::abs(y[0] - std::exp(-g * t) *
                                     (std::cos(wd * t) + g / wd * std::sin(wd * t))) <= 8 * eps);
      BOOST_TEST(std::abs(y[1] + std::exp(-g * t) / wd * std::sin(wd * t)) <= 8 * eps);
    }
    {
      const Vector y = exact_at(damped(2.0), t);
      BOOST_TEST(std::abs(y[0] - (1 + t) * std::exp(-t)) <= 8 * eps);
      BOOST_TEST(std::abs(y[1] + t * std::exp(-t)) <= 8 * eps);
    }
    {
      const Real g = 2.5;
      const Real b = std::sqrt(g * g - 1);
      const Real r1 = -g + b;
      const Real r2 = -g - b;
      const Vector y = exact_at(damped(5.0), t);
      const Real x = (r2 * std::exp(r1 * t) - r1 * std::exp(r2 * t)) / (r2 - r1);
      const Real v = r1 * r2 * (std::exp(r1 * t) - std::exp(r2 * t)) / (r2 - r1);
      BOOST_TEST(std::abs(y[0] - x) <= 32 * eps);
      BOOST_TEST(std::abs(y[1] - v) <= 32 * eps);
    }
  }
}

BOOST_AUTO_TEST_CASE(damped_closed_form_is_continuous_through_critical_damping) {
  // x and v are analytic in c; |dx/dc| <= t^2 e^{-t} <= 1 for m = k = 1 near c = 2, so a change
  // of c by 2 delta moves them by at most ~2 delta, plus rounding.
  const auto crit = damped(2.0);
  for (const Real delta : {1e-14, 1e-10, 1e-6}) {
    for (const Real sign : {-1.0, 1.0}) {
      const auto near = damped(2.0 * (1 + sign * delta));
      for (const Real t : {0.5, 3.0, 9.0}) {
        BOOST_TEST_CONTEXT("delta = " << sign * delta << ", t = " << t) {
          BOOST_TEST((exact_at(near, t) - exact_at(crit, t)).cwiseAbs().maxCoeff() <=
                     4 * delta + 16 * eps);
          BOOST_TEST(ode_residual(near, t) <= 1e-6);
        }
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(damped_closed_form_is_finite_for_heavy_damping) {
  // c = 1e4: gamma t = 5e4 would overflow cosh; the slow mode x ~ (1 + g/b)/2 e^{r1 t},
  // r1 = -w0^2/(g + b), dominates (the fast one is e^{-1e4 t}).
  const auto p = damped(1e4);
  const Real g = 5e3;
  const Real b = std::sqrt(g * g - 1);
  for (const Real t : {0.5, 2.0, 10.0}) {
    const Vector y = exact_at(p, t);
    const Real x = 0.5 * (1 + g / b) * std::exp(-t / (g + b));
    BOOST_TEST(std::isfinite(y[0]));
    BOOST_TEST(std::abs(y[0] - x) <= 8 * eps);
    BOOST_TEST(ode_residual(p, t) <= 1e-6);
  }
}

BOOST_AUTO_TEST_CASE(acceleration_depends_on_velocity_only_for_damped) {
  BOOST_TEST(!ordo::make_problem("harmonic").system->acceleration_depends_on_velocity());
  BOOST_TEST(!ordo::make_problem("projectile").system->acceleration_depends_on_velocity());
  BOOST_TEST(!ordo::make_problem("kepler").system->acceleration_depends_on_velocity());
  BOOST_TEST(ordo::make_problem("damped").system->acceleration_depends_on_velocity());
  for (const std::string name : {"harmonic", "damped", "projectile", "kepler"}) {
    const auto p = ordo::make_problem(name);
    BOOST_TEST(p.system->is_second_order());
    BOOST_TEST(p.system->has_energy());
  }
  BOOST_TEST(!ordo::make_problem("stiff-decay").system->is_second_order());
}

BOOST_AUTO_TEST_CASE(analytic_jacobians_match_central_differences) {
  // h = 1e-6 (scaled by |y_j|): truncation h^2 |f'''| / 6 < 1e-10 and round-off eps |f| / h
  // < 1e-8 relative to max |J| for these states, so 1e-6 is safe and catches any wrong entry.
  for (const std::string& name : small_problems) {
    const auto p = ordo::make_problem(name);
    BOOST_TEST_REQUIRE(p.system->has_jacobian());
    for (const Real t : {0.7, 2.2}) {
      const Vector y = exact_at(p, t);
      const auto J = ordo::test::analytic_jacobian(*p.system, t, y);
      const auto fd = ordo::test::fd_jacobian(*p.system, t, y, 1e-6);
      BOOST_TEST_CONTEXT(name << " at t = " << t) {
        BOOST_TEST(ordo::test::relative_max_difference(J, fd) <= 1e-6);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(robertson_is_the_textbook_system) {
  // problems.md: y(0) = (1, 0, 0), t in [0, 1e5], no exact solution, the mass y1 + y2 + y3
  // declared as an invariant; f sums to zero (the mass is conserved) and the analytic Jacobian
  // matches central differences at states of the trajectory (f is quadratic: the differences are
  // exact up to round-off, 1e-9 relative to max |J|).
  const auto p = ordo::make_problem("robertson");
  BOOST_TEST(p.y0 == (Vector{{1.0, 0.0, 0.0}}));
  BOOST_TEST(p.t0 == 0.0);
  BOOST_TEST(p.t_end == 1e5);
  BOOST_TEST(ordo::make_problem("robertson", {{"t_end", "40"}}).t_end == 40.0);
  BOOST_TEST((p.exact == nullptr));
  BOOST_TEST(!p.system->is_second_order());
  BOOST_REQUIRE(p.invariants.size() == 1u);
  BOOST_TEST(p.invariants[0].name == "mass");
  for (const Vector& y : {Vector{{0.9, 3e-5, 0.1 - 3e-5}}, Vector{{0.018, 7.3e-8, 0.982}}}) {
    Vector f(3), mass(1);
    p.system->rhs(0, y, f);
    BOOST_TEST(std::abs(f.sum()) <= 8 * eps * f.cwiseAbs().maxCoeff());
    p.invariants[0].value(0, y, mass);
    BOOST_TEST(mass[0] == y.sum());
    const auto J = ordo::test::analytic_jacobian(*p.system, 0, y);
    const auto fd = ordo::test::fd_jacobian(*p.system, 0, y, 1e-6);
    BOOST_TEST(ordo::test::relative_max_difference(J, fd) <= 1e-9);
  }
}

BOOST_AUTO_TEST_CASE(jacobian_refill_rejects_a_foreign_pattern) {
  const auto p = ordo::make_problem("kepler");
  ordo::SparseMatrix J(4, 4);
  BOOST_CHECK_THROW(p.system->jacobian(0, p.y0, J), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(stiff_decay_split_sums_to_f_and_implicit_jacobian_is_lambda) {
  const auto p = ordo::make_problem("stiff-decay", {{"lambda", "-250"}});
  BOOST_TEST_REQUIRE(p.system->has_split());
  for (const Real t : {0.0, 0.4, 0.9}) {
    for (const Real y0 : {1.0, -0.3, 2.5}) {
      const Vector y{{y0}};
      Vector f(1), fe(1), fi(1);
      p.system->rhs(t, y, f);
      p.system->rhs_explicit(t, y, fe);
      p.system->rhs_implicit(t, y, fi);
      BOOST_TEST(fi[0] == -250 * y0);
      BOOST_TEST(std::abs(fe[0] + fi[0] - f[0]) <= 4 * eps * 250 * 3);
    }
  }
  ordo::SparseMatrix J;
  p.system->jacobian_pattern(J);
  p.system->implicit_jacobian(0.3, p.y0, J);
  BOOST_TEST(J.nonZeros() == 1);
  BOOST_TEST(J.coeff(0, 0) == -250.0);
}

BOOST_AUTO_TEST_CASE(max_norm_error_is_the_largest_component_difference) {
  const auto p = ordo::make_problem("projectile");
  Vector y = p.y0;
  y[1] += 0.5;
  y[4] -= 2.0;
  BOOST_TEST(ordo::measure_error(p, y, p.y0) == 2.0);
}

BOOST_AUTO_TEST_CASE(particle_error_is_the_largest_position_distance) {
  const auto p = ordo::make_problem("rope", {{"N", "3"}});  // two free particles: 12 numbers
  BOOST_TEST_REQUIRE(p.y0.size() == 12);
  Vector y = p.y0;
  y.segment<3>(3) += Vector{{3.0, 4.0, 0.0}};  // particle 1 (slot 1) moved by 5
  y.tail<6>().setConstant(100.0);              // velocities do not count
  BOOST_TEST(std::abs(ordo::measure_error(p, y, p.y0) - 5.0) <= 8 * eps);
}

BOOST_AUTO_TEST_CASE(unknown_problem_lists_the_known_names) {
  const std::string msg = input_error_of("pendulum", {});
  BOOST_TEST(msg ==
             "problem: unknown problem 'pendulum' (known: harmonic, damped, projectile, "
             "bouncing-ball, kepler, "
             "stiff-decay, robertson, rope, cloth, membrane, softbody, grain-collision, "
             "grain-pile, grain-column, sph-column, dam-break)");
}

BOOST_AUTO_TEST_CASE(unknown_parameter_names_the_flag_and_the_known_ones) {
  BOOST_TEST(input_error_of("cloth", {{"Q", "1"}}) ==
             "params.Q: unknown parameter of problem 'cloth' (known: N, k, c, bend, drag)");
  BOOST_TEST(input_error_of("damped", {{"zeta", "1"}}) ==
             "params.zeta: unknown parameter of problem 'damped' (known: m, k, c)");
}

BOOST_AUTO_TEST_CASE(bad_parameter_values_are_input_errors_naming_the_flag) {
  BOOST_TEST(input_error_of("harmonic", {{"m", "0"}}) ==
             "params.m: expected a number > 0, got '0'");
  BOOST_TEST(input_error_of("harmonic", {{"k", "abc"}}) ==
             "params.k: expected a number > 0, got 'abc'");
  BOOST_TEST(input_error_of("damped", {{"c", "-0.1"}}) ==
             "params.c: expected a number >= 0, got '-0.1'");
  BOOST_TEST(input_error_of("kepler", {{"e", "1"}}) ==
             "params.e: expected a number in [0, 1), got '1'");
  BOOST_TEST(input_error_of("projectile", {{"g", "inf"}}) ==
             "params.g: expected a finite number, got 'inf'");
  BOOST_TEST(input_error_of("stiff-decay", {{"lambda", "5"}}) ==
             "params.lambda: expected a number <= 0, got '5'");
  BOOST_TEST(input_error_of("harmonic", {{"m", "1.5x"}}) ==
             "params.m: expected a number > 0, got '1.5x'");
  BOOST_TEST(input_error_of("harmonic", {{"m", ""}}) == "params.m: expected a number > 0, got ''");
}

BOOST_AUTO_TEST_CASE(parameter_text_allows_blanks_sign_and_exponent) {
  const auto p = ordo::make_problem("damped", {{"m", " 2 "}, {"k", "+8"}, {"c", "1e-1"}});
  BOOST_TEST(p.params.at("m") == 2.0);
  BOOST_TEST(p.params.at("k") == 8.0);
  BOOST_TEST(p.params.at("c") == 0.1);
}

BOOST_AUTO_TEST_SUITE_END()
