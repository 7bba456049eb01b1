# SPDX-License-Identifier: BSD-3-Clause
# A research code outside ordo's tree that links the installed ordo and integrates its own RHS:
#   cmake --install <ordo-build> --prefix <prefix>
#   cmake -S docs/examples/user_rhs -B build-example -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-example && build-example/user_rhs
# CI builds and runs it (tests/package/CMakeLists.txt, test package.find_package).
cmake_minimum_required(VERSION 3.23)
project(ordo_user_rhs LANGUAGES CXX)
find_package(ordo 0.1 REQUIRED)
add_executable(user_rhs user_rhs.cpp)
target_link_libraries(user_rhs PRIVATE ordo::ordo)
