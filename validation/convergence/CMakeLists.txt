# SPDX-License-Identifier: BSD-3-Clause
# Convergence-order studies (label validation, run in CI): observed orders of every fixed-step
# method on the standard problems, and the structure checks (energy, stiffness, round-off,
# ill-conditioning).
ordo_add_test(FOLDER validation SOURCE test_convergence_orders.cpp TIMEOUT 300)
ordo_add_test(FOLDER validation SOURCE test_convergence_structure.cpp TIMEOUT 300)
ordo_add_test(FOLDER validation SOURCE test_main_job_reference.cpp TIMEOUT 300)
ordo_add_test(FOLDER validation SOURCE test_grain_collision.cpp TIMEOUT 300)
