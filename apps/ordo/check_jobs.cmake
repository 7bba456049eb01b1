# SPDX-License-Identifier: BSD-3-Clause
# Runs one `ordo` study with --jobs 1 and with --jobs J and requires the same JSON report apart
# from what measures time: the members wall_s, median_s, min_s, max_s, times_s, peak_rss_kb,
# the machine and provenance blocks (they hold the command line, with --jobs, and the time), and
# bench's pareto, cheapest and the crossover answers' runner_up, tie and tied (ranked or decided by
# time). Every other number must be identical.
#
#   cmake -DJOBS=<J> -P check_jobs.cmake -- <ordo> <study arguments... --format json>

cmake_minimum_required(VERSION 3.23)

set(command "")
set(seen_separator FALSE)
math(EXPR last "${CMAKE_ARGC} - 1")
foreach(i RANGE ${last})
  if(seen_separator)
    list(APPEND command "${CMAKE_ARGV${i}}")
  elseif("${CMAKE_ARGV${i}}" STREQUAL "--")
    set(seen_separator TRUE)
  endif()
endforeach()
if(NOT command OR NOT JOBS)
  message(FATAL_ERROR "check_jobs.cmake: usage: cmake -DJOBS=J -P check_jobs.cmake -- <command>")
endif()

set(timing_members wall_s median_s min_s max_s times_s peak_rss_kb machine provenance pareto
    cheapest runner_up tie tied)

# strip_timing(<json> <out-var>): the JSON value without the timing members, at any depth.
function(strip_timing json out)
  string(JSON type TYPE "${json}")
  if(type STREQUAL "OBJECT")
    string(JSON n LENGTH "${json}")
    set(names "")
    if(n GREATER 0)
      math(EXPR last "${n} - 1")
      foreach(i RANGE ${last})
        string(JSON name MEMBER "${json}" ${i})
        list(APPEND names "${name}")
      endforeach()
    endif()
    foreach(name IN LISTS names)
      if(name IN_LIST timing_members)
        string(JSON json REMOVE "${json}" "${name}")
      else()
        string(JSON value GET "${json}" "${name}")
        string(JSON value_type TYPE "${json}" "${name}")
        if(value_type STREQUAL "OBJECT" OR value_type STREQUAL "ARRAY")
          strip_timing("${value}" value)
          string(JSON json SET "${json}" "${name}" "${value}")
        endif()
      endif()
    endforeach()
  elseif(type STREQUAL "ARRAY")
    string(JSON n LENGTH "${json}")
    if(n GREATER 0)
      math(EXPR last "${n} - 1")
      foreach(i RANGE ${last})
        string(JSON value_type TYPE "${json}" ${i})
        if(value_type STREQUAL "OBJECT" OR value_type STREQUAL "ARRAY")
          string(JSON value GET "${json}" ${i})
          strip_timing("${value}" value)
          string(JSON json SET "${json}" ${i} "${value}")
        endif()
      endforeach()
    endif()
  endif()
  set(${out} "${json}" PARENT_SCOPE)
endfunction()

foreach(jobs 1 ${JOBS})
  execute_process(COMMAND ${command} --jobs ${jobs} RESULT_VARIABLE status
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "--jobs ${jobs}: exit status ${status}: ${err}")
  endif()
  strip_timing("${out}" report_${jobs})
endforeach()
if(NOT report_1 STREQUAL report_${JOBS})
  file(WRITE jobs_1.json "${report_1}")
  file(WRITE jobs_${JOBS}.json "${report_${JOBS}}")
  message(FATAL_ERROR "the report with --jobs ${JOBS} differs from --jobs 1 apart from timing "
                      "(both written: jobs_1.json, jobs_${JOBS}.json)")
endif()
string(LENGTH "${report_1}" size)
message(STATUS "--jobs 1 and --jobs ${JOBS}: the same report (${size} characters without timing)")
