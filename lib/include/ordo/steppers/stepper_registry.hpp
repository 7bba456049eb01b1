// SPDX-License-Identifier: BSD-3-Clause
// The hand-written fixed-step methods by name. The full method registry (methods/registry.hpp)
// builds on it.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "ordo/steppers/implicit_steppers.hpp"
#include "ordo/steppers/stepper.hpp"

namespace ordo {

/// Ids of the hand-written explicit one-step methods: euler, symplectic-euler, const-accel,
/// midpoint, rk4, verlet.
const std::vector<std::string>& stepper_names();

/// Ids of the hand-written implicit one-step methods (NewtonStepper): implicit-euler,
/// implicit-euler-1, implicit-midpoint.
const std::vector<std::string>& implicit_stepper_names();

/// @brief A new stepper by id (explicit or implicit); nullptr for an unknown id. The implicit
/// methods get the default NewtonOptions (the default linear solver, newton_tol 1e-12).
std::unique_ptr<Stepper> make_stepper(std::string_view name);

/// @brief As make_stepper(name), with the linear solver and Newton tolerance of the implicit
/// methods (the explicit ones ignore newton).
/// @throws InputError from the implicit methods' constructors for bad options.
std::unique_ptr<Stepper> make_stepper(std::string_view name, const NewtonOptions& newton);

}  // namespace ordo
