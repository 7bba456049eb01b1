# SPDX-License-Identifier: BSD-3-Clause
# A research code that links the installed ordo.
cmake_minimum_required(VERSION 3.23)
project(ordo_consumer LANGUAGES CXX)
find_package(ordo 0.1 REQUIRED)
add_executable(user_rhs ../user_rhs.cpp)
target_link_libraries(user_rhs PRIVATE ordo::ordo)
