// SPDX-License-Identifier: BSD-3-Clause
// SphSystem's contract: rhs(), energy() and dissipation_rates() allocate nothing after the first
// call (its workspace and cell list are sized by then), counting malloc calls
// (tests/support/malloc_counter.hpp; not built under the sanitizers, which own malloc).
#define BOOST_TEST_MODULE sph_no_allocation
#include "ordo/scenes/sph.hpp"

#include <boost/test/unit_test.hpp>
#include <cmath>

#include "ordo/problems/problem.hpp"

#include "malloc_counter.hpp"

BOOST_AUTO_TEST_CASE(evaluations_do_not_allocate_after_the_first) {
  const ordo::Problem p = ordo::make_problem("dam-break", {{"n", "8"}});
  ordo::Vector y = p.y0, f(p.y0.size()), power(1);
  y.tail(y.size() / 2).setConstant(0.3);  // moving: the viscosity's branch runs too
  p.system->rhs(0, y, f);
  long calls = 0;
  ordo::Real sum = 0;
  {
    const ordo::test::MallocCount count;
    for (int i = 0; i < 3; ++i) {
      y.head(y.size() / 2).array() += 1e-4;  // move the particles: a fresh neighbour search
      p.system->rhs(0, y, f);
      sum += p.system->energy(0, y);
      p.system->dissipation_rates(0, y, power);
      sum += power[0];
    }
    calls = count.calls();
  }
  BOOST_TEST(calls == 0, calls << " allocations in 3 rounds");
  BOOST_TEST(std::isfinite(sum));
  BOOST_TEST(power[0] > 0.0);
}
