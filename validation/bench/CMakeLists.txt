# SPDX-License-Identifier: BSD-3-Clause
# A validation check (label validation, always built with the studies) and the benchmark
# programs (label bench), which are built only when ordo_benchmarks is ON: Google Benchmark found
# and ORDO_BUILD_BENCHMARKS not turned off (top CMakeLists.txt).

# Not a timing: a pass/fail check that explicit methods never build a Jacobian (peak memory).
# Not under the sanitizers: ASan's shadow memory and quarantine grow the peak RSS of the explicit
# runs by more than the check allows (it fails there without a leak or a Jacobian).
if(NOT ORDO_SANITIZE)
  add_executable(check_explicit_memory check_explicit_memory.cpp)
  target_link_libraries(check_explicit_memory PRIVATE ordo::ordo ordo_warnings)
  add_test(NAME validation.explicit_memory COMMAND check_explicit_memory)
  set_tests_properties(validation.explicit_memory PROPERTIES LABELS validation TIMEOUT 300)
endif()

if(NOT ordo_benchmarks)
  return()
endif()
# Overhead benchmarks: ordo's drivers against hand-rolled loops and raw SUNDIALS on the same RHS.
add_executable(bench_overhead bench_overhead.cpp)
target_link_libraries(bench_overhead PRIVATE ordo::ordo benchmark::benchmark ordo_warnings
  SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixsparse SUNDIALS::sunlinsolklu)
add_test(NAME bench.overhead COMMAND bench_overhead --benchmark_min_time=0.01)
set_tests_properties(bench.overhead PROPERTIES LABELS bench)
# Not Google Benchmark (runs are seconds to hours): ordo's paths against raw CVODE BDF + KLU with
# SUNDIALS' defaults on the stiff membrane (docs/performance.md, "Stiff sheets"). The shared raw
# CVODE code is raw_cvode.hpp. The CTest entry is a tiny configuration, to exercise it.
add_executable(stiff_sheet_speedup stiff_sheet_speedup.cpp)
target_link_libraries(stiff_sheet_speedup PRIVATE ordo::ordo ordo_warnings
  SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixsparse SUNDIALS::sunlinsolklu)
add_test(NAME bench.stiff_sheet_speedup
  COMMAND stiff_sheet_speedup --N 6 --t-end 0.01 --repeat 1 --rtols 1e-4,1e-6)
set_tests_properties(bench.stiff_sheet_speedup PROPERTIES LABELS bench TIMEOUT 300)

# Speed (docs/performance.md): RHS against the memory bandwidth, N_Vector, scaling; each has a
# Python helper beside it that runs it with repetitions and prints the ratios and tables.
add_executable(bench_rhs bench_rhs.cpp)
target_link_libraries(bench_rhs PRIVATE ordo::ordo benchmark::benchmark ordo_warnings)
add_test(NAME bench.rhs COMMAND bench_rhs --benchmark_min_time=0.01 --benchmark_filter=rhs/16)
set_tests_properties(bench.rhs PROPERTIES LABELS bench)
# bench_nvector switches between ordo's N_Vector and NVECTOR_SERIAL through a private header.
add_executable(bench_nvector bench_nvector.cpp)
target_include_directories(bench_nvector PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
target_link_libraries(bench_nvector PRIVATE ordo::ordo benchmark::benchmark ordo_warnings
  SUNDIALS::nvecserial)
add_test(NAME bench.nvector COMMAND bench_nvector --benchmark_min_time=0.01)
set_tests_properties(bench.nvector PROPERTIES LABELS bench)
add_executable(bench_scaling bench_scaling.cpp)
target_link_libraries(bench_scaling PRIVATE ordo::ordo benchmark::benchmark ordo_warnings)
add_test(NAME bench.scaling COMMAND bench_scaling --benchmark_min_time=0.01
  --benchmark_filter=/16$)
set_tests_properties(bench.scaling PROPERTIES LABELS bench)
# The embedded pairs against rk4 and ARKODE's ERKStep: cost per f evaluation beyond f, and the
# time to error 1e-6 on cloth N=64 (docs/performance.md; embedded_ratios.py prints the ratios).
add_executable(bench_embedded bench_embedded.cpp)
target_link_libraries(bench_embedded PRIVATE ordo::ordo benchmark::benchmark ordo_warnings)
add_test(NAME bench.embedded COMMAND bench_embedded --benchmark_min_time=0.01
  --benchmark_filter=dopri5_fixed)
set_tests_properties(bench.embedded PROPERTIES LABELS bench)
# Dense LU against KLU on I - gamma J across n (docs/linear_solvers.md, "The default linear
# solver"): where default_linear_solver() switches.
add_executable(bench_dense_vs_klu bench_dense_vs_klu.cpp)
target_link_libraries(bench_dense_vs_klu PRIVATE benchmark::benchmark ordo_warnings Eigen3::Eigen
  SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
  SUNDIALS::sunmatrixsparse SUNDIALS::sunlinsolklu)
add_test(NAME bench.dense_vs_klu COMMAND bench_dense_vs_klu --benchmark_min_time=0.01
  --benchmark_filter=/8$)
set_tests_properties(bench.dense_vs_klu PROPERTIES LABELS bench)
# Grains (docs/grains.md): the RHS and the neighbour search per grain at 1e3..1e5 grains;
# grain_ratios.py prints the times per grain and the max/min ratio.
add_executable(bench_grains bench_grains.cpp)
target_link_libraries(bench_grains PRIVATE ordo::ordo benchmark::benchmark ordo_warnings)
add_test(NAME bench.grains COMMAND bench_grains --benchmark_min_time=0.01
  --benchmark_filter=/1000$)
set_tests_properties(bench.grains PROPERTIES LABELS bench)
