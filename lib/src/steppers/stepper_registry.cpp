// SPDX-License-Identifier: BSD-3-Clause
// Construction of the hand-written one-step methods by id.
#include "ordo/steppers/stepper_registry.hpp"

#include "ordo/steppers/constant_acceleration.hpp"
#include "ordo/steppers/explicit_euler.hpp"
#include "ordo/steppers/explicit_midpoint.hpp"
#include "ordo/steppers/implicit_steppers.hpp"
#include "ordo/steppers/rk4.hpp"
#include "ordo/steppers/symplectic_euler.hpp"
#include "ordo/steppers/velocity_verlet.hpp"

namespace ordo {

const std::vector<std::string>& stepper_names() {
  static const std::vector<std::string> names = {
      "euler", "symplectic-euler", "const-accel", "midpoint", "rk4", "verlet"};
  return names;
}

const std::vector<std::string>& implicit_stepper_names() {
  static const std::vector<std::string> names = {"implicit-euler", "implicit-euler-1",
                                                 "implicit-midpoint"};
  return names;
}

std::unique_ptr<Stepper> make_stepper(std::string_view name) {
  return make_stepper(name, NewtonOptions{});
}

std::unique_ptr<Stepper> make_stepper(std::string_view name, const NewtonOptions& newton) {
  if (name == "euler") return std::make_unique<ExplicitEuler>();
  if (name == "symplectic-euler") return std::make_unique<SymplecticEuler>();
  if (name == "const-accel") return std::make_unique<ConstantAcceleration>();
  if (name == "midpoint") return std::make_unique<ExplicitMidpoint>();
  if (name == "rk4") return std::make_unique<Rk4>();
  if (name == "verlet") return std::make_unique<VelocityVerlet>();
  if (name == "implicit-euler") return std::make_unique<ImplicitEuler>(newton);
  if (name == "implicit-euler-1") return std::make_unique<LinearlyImplicitEuler>(newton);
  if (name == "implicit-midpoint") return std::make_unique<ImplicitMidpoint>(newton);
  return nullptr;
}

}  // namespace ordo
