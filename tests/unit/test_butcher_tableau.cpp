// SPDX-License-Identifier: BSD-3-Clause
// The tableaux satisfy their order conditions, and the check rejects tableaux that do not.
#define BOOST_TEST_MODULE butcher_tableau
#include "ordo/steppers/butcher_tableau.hpp"

#include <boost/test/unit_test.hpp>

BOOST_AUTO_TEST_SUITE(butcher_tableau)

BOOST_AUTO_TEST_CASE(every_tableau_satisfies_its_order_conditions) {
  for (const auto* t : ordo::tableaux()) {
    std::string why;
    BOOST_TEST(t->validate(&why), t->name << ": " << why);
  }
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

BOOST_AUTO_TEST_SUITE_END()
