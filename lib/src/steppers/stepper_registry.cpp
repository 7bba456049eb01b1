// SPDX-License-Identifier: BSD-3-Clause
// Construction of the hand-written one-step methods by id.
#include "ordo/steppers/stepper_registry.hpp"

#include "ordo/steppers/constant_acceleration.hpp"
#include "ordo/steppers/explicit_euler.hpp"
#include "ordo/steppers/explicit_midpoint.hpp"
#include "ordo/steppers/rk4.hpp"
#include "ordo/steppers/symplectic_euler.hpp"
#include "ordo/steppers/velocity_verlet.hpp"

namespace ordo {

const std::vector<std::string>& stepper_names() {
  static const std::vector<std::string> names = {
      "euler", "symplectic-euler", "const-accel", "midpoint", "rk4", "verlet"};
  return names;
}

std::unique_ptr<Stepper> make_stepper(std::string_view name) {
  if (name == "euler") return std::make_unique<ExplicitEuler>();
  if (name == "symplectic-euler") return std::make_unique<SymplecticEuler>();
  if (name == "const-accel") return std::make_unique<ConstantAcceleration>();
  if (name == "midpoint") return std::make_unique<ExplicitMidpoint>();
  if (name == "rk4") return std::make_unique<Rk4>();
  if (name == "verlet") return std::make_unique<VelocityVerlet>();
  return nullptr;
}

}  // namespace ordo
