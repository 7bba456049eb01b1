# SPDX-License-Identifier: BSD-3-Clause
# ordo_add_test(): one Boost.Test executable per test_<unit>.cpp, registered as <folder>.<unit>
# with a label and a timeout; used by tests/ and validation/.
add_library(ordo_test_support INTERFACE)
target_include_directories(ordo_test_support INTERFACE ${PROJECT_SOURCE_DIR}/tests/support)

# ordo_add_test(FOLDER <label> SOURCE <test_x.cpp> [TIMEOUT s] [LIBS ...])
function(ordo_add_test)
  cmake_parse_arguments(arg "" "FOLDER;SOURCE;TIMEOUT" "LIBS" ${ARGN})
  get_filename_component(stem ${arg_SOURCE} NAME_WE)
  string(REGEX REPLACE "^test_" "" unit ${stem})
  set(target ${arg_FOLDER}_${stem})
  add_executable(${target} ${arg_SOURCE})
  target_link_libraries(${target} PRIVATE ordo::ordo ordo_test_support Boost::unit_test_framework
                                          ordo_warnings ${arg_LIBS})
  # GCC 12 reports a false -Wrestrict inside Boost.Test's data-driven test names (GCC bug 105329)
  target_compile_options(${target} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
  if(NOT arg_TIMEOUT)
    set(arg_TIMEOUT 120)
  endif()
  add_test(NAME ${arg_FOLDER}.${unit} COMMAND ${target} --report_level=short --color_output=no)
  set_tests_properties(${arg_FOLDER}.${unit} PROPERTIES LABELS ${arg_FOLDER} TIMEOUT ${arg_TIMEOUT})
endfunction()

