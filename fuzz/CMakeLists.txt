# SPDX-License-Identifier: BSD-3-Clause
# libFuzzer targets (clang only; -DORDO_BUILD_FUZZERS=ON) with AddressSanitizer and
# UndefinedBehaviorSanitizer: fuzz_scene (the scene-file reader) and, given
# -DORDO_FUZZ_ORDO_LIBRARY=<a GCC-built libordo.a>, fuzz_reference (the reference-file reader of
# the tool, apps/ordo/converge_io.cpp, which needs the whole library: clang 14 cannot compile
# all of it, see below, so it links GCC's build, uninstrumented). Run: bash scripts/dev.sh fuzz
# (docs/robustness.md).
# Every input that ever crashed a target is kept in fuzz/regressions/<target>/ and replayed by
# the normal test suite (tests/scenes/test_fuzz_regressions.cpp), so that it stays fixed.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ORDO_BUILD_FUZZERS needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++")
endif()

set(ordo_fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined
                         -fno-omit-frame-pointer)
# The readers' part of the library, instrumented for coverage (fuzzer-no-link). Not the whole
# library: clang 14 (Debian 12) lacks C++20 floating-point template arguments, which the SUNDIALS
# settings tables use; the scene reader needs none of that code.
file(GLOB ordo_fuzz_lib_sources CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/lib/src/core/*.cpp ${PROJECT_SOURCE_DIR}/lib/src/scenes/*.cpp
     ${PROJECT_SOURCE_DIR}/lib/src/problems/*.cpp)
# Not the plugin loader: the readers do not load plugins, and it needs the generated
# ordo/version.hpp of the main build.
list(FILTER ordo_fuzz_lib_sources EXCLUDE REGEX "/problems/plugin[^/]*\\.cpp$")
# Nor the dependency versions (core/versions.cpp): they read the SUNDIALS and KLU headers, which
# this target does not see.
list(FILTER ordo_fuzz_lib_sources EXCLUDE REGEX "/core/versions\\.cpp$")
add_library(ordo_fuzz_lib STATIC ${ordo_fuzz_lib_sources})
target_compile_features(ordo_fuzz_lib PUBLIC cxx_std_20)
target_include_directories(ordo_fuzz_lib PUBLIC ${PROJECT_SOURCE_DIR}/lib/include
                           PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
target_link_libraries(ordo_fuzz_lib PUBLIC Eigen3::Eigen PRIVATE tomlplusplus::tomlplusplus)
target_compile_options(ordo_fuzz_lib PRIVATE -fsanitize=fuzzer-no-link ${ordo_fuzz_sanitizers})

# ordo_add_fuzzer(NAME SOURCES...): a libFuzzer executable fuzz_<NAME>.
function(ordo_add_fuzzer name)
  add_executable(fuzz_${name} ${ARGN})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${ordo_fuzz_sanitizers})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${ordo_fuzz_sanitizers})
  target_link_libraries(fuzz_${name} PRIVATE ordo_fuzz_lib)
endfunction()

ordo_add_fuzzer(scene fuzz_scene.cpp)

# The reference-file reader, compiled here with the tool's sources it needs, on a GCC-built
# library (the same libstdc++, so the two link).
set(ORDO_FUZZ_ORDO_LIBRARY "" CACHE FILEPATH
    "A GCC-built libordo.a for fuzz_reference (empty: fuzz_reference is not built)")
if(ORDO_FUZZ_ORDO_LIBRARY)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(Boost 1.74 CONFIG REQUIRED COMPONENTS program_options)
  add_library(ordo_gcc_library STATIC IMPORTED)
  set_target_properties(ordo_gcc_library PROPERTIES IMPORTED_LOCATION ${ORDO_FUZZ_ORDO_LIBRARY})
  target_link_libraries(ordo_gcc_library INTERFACE
    SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
    SUNDIALS::sunmatrixband SUNDIALS::sunmatrixsparse SUNDIALS::sunlinsoldense
    SUNDIALS::sunlinsolband SUNDIALS::sunlinsolklu SUNDIALS::sunlinsolspgmr KLU::KLU
    tomlplusplus::tomlplusplus Eigen3::Eigen)
  set(app ${PROJECT_SOURCE_DIR}/apps/ordo)
  add_executable(fuzz_reference fuzz_reference.cpp ${app}/converge_io.cpp ${app}/cli.cpp
                                ${app}/method_options.cpp ${app}/output_files.cpp
                                ${app}/interruption.cpp ${app}/child_process.cpp)
  target_compile_features(fuzz_reference PRIVATE cxx_std_20)
  target_include_directories(fuzz_reference PRIVATE ${app} ${PROJECT_SOURCE_DIR}/lib/include)
  # vptr: the library's classes come from an uninstrumented GCC build.
  target_compile_options(fuzz_reference PRIVATE -fsanitize=fuzzer ${ordo_fuzz_sanitizers}
                                                -fno-sanitize=vptr)
  target_link_options(fuzz_reference PRIVATE -fsanitize=fuzzer ${ordo_fuzz_sanitizers}
                                             -fno-sanitize=vptr -fopenmp)
  target_link_libraries(fuzz_reference PRIVATE ordo_gcc_library nlohmann_json::nlohmann_json
                                               Boost::program_options ${CMAKE_DL_LIBS})
endif()
