# SPDX-License-Identifier: BSD-3-Clause
# Built-in problems, mass-spring scenes and scene files (label: scenes).
ordo_add_test(FOLDER scenes SOURCE test_problems.cpp)
ordo_add_test(FOLDER scenes SOURCE test_mass_spring.cpp)
ordo_add_test(FOLDER scenes SOURCE test_builders.cpp)
ordo_add_test(FOLDER scenes SOURCE test_scene_file.cpp)
ordo_add_test(FOLDER scenes SOURCE test_sheet_fast_path.cpp)
# The fuzzer's regression inputs and seeds (fuzz/), replayed in every build.
ordo_add_test(FOLDER scenes SOURCE test_fuzz_regressions.cpp)
target_compile_definitions(scenes_test_fuzz_regressions PRIVATE
                           ORDO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ordo_add_test(FOLDER scenes SOURCE test_ground_plane.cpp)
ordo_add_test(FOLDER scenes SOURCE test_cell_list.cpp)
ordo_add_test(FOLDER scenes SOURCE test_grains.cpp)
target_compile_definitions(scenes_test_grains PRIVATE ORDO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ordo_add_test(FOLDER scenes SOURCE test_sph.cpp)
if(NOT ORDO_SANITIZE)  # the allocation check interposes malloc (as unit.no_allocation does)
  ordo_add_test(FOLDER scenes SOURCE test_sph_no_allocation.cpp)
endif()
