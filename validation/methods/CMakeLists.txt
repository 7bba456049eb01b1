# SPDX-License-Identifier: BSD-3-Clause
# Issue 17's methods in the studies (label validation): `ordo bench` on stiff-decay with the
# Rosenbrock, Radau, Gauss and embedded explicit methods next to TR-BDF2 and CVODE. Each method
# must be run and reported with its settings, in the table's order (a method the study dropped or
# refused fails the regular expression), and a cheapest method named.
if(TARGET ordo_cli)
  set(new_methods rodas4 ros34pw2 radau5 bs3 dopri5 tsit5 vern6 vern8 rodas4-fixed radau5-fixed
                  gauss4 trbdf2 cvode-bdf)
  set(each_reported "")
  foreach(m IN LISTS new_methods)
    string(APPEND each_reported "${m}: provider=[^\n]*\n.*")
  endforeach()
  string(REPLACE ";" "," method_list "${new_methods}")
  add_test(NAME validation.bench_new_methods_stiff_decay
    COMMAND ${CMAKE_COMMAND} -DSTATUS=0
            "-DSTDOUT=${each_reported}cheapest +to reach error"
            -P ${PROJECT_SOURCE_DIR}/apps/ordo/check_cli.cmake
            -- $<TARGET_FILE:ordo_cli> bench --problem stiff-decay --methods ${method_list})
  set_tests_properties(validation.bench_new_methods_stiff_decay PROPERTIES LABELS validation
                       TIMEOUT 300)
endif()
