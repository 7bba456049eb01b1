# SPDX-License-Identifier: BSD-3-Clause
# A research code that builds ordo as part of its own tree.
cmake_minimum_required(VERSION 3.23)
project(ordo_consumer LANGUAGES CXX)
add_subdirectory(${ORDO_SOURCE_DIR} ordo)
add_executable(user_rhs ${ORDO_SOURCE_DIR}/docs/examples/user_rhs/user_rhs.cpp)
target_link_libraries(user_rhs PRIVATE ordo::ordo)
