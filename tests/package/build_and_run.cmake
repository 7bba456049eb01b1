# SPDX-License-Identifier: BSD-3-Clause
# Configures a consumer project from scratch, builds it and runs one of its programs; any step
# that fails fails the test with its output.
#   cmake -DSOURCE=<dir> -DBINARY=<dir> -DGENERATOR=<name> -DRUN=<program> -P build_and_run.cmake
#         -- <configure options...>
# What `ctest --build-and-test` does, without its one side effect that matters here: it sets
# LC_ALL and LC_MESSAGES (empty) for the build, and ccache hashes them, so a consumer that compiles
# ordo's library with the main build's flags would miss the main build's objects in ccache. Here
# the build sees the test's environment, which is the main build's.
foreach(required SOURCE BINARY GENERATOR RUN)
  if(NOT DEFINED ${required})
    message(FATAL_ERROR "build_and_run.cmake: -D${required}=... is required")
  endif()
endforeach()
set(configure_options "")
set(after_separator OFF)
foreach(i RANGE 1 ${CMAKE_ARGC})
  if(after_separator AND DEFINED CMAKE_ARGV${i})
    list(APPEND configure_options "${CMAKE_ARGV${i}}")
  elseif("${CMAKE_ARGV${i}}" STREQUAL "--")
    set(after_separator ON)
  endif()
endforeach()

# run_step(<name> <command...>): runs the command, its output going to the test's log.
function(run_step name)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "build_and_run.cmake: ${name} failed (${status}): ${ARGN}")
  endif()
endfunction()

file(REMOVE_RECURSE "${BINARY}")
run_step(configure ${CMAKE_COMMAND} -S "${SOURCE}" -B "${BINARY}" -G "${GENERATOR}"
         ${configure_options})
run_step(build ${CMAKE_COMMAND} --build "${BINARY}")
run_step(run "${BINARY}/${RUN}")
