// SPDX-License-Identifier: BSD-3-Clause
// `ordo stability`: placeholder until the study lands (it reports that and exits with status 1).
#include <iostream>

#include "commands.hpp"

namespace ordo::cli {

int cmd_stability(const Invocation&) {
  std::cerr << "ordo stability: not available in this build yet\n";
  return 1;
}

}  // namespace ordo::cli
