// SPDX-License-Identifier: BSD-3-Clause
// Defaults of the Stepper interface: a method that does not declare a stability model throws
// when asked for one; a method without linear solves reports no linear-solver counters.
#include "ordo/steppers/stepper.hpp"

#include <stdexcept>
#include <string>

namespace ordo {

std::complex<Real> Stepper::stability_increment(std::complex<Real>) const {
  throw std::logic_error("method '" + std::string(name()) +
                         "' declares no stability function R(z) (not a Dahlquist-model method)");
}

void Stepper::linear_stats(IntegrationStats&) const {}

Eigen::Matrix2d Stepper::oscillator_increment(Real, Real) const {
  throw std::logic_error("method '" + std::string(name()) +
                         "' declares no oscillator amplification matrix");
}

void Stepper::step_with_error(const OdeSystem&, Real, Real, ConstVectorRef, ConstVectorRef,
                              VectorRef, VectorRef, VectorRef) {
  throw std::logic_error("method '" + std::string(name()) + "' has no error estimate");
}

void Stepper::interpolate(Real, VectorRef) const {
  throw std::logic_error("method '" + std::string(name()) + "' has no interpolant of its own");
}

}  // namespace ordo
