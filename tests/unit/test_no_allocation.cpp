// SPDX-License-Identifier: BSD-3-Clause
// No heap allocation in a step after init(), for every hand-written method, on a particle scene
// (so the scene's RHS is checked too), counting malloc calls (tests/support/malloc_counter.hpp).
#define BOOST_TEST_MODULE no_allocation
#include "ordo/methods/registry.hpp"

#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>
#include <cstddef>
#include <string>
#include <vector>

#include "ordo/problems/problem.hpp"

#include "malloc_counter.hpp"

namespace bdata = boost::unit_test::data;

namespace {
/// The hand-written fixed-step explicit methods, the scene-only ones (xpbd) included.
std::vector<std::string> explicit_methods() {
  std::vector<std::string> names = ordo::stepper_names();
  for (const auto& info : ordo::methods())
    if (info.needs_distance_constraints) names.push_back(info.name);
  return names;
}
}  // namespace

BOOST_AUTO_TEST_SUITE(no_allocation)

BOOST_DATA_TEST_CASE(step_does_not_allocate_after_init, bdata::make(explicit_methods()), method) {
  const ordo::Problem p = ordo::make_problem("cloth", {{"N", "6"}, {"drag", "0.1"}});
  auto stepper = ordo::make_stepper(method);
  stepper->init(*p.system);
  ordo::Vector y = p.y0, y_next(p.y0.size());
  long calls = 0;
  {
    const ordo::test::MallocCount count;
    for (int i = 0; i < 5; ++i) {
      stepper->step(*p.system, 1e-3 * i, 1e-3, y, y_next);
      y.swap(y_next);
    }
    calls = count.calls();
  }
  BOOST_TEST(calls == 0, method << ": " << calls << " allocations in 5 steps");
  // The counter works: an Eigen temporary allocates.
  ordo::Vector probe;
  {
    const ordo::test::MallocCount count;
    probe = ordo::Vector::Ones(100);
    calls = count.calls();
  }
  BOOST_TEST(calls >= 1);
  BOOST_TEST(probe.sum() == 100.0);
}

BOOST_AUTO_TEST_CASE(grain_rhs_does_not_allocate_after_the_first_call) {
  // The contact search (CellList) is rebuilt on every call into the system's workspace, which
  // grows only on the first call at a size: later calls, with other contacts, allocate nothing.
  const ordo::Problem p = ordo::make_problem("grain-pile", {{"N", "50"}, {"drag", "0.1"}});
  ordo::Vector y = p.y0, ydot(p.y0.size());
  p.system->rhs(0, y, ydot);
  long calls = 0;
  {
    const ordo::test::MallocCount count;
    for (int i = 0; i < 5; ++i) {
      y.head(p.y0.size() / 2) *= 0.95;  // the lattice shrinks: more pair contacts each time
      p.system->rhs(0, y, ydot);
    }
    calls = count.calls();
  }
  BOOST_TEST(calls == 0, calls << " allocations in 5 grain RHS calls");
  BOOST_TEST(ydot.allFinite());
}

BOOST_AUTO_TEST_SUITE_END()
