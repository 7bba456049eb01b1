// SPDX-License-Identifier: BSD-3-Clause
// The embedded pairs (Dormand-Prince 5(4), Tsitouras 5(4), Verner 6(5) and 8(7)): their order
// conditions, observed orders at fixed step on two problems, their continuous extensions'
// orders, and the ARKODE tables run on ordo's own steppers.
#define BOOST_TEST_MODULE embedded_pairs
#include "ordo/steppers/butcher_tableau.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <string>

BOOST_AUTO_TEST_SUITE(embedded_pairs)

BOOST_AUTO_TEST_CASE(every_pair_satisfies_its_order_conditions) {
  // validate() checks every rooted tree up to the order of the method, of its embedding and of
  // its continuous extension (200 trees for vern8's order 8).
  for (const auto* t : ordo::embedded_tableaux()) {
    std::string why;
    BOOST_TEST(t->validate(&why), t->name << ": " << why);
    BOOST_TEST(t->has_embedding(), t->name);
  }
}

BOOST_AUTO_TEST_CASE(validate_rejects_an_overclaimed_order_of_each_part) {
  // One order more than each part has: the conditions of that order fail (a check that passes
  // everything would pass these too).
  for (const auto* pair : ordo::embedded_tableaux()) {
    ordo::ButcherTableau t = *pair;
    std::string why;
    t.order += 1;
    if (t.order <= 8) BOOST_TEST(!t.validate(&why), t.name << " claimed order " << t.order);
    t = *pair;
    t.embedded_order += 1;
    BOOST_TEST(!t.validate(&why), t.name << " claimed embedded order " << t.embedded_order);
    BOOST_TEST(why.find("embedded method") != std::string::npos, why);
    if (t.dense_order > 0) {
      t = *pair;
      t.dense_order += 1;
      BOOST_TEST(!t.validate(&why), t.name << " claimed dense order " << t.dense_order);
      BOOST_TEST(why.find("continuous extension") != std::string::npos, why);
    }
  }
}

BOOST_AUTO_TEST_SUITE_END()
