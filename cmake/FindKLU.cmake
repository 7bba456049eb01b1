# SPDX-License-Identifier: BSD-3-Clause
# FindKLU: SuiteSparse's sparse LU, which lib/src/linear/klu_factorization.cpp calls directly.
# Defines the imported target KLU::KLU (klu.h's directory; libklu and the libraries it calls:
# amd, colamd, btf, suitesparseconfig) and KLU_FOUND, KLU_VERSION.
# SuiteSparse >= 7 installs KLUConfig.cmake (target SuiteSparse::KLU): that is tried first.
# SuiteSparse 5.x (Debian 12) installs no CMake files: then klu.h and the five libraries are
# searched for (hints: KLU_ROOT, CMAKE_PREFIX_PATH; or set KLU_INCLUDE_DIR and KLU_LIBRARY).
# Installed next to ordoConfig.cmake, because a static ordo needs KLU::KLU in its consumers.
include(FindPackageHandleStandardArgs)

# A user who points at a particular KLU by hand gets that one, not a config package elsewhere.
if(NOT KLU_INCLUDE_DIR AND NOT KLU_LIBRARY)
  find_package(KLU CONFIG QUIET)
  if(TARGET SuiteSparse::KLU OR TARGET SuiteSparse::KLU_static)
    if(NOT TARGET KLU::KLU)
      add_library(KLU::KLU INTERFACE IMPORTED)
      if(TARGET SuiteSparse::KLU)
        target_link_libraries(KLU::KLU INTERFACE SuiteSparse::KLU)
      else()
        target_link_libraries(KLU::KLU INTERFACE SuiteSparse::KLU_static)
      endif()
    endif()
    find_package_handle_standard_args(KLU CONFIG_MODE)
    return()
  endif()
endif()

find_path(KLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse)
find_library(KLU_LIBRARY klu)
# KLU's own dependencies, looked for first beside libklu.
if(KLU_LIBRARY)
  get_filename_component(_klu_library_dir "${KLU_LIBRARY}" DIRECTORY)
endif()
set(_klu_dependencies)
foreach(_klu_part IN ITEMS amd colamd btf suitesparseconfig)
  string(TOUPPER ${_klu_part} _klu_var)
  find_library(KLU_${_klu_var}_LIBRARY ${_klu_part} HINTS ${_klu_library_dir})
  mark_as_advanced(KLU_${_klu_var}_LIBRARY)
  list(APPEND _klu_dependencies KLU_${_klu_var}_LIBRARY)
endforeach()
mark_as_advanced(KLU_INCLUDE_DIR KLU_LIBRARY)

if(KLU_INCLUDE_DIR AND EXISTS "${KLU_INCLUDE_DIR}/klu.h")
  file(STRINGS "${KLU_INCLUDE_DIR}/klu.h" _klu_version_lines
       REGEX "^#define KLU_(MAIN|SUB|SUBSUB)_VERSION +[0-9]+")
  foreach(_klu_level IN ITEMS MAIN SUB SUBSUB)
    string(REGEX REPLACE ".*#define KLU_${_klu_level}_VERSION +([0-9]+).*" "\\1"
           _klu_${_klu_level} "${_klu_version_lines}")
  endforeach()
  set(KLU_VERSION "${_klu_MAIN}.${_klu_SUB}.${_klu_SUBSUB}")
endif()

find_package_handle_standard_args(KLU
  REQUIRED_VARS KLU_LIBRARY KLU_INCLUDE_DIR ${_klu_dependencies}
  VERSION_VAR KLU_VERSION)

if(KLU_FOUND AND NOT TARGET KLU::KLU)
  # Link order for static archives: klu before what it calls, suitesparseconfig last.
  set(_klu_link)
  foreach(_klu_var IN LISTS _klu_dependencies)
    list(APPEND _klu_link "${${_klu_var}}")
  endforeach()
  add_library(KLU::KLU UNKNOWN IMPORTED)
  set_target_properties(KLU::KLU PROPERTIES
    IMPORTED_LOCATION "${KLU_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${KLU_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${_klu_link}")
endif()
