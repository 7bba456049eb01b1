// SPDX-License-Identifier: BSD-3-Clause
// Explicit Euler, the explicit midpoint rule, classical RK4 and the generic tableau-driven ERK.
#include <stdexcept>
#include <utility>

#include "ordo/steppers/explicit_euler.hpp"
#include "ordo/steppers/explicit_midpoint.hpp"
#include "ordo/steppers/explicit_rk.hpp"
#include "ordo/steppers/rk4.hpp"

namespace ordo {

void ExplicitEuler::init(const OdeSystem& sys) {
  k_.resize(sys.size());
  rhs_evals_ = 0;
}

void ExplicitEuler::step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) {
  sys.rhs(t, y, k_);
  y_next = y + h * k_;
  rhs_evals_ += 1;
}

void ExplicitMidpoint::init(const OdeSystem& sys) {
  k_.resize(sys.size());
  y_stage_.resize(sys.size());
  rhs_evals_ = 0;
}

void ExplicitMidpoint::step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y,
                            VectorRef y_next) {
  sys.rhs(t, y, k_);
  y_stage_ = y + (h / 2) * k_;
  sys.rhs(t + h / 2, y_stage_, k_);
  y_next = y + h * k_;
  rhs_evals_ += 2;
}

void Rk4::init(const OdeSystem& sys) {
  k_.resize(sys.size());
  y_stage_.resize(sys.size());
  rhs_evals_ = 0;
}

void Rk4::step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) {
  const Real h2 = h / 2, h3 = h / 3, h6 = h / 6;
  sys.rhs(t, y, k_);  // k1
  y_next = y + h6 * k_;
  y_stage_ = y + h2 * k_;
  sys.rhs(t + h2, y_stage_, k_);  // k2
  y_next += h3 * k_;
  y_stage_ = y + h2 * k_;
  sys.rhs(t + h2, y_stage_, k_);  // k3
  y_next += h3 * k_;
  y_stage_ = y + h * k_;
  sys.rhs(t + h, y_stage_, k_);  // k4
  y_next += h6 * k_;
  rhs_evals_ += 4;
}

// Stability functions: R(z) - 1 in Horner form, so that small z loses no digits.
std::complex<Real> ExplicitEuler::stability_increment(std::complex<Real> z) const { return z; }

std::complex<Real> ExplicitMidpoint::stability_increment(std::complex<Real> z) const {
  return z * (Real(1) + z / Real(2));
}

std::complex<Real> Rk4::stability_increment(std::complex<Real> z) const {
  return z * (Real(1) + z * (Real(1) / 2 + z * (Real(1) / 6 + z / Real(24))));
}

ExplicitRk::ExplicitRk(ButcherTableau tableau, std::string name)
    : TableauStepper(std::move(tableau), std::move(name)) {
  if (tableau_.diagonally_implicit)
    throw std::invalid_argument("ExplicitRk: " + tableau_.name +
                                " is diagonally implicit (use Dirk, dirk.hpp)");
}

void ExplicitRk::init(const OdeSystem& sys) {
  size_stages(sys);
  y_stage_.resize(sys.size());
  rhs_evals_ = 0;
}

void ExplicitRk::step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) {
  const int s = tableau_.stages();
  for (int i = 0; i < s; ++i) {
    stage_base(i, h, y, y_stage_);
    sys.rhs(t + tableau_.c(i) * h, y_stage_, k_.col(i));
  }
  combine(h, y, y_next);
  rhs_evals_ += s;
}

}  // namespace ordo
