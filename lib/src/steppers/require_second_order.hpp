// SPDX-License-Identifier: BSD-3-Clause
// The check every second-order stepper's init() makes (private to lib/src/steppers).
#pragma once

#include <stdexcept>
#include <string>

#include "ordo/steppers/stepper.hpp"

namespace ordo::detail {

/// @brief The number of positions n/2 of sys.
/// @throws std::invalid_argument naming the method when sys is not second-order (y = [x; v])
inline Index require_second_order(const Stepper& stepper, const OdeSystem& sys) {
  if (!sys.is_second_order())
    throw std::invalid_argument("method '" + std::string(stepper.name()) +
                                "' needs a second-order system (y = [x; v]); '" +
                                std::string(sys.name()) + "' is not one");
  return sys.size() / 2;
}

}  // namespace ordo::detail
