# SPDX-License-Identifier: BSD-3-Clause
# Unit tests (Boost.Test), one executable per test_<unit>.cpp, registered as <folder>.<unit>.
# Labels: unit, scenes, sundials, package. CI runs `ctest -LE bench`.

add_subdirectory(unit)
add_subdirectory(scenes)
add_subdirectory(sundials)
add_subdirectory(studies)
add_subdirectory(package)
if(ORDO_BUILD_APPS)
  add_subdirectory(apps)
endif()
