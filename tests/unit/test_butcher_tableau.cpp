// SPDX-License-Identifier: BSD-3-Clause
// The tableaux satisfy their order conditions, and the check rejects tableaux that do not; a
// diagonal is accepted in a diagonally implicit tableau only; R(z) with a diagonal.
#define BOOST_TEST_MODULE butcher_tableau
#include "ordo/steppers/butcher_tableau.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <complex>
#include <limits>

BOOST_AUTO_TEST_SUITE(butcher_tableau)

BOOST_AUTO_TEST_CASE(every_tableau_satisfies_its_order_conditions) {
  for (const auto& list : {ordo::tableaux(), ordo::dirk_tableaux()}) {
    for (const auto* t : list) {
      std::string why;
      BOOST_TEST(t->validate(&why), t->name << ": " << why);
    }
  }
  for (const auto* t : ordo::tableaux()) BOOST_TEST(!t->diagonally_implicit, t->name);
  for (const auto* t : ordo::dirk_tableaux()) BOOST_TEST(t->diagonally_implicit, t->name);
  BOOST_TEST(ordo::euler_1_1().order == 1);
  BOOST_TEST(ordo::midpoint_2_2().order == 2);
  BOOST_TEST(ordo::rk4_4_4().order == 4);
  BOOST_TEST(ordo::rk4_4_4().stages() == 4);
}

BOOST_AUTO_TEST_CASE(validate_rejects_an_overclaimed_order) {
  ordo::ButcherTableau t = ordo::midpoint_2_2();
  t.order = 3;  // the midpoint rule fails sum b_i c_i^2 = 1/3
  std::string why;
  BOOST_TEST(!t.validate(&why));
  BOOST_TEST(why.find("c_i^2 = 1/3") != std::string::npos, why);
}

BOOST_AUTO_TEST_CASE(validate_rejects_a_broken_row_sum) {
  ordo::ButcherTableau t = ordo::rk4_4_4();
  t.c(1) = 0.4;
  std::string why;
  BOOST_TEST(!t.validate(&why));
  BOOST_TEST(why.find("row-sum") != std::string::npos, why);
}

BOOST_AUTO_TEST_CASE(a_diagonal_is_accepted_in_a_dirk_only) {
  ordo::ButcherTableau t = ordo::trbdf2_3_2();
  BOOST_TEST(t.stiffly_accurate());
  BOOST_TEST(!ordo::rk4_4_4().stiffly_accurate());
  std::string why;
  t.diagonally_implicit = false;  // TR-BDF2 claimed explicit: its diagonal is rejected
  BOOST_TEST(!t.validate(&why));
  BOOST_TEST(why.find("not strictly lower triangular") != std::string::npos, why);
  t = ordo::trbdf2_3_2();
  t.A(0, 1) = 0.1;  // above the diagonal: not a DIRK (the row sum is fixed so only this fails)
  t.c(0) = 0.1;
  BOOST_TEST(!t.validate(&why));
  BOOST_TEST(why.find("A is not lower triangular") != std::string::npos, why);
  t = ordo::trbdf2_3_2();
  t.order = 3;  // the order conditions still apply: sum b_i c_i^2 = sqrt 2 - 1, not 1/3
  BOOST_TEST(!t.validate(&why));
  BOOST_TEST(why.find("c_i^2 = 1/3") != std::string::npos, why);
}

BOOST_AUTO_TEST_CASE(stability_increment_with_a_diagonal) {
  // Backward Euler as a one-stage DIRK: R - 1 = z / (1 - z); and TR-BDF2 is L-stable,
  // R(z) = (1 + (sqrt 2 - 1) z) / (1 - d z)^2 -> 0 as z -> -inf.
  using C = std::complex<double>;
  constexpr double eps = std::numeric_limits<double>::epsilon();
  ordo::ButcherTableau be;
  be.name = "backward_euler_1_1";
  be.order = 1;
  be.A = Eigen::MatrixXd::Ones(1, 1);
  be.b = ordo::Vector::Ones(1);
  be.c = ordo::Vector::Ones(1);
  be.diagonally_implicit = true;
  BOOST_TEST(be.validate());
  for (const C z : {C(-0.5, 0), C(-3, 4), C(0, 100), C(1e-12, 0)})
    BOOST_TEST(std::abs(ordo::butcher_stability_increment(be, z) - z / (1.0 - z)) <=
                   4 * eps * std::abs(z / (1.0 - z)),
               "z = " << z);
  const double r_inf = std::abs(1.0 + ordo::butcher_stability_increment(ordo::trbdf2_3_2(), -1e8));
  BOOST_TEST(r_inf < 1e-7, r_inf);
}

BOOST_AUTO_TEST_SUITE_END()
