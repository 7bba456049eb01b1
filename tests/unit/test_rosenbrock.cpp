// SPDX-License-Identifier: BSD-3-Clause
// The Rosenbrock methods (ros34pw2, rodas4 on the generic Rosenbrock stepper): their tables'
// order conditions and published nodes, R(z) against one step on y' = lambda y, global orders
// at fixed step on two problems, the linear solvers' agreement, and the robertson problem.
#define BOOST_TEST_MODULE rosenbrock
#include "ordo/steppers/rosenbrock.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "fixed_step_error.hpp"
#include "ordo/integrate/fixed_step_integrator.hpp"
#include "ordo/integrate/integrator.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/builtin.hpp"
#include "ordo/problems/problem.hpp"
#include "test_systems.hpp"

using ordo::Real;
using ordo::Vector;
namespace tt = boost::test_tools;

namespace {

const std::vector<std::string> methods = {"ros34pw2-fixed", "rodas4-fixed"};
const int orders[] = {3, 4};

using ordo::test::fixed_step_error;

}  // namespace

BOOST_AUTO_TEST_SUITE(rosenbrock)

BOOST_AUTO_TEST_CASE(tables_meet_their_order_conditions) {
  for (const ordo::RosenbrockTableau* t : {&ordo::ros34pw2_tableau(), &ordo::rodas4_tableau()}) {
    std::string why;
    BOOST_TEST(t->validate(&why), why);
  }
  BOOST_TEST(ordo::ros34pw2_tableau().order == 3);
  BOOST_TEST(ordo::rodas4_tableau().order == 4);
  BOOST_TEST(ordo::rodas4_tableau().stages() == 6);
  // A perturbed weight breaks the first condition it enters.
  ordo::RosenbrockTableau broken = ordo::rodas4_tableau();
  broken.b[1] += 1e-9;
  std::string why;
  BOOST_TEST(!broken.validate(&why));
  BOOST_TEST(why.find("sum b = 1") != std::string::npos, why);
}

BOOST_AUTO_TEST_CASE(rodas4_back_transform_gives_hairers_nodes) {
  // rodas.f states the nodes alpha_i (C2, C3, C4, 1, 1) and the f_t weights gamma_i (D1..D4,
  // 0, 0) besides the a_ij, c_ij it is built from: an independent check of the conversion.
  const ordo::RosenbrockCoefficients c = ordo::transformed(ordo::rodas4_tableau());
  const Real alpha[] = {0, 0.386, 0.21, 0.63, 1, 1};
  const Real gamma[] = {0.25, -0.1043, 0.1035, -0.0362, 0, 0};
  for (int i = 0; i < 6; ++i) {
    BOOST_TEST(c.alpha_sum[i] == alpha[i], tt::tolerance(1e-13));
    BOOST_TEST(std::abs(c.gamma_sum[i] - gamma[i]) < 1e-13, "gamma_" << i);
  }
}

BOOST_AUTO_TEST_CASE(one_step_on_linear_decay_multiplies_by_r_of_z) {
  // On a linear autonomous system the Rosenbrock step is exact linear algebra: y1 = R(z) y0 to
  // round-off of the 2x2 solves (1e-13 relative). Both methods are L-stable: |R(-1e12)| ~ 0.
  for (const std::string& method : methods) {
    for (const std::complex<Real> z : {std::complex<Real>(-0.5, 0), std::complex<Real>(-3, 2),
                                       std::complex<Real>(0, 5), std::complex<Real>(-1e3, 1)}) {
      auto stepper = ordo::make_stepper(method);
      const std::complex<Real> y1 = ordo::test::one_step_factor(*stepper, z, 0.1);
      const std::complex<Real> r = stepper->stability_function(z);
      BOOST_TEST(std::abs(y1 - r) < 1e-13 * (1 + std::abs(r)), method << " at z = " << z);
      BOOST_TEST(std::abs(r) <= 1 + 1e-14, method << " A-stable at z = " << z);
    }
    BOOST_TEST(std::abs(ordo::make_stepper(method)->stability_function(-1e12)) < 1e-6);
  }
}

BOOST_AUTO_TEST_CASE(global_orders_on_kepler_and_damped) {
  // Global error C h^p + O(h^{p+1}): the observed order log(e(h)/e(h/2)) / log 2 is within 0.15
  // of p at step counts where the next term is below ~10 % (measured: ros34pw2 3.04 and 3.02,
  // rodas4 3.91 and 3.99). stiff-decay is left out: RODAS4 is not built for the
  // Prothero-Robinson problem and shows order reduction there (Steinebach's RODAS4P is).
  for (std::size_t i = 0; i < methods.size(); ++i) {
    for (const auto& [name, n] :
         {std::pair<std::string, std::int64_t>{"kepler", 400}, {"damped", 100}}) {
      const ordo::Problem p = ordo::make_problem(name);
      const Real e1 = fixed_step_error(methods[i], p, n),
                 e2 = fixed_step_error(methods[i], p, 2 * n);
      const Real observed = std::log(e1 / e2) / std::log(2.0);
      BOOST_TEST(std::abs(observed - orders[i]) < 0.15,
                 methods[i] << " on " << name << ": observed order " << observed);
    }
  }
}

BOOST_AUTO_TEST_CASE(non_autonomous_term_keeps_the_order) {
  // stiff-decay at lambda = -10 (not stiff) is forced through cos t: without the f_t term the
  // methods would be first order. ros34pw2's observed order: 2.96.
  const ordo::Problem p = ordo::make_problem("stiff-decay", {{"lambda", "-10"}});
  const Real observed = std::log(fixed_step_error("ros34pw2-fixed", p, 50) /
                                 fixed_step_error("ros34pw2-fixed", p, 100)) /
                        std::log(2.0);
  BOOST_TEST(std::abs(observed - 3) < 0.15, "observed order " << observed);
}

BOOST_AUTO_TEST_CASE(linear_solvers_agree) {
  // dense, klu and (on a second-order system) the reduced solvers solve the same matrix
  // I - h gamma J: the states agree to the round-off of the direct solves (1e-13 over 100 steps
  // of a state of size 1) and to reduced-cg's tolerance, 0.1 newton.tol (1 + |y|) per solve
  // (1e-10 after 100 steps of 6 solves).
  const ordo::Problem damped = ordo::make_problem("damped");
  const auto final_state = [&](const std::string& method, const char* linsol) {
    ordo::IntegratorOptions o;
    o.linsol = ordo::parse_linear_solver(linsol);
    ordo::FixedStepIntegrator integrator(ordo::make_stepper(method, o), damped.t_end / 100);
    integrator.init(*damped.system, damped.t0, damped.y0);
    integrator.advance_to(damped.t_end);
    return Vector(integrator.state());
  };
  for (const std::string& method : methods) {
    const Vector dense = final_state(method, "dense");
    for (const char* linsol : {"klu", "reduced-klu", "reduced-cg"}) {
      const Real tol = std::string(linsol) == "reduced-cg" ? 1e-10 : 1e-13;
      BOOST_TEST((final_state(method, linsol) - dense).lpNorm<Eigen::Infinity>() < tol,
                 method << " with " << linsol);
    }
  }
}

/// A system whose Jacobian is wrong by a factor: f of the inner system, J = scale df/dy.
class ScaledJacobian final : public ordo::OdeSystem {
 public:
  ScaledJacobian(const ordo::OdeSystem& inner, Real scale) : inner_(inner), scale_(scale) {}
  ordo::Index size() const override { return inner_.size(); }
  std::string_view name() const override { return "scaled-jacobian"; }
  void rhs(Real t, ordo::ConstVectorRef y, ordo::VectorRef ydot) const override {
    inner_.rhs(t, y, ydot);
  }
  bool has_jacobian() const override { return true; }
  void jacobian_pattern(ordo::SparseMatrix& J) const override { inner_.jacobian_pattern(J); }
  void jacobian(Real t, ordo::ConstVectorRef y, ordo::SparseMatrix& J) const override {
    inner_.jacobian(t, y, J);
    J *= scale_;
  }

 private:
  const ordo::OdeSystem& inner_;
  Real scale_;
};

BOOST_AUTO_TEST_CASE(ros34pw2_is_a_w_method_and_rodas4_is_not) {
  // A W-method keeps its order with any matrix W in place of J (Rang and Angermann 2005): with
  // J/2 on kepler ros34pw2's observed order stays within 0.15 of 3 (measured 2.99). rodas4,
  // built on the exact Jacobian, is first order with W != J: the second-order W condition
  // sum_i b_i alpha_i = 1/2 does not hold for it (0.468; only sum b (alpha + Gamma) does), so
  // its observed order is 1.03; checked below 1.5.
  const ordo::Problem p = ordo::make_problem("kepler");
  const ScaledJacobian wrong(*p.system, 0.5);
  Vector exact(p.y0.size());
  p.exact->exact(p.t_end, exact);
  const auto error = [&](const std::string& method, std::int64_t n) {
    ordo::FixedStepIntegrator integrator(ordo::make_stepper(method),
                                         (p.t_end - p.t0) / static_cast<Real>(n));
    integrator.init(wrong, p.t0, p.y0);
    integrator.advance_to(p.t_end);
    return (integrator.state() - exact).lpNorm<Eigen::Infinity>();
  };
  const auto order = [&](const std::string& method) {
    return std::log(error(method, 400) / error(method, 800)) / std::log(2.0);
  };
  const Real w = order("ros34pw2-fixed"), r = order("rodas4-fixed");
  BOOST_TEST_MESSAGE("with J/2: ros34pw2 order " << w << ", rodas4 order " << r);
  BOOST_TEST(std::abs(w - 3) < 0.15, "ros34pw2 with J/2: observed order " << w);
  BOOST_TEST(r < 1.5, "rodas4 with J/2: observed order " << r);
}

/// The final state and counters of an adaptive run of method on p at rtol (atol: the problem's
/// recommendation, else atol = rtol).
struct AdaptiveRun {
  Vector y;
  ordo::IntegrationStats stats;
};
AdaptiveRun adaptive(const std::string& method, const ordo::Problem& p, Real rtol) {
  ordo::IntegratorOptions o;
  o.rtol = rtol;
  o.atol = rtol;
  if (p.default_atol.size() > 0) o.atol_components = p.default_atol;
  auto integrator = ordo::make_integrator(method, o);
  integrator->init(*p.system, p.t0, p.y0);
  integrator->advance_to(p.t_end);
  return {integrator->state(), integrator->stats()};
}

BOOST_AUTO_TEST_CASE(adaptive_error_is_proportional_to_tolerance) {
  // With rtol = atol = tol the global error of a controlled run is about C tol: measured
  // C = 0.13-0.35 (rodas4) and 2-4.7 (ros34pw2) over tol = 1e-4 .. 1e-9 on kepler and damped,
  // slopes d log(error) / d log(tol) 0.94-1.0. Checked: error <= 10 tol at 1e-6 and 1e-9, and
  // the slope between them within [0.85, 1.15].
  for (const char* method : {"rodas4", "ros34pw2"}) {
    for (const char* name : {"kepler", "damped"}) {
      const ordo::Problem p = ordo::make_problem(name);
      Vector exact(p.y0.size());
      p.exact->exact(p.t_end, exact);
      const Real e6 = ordo::measure_error(p, adaptive(method, p, 1e-6).y, exact);
      const Real e9 = ordo::measure_error(p, adaptive(method, p, 1e-9).y, exact);
      BOOST_TEST_CONTEXT(method << " on " << name << ": errors " << e6 << ", " << e9) {
        BOOST_TEST(e6 <= 10 * 1e-6);
        BOOST_TEST(e9 <= 10 * 1e-9);
        const Real slope = std::log(e6 / e9) / std::log(1e3);
        BOOST_TEST((slope >= 0.85 && slope <= 1.15), "slope " << slope);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(robertson_to_1e5_at_every_tolerance) {
  // Reference: cvode-bdf at rtol 1e-12, atol 1e-22 (an independent method; at t = 1e11 the same
  // settings agree with the reference of the Test Set for IVP Solvers, y1 = 2.083340149701255e-8,
  // y2 = 8.333360770334713e-14, to 7e-11 relative). Measured relative errors per component:
  // rodas4 1e-7, 1.4e-9, 9e-11, 3.6e-11 at rtol 1e-4, 1e-6, 1e-8, 1e-10 (the last is the
  // reference's own accuracy), ros34pw2 4.2e-5, 6.1e-7, 1.2e-8, 2.8e-9. Checked: relative error
  // <= 10 rtol (rodas4), 50 rtol (ros34pw2), plus 1e-9 for the reference. The mass y1 + y2 + y3
  // is a linear invariant (e^T f = 0, so e^T J = 0 and e^T f_t = 0): every stage keeps it, to
  // round-off (measured drift <= 1.3e-14).
  const ordo::Problem p = ordo::make_problem("robertson");
  ordo::IntegratorOptions o;
  o.rtol = 1e-12;
  o.atol = 1e-22;
  auto cvode = ordo::make_integrator("cvode-bdf", o);
  cvode->init(*p.system, p.t0, p.y0);
  cvode->advance_to(p.t_end);
  const Vector ref = cvode->state();
  for (const auto& [method, factor] :
       {std::pair<std::string, Real>{"rodas4", 10}, {"ros34pw2", 50}}) {
    for (const Real rtol : {1e-4, 1e-6, 1e-8, 1e-10}) {
      const AdaptiveRun run = adaptive(method, p, rtol);
      const Real relative = (run.y - ref).cwiseQuotient(ref).lpNorm<Eigen::Infinity>();
      BOOST_TEST(relative <= factor * rtol + 1e-9, method << " at rtol " << rtol
                                                          << ": relative error " << relative << ", "
                                                          << run.stats.steps << " steps");
      BOOST_TEST(std::abs(ordo::Robertson::total_mass(run.y) - 1) < 1e-13);
      // A rejected step is retried from the same (t, y) with the same Jacobian.
      BOOST_TEST(run.stats.jac_evals == run.stats.steps, method << " at rtol " << rtol);
    }
  }
}

BOOST_AUTO_TEST_SUITE_END()
