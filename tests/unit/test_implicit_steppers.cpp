// SPDX-License-Identifier: BSD-3-Clause
// The hand-written implicit methods (implicit-euler, implicit-euler-1, implicit-midpoint, and
// trbdf2, the DIRK stepper on the TR-BDF2 tableau):
// stability functions against one step on y' = lambda y, global orders on problems with exact
// solutions, boundedness far past every explicit limit, conservation of quadratic invariants by
// the midpoint rule, agreement of the linear solvers, counters, no allocation after the first
// step, and errors for what they cannot do.
#define BOOST_TEST_MODULE implicit_steppers
#include "ordo/steppers/implicit_steppers.hpp"

#include <Eigen/LU>
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <complex>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "ordo/core/errors.hpp"
#include "ordo/integrate/fixed_step_integrator.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/studies/stability.hpp"
#include "test_systems.hpp"

#ifdef ORDO_TEST_COUNT_MALLOC
#include "malloc_counter.hpp"
#endif

using ordo::Real;
using ordo::Vector;
namespace tt = boost::test_tools;

namespace {

constexpr Real eps = std::numeric_limits<Real>::epsilon();
const std::vector<std::string> implicit_methods = {"implicit-euler", "implicit-euler-1",
                                                   "implicit-midpoint", "trbdf2"};
const int orders[] = {1, 1, 2, 2};
/// The Rosenbrock methods are implicit too (one matrix per step, no Newton iteration): their
/// own tests are in test_rosenbrock.cpp.
const std::vector<std::string> rosenbrock_methods = {"ros34pw2-fixed", "rodas4-fixed"};
/// The collocation methods, also implicit fixed-step entries; their orders need other step
/// counts than the list above, so tests/unit/test_collocation.cpp checks them.
const std::vector<std::string> collocation_methods = {"radau5-fixed", "gauss2", "gauss4", "gauss6"};
const std::vector<std::string> linsols = {"klu", "reduced-klu", "reduced-cg"};

/// Fills J with a dense n x n pattern (the test systems are tiny).
void dense_pattern(ordo::SparseMatrix& J, ordo::Index n) {
  J.resize(n, n);
  std::vector<Eigen::Triplet<Real, std::int64_t>> t;
  for (ordo::Index j = 0; j < n; ++j)
    for (ordo::Index i = 0; i < n; ++i) t.emplace_back(i, j, 1.0);
  J.setFromTriplets(t.begin(), t.end());
  J.makeCompressed();
}

using ordo::test::ComplexDecay;

/// y' = -y + sin t, non-autonomous: y(t) = (y0 + 1/2) e^{-t} + (sin t - cos t) / 2. A method
/// that evaluated f at the wrong time would lose its order.
class ForcedDecay final : public ordo::OdeSystem {
 public:
  ordo::Index size() const override { return 1; }
  std::string_view name() const override { return "forced-decay"; }
  void rhs(Real t, ordo::ConstVectorRef y, ordo::VectorRef ydot) const override {
    ydot[0] = -y[0] + std::sin(t);
  }
  bool has_jacobian() const override { return true; }
  void jacobian_pattern(ordo::SparseMatrix& J) const override { dense_pattern(J, 1); }
  void jacobian(Real, ordo::ConstVectorRef, ordo::SparseMatrix& J) const override {
    J.coeffRef(0, 0) = -1;
  }
  static Real exact(Real t, Real y0) {
    return (y0 + 0.5) * std::exp(-t) + (std::sin(t) - std::cos(t)) / 2;
  }
};

/// y' = 1 + y^2 (y = tan t): backward Euler's z = h (1 + z^2) from y = 0 has no real root when
/// h > 1/2, so Newton cannot converge.
class Riccati final : public ordo::OdeSystem {
 public:
  ordo::Index size() const override { return 1; }
  std::string_view name() const override { return "riccati"; }
  void rhs(Real, ordo::ConstVectorRef y, ordo::VectorRef ydot) const override {
    ydot[0] = 1 + y[0] * y[0];
  }
  bool has_jacobian() const override { return true; }
  void jacobian_pattern(ordo::SparseMatrix& J) const override { dense_pattern(J, 1); }
  void jacobian(Real, ordo::ConstVectorRef y, ordo::SparseMatrix& J) const override {
    J.coeffRef(0, 0) = 2 * y[0];
  }
};

/// y' = -y without a Jacobian.
class NoJacobian final : public ordo::OdeSystem {
 public:
  ordo::Index size() const override { return 1; }
  std::string_view name() const override { return "no-jacobian"; }
  void rhs(Real, ordo::ConstVectorRef y, ordo::VectorRef ydot) const override { ydot = -y; }
};

ordo::IntegratorOptions with_linsol(const std::string& linsol) {
  ordo::IntegratorOptions o;
  o.linsol = ordo::parse_linear_solver(linsol);
  return o;
}

/// A fixed-step run of a method from (t0, y0) to t_end with n steps.
ordo::FixedStepIntegrator run(const std::string& method, const ordo::OdeSystem& sys, Real t0,
                              const Vector& y0, Real t_end, std::int64_t n,
                              const ordo::IntegratorOptions& newton = {}) {
  ordo::FixedStepIntegrator integrator(ordo::make_stepper(method, newton),
                                       (t_end - t0) / static_cast<Real>(n));
  integrator.init(sys, t0, y0);
  integrator.advance_to(t_end);
  return integrator;
}

Real global_error(const std::string& method, const ordo::Problem& p, std::int64_t n) {
  const auto integrator = run(method, *p.system, p.t0, p.y0, p.t_end, n);
  Vector exact(p.y0.size());
  p.exact->exact(p.t_end, exact);
  return ordo::measure_error(p, integrator.state(), exact);
}

/// One step's amplification on y' = lambda y, z = h lambda, with y0 = 1: y1 as a complex number.
std::complex<Real> one_step_factor(const std::string& method, std::complex<Real> z, Real h) {
  return ordo::test::one_step_factor(*ordo::make_stepper(method), z, h);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(implicit_steppers)

BOOST_AUTO_TEST_CASE(registry_knows_the_implicit_methods) {
  // `dirk` runs the generic Dirk on any table (--table): its formula is the table's, so it is
  // left out here; the generic Dirk is covered through trbdf2 and by sundials.arkode_dirk.
  std::vector<std::string> all = implicit_methods;
  all.insert(all.end(), rosenbrock_methods.begin(), rosenbrock_methods.end());
  all.insert(all.end(), collocation_methods.begin(), collocation_methods.end());
  std::vector<std::string> fixed_formula;
  for (const std::string& name : ordo::implicit_stepper_names())
    if (!ordo::method_info(name).takes_table) fixed_formula.push_back(name);
  BOOST_TEST(fixed_formula == all, tt::per_element());
  const int stages[] = {1, 1, 1, 3};
  for (std::size_t i = 0; i < implicit_methods.size(); ++i) {
    const auto stepper = ordo::make_stepper(implicit_methods[i]);
    BOOST_REQUIRE(stepper);
    BOOST_TEST(stepper->name() == implicit_methods[i]);
    BOOST_TEST(stepper->order() == orders[i]);
    BOOST_TEST(stepper->stages() == stages[i]);
    BOOST_TEST(!stepper->needs_second_order());
    BOOST_TEST((stepper->stability_model() == ordo::Stepper::StabilityModel::dahlquist));
  }
}

/// The closed form of R(z): 1/(1-z) (the Euler methods), (1+z/2)/(1-z/2) (midpoint), and for
/// TR-BDF2 (stiffly accurate, so R = g_3) (1 + (sqrt 2 - 1) z) / (1 - d z)^2, d = 1 - sqrt(2)/2.
std::complex<Real> closed_form_r(const std::string& method, std::complex<Real> z) {
  const Real one = 1;
  if (method == "implicit-midpoint") return (one + z / Real(2)) / (one - z / Real(2));
  if (method == "trbdf2") {
    const Real d = 1 - std::sqrt(2.0) / 2;
    return (one + (std::sqrt(2.0) - 1) * z) / ((one - d * z) * (one - d * z));
  }
  return one / (one - z);
}

BOOST_AUTO_TEST_CASE(stability_increment_matches_the_closed_forms) {
  // R(z) - 1 against the closed forms (closed_form_r) minus 1 away from 0, where the subtraction
  // loses nothing, to a few ulps; near 0 against the series z + z^2 (backward Euler) and
  // z + z^2/2 (the second-order methods), which a form with cancellation would miss by
  // |1 - z| eps / |z| relative: 1e-6 at z = 1e-10.
  using C = std::complex<Real>;
  const C zs[] = {{-0.3, 0.0}, {-1.2, 0.7}, {0.0, 2.5}, {-2.7, -0.1}, {-1e4, 0.0}, {0.0, 1e3}};
  for (std::size_t m = 0; m < implicit_methods.size(); ++m) {
    const std::string& method = implicit_methods[m];
    const auto stepper = ordo::make_stepper(method);
    const bool second_order = orders[m] == 2;
    for (const C z : zs) {
      const C want = closed_form_r(method, z) - Real(1);
      BOOST_TEST(std::abs(stepper->stability_increment(z) - want) <= 8 * eps * std::abs(want),
                 method << " z = " << z);
    }
    for (const C z : {C(1e-10, 0), C(-3e-9, 2e-9), C(0, 1e-12)}) {
      const C series = z + (second_order ? z * z / Real(2) : z * z);
      BOOST_TEST(std::abs(stepper->stability_increment(z) - series) <= 4 * eps * std::abs(z),
                 method << " z = " << z);
    }
  }
}

BOOST_AUTO_TEST_CASE(one_step_on_linear_decay_multiplies_by_r_of_z) {
  // On y' = lambda y (linear: Newton's first iterate is exact, the second correction is
  // round-off) one step multiplies y0 = 1 by R(z) to a few ulps of |R|, from z = -0.5 to far
  // outside every explicit stability region. TR-BDF2's explicit first stage k_1 = lambda y0
  // enters the later stages and the step as h a_i1 k_1 = a_i1 z y0: terms of size |z| that cancel
  // to R, so its round-off is a few ulps of |z|.
  using C = std::complex<Real>;
  const C zs[] = {{-0.5, 0},  {-10, 0}, {-1e4, 0},  {0, 1},   {0, 1e3},
                  {-2, 30.0}, {0.3, 0}, {-1e-3, 0}, {-50, -5}};
  for (const auto& method : implicit_methods) {
    const auto stepper = ordo::make_stepper(method);
    const bool explicit_first_stage = method == "trbdf2";
    for (const C z : zs) {
      const C got = one_step_factor(method, z, 0.1);
      const C want = stepper->stability_function(z);
      const Real size = std::max<Real>({1, std::abs(want), explicit_first_stage ? std::abs(z) : 0});
      BOOST_TEST(std::abs(got - want) <= 16 * eps * size,
                 method << " z = " << z << ": " << got << " vs R(z) = " << want);
    }
  }
  // backward Euler's factor written out, 1 / (1 - h lambda): the step is y0 + z with
  // z = h lambda / (1 - h lambda), so its round-off is a few ulps of |y0| = 1 (not of |y1|).
  for (Real z : {-0.5, -10.0, -1e4, -1e8}) {
    const C got = one_step_factor("implicit-euler", z, 0.01);
    BOOST_TEST(std::abs(got - 1 / (1 - z)) <= 4 * eps, "z = " << z << ": " << got);
  }
}

BOOST_AUTO_TEST_CASE(ray_limits_are_infinite) {
  // A-stable: no exit from |R| <= 1 along any ray of the left half-plane, the imaginary axis
  // included (|R(iy)| = 1 for the midpoint rule, decided within the 16 eps of dahlquist_stable).
  for (const auto& method : implicit_methods) {
    const auto stepper = ordo::make_stepper(method);
    for (const std::complex<Real> u : {std::complex<Real>(-1, 0), std::complex<Real>(0, 1),
                                       std::complex<Real>(-1, 1), std::complex<Real>(-1e-3, 1)}) {
      BOOST_TEST(std::isinf(ordo::ray_limit(*stepper, u)), method << " along " << u);
    }
    BOOST_TEST(ordo::dahlquist_stable(*stepper, {-1e12, 0}));
    BOOST_TEST(ordo::dahlquist_stable(*stepper, {0, 1e12}));
    BOOST_TEST(!ordo::dahlquist_stable(*stepper, {0.1, 0}));
  }
}

BOOST_AUTO_TEST_CASE(error_shrinks_by_two_to_the_p_on_harmonic_kepler_and_forced_decay) {
  // Global error C h^p + O(h^{p+1}): observed order log(e(h)/e(h/2)) / log 2 within 0.1 of p at
  // the step counts where the second term is below 5 % of the first (the same counts the
  // explicit methods are checked at, tests/unit/test_steppers.cpp).
  for (std::size_t i = 0; i < implicit_methods.size(); ++i) {
    const std::string& method = implicit_methods[i];
    for (const auto& [name, n] :
         {std::pair<std::string, std::int64_t>{"harmonic", 2000}, {"kepler", 4000}}) {
      const ordo::Problem problem = ordo::make_problem(name);
      const Real e1 = global_error(method, problem, n), e2 = global_error(method, problem, 2 * n);
      const Real observed = std::log(e1 / e2) / std::log(2.0);
      BOOST_TEST(std::abs(observed - orders[i]) < 0.1,
                 method << " on " << name << ": observed order " << observed);
    }
    const ForcedDecay sys;
    Vector y0(1);
    y0 << 1.0;
    auto error = [&](std::int64_t n) {
      return std::abs(run(method, sys, 0, y0, 2, n).state()[0] - ForcedDecay::exact(2, 1));
    };
    const Real observed = std::log(error(40) / error(80)) / std::log(2.0);
    BOOST_TEST(std::abs(observed - orders[i]) < 0.1,
               method << " on forced-decay: observed order " << observed);
  }
}

BOOST_AUTO_TEST_CASE(stay_bounded_far_past_every_explicit_limit) {
  // stiff-decay with h lambda = -1e3 and undamped harmonic with h w = 1e3: explicit methods
  // explode within a step or two; these stay bounded. On stiff-decay the L-stable Euler methods
  // follow the slow solution cos t to within O(h) (|y - cos t| <= h |d/dt cos| + their error
  // constant); the midpoint rule keeps |y| <= |y0| + the forcing's contribution.
  const ordo::Problem stiff = ordo::make_problem("stiff-decay", {{"lambda", "-1e4"}});
  const ordo::Problem spring = ordo::make_problem("harmonic", {{"k", "1e6"}});  // w = 1e3
  for (const auto& method : implicit_methods) {
    const auto a = run(method, *stiff.system, stiff.t0, stiff.y0, stiff.t_end, 10);  // h = 0.1
    BOOST_TEST(std::abs(a.state()[0]) <= 2.0, method << " on stiff-decay: " << a.state()[0]);
    if (method != "implicit-midpoint")
      BOOST_TEST(std::abs(a.state()[0] - std::cos(stiff.t_end)) <= 0.1, method);
    const auto b = run(method, *spring.system, spring.t0, spring.y0, spring.t_end, 10);  // h = 1
    // energy k x^2 + v^2 relative to its initial value: 1 for the midpoint rule, (1 + (h w)^2)
    // ^-n for backward Euler (|R(i h w)|^2 per step)
    const Real k = 1e6;
    const Real e0 = k * spring.y0[0] * spring.y0[0] + spring.y0[1] * spring.y0[1];
    const Real e = k * b.state()[0] * b.state()[0] + b.state()[1] * b.state()[1];
    BOOST_TEST(std::isfinite(e));
    if (method == "implicit-midpoint")
      BOOST_TEST(e / e0 == 1.0, tt::tolerance(1e-12));
    else
      BOOST_TEST(e / e0 <= 1.0);
  }
}

BOOST_AUTO_TEST_CASE(backward_euler_damps_the_oscillator_by_r_of_ihw) {
  // On x'' = -w^2 x every step multiplies the energy by |R(i h w)|^2 = 1 / (1 + (h w)^2), so
  // after n steps E / E0 = (1 + (h w)^2)^-n; linear, so to round-off (n ulps, relative).
  const ordo::Problem p = ordo::make_problem("harmonic");  // w = 1
  const std::int64_t n = 1000;
  const Real h = (p.t_end - p.t0) / n;
  for (const char* method : {"implicit-euler", "implicit-euler-1"}) {
    const auto r = run(method, *p.system, p.t0, p.y0, p.t_end, n);
    const Real e = r.state().squaredNorm() / p.y0.squaredNorm();
    BOOST_TEST(e == std::pow(1 + h * h, -static_cast<Real>(n)), tt::tolerance(1e-12));
  }
}

BOOST_AUTO_TEST_CASE(implicit_midpoint_conserves_quadratic_invariants) {
  // The midpoint rule conserves every quadratic invariant exactly when its equation is solved
  // exactly; the Newton iteration stops with an error below newton_tol (1 + |y|) per step, so
  // over n steps the drift is at most n newton_tol (1 + |y|) |grad I| (the linear oscillator's
  // first Newton iterate is exact: its drift is round-off, ~sqrt(n) eps).
  {
    const ordo::Problem p = ordo::make_problem("harmonic");  // E = (x^2 + v^2) / 2
    const std::int64_t n = 10000;
    const auto r = run("implicit-midpoint", *p.system, p.t0, p.y0, 1000.0, n);  // h = 0.1
    const Real drift = std::abs(r.state().squaredNorm() / p.y0.squaredNorm() - 1);
    BOOST_TEST_MESSAGE("harmonic, 10000 steps: relative energy drift " << drift);
    BOOST_TEST(drift <= 1e3 * eps);
  }
  {
    const ordo::Problem p = ordo::make_problem("kepler");  // L = q1 p2 - q2 p1
    auto momentum = [](const Vector& y) { return y[0] * y[3] - y[1] * y[2]; };
    const std::int64_t n = 20000;
    const auto r = run("implicit-midpoint", *p.system, p.t0, p.y0, 200.0, n);  // h = 0.01
    const Real drift = std::abs(momentum(r.state()) - momentum(p.y0));
    // |grad L| = |y| <= 2 sqrt 3 (e = 0.5); 1 + |y|_inf <= 1 + sqrt 3
    const Real bound = static_cast<Real>(n) * 1e-12 * (1 + std::sqrt(3.0)) * 2 * std::sqrt(3.0);
    BOOST_TEST_MESSAGE("kepler, 20000 steps: angular momentum drift " << drift << " (bound "
                                                                      << bound << ")");
    BOOST_TEST(drift <= bound);
    // and the energy, which the midpoint rule does not conserve, stays bounded (symplectic)
    const Real energy = 0.5 * r.state().tail(2).squaredNorm() - 1 / r.state().head(2).norm();
    BOOST_TEST(std::abs(energy + 0.5) <= 1e-3);
  }
}

BOOST_AUTO_TEST_CASE(linearly_implicit_euler_equals_implicit_euler_on_linear_problems) {
  // On y' = A y backward Euler's first Newton iterate, from y_n with the matrix at y_n, is
  // y_n + (I - h A)^{-1} h A y_n = (I - h A)^{-1} y_n: the step of implicit-euler-1 and the exact
  // backward Euler step. The second correction is round-off: a few ulps per step.
  for (const auto& [name, params] :
       {std::pair<std::string, ordo::ParamMap>{"harmonic", {}}, {"damped", {{"c", "0.5"}}}}) {
    const ordo::Problem p = ordo::make_problem(name, params);
    for (const auto& linsol : linsols) {
      const auto a =
          run("implicit-euler", *p.system, p.t0, p.y0, p.t_end, 200, with_linsol(linsol));
      const auto b =
          run("implicit-euler-1", *p.system, p.t0, p.y0, p.t_end, 200, with_linsol(linsol));
      const Real diff = (a.state() - b.state()).lpNorm<Eigen::Infinity>();
      BOOST_TEST(diff <= 200 * 8 * eps, name << " " << linsol << ": " << diff);
    }
  }
  const ComplexDecay sys({-3.0, 20.0});
  Vector y0(2);
  y0 << 1, 0.5;
  const auto a = run("implicit-euler", sys, 0, y0, 1, 50);
  const auto b = run("implicit-euler-1", sys, 0, y0, 1, 50);
  BOOST_TEST((a.state() - b.state()).lpNorm<Eigen::Infinity>() <= 50 * 8 * eps);
}

BOOST_AUTO_TEST_CASE(the_linear_solvers_agree_on_a_membrane) {
  // klu (6n x 6n), reduced-klu and reduced-cg (3n x 3n) solve the same Newton equations, each
  // to newton_tol (1 + |y|) per step: over 20 steps the runs agree to 20 x 2 x 1e-12 (1 + |y|)
  // at worst; 1e-9 leaves room.
  const ordo::Problem p = ordo::make_problem("membrane", {{"N", "8"}});
  const Real scale = 1 + p.y0.lpNorm<Eigen::Infinity>();
  for (const auto& method : implicit_methods) {
    std::vector<Vector> ends;
    for (const auto& linsol : linsols) {
      const auto r = run(method, *p.system, p.t0, p.y0, 0.1, 20, with_linsol(linsol));  // h 5e-3
      const auto& stepper = dynamic_cast<const ordo::NewtonStepper&>(r.stepper());
      BOOST_TEST(ordo::to_string(stepper.linsol()) == linsol);
      const ordo::IntegrationStats s = r.stats();
      BOOST_TEST(s.steps == 20);
      BOOST_TEST(s.jac_evals >= 20);
      BOOST_TEST(s.lin_setups >= 20);
      BOOST_TEST(s.matrix_nonzeros > 0);
      if (method == "implicit-euler-1") {
        BOOST_TEST(s.rhs_evals == 20);
        BOOST_TEST(s.lin_solves == 20);
        BOOST_TEST(s.jac_evals == 20);
      } else {
        // one f and one solve per Newton iteration, and one f without a solve per explicit stage
        // (TR-BDF2's first)
        const std::int64_t explicit_evals = method == "trbdf2" ? s.steps : 0;
        BOOST_TEST(s.rhs_evals == s.lin_solves + explicit_evals);
        BOOST_TEST(s.lin_solves >= 40);  // at least two iterations to see convergence
        BOOST_TEST(stepper.newton_iterations() == s.rhs_evals - explicit_evals);
      }
      if (linsol == "reduced-cg") {
        BOOST_TEST(s.lin_iters > 0);
      } else {
        BOOST_TEST(s.factorizations == s.lin_setups);
        BOOST_TEST(s.factor_nonzeros > 0);
        BOOST_TEST(s.lin_iters == 0);
      }
      ends.push_back(r.state());
    }
    for (std::size_t i = 1; i < ends.size(); ++i) {
      const Real diff = (ends[i] - ends[0]).lpNorm<Eigen::Infinity>();
      BOOST_TEST(diff <= 1e-9 * scale, method << " " << linsols[i] << " vs klu: " << diff);
    }
  }
}

BOOST_AUTO_TEST_CASE(stability_study_reports_them_stable_for_every_h) {
  // No eigenvalue limits h (prediction: no finite h_max, not "unstable for every h"); the
  // search doubles h up to one step over the whole span and stops there (measured_capped).
  for (const auto& [name, params] :
       {std::pair<std::string, ordo::ParamMap>{"stiff-decay", {}}, {"harmonic", {{"k", "1e4"}}}}) {
    const ordo::Problem p = ordo::make_problem(name, params);
    const auto r = ordo::study_stability(p, implicit_methods, ordo::StabilityOptions{});
    for (const auto& m : r.methods) {
      BOOST_TEST_CONTEXT(name << " " << m.method) {
        BOOST_TEST(!m.adaptive);
        BOOST_TEST(!m.predicted_h_max);
        BOOST_TEST(!m.unstable_for_every_h);
        BOOST_TEST(m.measured_capped);
        BOOST_REQUIRE(m.measured_h_max);
        BOOST_TEST(*m.measured_h_max == p.t_end - p.t0);
        BOOST_TEST(!m.ratio);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(newton_failure_is_a_solver_error) {
  const Riccati sys;
  Vector y0(1);
  y0 << 0.0;
  auto stepper = ordo::make_stepper("implicit-euler");
  stepper->init(sys);
  Vector y1(1);
  BOOST_CHECK_NO_THROW(stepper->step(sys, 0, 0.1, y0, y1));  // a root exists for h < 1/2
  BOOST_TEST(y1[0] == (1 - std::sqrt(1 - 4 * 0.01)) / (2 * 0.1), tt::tolerance(1e-12));
  try {
    stepper->step(sys, 0, 1.0, y0, y1);
    BOOST_FAIL("no exception");
  } catch (const ordo::SolverError& e) {
    const std::string what = e.what();
    BOOST_TEST_MESSAGE(what);
    BOOST_TEST(what.rfind("implicit-euler: Newton", 0) == 0u, what);
  }
}

/// The fixed-step run of run() with the Newton counters of its stepper.
const ordo::NewtonStepper& newton_of(const ordo::FixedStepIntegrator& integrator) {
  return dynamic_cast<const ordo::NewtonStepper&>(integrator.stepper());
}

BOOST_AUTO_TEST_CASE(newton_damping_converges_on_the_stiff_rope_and_membrane) {
  // rope N=40, k=1e7, c=1: the undamped iteration from z = 0 with the Jacobian at y0 diverged at
  // t ~ 0.43 for every h >= 2e-3 tried (2e-3, 2.5e-3, 2.8e-3, 3e-3, 3.6e-3, 4e-3, 4.5e-3, 5e-3;
  // the residual grew 100-fold within three iterations, fresh Jacobians or not). With the
  // predictor and the natural monotonicity test these run to t = 1, and the damping is what
  // does it (damped steps occur). The membrane N=16 failed at h = 0.05, 0.1, 0.25.
  const ordo::Problem rope = ordo::make_problem("rope", {{"N", "40"}, {"k", "1e7"}, {"c", "1"}});
  for (const Real h : {2e-3, 3e-3, 3.6e-3}) {
    const auto n = static_cast<std::int64_t>(std::llround(1.0 / h));
    BOOST_TEST_CONTEXT("rope, h = " << h) {
      std::unique_ptr<ordo::FixedStepIntegrator> integrator;
      BOOST_CHECK_NO_THROW(integrator = std::make_unique<ordo::FixedStepIntegrator>(
                               run("implicit-midpoint", *rope.system, 0, rope.y0, 1.0, n)));
      if (!integrator) continue;
      BOOST_TEST(integrator->state().allFinite());
      BOOST_TEST(newton_of(*integrator).newton_damped_steps() > 0);
    }
  }
  const ordo::Problem sheet = ordo::make_problem("membrane", {{"N", "16"}});
  for (const std::int64_t n : {20, 10, 4}) {  // h = 0.05, 0.1, 0.25
    BOOST_TEST_CONTEXT("membrane, n = " << n) {
      BOOST_CHECK_NO_THROW(run("implicit-midpoint", *sheet.system, 0, sheet.y0, 1.0, n));
    }
  }
}

BOOST_AUTO_TEST_CASE(predictor_and_damping_leave_easy_runs_unchanged) {
  // On an easy problem the full Newton steps contract: no step is damped, and the result is the
  // converged implicit solution. On the linear harmonic oscillator the midpoint rule is the
  // Cayley map (I - hA/2)^{-1} (I + hA/2), to the Newton tolerance (1e-12 relative per step,
  // 1000 steps: 1e-10). On kepler the predictor saves an iteration per step: 2 f evaluations
  // per step (measured 5001 for 2500 steps; 3 per step from z = 0).
  const ordo::Problem spring = ordo::make_problem("harmonic");
  const std::int64_t steps = 1000;
  const auto midpoint = run("implicit-midpoint", *spring.system, 0, spring.y0, 10.0, steps);
  const Real h = 10.0 / steps;
  Eigen::Matrix2d A;
  A << 0, 1, -1, 0;
  const Eigen::Matrix2d cayley = (Eigen::Matrix2d::Identity() - h / 2 * A).inverse() *
                                 (Eigen::Matrix2d::Identity() + h / 2 * A);
  Eigen::Vector2d y = spring.y0;
  for (std::int64_t i = 0; i < steps; ++i) y = cayley * y;
  BOOST_TEST((midpoint.state() - y).lpNorm<Eigen::Infinity>() < 1e-10);
  BOOST_TEST(newton_of(midpoint).newton_damped_steps() == 0);

  const ordo::Problem orbit = ordo::make_problem("kepler");
  for (const std::string& method : implicit_methods) {
    if (method == "implicit-euler-1") continue;  // no iteration
    const auto k = run(method, *orbit.system, 0, orbit.y0, 2.5, 2500);
    const ordo::NewtonStepper& newton = newton_of(k);
    BOOST_TEST(newton.newton_damped_steps() == 0, method);
    BOOST_TEST(newton.newton_backtracks() == 0, method);
    const int implicit_stages = method == "trbdf2" ? 2 : 1;
    BOOST_TEST(newton.newton_iterations() <= 2 * 2500 * implicit_stages + implicit_stages,
               method << ": " << newton.newton_iterations() << " iterations");
  }
}

BOOST_AUTO_TEST_CASE(bad_options_and_systems_are_input_errors) {
  BOOST_CHECK_THROW(ordo::ImplicitEuler(with_linsol("gmres")), ordo::InputError);
  BOOST_CHECK_THROW(ordo::parse_klu_ordering("metis"), ordo::OptionError);
  ordo::IntegratorOptions o;
  o.linsol = ordo::LinearSolver::band;
  BOOST_CHECK_THROW(ordo::ImplicitMidpoint{o}, ordo::OptionError);
  o = {};
  o.newton.tol = 0;
  BOOST_CHECK_THROW(ordo::LinearlyImplicitEuler{o}, ordo::InputError);
  const NoJacobian no_jacobian;
  BOOST_CHECK_THROW(ordo::make_stepper("implicit-euler")->init(no_jacobian), ordo::InputError);
  const ordo::Problem stiff = ordo::make_problem("stiff-decay");  // first order
  BOOST_CHECK_THROW(
      ordo::make_stepper("implicit-midpoint", with_linsol("reduced-klu"))->init(*stiff.system),
      ordo::InputError);
  auto stepper = ordo::make_stepper("implicit-euler");
  stepper->init(*stiff.system);
  BOOST_TEST(ordo::to_string(dynamic_cast<const ordo::NewtonStepper&>(*stepper).linsol()) ==
             "dense");  // default for n <= 16
  const ordo::Problem spring = ordo::make_problem("harmonic");
  stepper->init(*spring.system);
  BOOST_TEST(ordo::to_string(dynamic_cast<const ordo::NewtonStepper&>(*stepper).linsol()) ==
             "dense");
  const ordo::Problem sheet = ordo::make_problem("membrane", {{"N", "4"}});  // n = 96
  stepper->init(*sheet.system);
  BOOST_TEST(ordo::to_string(dynamic_cast<const ordo::NewtonStepper&>(*stepper).linsol()) ==
             "reduced-klu");
}

#ifdef ORDO_TEST_COUNT_MALLOC
BOOST_AUTO_TEST_CASE(step_does_not_allocate_after_the_first) {
  // The first step makes KLU's first factorisation (its symbolic analysis and numeric memory);
  // after that steps allocate nothing, with every linear solver (on the cloth, as
  // tests/unit/test_no_allocation.cpp checks the explicit methods); the Rosenbrock methods too.
  const ordo::Problem p = ordo::make_problem("cloth", {{"N", "6"}, {"drag", "0.1"}});
  std::vector<std::string> methods = implicit_methods;
  methods.insert(methods.end(), rosenbrock_methods.begin(), rosenbrock_methods.end());
  for (const auto& method : methods) {
    for (const auto& linsol : linsols) {
      auto stepper = ordo::make_stepper(method, with_linsol(linsol));
      stepper->init(*p.system);
      Vector y = p.y0, y_next(p.y0.size());
      stepper->step(*p.system, 0, 1e-3, y, y_next);
      y.swap(y_next);
      long calls = 0;
      {
        const ordo::test::MallocCount count;
        for (int i = 1; i <= 5; ++i) {
          stepper->step(*p.system, 1e-3 * i, 1e-3, y, y_next);
          y.swap(y_next);
        }
        calls = count.calls();
      }
      BOOST_TEST(calls == 0, method << " " << linsol << ": " << calls << " allocations in 5 steps");
    }
  }
}
#endif

BOOST_AUTO_TEST_SUITE_END()
