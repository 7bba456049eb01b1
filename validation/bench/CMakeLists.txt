# SPDX-License-Identifier: BSD-3-Clause
# Overhead benchmarks: ordo's drivers against hand-rolled loops and raw SUNDIALS on the same RHS.
add_executable(bench_overhead bench_overhead.cpp)
target_link_libraries(bench_overhead PRIVATE ordo::ordo benchmark::benchmark ordo_warnings
  SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixsparse SUNDIALS::sunlinsolklu)
add_test(NAME bench.overhead COMMAND bench_overhead --benchmark_min_time=0.01)
set_tests_properties(bench.overhead PROPERTIES LABELS bench)
