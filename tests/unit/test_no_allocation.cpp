// SPDX-License-Identifier: BSD-3-Clause
// No heap allocation in a step after init(), for every hand-written method, on a particle scene
// (so the scene's RHS is checked too). Counts calls to malloc by interposing it: the library is
// linked statically into this executable, so Eigen's aligned_malloc and operator new both land
// here. (EIGEN_RUNTIME_NO_MALLOC would only see code compiled with the macro, not the library.)
#define BOOST_TEST_MODULE no_allocation
#include "ordo/steppers/stepper_registry.hpp"

#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>
#include <cstddef>

#include "ordo/problems/problem.hpp"

extern "C" void* __libc_malloc(std::size_t);
namespace {
bool counting = false;
long allocations = 0;
}  // namespace
extern "C" void* malloc(std::size_t n) {
  if (counting) ++allocations;
  return __libc_malloc(n);
}

namespace bdata = boost::unit_test::data;

BOOST_AUTO_TEST_SUITE(no_allocation)

BOOST_DATA_TEST_CASE(step_does_not_allocate_after_init, bdata::make(ordo::stepper_names()),
                     method) {
  const ordo::Problem p = ordo::make_problem("cloth", {{"N", "6"}, {"drag", "0.1"}});
  auto stepper = ordo::make_stepper(method);
  stepper->init(*p.system);
  ordo::Vector y = p.y0, y_next(p.y0.size());
  allocations = 0;
  counting = true;
  for (int i = 0; i < 5; ++i) {
    stepper->step(*p.system, 1e-3 * i, 1e-3, y, y_next);
    y.swap(y_next);
  }
  counting = false;
  BOOST_TEST(allocations == 0, method << ": " << allocations << " allocations in 5 steps");
  // The counter works: an Eigen temporary allocates.
  counting = true;
  ordo::Vector probe = ordo::Vector::Ones(100);
  counting = false;
  BOOST_TEST(allocations >= 1);
  BOOST_TEST(probe.sum() == 100.0);
}

BOOST_AUTO_TEST_SUITE_END()
