// SPDX-License-Identifier: BSD-3-Clause
// The versions of the libraries ordo was compiled against, for the provenance of results.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace ordo {

/// @brief The libraries ordo was compiled against and their versions, read from their headers:
/// ("sundials", "6.4.1"), ("eigen", "3.4.0"), ("klu", "1.3.9") (SuiteSparse's KLU),
/// ("tomlplusplus", "3.3.0"), ("boost", "1.74") in that order.
std::vector<std::pair<std::string, std::string>> dependency_versions();

}  // namespace ordo
