# SPDX-License-Identifier: BSD-3-Clause
# Dense output and event location (label validation, run in CI): the observed order of every
# hand-written method's interpolated solution and of its located event times.
ordo_add_test(FOLDER validation SOURCE test_event_orders.cpp TIMEOUT 300)
