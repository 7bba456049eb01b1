# SPDX-License-Identifier: BSD-3-Clause
ordo_add_test(FOLDER studies SOURCE test_spectrum.cpp)
ordo_add_test(FOLDER studies SOURCE test_stability.cpp)
ordo_add_test(FOLDER studies SOURCE test_convergence.cpp)
ordo_add_test(FOLDER studies SOURCE test_reference_solution.cpp)
ordo_add_test(FOLDER studies SOURCE test_error_norms.cpp)
ordo_add_test(FOLDER studies SOURCE test_work_precision.cpp)
ordo_add_test(FOLDER studies SOURCE test_crossover.cpp)
