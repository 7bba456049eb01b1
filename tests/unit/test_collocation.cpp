// SPDX-License-Identifier: BSD-3-Clause
// The collocation methods (radau5, radau5-fixed, gauss2, gauss4, gauss6): their tableaux and the
// transformation against Hairer and Wanner's closed forms, observed orders on two problems with
// exact solutions, R(z) against one step, the complex Newton solves against a dense complex
// reference, conservation of quadratic invariants by the Gauss methods, radau5 on a very stiff
// problem at large steps, and the adaptive radau5's error against its tolerance.
#define BOOST_TEST_MODULE collocation
#include "ordo/steppers/collocation.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fixed_step_error.hpp"
#include "ordo/core/errors.hpp"
#include "ordo/integrate/fixed_step_integrator.hpp"
#include "ordo/linear/newton_system.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/studies/stability.hpp"

#ifdef ORDO_TEST_COUNT_MALLOC
#include "malloc_counter.hpp"
#endif

using ordo::Complex;
using ordo::Real;
using ordo::Vector;

namespace {

constexpr Real eps = std::numeric_limits<Real>::epsilon();

struct Method {
  std::string name;
  int order;
};
const std::vector<Method> fixed_methods = {
    {"radau5-fixed", 5}, {"gauss2", 2}, {"gauss4", 4}, {"gauss6", 6}};

using ordo::test::fixed_step_error;

/// J = df/dy as a dense matrix: from jacobian(), or [[0, I], [K, C]] from the acceleration
/// Jacobian of a second-order system.
ordo::DenseMatrix dense_jacobian(const ordo::OdeSystem& sys, Real t, const Vector& y) {
  const ordo::Index n = sys.size();
  if (sys.has_acceleration_jacobian()) {
    ordo::SparseMatrix K, C;
    sys.acceleration_jacobian_pattern(K, C);
    sys.acceleration_jacobian(t, y, K, C);
    const ordo::Index m = n / 2;
    ordo::DenseMatrix J = ordo::DenseMatrix::Zero(n, n);
    J.topRightCorner(m, m).setIdentity();
    J.bottomLeftCorner(m, m) = ordo::DenseMatrix(K);
    J.bottomRightCorner(m, m) = ordo::DenseMatrix(C);
    return J;
  }
  ordo::SparseMatrix J;
  sys.jacobian_pattern(J);
  sys.jacobian(t, y, J);
  return ordo::DenseMatrix(J);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(collocation)

BOOST_AUTO_TEST_CASE(tableaux_and_transformation_match_hairer_wanner) {
  // Radau IIA (HW II Table IV.5.6) from its nodes, and the constants of RADAU5's code: the real
  // eigenvalue of A^{-1} u1 = 3.6378..., the pair 2.6811 +- 3.0504 i, and the estimate's
  // dd = (-(13 + 7 sqrt 6)/3, (-13 + 7 sqrt 6)/3, -1/3). The coefficients come out of 3x3 solves
  // whose condition is below 1e2: 1e-13 absolute.
  const Real r6 = std::sqrt(6.0);
  const auto& radau = ordo::radau_iia_3_5();
  BOOST_TEST(std::abs(radau.A(0, 0) - (88 - 7 * r6) / 360) < 1e-13);
  BOOST_TEST(std::abs(radau.A(0, 1) - (296 - 169 * r6) / 1800) < 1e-13);
  BOOST_TEST(std::abs(radau.A(0, 2) - (-2 + 3 * r6) / 225) < 1e-13);
  BOOST_TEST(std::abs(radau.A(1, 0) - (296 + 169 * r6) / 1800) < 1e-13);
  BOOST_TEST(std::abs(radau.b[0] - (16 - r6) / 36) < 1e-13);
  BOOST_TEST(std::abs(radau.b[2] - 1.0 / 9) < 1e-13);
  const ordo::CollocationStepper s(radau, "radau5-fixed");
  const auto& L = s.transformed_inverse();
  BOOST_TEST(std::abs(L(0, 0) - 3.637834252744496) < 1e-12);
  BOOST_TEST(std::abs(L(1, 1) - 2.681082873627752) < 1e-12);
  BOOST_TEST(std::abs(std::abs(L(2, 1)) - 3.050430199247411) < 1e-12);
  BOOST_TEST(std::abs(L(1, 2) + L(2, 1)) < 1e-12);  // [[alpha, -beta], [beta, alpha]]
  BOOST_TEST(std::abs(L(2, 2) - L(1, 1)) < 1e-12);
  BOOST_TEST(std::abs(L(0, 1)) + std::abs(L(0, 2)) + std::abs(L(1, 0)) + std::abs(L(2, 0)) < 1e-12);
  const Vector& dd = s.estimate_weights();
  BOOST_REQUIRE(dd.size() == 3);
  BOOST_TEST(std::abs(dd[0] + (13 + 7 * r6) / 3) < 1e-11);
  BOOST_TEST(std::abs(dd[1] - (-13 + 7 * r6) / 3) < 1e-11);
  BOOST_TEST(std::abs(dd[2] + 1.0 / 3) < 1e-11);
  // Gauss 4 (HW I Table II.7.4): a11 = 1/4, a12 = 1/4 - sqrt(3)/6, b = (1/2, 1/2)
  const auto& g4 = ordo::gauss_legendre_2_4();
  BOOST_TEST(std::abs(g4.A(0, 0) - 0.25) < 1e-14);
  BOOST_TEST(std::abs(g4.A(0, 1) - (0.25 - std::sqrt(3.0) / 6)) < 1e-14);
  BOOST_TEST(std::abs(g4.b[1] - 0.5) < 1e-14);
  // Gauss 6: b = (5/18, 4/9, 5/18), a11 = 5/36
  const auto& g6 = ordo::gauss_legendre_3_6();
  BOOST_TEST(std::abs(g6.b[0] - 5.0 / 18) < 1e-13);
  BOOST_TEST(std::abs(g6.b[1] - 4.0 / 9) < 1e-13);
  BOOST_TEST(std::abs(g6.A(0, 0) - 5.0 / 36) < 1e-13);
}

BOOST_AUTO_TEST_CASE(observed_orders_on_kepler_and_damped) {
  // Global error C h^p (1 + O(h)): log(e(n) / e(2n)) / log 2 of the finest pair of grids whose
  // errors are both above 1e-10 (round-off, ~n eps |y| for n <= 5120, below 1 % of them), within
  // 0.15 of p (issue 17's acceptance).
  for (const auto& [name, p] : fixed_methods) {
    for (const char* problem_name : {"kepler", "damped"}) {
      const ordo::Problem problem = ordo::make_problem(problem_name);
      Real observed = 0, previous = 0;
      for (std::int64_t n = 10; n <= 2560; n *= 2) {
        const Real e = fixed_step_error(name, problem, n);
        if (previous > 1e-10 && e > 1e-10) observed = std::log(previous / e) / std::log(2.0);
        previous = e;
      }
      BOOST_TEST(std::abs(observed - p) < 0.15,
                 name << " on " << problem_name << ": observed order " << observed);
    }
  }
}

BOOST_AUTO_TEST_CASE(one_step_on_linear_decay_is_r_of_z) {
  // On y' = lambda y one step multiplies y0 by R(z): Newton's first iterate is exact on a
  // linear problem, so the step equals R(z) to round-off of the transformed solves (the
  // condition of T, ~1e2, times a few ulps of |R|), here 1e-12 relative to max(1, |R|).
  class Decay final : public ordo::OdeSystem {
   public:
    explicit Decay(Real l) : l_(l) {}
    ordo::Index size() const override { return 1; }
    std::string_view name() const override { return "decay"; }
    void rhs(Real, ordo::ConstVectorRef y, ordo::VectorRef f) const override { f = l_ * y; }
    bool has_jacobian() const override { return true; }
    void jacobian_pattern(ordo::SparseMatrix& J) const override {
      J.resize(1, 1);
      J.insert(0, 0) = 1;
      J.makeCompressed();
    }
    void jacobian(Real, ordo::ConstVectorRef, ordo::SparseMatrix& J) const override {
      J.coeffRef(0, 0) = l_;
    }

   private:
    Real l_;
  };
  for (const auto& m : fixed_methods) {
    for (const Real z : {-0.5, -3.0, -1e3, -1e6, 0.4}) {
      const Decay sys(z / 0.1);
      auto stepper = ordo::make_stepper(m.name);
      stepper->init(sys);
      Vector y(1), y1(1);
      y << 1;
      stepper->step(sys, 0, 0.1, y, y1);
      const Complex r = stepper->stability_function(Complex(z, 0));
      BOOST_TEST(std::abs(y1[0] - r.real()) <= 1e-12 * std::max<Real>(1, std::abs(r)),
                 m.name << " z = " << z << ": " << y1[0] << " vs " << r);
    }
    // A-stability: |R| <= 1 on the imaginary axis (= 1 for Gauss) and far into the left plane
    const auto s = ordo::make_stepper(m.name);
    for (const Complex z : {Complex(0, 3), Complex(-1e8, 1), Complex(-2, 40)})
      BOOST_TEST(std::abs(s->stability_function(z)) <= 1 + 1e-14, m.name << " z = " << z);
  }
  // Radau IIA is L-stable, R(-inf) = 0; Gauss has |R(iy)| = 1 (HW II sec. IV.3, IV.5)
  BOOST_TEST(std::abs(ordo::make_stepper("radau5-fixed")->stability_function({-1e12, 0})) < 1e-10);
  BOOST_TEST(std::abs(std::abs(ordo::make_stepper("gauss6")->stability_function({0, 7})) - 1) <
             1e-13);
}

BOOST_AUTO_TEST_CASE(a_stable_along_every_ray_and_accurate_near_zero) {
  // A-stable (HW II Thm. IV.5.3 for Gauss and Radau IIA): no exit from |R| <= 1 along any ray of
  // the closed left half-plane, the imaginary axis included (|R(iy)| = 1 for Gauss, decided by
  // dahlquist_stable within 16 eps: R's polynomials keep N(z) = D(-z) exactly). Near 0,
  // R(z) - 1 = z + z^2/2 + O(z^3) to a few ulps of |z| (no cancellation).
  for (const auto& m : fixed_methods) {
    const auto s = ordo::make_stepper(m.name);
    for (const Complex u : {Complex(-1, 0), Complex(0, 1), Complex(-1, 1), Complex(-1e-3, 1)})
      BOOST_TEST(std::isinf(ordo::ray_limit(*s, u)), m.name << " along " << u);
    BOOST_TEST(ordo::dahlquist_stable(*s, {0, 1e12}));
    BOOST_TEST(!ordo::dahlquist_stable(*s, {0.1, 0}));
    for (const Complex z : {Complex(1e-10, 0), Complex(-3e-9, 2e-9), Complex(0, 1e-12)})
      BOOST_TEST(
          std::abs(s->stability_increment(z) - (z + z * z / Real(2))) <= 4 * eps * std::abs(z),
          m.name << " z = " << z);
  }
}

BOOST_AUTO_TEST_CASE(complex_solves_match_a_dense_complex_reference) {
  // (I - g J) x = r with complex g and r, by every linear solver, against Eigen's complex LU of
  // the dense matrix built independently from the system's Jacobian: the relative residual
  // |(I - g J) x - r| / |r| is a few ulps times the condition of I - g J (|g| |J| <= 1e2 here),
  // so 1e-12.
  struct Case {
    ordo::Problem problem;
    std::vector<ordo::LinearSolver> solvers;
  };
  using L = ordo::LinearSolver;
  std::vector<Case> cases;
  cases.push_back({ordo::make_problem("rope", {{"N", "5"}}),
                   {L::dense, L::klu, L::reduced_klu, L::reduced_cg}});
  Vector y_rob(3);
  y_rob << 0.9, 3e-5, 0.1;
  cases.push_back({ordo::Problem{}, {L::dense, L::klu}});
  const ordo::Problem robertson = ordo::make_problem("robertson");
  for (const Case& c : cases) {
    const bool rope = c.problem.system != nullptr;
    const ordo::OdeSystem& sys = rope ? *c.problem.system : *robertson.system;
    const Vector y = rope ? c.problem.y0 : y_rob;
    const ordo::Index n = sys.size();
    const Complex g = rope ? Complex(2e-3, 1.5e-3) : Complex(1e-5, 2e-5);
    const Eigen::MatrixXcd M =
        Eigen::MatrixXcd::Identity(n, n) - g * dense_jacobian(sys, 0, y).cast<Complex>();
    ordo::ComplexVector r(n);
    for (ordo::Index i = 0; i < n; ++i) r[i] = Complex(std::sin(1.0 + i), std::cos(2.0 * i));
    const ordo::ComplexVector reference = M.partialPivLu().solve(r);
    for (const L solver : c.solvers) {
      ordo::NewtonSystem newton(sys, solver);
      BOOST_REQUIRE(newton.setup(0, y, 0.01));  // a real matrix too: the two must not interfere
      BOOST_REQUIRE(newton.setup_complex(0, y, g, true));
      ordo::ComplexVector x(n);
      newton.solve_complex(r, x);
      const Real residual = (M * x - r).norm() / r.norm();
      BOOST_TEST(residual < 1e-12, sys.name()
                                       << " " << ordo::to_string(solver) << ": " << residual);
      BOOST_TEST((x - reference).norm() <= 1e-10 * reference.norm());
      BOOST_TEST(newton.stats().complex_solves == 1);
      BOOST_TEST(newton.stats().complex_setups == 1);
      BOOST_TEST(newton.stats().jac_evals == 1);  // the complex setup reused the Jacobian
    }
  }
}

BOOST_AUTO_TEST_CASE(gauss_methods_conserve_quadratic_invariants) {
  // Gauss collocation conserves every quadratic invariant exactly (HLW GNI Thm. IV.2.2): the
  // oscillator's energy x^2 + v^2 (k = m = 1) and Kepler's angular momentum q1 p2 - q2 p1, up to
  // the Newton tolerance and round-off per step: newton.tol = 1e-12 (1 + |y|), so after n steps
  // |drift| <= n * 1e-12 * 4 (|y| <= 3), taken as n * 5e-12.
  for (const char* method : {"gauss2", "gauss4", "gauss6"}) {
    const ordo::Problem harmonic = ordo::make_problem("harmonic");
    const std::int64_t n = 1000;  // h = 0.5 (h w = 0.5), 1000 steps
    ordo::FixedStepIntegrator a(ordo::make_stepper(method), 0.5);
    a.init(*harmonic.system, 0, harmonic.y0);
    a.advance_to(0.5 * n);
    const Real e0 = harmonic.y0.squaredNorm();
    BOOST_TEST(std::abs(a.state().squaredNorm() - e0) <= n * 5e-12, method);
    const ordo::Problem kepler = ordo::make_problem("kepler");
    const auto momentum = [](const Vector& y) { return y[0] * y[3] - y[1] * y[2]; };
    ordo::FixedStepIntegrator b(ordo::make_stepper(method), kepler.t_end / 200);
    b.init(*kepler.system, 0, kepler.y0);
    b.advance_to(kepler.t_end);
    BOOST_TEST(std::abs(momentum(b.state()) - momentum(kepler.y0)) <= 200 * 5e-12, method);
  }
}

BOOST_AUTO_TEST_CASE(radau5_on_very_stiff_decay_at_large_steps) {
  // stiff-decay, lambda = -1e6, h = 0.1 (h lambda = -1e5): L-stable and stiffly accurate, the
  // step follows the slow solution cos t; the error of a stiff Prothero-Robinson component is
  // O(h^{q+1} / |h lambda|) with stage order q = 3 (HW II sec. IV.15): 1e-4 / 1e5 ~ 1e-9.
  const ordo::Problem p = ordo::make_problem("stiff-decay", {{"lambda", "-1e6"}});
  ordo::FixedStepIntegrator integrator(ordo::make_stepper("radau5-fixed"), 0.1);
  integrator.init(*p.system, p.t0, p.y0);
  integrator.advance_to(p.t_end);
  BOOST_TEST(std::abs(integrator.state()[0] - std::cos(p.t_end)) < 1e-8);
  // the Gauss methods are A- but not L-stable (R(-inf) = (-1)^s): bounded, not damped
  ordo::FixedStepIntegrator g(ordo::make_stepper("gauss4"), 0.1);
  g.init(*p.system, p.t0, p.y0);
  g.advance_to(p.t_end);
  BOOST_TEST(std::abs(g.state()[0]) <= 2);
}

BOOST_AUTO_TEST_CASE(radau5_error_estimate_is_of_order_four) {
  // The embedded method of HW II (8.16) has order 3: its local error, and so the estimate
  // (I - h gamma0 J)^{-1} (y^_1 - y_1) for a non-stiff problem, is C h^4 + O(h^5). On kepler from
  // t = 0, halving h from 0.04 to 0.02 divides it by 2^4: log2 of the ratio within 0.3 of 4 (the
  // O(h^5) term is h / (2.5 e period) ~ 5 % here). The first step uses the filtered variant
  // (8.20), a step continuing the first the plain (8.19); both are checked.
  const ordo::Problem p = ordo::make_problem("kepler");
  const ordo::Index n = p.system->size();
  const auto estimates = [&](Real h) {
    ordo::CollocationStepper s(ordo::radau_iia_3_5(), "radau5");
    s.init(*p.system);
    Vector f0(n), y1(n), y2(n), f_next(n), e1(n), e2(n);
    p.system->rhs(0, p.y0, f0);
    s.step_with_error(*p.system, 0, h, p.y0, f0, y1, f_next, e1);
    p.system->rhs(h, y1, f0);
    s.step_with_error(*p.system, h, h, y1, f0, y2, f_next, e2);
    return std::pair<Real, Real>{e1.norm(), e2.norm()};
  };
  const auto [first_h, second_h] = estimates(0.04);
  const auto [first_h2, second_h2] = estimates(0.02);
  BOOST_TEST(std::abs(std::log2(first_h / first_h2) - 4) < 0.3, first_h << " " << first_h2);
  BOOST_TEST(std::abs(std::log2(second_h / second_h2) - 4) < 0.3, second_h << " " << second_h2);
}

BOOST_AUTO_TEST_CASE(interpolant_is_the_collocation_polynomial) {
  // interpolate(theta) is u(t0 + theta h): u(t0) = y0, u(t0 + h) = y1 (collocation methods), and
  // inside the step u - y(t) = O(h^{s+1}): on harmonic (y = (cos t, -sin t)) halving h divides
  // the error at theta = 0.3 by 2^{s+1}, within 0.3 (the next term is O(h) smaller).
  const ordo::Problem p = ordo::make_problem("harmonic");
  for (const auto& [name, order] : fixed_methods) {
    Real previous = 0;
    for (const Real h : {0.2, 0.1}) {
      auto stepper = ordo::make_stepper(name);
      auto& s = dynamic_cast<ordo::CollocationStepper&>(*stepper);
      s.init(*p.system);
      Vector y1(2), u(2);
      s.step(*p.system, 0, h, p.y0, y1);
      s.interpolate(0, u);
      BOOST_TEST((u - p.y0).norm() <= 4 * eps);
      s.interpolate(1, u);
      BOOST_TEST((u - y1).norm() <= 1e-13);  // y1 = y0 + sum d_j Z_j vs the polynomial at 1
      s.interpolate(0.3, u);
      const Real e = std::hypot(u[0] - std::cos(0.3 * h), u[1] + std::sin(0.3 * h));
      if (previous > 0) {
        BOOST_TEST(std::abs(std::log2(previous / e) - (s.stages() + 1)) < 0.3,
                   name << ": " << previous << " -> " << e);
      }
      previous = e;
    }
  }
}

/// radau5 through make_integrator() with rtol and atol = 1e-3 rtol (unless atol is given).
std::unique_ptr<ordo::Integrator> radau5(Real rtol, Real atol = 0) {
  ordo::IntegratorOptions o;
  o.rtol = rtol;
  o.atol = atol > 0 ? atol : 1e-3 * rtol;
  return ordo::make_integrator("radau5", o);
}

BOOST_AUTO_TEST_CASE(radau5_adaptive_error_follows_the_tolerance) {
  // The controller keeps the estimate, O(h^4), near tol: h ~ tol^(1/4), and the global error of
  // the fifth-order solution ~ h^5 ~ tol^(5/4). The log-log slope of error against rtol over
  // 1e-4 .. 1e-10 is then between 1 and 5/4, checked in [0.9, 1.4]; each error within
  // [1e-4, 10] rtol (the error constant of kepler relative to the estimate's: measured down to
  // 8e-4 rtol at rtol 1e-10 since the first Newton iteration is no longer accepted on a
  // near-zero inherited contraction, collocation.cpp).
  const ordo::Problem p = ordo::make_problem("kepler");
  std::vector<Real> log_tol, log_err;
  for (const Real rtol : {1e-4, 1e-6, 1e-8, 1e-10}) {
    auto integrator = radau5(rtol);
    integrator->init(*p.system, p.t0, p.y0);
    integrator->advance_to(p.t_end);
    Vector exact(p.y0.size());
    p.exact->exact(p.t_end, exact);
    const Real e = ordo::measure_error(p, integrator->state(), exact);
    BOOST_TEST(e <= 10 * rtol, "rtol " << rtol << ": error " << e);
    BOOST_TEST(e >= 1e-4 * rtol, "rtol " << rtol << ": error " << e);
    log_tol.push_back(std::log(rtol));
    log_err.push_back(std::log(e));
  }
  const Real slope = (log_err.back() - log_err.front()) / (log_tol.back() - log_tol.front());
  BOOST_TEST(slope >= 0.9);
  BOOST_TEST(slope <= 1.4);
}

BOOST_AUTO_TEST_CASE(radau5_solves_robertson_at_every_tolerance) {
  // The built-in robertson (HW II sec. IV.10), with its atol (1e-10, 1e-14, 1e-10), over [0, 40]
  // and on to its t_end = 1e5. Reference at t = 40 from HW II's tables (RADAU5 at tol 1e-14):
  // y = (0.7158270687193941, 9.185534764557e-6, 0.2841637457458413). At each rtol in 1e-4 ..
  // 1e-10 the relative error of each component is below 20 rtol + 1e-10 (the reference's
  // digits); sum y_i = 1 is a linear invariant every Runge-Kutta method keeps, here up to
  // Newton's and the solves' round-off: 1e-12 over the run.
  const ordo::Problem p = ordo::make_problem("robertson");
  const Vector reference =
      (Vector(3) << 0.7158270687193941, 9.185534764557e-6, 0.2841637457458413).finished();
  for (const Real rtol : {1e-4, 1e-6, 1e-8, 1e-10}) {
    ordo::IntegratorOptions o;
    o.rtol = rtol;
    o.atol = rtol;
    if (p.default_atol.size() > 0) o.atol_components = p.default_atol;
    auto integrator = ordo::make_integrator("radau5", o);
    integrator->init(*p.system, p.t0, p.y0);
    integrator->advance_to(40);
    const Real relative =
        (integrator->state() - reference).cwiseQuotient(reference).lpNorm<Eigen::Infinity>();
    BOOST_TEST(relative <= 20 * rtol + 1e-10, "rtol " << rtol << ": relative error " << relative);
    integrator->advance_to(p.t_end);
    BOOST_TEST(std::abs(integrator->state().sum() - 1) <= 1e-12);
    BOOST_TEST(integrator->stats().steps < 5000, "rtol " << rtol);
  }
}

#ifdef ORDO_TEST_COUNT_MALLOC
BOOST_AUTO_TEST_CASE(step_does_not_allocate_after_the_first) {
  // The first step makes KLU's first real and complex factorisations; after that fixed and
  // adaptive steps allocate nothing, with every linear solver (on the cloth, as
  // test_implicit_steppers.cpp checks the other implicit methods).
  const ordo::Problem p = ordo::make_problem("cloth", {{"N", "6"}, {"drag", "0.1"}});
  for (const auto& method : fixed_methods) {
    for (const char* linsol : {"dense", "klu", "reduced-klu", "reduced-cg"}) {
      ordo::IntegratorOptions o;
      o.linsol = ordo::parse_linear_solver(linsol);
      auto stepper = ordo::make_stepper(method.name, o);
      stepper->init(*p.system);
      const ordo::Index n = p.y0.size();
      Vector y = p.y0, y_next(n), f0(n), f_next(n), error(n);
      stepper->step(*p.system, 0, 1e-3, y, y_next);
      y.swap(y_next);
      long calls = 0;
      {
        const ordo::test::MallocCount count;
        for (int i = 1; i <= 5; ++i) {
          if (stepper->error_order() > 0) {
            p.system->rhs(1e-3 * i, y, f0);
            stepper->step_with_error(*p.system, 1e-3 * i, 1e-3, y, f0, y_next, f_next, error);
          } else {
            stepper->step(*p.system, 1e-3 * i, 1e-3, y, y_next);
          }
          y.swap(y_next);
        }
        calls = count.calls();
      }
      BOOST_TEST(calls == 0, method.name << " " << linsol << ": " << calls << " allocations");
    }
  }
}
#endif

BOOST_AUTO_TEST_SUITE_END()
