# SPDX-License-Identifier: BSD-3-Clause
# ordo_add_test(): one Boost.Test executable per test_<unit>.cpp, registered as <folder>.<unit>
# with a label and a timeout; used by tests/ and validation/.
add_library(ordo_test_support INTERFACE)
target_include_directories(ordo_test_support INTERFACE ${PROJECT_SOURCE_DIR}/tests/support)

# The tests' precompiled header. Every test is one file that parses Boost.Test, Eigen and ordo's
# headers before its own code; one header precompiled once per build (10 s of CPU), reused by
# every test (REUSE_FROM), parses them once: the 63 tests of tests/ build in 321 s of CPU instead
# of 391 in Release with GCC 12, and about 8% faster under ASan (measured, .ci/run). CMake
# compiles with -Winvalid-pch: with ORDO_WERROR a test whose flags GCC finds incompatible with
# the header's fails to build instead of silently parsing everything again.
# Its contents: Boost.Test but for unit_test_suite.hpp and unit_test.hpp, whose last lines define
# main() when BOOST_TEST_MAIN is set (they stay in each test, after its BOOST_TEST_MODULE), the
# Eigen modules the tests use, and the ordo headers that five or more tests include (with what
# they include: 25 of the 57), named as <ordo/...> so the header's text is the same in every
# checkout (ccache). Not every public header: a test's own class may share a name with one that
# its test does not include (tests/sundials/test_vector_tolerances.cpp has a Robertson and
# `using namespace ordo`, problems/builtin.hpp an ordo::Robertson). Not the test support
# headers: malloc_counter.hpp replaces malloc in the few tests that include it.
# BOOST_TEST_MAIN is defined for every test: boost/test/detail/config.hpp derives it from
# BOOST_TEST_MODULE, but inside the precompiled header it is read before the test's own
# `#define BOOST_TEST_MODULE`. Every test defines BOOST_TEST_MODULE (its master suite's name).
# Turn off with -DORDO_TEST_PCH=OFF (to check that each test includes what it uses, say).
option(ORDO_TEST_PCH "Compile the tests with one precompiled header (Boost.Test, Eigen, ordo)" ON)

# ordo_test_flags(<target> [LIBS...]): what every test target is compiled and linked with.
function(ordo_test_flags target)
  target_link_libraries(${target} PRIVATE ordo::ordo ordo_test_support Boost::unit_test_framework
                                          ordo_warnings ${ARGN})
  target_compile_definitions(${target} PRIVATE BOOST_TEST_MAIN)
  # GCC 12 reports a false -Wrestrict inside Boost.Test's data-driven test names (GCC bug 105329)
  target_compile_options(${target} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
  # and, after the precompiled header, false -Wstringop-overflow and -Warray-bounds of the same
  # family at -O3, inside libstdc++'s char_traits.h (a memcpy "bound between 2^63 and 2^64", a
  # "pointer overflow between offset [2, 2^63 - 1]") inlined into std::string's insert and
  # concatenation: seen in data-driven names and `"..." + std::string(...)` of three tests that
  # compile clean without it, and liable to move to any test. Off for the tests alone; the
  # library and the tool keep them, and so do the tests with -DORDO_TEST_PCH=OFF.
  if(ORDO_TEST_PCH)
    target_compile_options(${target} PRIVATE
                           $<$<CXX_COMPILER_ID:GNU>:-Wno-stringop-overflow -Wno-array-bounds>)
  endif()
  # ccache caches a compile that uses a precompiled header only with this sloppiness (its
  # manual, "Precompiled headers"; CMake passes the header with -include, and ccache 4.7 adds
  # -fpch-preprocess to its preprocessor run itself, as its log shows). Set for these targets
  # alone, through the environment: CI's cache has no configuration file. Checked: a test's
  # object compiled again is a direct hit.
  if(ORDO_TEST_PCH AND CMAKE_CXX_COMPILER_LAUNCHER MATCHES "ccache")
    set(sloppiness CCACHE_SLOPPINESS=pch_defines,time_macros)
    set_target_properties(${target} PROPERTIES CXX_COMPILER_LAUNCHER
      "${CMAKE_COMMAND};-E;env;${sloppiness};${CMAKE_CXX_COMPILER_LAUNCHER}")
  endif()
endfunction()

if(ORDO_TEST_PCH)
  # The header's host: an object library with one empty file and the tests' flags.
  set(pch_host_source ${CMAKE_CURRENT_BINARY_DIR}/ordo_test_pch.cpp)
  file(CONFIGURE OUTPUT ${pch_host_source}
       CONTENT "// Host of the tests' precompiled header (cmake/OrdoTest.cmake).\n")
  add_library(ordo_test_pch OBJECT ${pch_host_source})
  ordo_test_flags(ordo_test_pch)
  target_precompile_headers(ordo_test_pch PRIVATE
    <boost/test/test_tools.hpp> <boost/test/framework.hpp> <boost/test/tree/auto_registration.hpp>
    <boost/test/tree/test_case_template.hpp> <boost/test/tree/global_fixture.hpp>
    <boost/test/data/test_case.hpp> <boost/test/data/monomorphic.hpp>
    <Eigen/Dense> <Eigen/Sparse> <Eigen/Eigenvalues>
    <ordo/problems/problem.hpp> <ordo/methods/registry.hpp> <ordo/core/errors.hpp>
    <ordo/integrate/fixed_step_integrator.hpp> <ordo/integrate/run.hpp>
    <ordo/scenes/builders.hpp> <ordo/scenes/mass_spring.hpp>
    <ordo/studies/convergence.hpp> <ordo/studies/reference_solution.hpp>
    <ordo/studies/stability.hpp> <ordo/studies/work_precision.hpp>
    <ordo/sundials/arkode_integrator.hpp> <ordo/sundials/cvode_integrator.hpp>)
endif()

# ordo_add_test(FOLDER <label> SOURCE <test_x.cpp> [TIMEOUT s] [LIBS ...])
function(ordo_add_test)
  cmake_parse_arguments(arg "" "FOLDER;SOURCE;TIMEOUT" "LIBS" ${ARGN})
  get_filename_component(stem ${arg_SOURCE} NAME_WE)
  string(REGEX REPLACE "^test_" "" unit ${stem})
  set(target ${arg_FOLDER}_${stem})
  add_executable(${target} ${arg_SOURCE})
  ordo_test_flags(${target} ${arg_LIBS})
  if(ORDO_TEST_PCH)
    target_precompile_headers(${target} REUSE_FROM ordo_test_pch)
  endif()
  if(NOT arg_TIMEOUT)
    set(arg_TIMEOUT 120)
  endif()
  add_test(NAME ${arg_FOLDER}.${unit} COMMAND ${target} --report_level=short --color_output=no)
  set_tests_properties(${arg_FOLDER}.${unit} PROPERTIES LABELS ${arg_FOLDER} TIMEOUT ${arg_TIMEOUT})
endfunction()
