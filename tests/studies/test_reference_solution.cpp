// SPDX-License-Identifier: BSD-3-Clause
// Reference solutions: exact, SUNDIALS with its 10x check, stored states, Richardson.
#define BOOST_TEST_MODULE reference_solution
#include "ordo/studies/reference_solution.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>

#include "ordo/core/errors.hpp"

using ordo::Real;
using ordo::Vector;
namespace tt = boost::test_tools;

BOOST_AUTO_TEST_CASE(sundials_reference_is_accurate_and_estimates_its_error) {
  const ordo::Problem p = ordo::make_problem("kepler");
  ordo::ReferenceOptions o;
  o.kind = ordo::ReferenceKind::sundials;
  const ordo::ReferenceSolution r = ordo::sundials_reference(p, o, {0.5, 1.25}, true);
  BOOST_TEST(r.times().size() == 3u);  // 0.5, 1.25 and t_end
  Vector y(4), exact(4);
  for (Real t : {0.5, 1.25, 2.5}) {
    BOOST_TEST(r.state(t, y));
    p.exact->exact(t, exact);
    BOOST_TEST((y - exact).cwiseAbs().maxCoeff() < 1e-9);
  }
  // the estimate (difference to the 10x run) is positive and bounds the real error
  r.state(2.5, y);
  const Real actual = (y - exact).cwiseAbs().maxCoeff();
  BOOST_TEST(r.accuracy().max > 0);
  BOOST_TEST(r.accuracy().max >= actual);
  BOOST_TEST(r.accuracy().max < 1e-8);
  BOOST_TEST(!r.state(1.0, y));  // not a stored time
  // the same on one thread
  const ordo::ReferenceSolution serial = ordo::sundials_reference(p, o, {0.5, 1.25}, false);
  BOOST_TEST(serial.states().back() == r.states().back());
  BOOST_TEST(serial.accuracy().max == r.accuracy().max);
}

BOOST_AUTO_TEST_CASE(sundials_reference_rejects_fixed_step_methods) {
  const ordo::Problem p = ordo::make_problem("harmonic");
  ordo::ReferenceOptions o;
  o.kind = ordo::ReferenceKind::sundials;
  o.method = "rk4";
  BOOST_CHECK_THROW(ordo::sundials_reference(p, o, {}), ordo::InputError);
}

BOOST_AUTO_TEST_CASE(stored_states_match_times_within_round_off) {
  Vector a(1), b(1);
  a << 1;
  b << 2;
  const auto r =
      ordo::ReferenceSolution::from_states(ordo::ReferenceKind::file, "test", {0.3, 0.1}, {b, a});
  BOOST_TEST(r.times().front() == 0.1);  // sorted
  Vector y(1);
  BOOST_TEST(r.state(0.1 + 1e-15, y));
  BOOST_TEST(y[0] == 1);
  BOOST_TEST(r.state(3 * 0.1, y));  // 0.30000000000000004
  BOOST_TEST(y[0] == 2);
  BOOST_TEST(!r.state(0.2, y));
  BOOST_TEST(!r.is_exact());
}

BOOST_AUTO_TEST_CASE(analytic_reference_needs_an_exact_solution) {
  BOOST_CHECK_THROW(ordo::ReferenceSolution::analytic(ordo::make_problem("rope", {{"N", "3"}})),
                    ordo::InputError);
  const auto r = ordo::ReferenceSolution::analytic(ordo::make_problem("harmonic"));
  Vector y(2);
  BOOST_TEST(r.state(0.7, y));
  BOOST_TEST(y[0] == std::cos(0.7), tt::tolerance(1e-15));
  BOOST_TEST(r.accuracy().max == 0);
}

BOOST_AUTO_TEST_CASE(richardson_order_uses_the_actual_steps) {
  // errors C h^p with p = 3 at steps that are not a geometric sequence
  const Real p = 3, c = 2.5, h0 = 0.1, h1 = 0.07, h2 = 0.02;
  const Real d01 = c * (std::pow(h0, p) - std::pow(h1, p));
  const Real d12 = c * (std::pow(h1, p) - std::pow(h2, p));
  BOOST_TEST(ordo::richardson_order(h0, h1, h2, d01, d12) == p, tt::tolerance(1e-9));
  // constant ratio r: p = log(d01/d12)/log(r), with r = 3 (not a halving)
  const Real q = 2, e0 = std::pow(0.09, q), e1 = std::pow(0.03, q), e2 = std::pow(0.01, q);
  BOOST_TEST(ordo::richardson_order(0.09, 0.03, 0.01, e0 - e1, e1 - e2) ==
                 std::log((e0 - e1) / (e1 - e2)) / std::log(3.0),
             tt::tolerance(1e-9));
  BOOST_TEST(std::isnan(ordo::richardson_order(0.1, 0.05, 0.025, 1.0, 2.0)));  // not converging
  BOOST_TEST(std::isnan(ordo::richardson_order(0.1, 0.05, 0.025, 0.0, 1.0)));
}

BOOST_AUTO_TEST_CASE(richardson_extrapolation_removes_the_leading_term) {
  Vector exact(2), coarse(2), fine(2), dir(2);
  exact << 1.0, -2.0;
  dir << 0.3, 0.7;
  const Real p = 4, hc = 0.2, hf = 0.08;
  coarse = exact + dir * std::pow(hc, p);
  fine = exact + dir * std::pow(hf, p);
  const Vector ext = ordo::richardson_extrapolate(coarse, fine, hc, hf, p);
  BOOST_TEST((ext - exact).cwiseAbs().maxCoeff() < 1e-15);
}
