# SPDX-License-Identifier: BSD-3-Clause
# Runs one `ordo` study with --jobs 1 and with --jobs J and requires the same JSON report apart
# from what measures time: the members wall_s, median_s, min_s, max_s, times_s, peak_rss_kb,
# the machine and provenance blocks (they hold the command line, with --jobs, and the time), and
# bench's pareto, cheapest and the crossover answers' runner_up, tie and tied (ranked or decided by
# time), and the time split of the units of work (time) and where they ran (timed_on). Every
# other number must be identical.
#
#   cmake -DJOBS=<J> -P check_jobs.cmake -- <ordo> <study arguments... --format json>
#
# With -DRESULTS=<file> instead (docs/scaling.md, "Results files"): the study with --results FILE,
# then FILE cut to its header and first line (a unit or a reference) as a kill would leave it,
# then --resume FILE --jobs 2 (the rest, side by side): the same report; then --results FILE once
# more must be refused, status 2 and one line, FILE left as it was.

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
if(NOT command OR NOT (JOBS OR RESULTS))
  message(FATAL_ERROR "check_jobs.cmake: usage: cmake -DJOBS=J|-DRESULTS=FILE -P check_jobs.cmake "
                      "-- <command>")
endif()

set(timing_members wall_s median_s min_s max_s times_s peak_rss_kb machine provenance time timed_on pareto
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

# run_study(<label> <out-var> <args...>): the command with args, its report without timing.
function(run_study label out)
  execute_process(COMMAND ${command} ${ARGN} RESULT_VARIABLE status
                  OUTPUT_VARIABLE text ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${label}: exit status ${status}: ${err}")
  endif()
  strip_timing("${text}" report)
  set(${out} "${report}" PARENT_SCOPE)
endfunction()

if(RESULTS)
  file(REMOVE "${RESULTS}")
  run_study("--results" whole --results "${RESULTS}")
  file(READ "${RESULTS}" lines)
  string(FIND "${lines}" "\n" header_end)
  math(EXPR from "${header_end} + 1")
  string(SUBSTRING "${lines}" ${from} -1 rest)
  string(FIND "${rest}" "\n" first_end)
  math(EXPR kept "${from} + ${first_end} + 1")
  string(SUBSTRING "${lines}" 0 ${kept} cut)
  file(WRITE "${RESULTS}" "${cut}")
  run_study("--resume" resumed --resume "${RESULTS}" --jobs 2)
  if(NOT whole STREQUAL resumed)
    file(WRITE results_whole.json "${whole}")
    file(WRITE results_resumed.json "${resumed}")
    message(FATAL_ERROR "the report of --resume differs from the uninterrupted one apart from "
                        "timing (both written: results_whole.json, results_resumed.json)")
  endif()
  file(READ "${RESULTS}" before)
  execute_process(COMMAND ${command} --results "${RESULTS}" RESULT_VARIABLE status
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  file(READ "${RESULTS}" after)
  if(NOT status EQUAL 2 OR NOT err MATCHES "^ordo [a-z]+: --results: '[^\n]*' exists [^\n]*\n$"
     OR NOT before STREQUAL after)
    message(FATAL_ERROR "--results on an existing file: status ${status}, stderr '${err}' "
                        "(expected 2 and one line; the file unchanged)")
  endif()
  string(LENGTH "${whole}" size)
  message(STATUS "--results, then --resume after its first line: the same report (${size} "
                 "characters without timing); an existing --results refused")
  return()
endif()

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
