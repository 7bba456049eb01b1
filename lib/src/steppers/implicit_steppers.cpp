// SPDX-License-Identifier: BSD-3-Clause
// Backward Euler, the linearly implicit (Baraff-Witkin) Euler step and the implicit midpoint
// rule, with the simplified Newton iteration they share (Hairer, Wanner, Solving ODEs II,
// sec. IV.8): the Newton matrix I - gamma J is set up once per step and reused while the
// iteration contracts.
#include "ordo/steppers/implicit_steppers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"
#include "ordo/core/interrupt.hpp"

namespace ordo {
namespace {

constexpr Real eps = std::numeric_limits<Real>::epsilon();

/// Significant digits of the numbers in Newton's messages and settings.
constexpr int digits = 9;

}  // namespace

// ------------------------------------------------------------------------- the Newton machinery

NewtonStepper::NewtonStepper(const IntegratorOptions& options)
    : requested_linsol_(options.linsol),
      ordering_(options.klu_ordering()),
      newton_options_(options.newton) {
  if (requested_linsol_ != LinearSolver::automatic && !is_newton_linear_solver(requested_linsol_))
    throw OptionError("linsol", std::string(to_string(requested_linsol_)) +
                                    " is not a linear solver of the hand-written implicit "
                                    "methods (valid: dense, klu, reduced-klu, reduced-cg)");
  IntegratorOptions newton_only;
  newton_only.newton = newton_options_;
  newton_only.validate();
}

NewtonStepper::~NewtonStepper() = default;

void NewtonStepper::init(const OdeSystem& sys) {
  const std::string method(name());
  if (!has_analytic_jacobian(sys))
    throw InputError(method + " needs an analytic Jacobian; system " + std::string(sys.name()) +
                     " has none");
  try {
    const LinearSolver solver =
        resolve_linear_solver(requested_linsol_, sys, DenseFactorization::eigen);
    newton_ = std::make_unique<NewtonSystem>(sys, solver, JacobianPart::full, ordering_);
  } catch (const OptionError& e) {
    throw OptionError(e.field(), method + ": " + e.message());
  }
  const Index n = sys.size();
  z_.setZero(n);
  dz_.setZero(n);
  r_.setZero(n);
  f_.setZero(n);
  y_stage_.setZero(n);
  z_trial_.setZero(n);
  dz_trial_.setZero(n);
  last_z_.setZero(n, stages());
  last_h_.assign(static_cast<std::size_t>(stages()), Real(0));
  rhs_evals_ = 0;
  newton_iterations_ = 0;
  backtracks_ = 0;
  damped_steps_ = 0;
}

LinearSolver NewtonStepper::linsol() const {
  return newton_ ? newton_->kind() : LinearSolver::automatic;
}

std::vector<std::pair<std::string, std::string>> NewtonStepper::settings() const {
  std::vector<std::pair<std::string, std::string>> s;
  const LinearSolver solver = newton_ ? newton_->kind() : requested_linsol_;
  s.emplace_back("linsol", std::string(to_string(solver)));
  if ((solver == LinearSolver::automatic || uses_klu(solver)) && solver != LinearSolver::reduced_cg)
    s.emplace_back("klu_ordering", std::string(to_string(ordering_)));
  if (!iterates()) {
    s.emplace_back("newton", "one linearised Newton step per step, Jacobian at (t, y_n)");
    return s;
  }
  s.emplace_back("newton_tol", format_number(newton_options_.tol, digits));
  s.emplace_back("newton_max_iterations", std::to_string(newton_options_.max_iterations));
  s.emplace_back("newton_iterations_per_setup",
                 std::to_string(newton_options_.iterations_per_setup));
  s.emplace_back("newton_max_contraction", format_number(newton_options_.max_contraction, digits));
  s.emplace_back("newton",
                 "simplified Newton from the previous step's increment scaled by the step ratio, "
                 "Jacobian at the start of each implicit stage, damped by Deuflhard's natural "
                 "monotonicity test");
  return s;
}

void NewtonStepper::linear_stats(IntegrationStats& stats) const {
  if (!newton_) return;
  const NewtonStats& s = newton_->stats();
  stats.jac_evals += s.jac_evals;
  stats.lin_setups += s.setups;
  stats.lin_solves += s.solves;
  stats.factorizations += s.factorizations;
  stats.lin_iters += s.cg_iterations;
  stats.lin_fallbacks += s.cg_fallbacks;
  stats.pattern_changes += s.pattern_changes;
  stats.matrix_nonzeros = std::max(stats.matrix_nonzeros, s.matrix_nonzeros);
  stats.factor_nonzeros = std::max(stats.factor_nonzeros, s.factor_nonzeros);
}

void NewtonStepper::setup(Real t_jac, ConstVectorRef y_jac, Real gamma, Real t, Real h,
                          bool reuse_jacobian) {
  if (!newton_->setup(t_jac, y_jac, gamma, reuse_jacobian))
    throw SolverError(std::string(name()) + ": the Newton matrix I - gamma J is singular at t = " +
                      format_number(t, digits) + " (h = " + format_number(h, digits) +
                      ", gamma = " + format_number(gamma, digits) + ")");
}

void NewtonStepper::linear_solve(Real gamma, Real y_norm) {
  // An iterative solve (reduced-cg) is converged when the residual's 2-norm is a tenth of the
  // Newton tolerance: A = I - gamma J has ||A^{-1}|| <= 1 for the damped spring systems it
  // serves, so the error of dz is below that too, and Newton's test is not disturbed. Direct
  // solvers ignore the tolerance.
  linear_solve_into(gamma, y_norm, dz_);
}

void NewtonStepper::linear_solve_into(Real gamma, Real y_norm, Vector& dz) {
  const Real tol = std::max(0.1 * newton_options_.tol * (1 + y_norm), 1e-12 * r_.norm());
  newton_->solve(r_, dz, gamma, tol);
}

void NewtonStepper::residual_at(const OdeSystem& sys, Real t_f, Real gamma, ConstVectorRef y,
                                ConstVectorRef z, VectorRef r) {
  y_stage_ = y + z;
  sys.rhs(t_f, y_stage_, f_);
  ++rhs_evals_;
  r = gamma * f_ - z;  // minus the residual of z - gamma f(t_f, y + z) = 0
}

void NewtonStepper::predict(int stage, Real h) {
  const auto i = static_cast<std::size_t>(stage);
  if (i < last_h_.size() && last_h_[i] > 0 && std::isfinite(last_h_[i])) {
    z_ = (h / last_h_[i]) * last_z_.col(stage);  // z ~ gamma f: proportional to h
  } else {
    z_.setZero();
  }
}

void NewtonStepper::remember(int stage, Real h) {
  const auto i = static_cast<std::size_t>(stage);
  if (i >= last_h_.size()) return;
  last_z_.col(stage) = z_;
  last_h_[i] = h;
}

Real NewtonStepper::damped_step(const OdeSystem& sys, Real t_f, Real gamma, ConstVectorRef y,
                                Real scale, Real y_norm) {
  // Deuflhard's natural monotonicity test (affine invariant: the level function is the size of
  // the simplified Newton correction, not of the residual, whose x and v parts of a stiff
  // spring system differ by orders of magnitude): lambda is accepted when
  // |M^{-1} r(z + lambda dz)| <= (1 - lambda / 4) |dz|, else halved. The trial correction for
  // lambda = 1 is the next iteration's: an undamped iteration costs nothing extra.
  const Real dz_norm = scale * dz_.lpNorm<Eigen::Infinity>();
  Real lambda = 1;
  for (int b = 0;; ++b) {
    z_trial_ = z_ + lambda * dz_;
    residual_at(sys, t_f, gamma, y, z_trial_, r_);
    linear_solve_into(gamma, y_norm, dz_trial_);
    const Real ratio = scale * dz_trial_.lpNorm<Eigen::Infinity>() / dz_norm;
    if (ratio <= 1 - lambda / 4 || b == max_backtracks || !std::isfinite(ratio)) {
      z_.swap(z_trial_);
      dz_.swap(dz_trial_);
      if (lambda < 1) ++damped_steps_;
      return lambda < 1 ? -ratio : ratio;  // negative: damped
    }
    lambda *= 0.5;
    ++backtracks_;
  }
}

void NewtonStepper::solve_stage(const OdeSystem& sys, Real t, Real h, Real t_f, Real gamma,
                                ConstVectorRef y, Real scale, int stage) {
  predict(stage, h);
  residual_at(sys, t_f, gamma, y, z_, r_);
  setup(t_f, y_stage_, gamma, t, h);  // the Jacobian at the predicted stage y + z
  Real y_norm = (y + scale * z_).lpNorm<Eigen::Infinity>();
  linear_solve(gamma, y_norm);
  int on_matrix = 1;    // solves on the current Newton matrix
  Real correction = 0;  // scale |dz|_inf of this iteration
  Real theta = 0;       // |dz_k| / |dz_{k-1}| (0: none yet)
  for (int k = 1; k <= newton_options_.max_iterations; ++k) {
    throw_if_interrupted();  // a large system's iteration may take long
    ++newton_iterations_;
    correction = scale * dz_.lpNorm<Eigen::Infinity>();
    y_norm = (y + scale * (z_ + dz_)).lpNorm<Eigen::Infinity>();
    if (!std::isfinite(correction) || !std::isfinite(y_norm))
      throw SolverError(std::string(name()) + ": Newton iterate is not finite at t = " +
                        format_number(t, digits) + " (h = " + format_number(h, digits) + ")");
    // At the round-off floor the corrections stop contracting: what is left is noise. The floor
    // is relative to the terms the residual gamma f - z cancels, z as well as y + z: a DIRK stage
    // whose base carries a large explicit stage (TR-BDF2 at h |lambda| >> 1) has |z| >> |y + z|.
    const Real terms = 1 + std::max(y_norm, scale * (z_ + dz_).lpNorm<Eigen::Infinity>());
    if (correction <= newton_options_.tol * (1 + y_norm) ||
        (theta > newton_options_.max_contraction && correction <= roundoff_ulps * eps * terms)) {
      z_ += dz_;
      remember(stage, h);
      return;
    }
    if (k == newton_options_.max_iterations) break;
    // The next iterate, damped when the full step does not pass the monotonicity test. Below
    // sqrt(newton.tol) the iteration is in its region of convergence and the test would only
    // see round-off: the full step is taken.
    bool damped = false;
    if (correction <= std::sqrt(newton_options_.tol) * (1 + y_norm)) {
      z_ += dz_;
      residual_at(sys, t_f, gamma, y, z_, r_);
      linear_solve(gamma, y_norm);
      theta = scale * dz_.lpNorm<Eigen::Infinity>() / correction;
    } else {
      theta = damped_step(sys, t_f, gamma, y, scale, y_norm);
      damped = theta < 0;
      theta = std::abs(theta);
    }
    ++on_matrix;
    if (damped || theta > newton_options_.max_contraction ||
        on_matrix > newton_options_.iterations_per_setup) {
      setup(t_f, y_stage_, gamma, t, h);  // the Jacobian at the current iterate (y_stage_)
      linear_solve(gamma, y_norm);        // this iteration's correction on the new matrix
      on_matrix = 1;
    }
  }
  throw SolverError(std::string(name()) + ": Newton did not converge at t = " +
                    format_number(t, digits) + ", |dy| = " + format_number(correction, digits) +
                    " after " + std::to_string(newton_options_.max_iterations) +
                    " iterations (h = " + format_number(h, digits) +
                    ", newton.tol = " + format_number(newton_options_.tol, digits) + ")");
}

// ------------------------------------------------------------------------------- the methods

void ImplicitEuler::step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) {
  solve_stage(sys, t, h, t + h, h, y, 1, 0);  // z = h f(t + h, y + z)
  y_next = y + z_;
}

void LinearlyImplicitEuler::step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y,
                                 VectorRef y_next) {
  sys.rhs(t, y, f_);
  ++rhs_evals_;
  setup(t, y, h, t, h);
  r_ = h * f_;
  linear_solve(h, y.lpNorm<Eigen::Infinity>());
  y_next = y + dz_;
}

void ImplicitMidpoint::step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y,
                            VectorRef y_next) {
  solve_stage(sys, t, h, t + h / 2, h / 2, y, 2, 0);  // Y = y + z, z = h/2 f(t + h/2, Y)
  y_next = y + 2 * z_;                                // 2 Y - y
}

// Stability functions, R(z) - 1 written without the cancellation of R(z) - 1 near z = 0.
std::complex<Real> ImplicitEuler::stability_increment(std::complex<Real> z) const {
  return z / (Real(1) - z);
}

std::complex<Real> LinearlyImplicitEuler::stability_increment(std::complex<Real> z) const {
  return z / (Real(1) - z);
}

std::complex<Real> ImplicitMidpoint::stability_increment(std::complex<Real> z) const {
  return z / (Real(1) - z / Real(2));
}

}  // namespace ordo
