# SPDX-License-Identifier: BSD-3-Clause
# Stability stress tests (issue 5): the acceptance points through the library, and the tool's
# JSON report (label validation).
ordo_add_test(FOLDER validation SOURCE test_stability_acceptance.cpp TIMEOUT 300)

# The membrane's modes and their damping ratios (docs/crossover.md): a program, and a check on a
# small sheet that the dashpots damp the in-plane modes proportionally and the transverse ones not.
add_executable(membrane_modes membrane_modes.cpp)
target_link_libraries(membrane_modes PRIVATE ordo::ordo ordo_warnings)
add_test(NAME validation.membrane_modes COMMAND membrane_modes --N 8 --check)
set_tests_properties(validation.membrane_modes PROPERTIES LABELS validation TIMEOUT 120)

if(TARGET ordo_cli)
  add_test(NAME validation.stability_cli_json
    COMMAND ${CMAKE_COMMAND} -DSTATUS=0
            "-DJSON_KEYS=problem,params,criterion,sweep_param,methods,spectrum,trajectory,warnings,time,provenance"
            -P ${PROJECT_SOURCE_DIR}/apps/ordo/check_cli.cmake
            -- $<TARGET_FILE:ordo_cli> stability --problem harmonic --param k=1e4
            --methods rk4,symplectic-euler,verlet --format json)
  set_tests_properties(validation.stability_cli_json PROPERTIES LABELS validation TIMEOUT 120)
  # Issue 14: on the cloth, Euler's and midpoint's measured limits are finite-time figures, and
  # the report says so in one line each.
  add_test(NAME validation.stability_cli_finite_time_warning
    COMMAND ${CMAKE_COMMAND} -DSTATUS=0
            "-DSTDOUT=warning: euler: measured_h_max [0-9.e+-]+ is [0-9.]+x growth_h_max [^\n]*a finite-time figure[^\n]*\nwarning: midpoint: measured_h_max [^\n]*a finite-time figure"
            -P ${PROJECT_SOURCE_DIR}/apps/ordo/check_cli.cmake
            -- $<TARGET_FILE:ordo_cli> stability --problem cloth --param N=16
            --methods euler,midpoint)
  set_tests_properties(validation.stability_cli_finite_time_warning PROPERTIES LABELS validation
                       TIMEOUT 120)
  # Bad input: status 2, one line naming the flag.
  function(stability_bad_input name regex)
    add_test(NAME validation.stability_cli_${name}
      COMMAND ${CMAKE_COMMAND} -DSTATUS=2 "-DSTDERR=${regex}"
              -P ${PROJECT_SOURCE_DIR}/apps/ordo/check_cli.cmake
              -- $<TARGET_FILE:ordo_cli> stability ${ARGN})
    set_tests_properties(validation.stability_cli_${name} PROPERTIES LABELS validation TIMEOUT 60)
  endfunction()
  set(h --problem harmonic)
  stability_bad_input(methods_unknown "^ordo stability: --methods: unknown method 'rk5'"
    ${h} --methods rk5)
  stability_bad_input(methods_needs_second_order
    "^ordo stability: --methods: verlet needs a second-order" --problem stiff-decay --methods verlet)
  stability_bad_input(sweep_form "^ordo stability: --sweep: expected KEY=LO:HI:N"
    ${h} --methods rk4 --sweep k=1:2)
  stability_bad_input(sweep_unknown_param "^ordo stability: --sweep: 'q' is not a parameter"
    ${h} --methods rk4 --sweep q=1:2:3)
  stability_bad_input(growth_negative "^ordo stability: --growth: must be > 0"
    ${h} --methods rk4 --growth -1)
  stability_bad_input(rel_tol_range "^ordo stability: --rel-tol: must be in"
    ${h} --methods rk4 --rel-tol 2)
  stability_bad_input(plot_needs_sweep "^ordo stability: --plot: needs --sweep"
    ${h} --methods rk4 --plot x.png)
  stability_bad_input(format_unknown "^ordo stability: --format: must be table, json or csv"
    ${h} --methods rk4 --format xml)
  stability_bad_input(methods_missing "^ordo stability: --methods: required" ${h})
endif()

# growth_h_max against dense eigen-decompositions at trajectory states (issue 14).
ordo_add_test(FOLDER validation SOURCE test_growth_dense.cpp TIMEOUT 300)

# Every hand-written fixed-step method's measured limit on harmonic against its declared model
# (issue 17).
ordo_add_test(FOLDER validation SOURCE test_stability_every_method.cpp TIMEOUT 300)
