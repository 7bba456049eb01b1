// SPDX-License-Identifier: BSD-3-Clause
// Explicit Euler, the explicit midpoint rule, classical RK4 and the generic tableau-driven ERK.
#include <cmath>
#include <limits>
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
  y_cache_.resize(fsal() ? sys.size() : 0);
  y_start_.resize(tableau_.dense_order > 0 ? sys.size() : 0);
  cache_valid_ = false;
  rhs_evals_ = 0;
}

void ExplicitRk::stages_from(const OdeSystem& sys, int first, Real t, Real h, ConstVectorRef y) {
  const int s = tableau_.stages();
  for (int i = first; i < s; ++i) {
    stage_base(i, h, y, y_stage_);
    sys.rhs(t + tableau_.c(i) * h, y_stage_, k_.col(i));
  }
  rhs_evals_ += s - first;
}

void ExplicitRk::step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) {
  // FSAL: the last stage of the previous step is f(t, y) when this step starts where it ended.
  // The driver computes t_{n+1} as t0 + (n+1) h, which may differ from the t_n + h cached here by
  // an ulp or two of t: the cached stage is accepted within that (as velocity Verlet does).
  const int s = tableau_.stages();
  const Real t_slack = 4 * std::numeric_limits<Real>::epsilon() * (std::abs(t) + std::abs(h));
  int first = 0;
  if (cache_valid_ && std::abs(t - t_cache_) <= t_slack && y == y_cache_) {
    k_.col(0) = k_.col(s - 1);
    first = 1;
  }
  stages_from(sys, first, t, h, y);
  keep_step_start(h, y);
  if (fsal())
    y_next = y_stage_;  // the last stage's base is the solution (a_s = b)
  else
    combine(h, y, y_next);
  if (fsal()) {
    y_cache_ = y_next;
    t_cache_ = t + h;
    cache_valid_ = true;
  }
}

void ExplicitRk::step_with_error(const OdeSystem& sys, Real t, Real h, ConstVectorRef y,
                                 ConstVectorRef f0, VectorRef y_next, VectorRef f_next,
                                 VectorRef error) {
  if (!tableau_.has_embedding()) Stepper::step_with_error(sys, t, h, y, f0, y_next, f_next, error);
  cache_valid_ = false;  // the driver hands over f(t, y) itself
  k_.col(0) = f0;
  stages_from(sys, 1, t, h, y);
  keep_step_start(h, y);
  if (fsal())
    y_next = y_stage_;  // the last stage's base, y + h sum_j a_sj k_j with a_s = b: the solution
  else
    combine(h, y, y_next);
  weights_ = h * (tableau_.b - tableau_.b_embedded);
  add_combination(nullptr, tableau_.stages(), error);
  if (fsal()) f_next = k_.col(tableau_.stages() - 1);
}

void ExplicitRk::keep_step_start(Real h, ConstVectorRef y) {
  if (tableau_.dense_order == 0) return;
  y_start_ = y;
  h_last_ = h;
}

void ExplicitRk::interpolate(Real theta, VectorRef y) const {
  if (tableau_.dense_order == 0) {
    Stepper::interpolate(theta, y);
    return;
  }
  y = y_start_;
  for (int i = 0; i < tableau_.stages(); ++i) {
    Real w = 0, power = theta;  // b_i(theta) = sum_m dense(i, m) theta^(m+1)
    for (Eigen::Index m = 0; m < tableau_.dense.cols(); ++m, power *= theta)
      w += tableau_.dense(i, m) * power;
    if (w != 0.0) y += (h_last_ * w) * k_.col(i);
  }
}

}  // namespace ordo
