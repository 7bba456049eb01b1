# SPDX-License-Identifier: BSD-3-Clause
# WCSPH fluids (issue 16, docs/fluids.md): the hydrostatic column and the dam break against
# Martin & Moyce (1952). Label slow besides validation: 10-20 s each in Release.
ordo_add_test(FOLDER validation SOURCE test_sph_column.cpp TIMEOUT 120)
ordo_add_test(FOLDER validation SOURCE test_dam_break.cpp TIMEOUT 120)
target_compile_definitions(validation_test_dam_break PRIVATE
  ORDO_MARTIN_MOYCE_CSV="${CMAKE_CURRENT_SOURCE_DIR}/martin_moyce_1952.csv")
set_tests_properties(validation.sph_column validation.dam_break PROPERTIES LABELS "validation;slow")
# The plot's data (validation/scripts/plot_dam_break.py): not a test.
add_executable(dam_break_front dam_break_front.cpp)
target_link_libraries(dam_break_front PRIVATE ordo::ordo ordo_warnings)
