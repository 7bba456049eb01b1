// SPDX-License-Identifier: BSD-3-Clause
// Exception types. Each carries a one-line message fit to print as it is.
#pragma once

#include <stdexcept>
#include <string>

namespace ordo {

/// Bad user input: a parameter, a flag, a scene file. The message names the place
/// ("scene.toml:12:5: ..." or "--param k: ..."); the tool exits with status 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A solver failed (a SUNDIALS error flag, a step budget exhausted); the tool exits with status 1.
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ordo
