// SPDX-License-Identifier: BSD-3-Clause
// The hand-written fixed-step methods by name. The full method registry (methods/registry.hpp)
// builds on it.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "ordo/steppers/stepper.hpp"

namespace ordo {

/// Ids of the hand-written one-step methods: euler, symplectic-euler, const-accel, midpoint,
/// rk4, verlet.
const std::vector<std::string>& stepper_names();

/// @brief A new stepper by id; nullptr for an unknown id.
std::unique_ptr<Stepper> make_stepper(std::string_view name);

}  // namespace ordo
