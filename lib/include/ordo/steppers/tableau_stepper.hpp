// SPDX-License-Identifier: BSD-3-Clause
// What the steppers driven by a Butcher tableau share (ExplicitRk, Dirk): their declarations read
// off the tableau, the stage derivatives k_i, and the two sums of a Runge-Kutta step.
#pragma once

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
  /// base = y + h sum_{j<i} a_ij k_j, as one matrix-vector product over the stages (one pass
  /// over memory instead of one per stage; no allocation).
  void stage_base(int i, Real h, ConstVectorRef y, VectorRef base) const {
    base = y;
    if (i == 0) return;
    weights_.head(i) = h * tableau_.A.row(i).head(i).transpose();
    base.noalias() += k_.leftCols(i) * weights_.head(i);
  }
  /// y_next = y + h sum_i b_i k_i (one matrix-vector product; no allocation).
  void combine(Real h, ConstVectorRef y, VectorRef y_next) const {
    y_next = y;
    weights_ = h * tableau_.b;
    y_next.noalias() += k_ * weights_;
  }

  ButcherTableau tableau_;
  std::string name_;
  Eigen::MatrixXd k_;
  mutable Vector weights_;  // h a_ij or h b_i of the sum being formed
};

}  // namespace ordo
