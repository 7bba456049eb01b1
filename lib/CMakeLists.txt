# SPDX-License-Identifier: BSD-3-Clause
# The ordo library: one target, ordo::ordo. Eigen is public (its types are in the headers);
# SUNDIALS, KLU, toml++, Boost's headers and the dynamic loader (plugins) are private (SUNDIALS types never appear
# in public headers).
# One target rather than core/sundials/scenes parts: the method registry spans hand-written and
# SUNDIALS methods, and every user of ordo wants both.

# Sources are collected by folder: a new file in lib/src/<area>/ is picked up on the next build.
file(GLOB_RECURSE ordo_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
file(GLOB_RECURSE ordo_headers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/include/ordo/*.hpp")
# ordo/version.hpp: the version string a plugin records and the loader checks (plugin.hpp).
set(ordo_generated_include ${CMAKE_CURRENT_BINARY_DIR}/include)
configure_file(version.hpp.in ${ordo_generated_include}/ordo/version.hpp @ONLY)

add_library(ordo ${ordo_sources})
add_library(ordo::ordo ALIAS ordo)
set_target_properties(ordo PROPERTIES EXPORT_NAME ordo POSITION_INDEPENDENT_CODE ON)
target_sources(ordo PUBLIC FILE_SET HEADERS BASE_DIRS include ${ordo_generated_include}
  FILES ${ordo_headers} ${ordo_generated_include}/ordo/version.hpp)
target_compile_features(ordo PUBLIC cxx_std_20)
target_include_directories(ordo PRIVATE src)
target_link_libraries(ordo
  PUBLIC Eigen3::Eigen
  PRIVATE
    SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
    SUNDIALS::sunmatrixband SUNDIALS::sunmatrixsparse SUNDIALS::sunlinsoldense
    SUNDIALS::sunlinsolband SUNDIALS::sunlinsolklu SUNDIALS::sunlinsolspgmr KLU::KLU
    tomlplusplus::tomlplusplus
    $<BUILD_INTERFACE:Boost::headers>  # header-only (Boost.Math): nothing for users to link
    ${CMAKE_DL_LIBS}
    $<BUILD_INTERFACE:ordo_warnings>)
target_compile_definitions(ordo PRIVATE ORDO_VERSION="${PROJECT_VERSION}")

if(ORDO_INSTALL)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  install(TARGETS ordo EXPORT ordoTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set(ordo_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/ordo)
  install(EXPORT ordoTargets NAMESPACE ordo:: DESTINATION ${ordo_cmake_dir})
  # A static ordo's users link its private dependencies: ordoConfig.cmake finds them then only.
  get_target_property(ordo_type ordo TYPE)
  if(ordo_type STREQUAL "STATIC_LIBRARY")
    set(ordo_static_library ON)
  else()
    set(ordo_static_library OFF)
  endif()
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ordoConfig.cmake.in
    ${PROJECT_BINARY_DIR}/ordoConfig.cmake INSTALL_DESTINATION ${ordo_cmake_dir})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/ordoConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/ordoConfig.cmake ${PROJECT_BINARY_DIR}/ordoConfigVersion.cmake
                ${PROJECT_SOURCE_DIR}/cmake/FindKLU.cmake
    DESTINATION ${ordo_cmake_dir})
endif()
