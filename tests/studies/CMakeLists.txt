# SPDX-License-Identifier: BSD-3-Clause
ordo_add_test(FOLDER studies SOURCE test_spectrum.cpp)
ordo_add_test(FOLDER studies SOURCE test_stability.cpp)
ordo_add_test(FOLDER studies SOURCE test_stability_growth.cpp)
ordo_add_test(FOLDER studies SOURCE test_convergence.cpp)
ordo_add_test(FOLDER studies SOURCE test_convergence_verdicts.cpp)
ordo_add_test(FOLDER studies SOURCE test_reference_solution.cpp)
ordo_add_test(FOLDER studies SOURCE test_reference_precise.cpp TIMEOUT 120)
ordo_add_test(FOLDER studies SOURCE test_error_norms.cpp)
ordo_add_test(FOLDER studies SOURCE test_energy_ledger.cpp)
ordo_add_test(FOLDER studies SOURCE test_work_precision.cpp)
ordo_add_test(FOLDER studies SOURCE test_work_precision_ties.cpp)
ordo_add_test(FOLDER studies SOURCE test_crossover.cpp)
ordo_add_test(FOLDER studies SOURCE test_study_setup.cpp)
# Private parts of the library: their headers are under lib/src.
ordo_add_test(FOLDER studies SOURCE test_isolated_run.cpp)
target_include_directories(studies_test_isolated_run PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
# The studies with jobs 1 and 2 on a system with a thread-unsafe workspace (label threads; the
# tsan preset runs it under ThreadSanitizer).
ordo_add_test(FOLDER threads SOURCE test_threads.cpp TIMEOUT 300)
ordo_add_test(FOLDER studies SOURCE test_study_tolerances.cpp)
ordo_add_test(FOLDER studies SOURCE test_invariants.cpp)
ordo_add_test(FOLDER studies SOURCE test_study_units.cpp)
# The studies on grains: stability limits at contacts (reads apps/ordo/samples/grain_rest.toml)
# and the energy ledger on a pile.
ordo_add_test(FOLDER studies SOURCE test_grain_studies.cpp)
target_compile_definitions(studies_test_grain_studies PRIVATE ORDO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
