# SPDX-License-Identifier: BSD-3-Clause
# Long runs (issue 17, label validation): the energy error over 1000 Kepler periods stays bounded
# for the symplectic methods and grows for the others.
ordo_add_test(FOLDER validation SOURCE test_energy_longrun.cpp TIMEOUT 300)
