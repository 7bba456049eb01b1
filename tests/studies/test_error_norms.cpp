// SPDX-License-Identifier: BSD-3-Clause
// Error measures of convergence studies: max, WRMS, particle position, names.
#define BOOST_TEST_MODULE error_norms
#include "ordo/studies/error_norms.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>

#include "ordo/core/errors.hpp"

using ordo::Real;
using ordo::Vector;

BOOST_AUTO_TEST_CASE(max_and_wrms_norms_follow_their_formulas) {
  Vector y(2), r(2);
  y << 1.5, -2.0;
  r << 1.0, -1.0;
  BOOST_TEST(ordo::max_norm_error(y, r) == 1.0);
  // weights 1 / (1 + |r_i|) = 1/2: sqrt(((0.5/2)^2 + (1/2)^2) / 2)
  BOOST_TEST(ordo::wrms_error(y, r) == std::sqrt((0.0625 + 0.25) / 2),
             boost::test_tools::tolerance(1e-15));
  BOOST_TEST(ordo::wrms_error(y, r, 0, 1) == std::sqrt((0.25 + 1.0) / 2),
             boost::test_tools::tolerance(1e-15));
}

BOOST_AUTO_TEST_CASE(final_errors_include_position_only_for_scenes) {
  const ordo::Problem kepler = ordo::make_problem("kepler");
  const Vector y = kepler.y0 + Vector::Constant(4, 1e-3);
  const ordo::ErrorMeasures m = ordo::final_errors(kepler, y, kepler.y0);
  BOOST_TEST(m.max == 1e-3, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(std::isnan(m.position));
  BOOST_TEST(std::isnan(m.max_times));
  BOOST_TEST((ordo::default_norm(kepler) == ordo::ErrorNorm::max));

  const ordo::Problem rope = ordo::make_problem("rope", {{"N", "3"}});
  Vector z = rope.y0;
  z[0] += 3e-3;  // x of the first free particle
  z[1] += 4e-3;
  z[7] += 1.0;  // a velocity: not a position error
  const ordo::ErrorMeasures s = ordo::final_errors(rope, z, rope.y0);
  BOOST_TEST(s.position == 5e-3, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(s.max == 1.0);
  BOOST_TEST((ordo::default_norm(rope) == ordo::ErrorNorm::position));
  BOOST_TEST(s.get(ordo::ErrorNorm::position) == s.position);
}

BOOST_AUTO_TEST_CASE(norm_names_round_trip_and_bad_names_name_the_field) {
  for (auto n : {ordo::ErrorNorm::max, ordo::ErrorNorm::wrms, ordo::ErrorNorm::max_times,
                 ordo::ErrorNorm::position})
    BOOST_TEST((ordo::parse_error_norm(ordo::to_string(n)) == n));
  try {
    ordo::parse_error_norm("l2");
    BOOST_FAIL("no error");
  } catch (const ordo::OptionError& e) {
    BOOST_TEST(e.field() == "norm");
    BOOST_TEST(e.message() == "must be max, wrms, max-times or position (got l2)");
  }
}
