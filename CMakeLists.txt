# SPDX-License-Identifier: BSD-3-Clause
# ordo: time integrators for ODEs behind one right-hand-side interface, with convergence,
# work-precision and stability studies. Top level: options, dependencies, sub-projects.
cmake_minimum_required(VERSION 3.23...3.31)
project(ordo VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ORDO_BUILD_TESTS "Build the unit tests" ${PROJECT_IS_TOP_LEVEL})
option(ORDO_BUILD_APPS "Build the ordo command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(ORDO_BUILD_VALIDATION "Build the validation studies and benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(ORDO_INSTALL "Generate the install target" ${PROJECT_IS_TOP_LEVEL})
option(ORDO_WERROR "Treat warnings as errors" OFF)
option(ORDO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ORDO_TSAN "Build with ThreadSanitizer (not together with ORDO_SANITIZE)" OFF)
if(ORDO_SANITIZE AND ORDO_TSAN)
  message(FATAL_ERROR "ORDO_SANITIZE (ASan) and ORDO_TSAN cannot be combined: use two builds")
endif()
option(ORDO_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only)" OFF)

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(OrdoWarnings)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# SUNDIALS' version file rejects ranges and 7.x rejects "6.4": ask without a version, check after.
find_package(SUNDIALS CONFIG REQUIRED
  COMPONENTS cvode arkode nvecserial sunmatrixdense sunmatrixband sunmatrixsparse
             sunlinsoldense sunlinsolband sunlinsolklu sunlinsolspgmr)
if(SUNDIALS_VERSION VERSION_LESS 6.4)
  message(FATAL_ERROR "ordo needs SUNDIALS >= 6.4, found ${SUNDIALS_VERSION}")
endif()
# lib/ calls KLU itself (klu_factorization.cpp), not only through SUNDIALS' KLU linear solver.
find_package(KLU REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
# Boost's headers: Boost.Math's TOMS 748 root bracketing locates events (lib/src/integrate/run.cpp).
find_package(Boost 1.74 CONFIG REQUIRED)

# Google Benchmark is optional: the benchmark programs under validation/bench are built by
# default when it is found. Asking for them (-DORDO_BUILD_BENCHMARKS=ON) without it is an error,
# not a silent skip. The first configure caches the default: after installing libbenchmark-dev,
# reconfigure with -DORDO_BUILD_BENCHMARKS=ON.
if(ORDO_BUILD_VALIDATION)
  find_package(benchmark QUIET)
endif()
set(ordo_benchmarks_default OFF)
if(PROJECT_IS_TOP_LEVEL AND benchmark_FOUND)
  set(ordo_benchmarks_default ON)
endif()
option(ORDO_BUILD_BENCHMARKS
  "Build the benchmark programs (Google Benchmark, libbenchmark-dev; default ON when found)"
  ${ordo_benchmarks_default})
# What is built: validation/bench/CMakeLists.txt reads ordo_benchmarks, the summary the note.
set(ordo_benchmarks OFF)
set(ordo_benchmarks_note "")
if(ORDO_BUILD_VALIDATION AND ORDO_BUILD_BENCHMARKS)
  if(NOT benchmark_FOUND)
    message(FATAL_ERROR "ORDO_BUILD_BENCHMARKS=ON but Google Benchmark was not found: install "
      "libbenchmark-dev (or set benchmark_DIR), or configure with -DORDO_BUILD_BENCHMARKS=OFF")
  endif()
  set(ordo_benchmarks ON)
elseif(ORDO_BUILD_VALIDATION AND NOT benchmark_FOUND)
  set(ordo_benchmarks_note " (Google Benchmark not found)")
  message(STATUS "ordo: Google Benchmark not found: the benchmark programs (bench_*) are not "
                 "built, the validation checks are")
endif()

add_subdirectory(lib)
if(ORDO_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(ORDO_BUILD_APPS OR ORDO_BUILD_TESTS OR ORDO_BUILD_VALIDATION)
  find_package(Boost 1.74 CONFIG REQUIRED COMPONENTS unit_test_framework program_options)
endif()
# VTK is optional: with it, `ordo run --vtk DIR` writes ParaView series (libvtk9-dev); without
# it the flag is refused and its tests are skipped.
set(ordo_vtk OFF)
if(ORDO_BUILD_APPS OR ORDO_BUILD_TESTS)
  find_package(VTK QUIET COMPONENTS CommonCore CommonDataModel CommonMisc IOXML)
  if(VTK_FOUND)
    set(ordo_vtk ON)
  else()
    message(STATUS "ordo: VTK not found: `ordo run --vtk` is refused, its tests are skipped "
                   "(install libvtk9-dev)")
  endif()
endif()
# MPI is optional and for the tool only: with it, `mpirun -n P ordo bench|converge|stability`
# spreads a study's units over ranks (Open MPI: libopenmpi-dev, openmpi-bin). apps/ reads
# ORDO_WITH_MPI (links MPI::MPI_CXX, defines ORDO_HAVE_MPI); ordo::ordo never links MPI, so the
# installed package and add_subdirectory users do not need it. Tests start ranks with
# MPIEXEC_EXECUTABLE, MPIEXEC_NUMPROC_FLAG and MPIEXEC_PREFLAGS (FindMPI's cache variables) in
# the environment ORDO_MPI_TEST_ENVIRONMENT, and carry the label mpi, which the sanitizer test
# presets leave out (CMakePresets.json: Open MPI is not built with the sanitizers).
option(ORDO_MPI "Build the ordo tool with MPI when it is found (Open MPI: libopenmpi-dev)" ON)
set(ORDO_WITH_MPI FALSE)
set(ORDO_MPI_TEST_ENVIRONMENT "")
if(NOT ORDO_BUILD_APPS)
  set(ordo_mpi_note "OFF (no tool)")
elseif(NOT ORDO_MPI)
  set(ordo_mpi_note "OFF")
  message(STATUS "ordo: MPI turned off (ORDO_MPI=OFF): the tool runs each study in one process")
else()
  set(MPI_DETERMINE_LIBRARY_VERSION TRUE)  # MPI_CXX_LIBRARY_VERSION_STRING, for the line below
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    set(ORDO_WITH_MPI TRUE)
    set(ordo_mpi_version "MPI ${MPI_CXX_VERSION}")
    if(MPI_CXX_LIBRARY_VERSION_STRING AND NOT MPI_CXX_LIBRARY_VERSION_STRING STREQUAL "NOTFOUND")
      # Open MPI's string is "Open MPI v4.1.4, package: ...": the part before the first comma.
      string(REGEX REPLACE ",.*" "" ordo_mpi_version "${MPI_CXX_LIBRARY_VERSION_STRING}")
    endif()
    set(ordo_mpi_note "ON (${ordo_mpi_version})")
    # For tests that start ranks (label mpi), as their ENVIRONMENT: Open MPI refuses to run as
    # root (CI does) and more ranks than cores unless told so. These variables tell it; other
    # MPIs ignore them, where MPICH's mpiexec rejects the flags --allow-run-as-root and
    # --oversubscribe. Checked with Open MPI 4.1.4's mpirun -n 3 as root on 2 cores.
    set(ORDO_MPI_TEST_ENVIRONMENT OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
                                  OMPI_MCA_rmaps_base_oversubscribe=1)
    message(STATUS "ordo: MPI found (${ordo_mpi_version}, ${MPIEXEC_EXECUTABLE}): "
                   "mpirun -n P ordo bench|converge|stability spreads a study over ranks")
  else()
    set(ordo_mpi_note "OFF (not found)")
    message(STATUS "ordo: MPI not found: the tool runs each study in one process; install "
                   "libopenmpi-dev and openmpi-bin for MPI")
  endif()
endif()
if(ORDO_BUILD_TESTS OR ORDO_BUILD_VALIDATION)
  enable_testing()
  include(OrdoTest)
endif()
if(ORDO_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(ORDO_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(ORDO_BUILD_VALIDATION)
  add_subdirectory(validation)
endif()

message(STATUS "ordo ${PROJECT_VERSION}: SUNDIALS ${SUNDIALS_VERSION}, Eigen ${Eigen3_VERSION}, "
               "KLU ${KLU_VERSION}, tests=${ORDO_BUILD_TESTS} apps=${ORDO_BUILD_APPS} "
               "validation=${ORDO_BUILD_VALIDATION} "
               "benchmarks=${ordo_benchmarks}${ordo_benchmarks_note} vtk=${ordo_vtk} "
               "mpi=${ordo_mpi_note} sanitize=${ORDO_SANITIZE} tsan=${ORDO_TSAN}")
