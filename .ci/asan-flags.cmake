# SPDX-License-Identifier: BSD-3-Clause
# Initial cache for CI's ASan pass (.ci/run, pass 2: cmake --preset asan -C <this file>).
# -O1 -g1 instead of RelWithDebInfo's -O2 -g: with both sanitizers GCC 12 compiles ordo's
# templates about twice as fast (-O2 -g is 35 s of CPU for tests/sundials/test_cvode_integrator.cpp,
# -O1 -g1 16 s), ASan's documentation asks only for -O1 or higher, and -g1 keeps the file:line of
# every frame in ASan/UBSan reports (what -g adds is variables, for a debugger).
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g1 -DNDEBUG" CACHE STRING
    "Flags of RelWithDebInfo builds (CI's ASan pass: .ci/asan-flags.cmake)")
