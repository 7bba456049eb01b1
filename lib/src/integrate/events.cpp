// SPDX-License-Identifier: BSD-3-Clause
// Events: the declaration's own checks.
#include "ordo/integrate/events.hpp"

#include <stdexcept>
#include <string>

namespace ordo {

void Events::validate() const {
  if (!values) throw std::invalid_argument("events: no values function");
  bool any_reset = false;
  for (const EventSpec& spec : specs) {
    if (spec.direction < -1 || spec.direction > 1) {
      throw std::invalid_argument("event '" + spec.name + "': direction " +
                                  std::to_string(spec.direction) + " is not -1, 0 or 1");
    }
    any_reset = any_reset || spec.resets;
  }
  if (any_reset && !reset)
    throw std::invalid_argument("events: an event resets the state but there is no reset function");
}

}  // namespace ordo
