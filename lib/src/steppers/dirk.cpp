// SPDX-License-Identifier: BSD-3-Clause
// The diagonally implicit Runge-Kutta stepper: one Newton solve per implicit stage
// (NewtonStepper::solve_stage), the stage derivatives recovered from the solved increments.
#include "ordo/steppers/dirk.hpp"

#include <stdexcept>
#include <utility>

namespace ordo {

Dirk::Dirk(ButcherTableau tableau, std::string name, const IntegratorOptions& options)
    : TableauStepper(std::move(tableau), std::move(name), options) {
  if (!tableau_.diagonally_implicit)
    throw std::invalid_argument("Dirk: " + tableau_.name +
                                " is not diagonally implicit (use ExplicitRk, explicit_rk.hpp)");
}

void Dirk::init(const OdeSystem& sys) {
  NewtonStepper::init(sys);
  size_stages(sys);
  base_.setZero(sys.size());
}

void Dirk::step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) {
  const int s = tableau_.stages();
  for (int i = 0; i < s; ++i) {
    stage_base(i, h, y, base_);
    const Real t_i = t + tableau_.c(i) * h;
    const Real gamma = h * tableau_.A(i, i);
    if (gamma == 0.0) {  // an explicit stage
      sys.rhs(t_i, base_, k_.col(i));
      ++rhs_evals_;
      continue;
    }
    solve_stage(sys, t, h, t_i, gamma, base_, 1, i);  // z = gamma f(t_i, base_i + z)
    k_.col(i) = z_ / gamma;
  }
  combine(h, y, y_next);
}

}  // namespace ordo
