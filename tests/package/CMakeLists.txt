# SPDX-License-Identifier: BSD-3-Clause
# Consumer tests: a project outside the tree that links ordo::ordo, once through the installed
# package (find_package) and once through add_subdirectory. Each builds and runs a user-written
# RHS integrated with rk4 and cvode-bdf: the example docs/examples/user_rhs/. package.scene_file
# builds docs/examples/scene_file/, a consumer of the scene-file API (toml++ at link time).
set(prefix ${CMAKE_BINARY_DIR}/package-prefix)
add_test(NAME package.install
  COMMAND ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix ${prefix} --config $<CONFIG>)
set_tests_properties(package.install PROPERTIES FIXTURES_SETUP ordo_installed LABELS package)

add_test(NAME package.find_package
  COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test
    ${PROJECT_SOURCE_DIR}/docs/examples/user_rhs ${CMAKE_CURRENT_BINARY_DIR}/user_rhs
    --build-generator ${CMAKE_GENERATOR}
    --build-options -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
    --test-command user_rhs)
set_tests_properties(package.find_package PROPERTIES FIXTURES_REQUIRED ordo_installed
                     LABELS package TIMEOUT 600)

add_test(NAME package.scene_file
  COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test
    ${PROJECT_SOURCE_DIR}/docs/examples/scene_file ${CMAKE_CURRENT_BINARY_DIR}/scene_file
    --build-generator ${CMAKE_GENERATOR}
    --build-options -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
    --test-command scene_file)
set_tests_properties(package.scene_file PROPERTIES FIXTURES_REQUIRED ordo_installed
                     LABELS package TIMEOUT 600)

# The consumer compiles ordo's library again (64 files, about 240 s on one core). With this
# build's compiler launcher (ccache: scripts/dev.sh, CI) and warning options it passes the
# compiler the same flags, so ccache returns the main build's objects: preprocessor-mode hits,
# since only the generated include folder differs and ccache leaves -I out of that hash. Run by
# build_and_run.cmake rather than ctest --build-and-test, whose locale settings ccache hashes
# (see there). The configure, the subproject logic, the compile of user_rhs, the link and the
# run are checked as before; what is not repeated is compiling the same files with the same
# flags. Measured on a clean clone: 242 s without ccache (CI log, loaded machine), 34 s with it
# (62 of the 64 files hit; the two that include the generated ordo/version.hpp, whose path is
# in their preprocessed text, and user_rhs.cpp compile). A high COST starts it first on a clean
# build, where ctest has no timings yet, instead of last and alone (without ccache that alone
# takes pass 1's ctest from 335 to 261 s, by list scheduling of CI's measured test times).
set(consumer_options -DORDO_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DCMAKE_BUILD_TYPE=Release
                     -DORDO_WERROR=${ORDO_WERROR})
if(CMAKE_CXX_COMPILER_LAUNCHER)
  list(APPEND consumer_options "-DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}")
endif()
add_test(NAME package.add_subdirectory
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/add_subdirectory
          -DBINARY=${CMAKE_CURRENT_BINARY_DIR}/add_subdirectory "-DGENERATOR=${CMAKE_GENERATOR}"
          -DRUN=user_rhs -P ${CMAKE_CURRENT_SOURCE_DIR}/build_and_run.cmake -- ${consumer_options})
set_tests_properties(package.add_subdirectory PROPERTIES LABELS package TIMEOUT 900 COST 1000)

# The example plugin (docs/examples/plugin/) built outside the tree against the installed package,
# then run through the installed `ordo`: converge on its oscillator must give the orders, bench
# on its kinetics system a work-precision table with a cheapest answer (check_plugin_study.cmake).
set(plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/example_plugin)
set(plugin ${plugin_dir}/libexamples.so)
include(GNUInstallDirs)
set(installed_ordo ${prefix}/${CMAKE_INSTALL_BINDIR}/ordo)
add_test(NAME package.plugin.build
  COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test
    ${PROJECT_SOURCE_DIR}/docs/examples/plugin ${plugin_dir}
    --build-generator ${CMAKE_GENERATOR}
    --build-options -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release)
set_tests_properties(package.plugin.build PROPERTIES FIXTURES_REQUIRED ordo_installed
                     FIXTURES_SETUP ordo_example_plugin LABELS package TIMEOUT 600)
if(ORDO_BUILD_APPS)
  add_test(NAME package.plugin.converge
    COMMAND ${CMAKE_COMMAND} -DKIND=converge -P ${CMAKE_CURRENT_SOURCE_DIR}/check_plugin_study.cmake
            -- ${installed_ordo} converge --system ${plugin} --problem coupled-oscillators
               --methods rk4,verlet,cvode-bdf --dt0 1e-2 --levels 5 --format json)
  add_test(NAME package.plugin.bench
    COMMAND ${CMAKE_COMMAND} -DKIND=bench -P ${CMAKE_CURRENT_SOURCE_DIR}/check_plugin_study.cmake
            -- ${installed_ordo} bench --system ${plugin} --problem robertson
               --methods cvode-bdf,arkode-dirk --tols 1e-5:1e-8:4 --repeat 1 --warmup 0
               --format json)
  set(ordo_check ${PROJECT_SOURCE_DIR}/apps/ordo/check_cli.cmake)
  add_test(NAME package.plugin.problems
    COMMAND ${CMAKE_COMMAND} -DSTATUS=0 -DJSON_KEYS=source,system_file,problems
            "-DSTDOUT=\"name\": \"robertson\".*\"name\": \"coupled-oscillators\""
            -P ${ordo_check} -- ${installed_ordo} problems --system ${plugin} --format json)
  add_test(NAME package.plugin.run_columns
    COMMAND ${CMAKE_COMMAND} -DSTATUS=0 -DCSV=robertson.csv "-DCSV_HEADER=^t,A,B,C$"
            -P ${ordo_check} -- ${installed_ordo} run --system ${plugin} --problem robertson
               --method cvode-bdf --rtol 1e-6 --out robertson.csv)
  # The plugin's event: A = 0.8 at t = 16.42 (measured with cvode-bdf at rtol 1e-8; the
  # regex pins the first four digits).
  add_test(NAME package.plugin.run_events
    COMMAND ${CMAKE_COMMAND} -DSTATUS=0 -DFILES=events.csv
            "-DSTDOUT=A=0\\.8 \\(falling\\) at t = 16\\.42"
            -P ${ordo_check} -- ${installed_ordo} run --system ${plugin} --problem robertson
               --method cvode-bdf --rtol 1e-8 --events events.csv)
  set_tests_properties(package.plugin.converge package.plugin.bench package.plugin.problems
                       package.plugin.run_columns package.plugin.run_events PROPERTIES
                       FIXTURES_REQUIRED ordo_example_plugin LABELS package TIMEOUT 300
                       WORKING_DIRECTORY ${plugin_dir})
endif()

# The loader's errors, with tiny plugins built in the test tree: each a one-line message naming
# --system or --problem, exit status 2, before any work.
add_library(ordo_test_plugin MODULE plugins/tiny_plugin.cpp)
add_library(ordo_test_no_entry MODULE plugins/no_entry.cpp)
add_library(ordo_test_other_version MODULE plugins/other_version.cpp)
target_compile_definitions(ordo_test_other_version PRIVATE ORDO_TEST_ABI=ordo::plugin_abi_version
                           ORDO_TEST_VERSION="0.0.1-other")
add_library(ordo_test_other_abi MODULE plugins/other_version.cpp)
target_compile_definitions(ordo_test_other_abi PRIVATE ORDO_TEST_ABI=999
                           ORDO_TEST_VERSION=ORDO_VERSION_STRING)
foreach(t ordo_test_plugin ordo_test_no_entry ordo_test_other_version ordo_test_other_abi)
  target_link_libraries(${t} PRIVATE ordo::ordo ordo_warnings)
endforeach()
if(ORDO_BUILD_APPS)
  set(not_a_library ${CMAKE_CURRENT_BINARY_DIR}/not_a_library.so)
  file(WRITE ${not_a_library} "this is text, not a shared library\n")
  set(ok_args --method rk4 --dt 1e-2)
  # plugin_check(<name> <stderr regex> <ordo arguments...>): exit 2, one line.
  function(plugin_check name stderr)
    add_test(NAME package.plugin_errors.${name}
      COMMAND ${CMAKE_COMMAND} -DSTATUS=2 "-DSTDERR=${stderr}"
              -P ${PROJECT_SOURCE_DIR}/apps/ordo/check_cli.cmake -- $<TARGET_FILE:ordo_cli> ${ARGN})
    set_tests_properties(package.plugin_errors.${name} PROPERTIES LABELS package TIMEOUT 60)
  endfunction()
  plugin_check(missing_file "^ordo run: --system: 'no-such-plugin.so': no such file\n$"
    run --system no-such-plugin.so ${ok_args})
  plugin_check(not_a_library
    "^ordo run: --system: '[^']*not_a_library.so' is not a shared library that can be loaded \\(.*\\)\n$"
    run --system ${not_a_library} ${ok_args})
  plugin_check(directory "^ordo run: --system: '[^']*' is a directory; give a regular file\n$"
    run --system ${CMAKE_CURRENT_BINARY_DIR} ${ok_args})
  plugin_check(no_entry_point
    "^ordo converge: --system: '[^']*' has no ordo plugin entry point \\(ordo_plugin_entry; define it with ORDO_PLUGIN from <ordo/problems/plugin.hpp>\\)\n$"
    converge --system $<TARGET_FILE:ordo_test_no_entry> --methods rk4 --dt0 1e-2)
  plugin_check(other_version
    "^ordo bench: --system: '[^']*' was built against ordo 0.0.1-other \\(plugin ABI 2\\); this is ordo ${PROJECT_VERSION} \\(plugin ABI 2\\): rebuild it\n$"
    bench --system $<TARGET_FILE:ordo_test_other_version> --methods rk4)
  plugin_check(other_abi
    "^ordo stability: --system: '[^']*' was built against ordo ${PROJECT_VERSION} \\(plugin ABI 999\\); this is ordo ${PROJECT_VERSION} \\(plugin ABI 2\\): rebuild it\n$"
    stability --system $<TARGET_FILE:ordo_test_other_abi> --methods rk4)
  plugin_check(problems_no_entry_point "^ordo problems: --system: .* has no ordo plugin entry point"
    problems --system $<TARGET_FILE:ordo_test_no_entry>)
  plugin_check(unknown_system
    "^ordo run: --problem: unknown system 'nosuch' in '[^']*' \\(known: decay, wrong-size, picky\\)\n$"
    run --system $<TARGET_FILE:ordo_test_plugin> --problem nosuch ${ok_args})
  plugin_check(system_required
    "^ordo run: --problem: required: '[^']*' holds 3 systems \\(decay, wrong-size, picky\\)\n$"
    run --system $<TARGET_FILE:ordo_test_plugin> ${ok_args})
  plugin_check(unknown_param
    "^ordo run: --param k: unknown parameter of problem 'decay' \\(known: lambda\\)\n$"
    run --system $<TARGET_FILE:ordo_test_plugin> --problem decay --param k=1 ${ok_args})
  plugin_check(bad_param
    "^ordo run: --param lambda: expected a number > 0, got '-1'\n$"
    run --system $<TARGET_FILE:ordo_test_plugin> --problem decay --param lambda=-1 ${ok_args})
  plugin_check(factory_wrong_size
    "^ordo run: --system: system 'wrong-size': y0 has 2 components, the system 1\n$"
    run --system $<TARGET_FILE:ordo_test_plugin> --problem wrong-size ${ok_args})
  plugin_check(factory_throws
    "^ordo run: --system: system 'picky': lambda > 10 is not modelled\n$"
    run --system $<TARGET_FILE:ordo_test_plugin> --problem picky --param lambda=11 ${ok_args})
  plugin_check(with_scene "^ordo run: --scene: cannot be combined with --system\n$"
    run --system $<TARGET_FILE:ordo_test_plugin> --scene x.toml ${ok_args})
  plugin_check(with_sweep "^ordo bench: --sweep: only with a built-in --problem, not with --system\n$"
    bench --system $<TARGET_FILE:ordo_test_plugin> --methods rk4 --sweep lambda=1:4:2)
  # And a good run: the plugin's component name is the CSV column, the exact solution is used.
  add_test(NAME package.plugin_errors.good_run
    COMMAND ${CMAKE_COMMAND} -DSTATUS=0 -DCSV=decay.csv "-DCSV_HEADER=^t,u$"
            "-DSTDOUT=\nproblem +decay\n"
            -P ${PROJECT_SOURCE_DIR}/apps/ordo/check_cli.cmake -- $<TARGET_FILE:ordo_cli>
            run --system $<TARGET_FILE:ordo_test_plugin> --problem decay ${ok_args} --out decay.csv)
  set_tests_properties(package.plugin_errors.good_run PROPERTIES LABELS package TIMEOUT 60
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()

# The loader in-process (Boost.Test): loading once, rebuild, the checks of the registry and of what
# a factory returns.
ordo_add_test(FOLDER package SOURCE test_plugin_loader.cpp)
target_compile_definitions(package_test_plugin_loader PRIVATE
                           ORDO_TEST_PLUGIN="$<TARGET_FILE:ordo_test_plugin>")
add_dependencies(package_test_plugin_loader ordo_test_plugin)
