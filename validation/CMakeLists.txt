# SPDX-License-Identifier: BSD-3-Clause
# Studies and benchmarks. Study checks are CTest cases with the label `validation` (run in CI);
# benchmarks are programs (Google Benchmark), never timed tests: their CTest entries carry the
# label `bench` and are left out of the default run (ctest -LE bench). validation/bench holds
# both; its benchmark programs are built only when ordo_benchmarks is ON (top CMakeLists.txt).
add_subdirectory(convergence)
add_subdirectory(stability)
add_subdirectory(events)
add_subdirectory(longrun)
add_subdirectory(methods)
add_subdirectory(bench)
add_subdirectory(fluids)
