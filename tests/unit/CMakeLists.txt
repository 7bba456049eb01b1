# SPDX-License-Identifier: BSD-3-Clause
ordo_add_test(FOLDER unit SOURCE test_butcher_tableau.cpp)
ordo_add_test(FOLDER unit SOURCE test_steppers.cpp)
ordo_add_test(FOLDER unit SOURCE test_integrators.cpp)
ordo_add_test(FOLDER unit SOURCE test_registry.cpp)
ordo_add_test(FOLDER unit SOURCE test_run.cpp)
ordo_add_test(FOLDER unit SOURCE test_newton_system.cpp)
if(NOT ORDO_SANITIZE)  # counts malloc calls by interposing malloc, which the sanitizers own
  ordo_add_test(FOLDER unit SOURCE test_no_allocation.cpp)
endif()
ordo_add_test(FOLDER unit SOURCE test_implicit_steppers.cpp)
if(NOT ORDO_SANITIZE)  # the allocation check interposes malloc (as test_no_allocation does)
  target_compile_definitions(unit_test_implicit_steppers PRIVATE ORDO_TEST_COUNT_MALLOC=1)
endif()
