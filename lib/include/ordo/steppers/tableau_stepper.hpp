// SPDX-License-Identifier: BSD-3-Clause
// What the steppers driven by a Butcher tableau share (ExplicitRk, Dirk): their declarations read
// off the tableau, the stage derivatives k_i, and the two sums of a Runge-Kutta step.
#pragma once

#include <algorithm>
#include <complex>
#include <string>
#include <string_view>
#include <utility>

#include <Eigen/Core>

#include "ordo/steppers/butcher_tableau.hpp"
#include "ordo/steppers/stepper.hpp"

namespace ordo {

/// @brief A Stepper (Base: Stepper or NewtonStepper) whose order, stages and R(z) are its
/// tableau's, with the workspace k (n x s, column i = k_i) and the sums
/// y + h sum_{j<i} a_ij k_j (a stage's base) and y + h sum_i b_i k_i (the step).
template <class Base>
class TableauStepper : public Base {
 public:
  std::string_view name() const override { return name_; }
  int order() const override { return tableau_.order; }
  int stages() const override { return tableau_.stages(); }
  Stepper::StabilityModel stability_model() const override {
    return Stepper::StabilityModel::dahlquist;
  }
  /// R(z) - 1 = z b^T (I - z A)^{-1} 1 (butcher_stability_increment()).
  std::complex<Real> stability_increment(std::complex<Real> z) const override {
    return butcher_stability_increment(tableau_, z);
  }
  const ButcherTableau& tableau() const { return tableau_; }

 protected:
  /// @param[in] name the registry id the stepper reports (name()); empty: the tableau's name
  /// @param[in] base_args the arguments of Base's constructor
  template <class... Args>
  TableauStepper(ButcherTableau tableau, std::string name, Args&&... base_args)
      : Base(std::forward<Args>(base_args)...),
        tableau_(std::move(tableau)),
        name_(name.empty() ? tableau_.name : std::move(name)) {}

  /// Sizes the stage derivatives for sys (n x s).
  void size_stages(const OdeSystem& sys) {
    k_.setZero(sys.size(), tableau_.stages());
    weights_.resize(tableau_.stages());
  }
  /// base = y + h sum_{j<i} a_ij k_j (zero coefficients skipped; no allocation).
  void stage_base(int i, Real h, ConstVectorRef y, VectorRef base) const {
    for (int j = 0; j < i; ++j) weights_(j) = h * tableau_.A(i, j);
    add_combination(&y, i, base);
  }
  /// y_next = y + h sum_i b_i k_i (zero weights skipped; no allocation).
  void combine(Real h, ConstVectorRef y, VectorRef y_next) const {
    weights_ = h * tableau_.b;
    add_combination(&y, tableau_.stages(), y_next);
  }
  /// @brief out = (y, or 0 when y is null) + sum_{j < m} weights_(j) k_j, in blocks of rows small
  /// enough for the first-level cache: each k_j and y is read once and out written once (a
  /// 7-stage pair's stage sums are memory-bound on large systems; a column-by-column update
  /// would read out again for every term).
  void add_combination(const ConstVectorRef* y, int m, VectorRef out) const {
    constexpr Index block = 512;  // 4 kB of each vector
    const Index n = out.size();
    for (Index r = 0; r < n; r += block) {
      const Index len = std::min(block, n - r);
      auto o = out.segment(r, len);
      if (y)
        o = y->segment(r, len);
      else
        o.setZero();
      for (int j = 0; j < m; ++j)
        if (weights_(j) != 0.0) o += weights_(j) * k_.col(j).segment(r, len);
    }
  }

  ButcherTableau tableau_;
  std::string name_;
  Eigen::MatrixXd k_;
  mutable Vector weights_;  // h a_ij or h b_i of the sum being formed
};

}  // namespace ordo
