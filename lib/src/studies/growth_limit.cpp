// SPDX-License-Identifier: BSD-3-Clause
// The growth limit: states along the trajectory with their eigenpairs, the actual stepper's
// one-step amplification of seeded modes (finite differences of its step), and the bisection on
// h against the exact flow's exp(h lambda). Method: docs/stability.md, "Growth limit".
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>

#include <Eigen/Eigenvalues>

#include "ordo/core/errors.hpp"
#include "ordo/integrate/run.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/studies/stability.hpp"

namespace ordo {
namespace {

constexpr Real inf = std::numeric_limits<Real>::infinity();
constexpr Real converged_pair_residual = 1e-6;  // as jacobian_eigenpairs() keeps them

/// The state's spectrum, eigenpairs and growth verdict.
TrajectoryState make_state(const OdeSystem& sys, Real t, const Vector& y,
                           const SpectrumOptions& options, Index dense_limit) {
  TrajectoryState s;
  s.t = t;
  s.y = y;
  s.spectrum = estimate_spectrum(sys, t, y, options);
  s.pairs = jacobian_eigenpairs(sys, t, y, options, dense_limit);
  s.dense = sys.size() <= dense_limit;
  Real lambda_max = 0;
  bool first = true;
  for (const EigenPair& p : s.pairs) {
    if (p.residual > converged_pair_residual) continue;  // an unconverged Ritz value says nothing
    lambda_max = std::max(lambda_max, std::abs(p.lambda));
    if (first || p.lambda.real() > s.max_real_eigenvalue.real()) s.max_real_eigenvalue = p.lambda;
    first = false;
  }
  // Above the dense limit the seeds are the stiff end of the spectrum; whether the physics grows
  // is decided on the soft end too, where a buckling sheet's growing modes are.
  if (!s.dense)
    for (const EigenPair& p : soft_eigenpairs(sys, t, y, lambda_max, options))
      if (p.lambda.real() > s.max_real_eigenvalue.real()) s.max_real_eigenvalue = p.lambda;
  s.physics_grows = s.max_real_eigenvalue.real() > physics_growth_floor * lambda_max;
  return s;
}

/// The tight adaptive method of the trajectory: cvode-bdf when SUNDIALS is built in.
std::string trajectory_method() {
  for (const MethodInfo& info : methods())
    if (info.name == "cvode-bdf") return info.name;
  return "rk4-adaptive";
}

/// The linear limit of one mode under the growth criterion (tau), by the method's stability
/// model (infinity: none).
Real mode_limit(const Stepper& method, std::complex<Real> lambda) {
  const Real a = std::abs(lambda);
  if (!(a > 0)) return inf;
  if (method.stability_model() == Stepper::StabilityModel::dahlquist)
    return ray_limit(method, lambda, growth_tolerance) / a;
  if (method.stability_model() == Stepper::StabilityModel::oscillator && lambda.real() <= 0)
    return oscillator_limit(method, -lambda.real() / a, growth_tolerance) / a;
  return inf;
}

/// Orthonormal columns spanning the given vectors (modified Gram-Schmidt twice; vectors that
/// are dependent to 1e-8 are dropped).
Eigen::MatrixXd orthonormal_basis(const std::vector<Vector>& vectors) {
  std::vector<Vector> basis;
  for (Vector v : vectors) {
    const Real norm0 = v.norm();
    if (!(norm0 > 0)) continue;
    for (int pass = 0; pass < 2; ++pass)
      for (const Vector& q : basis) v -= q.dot(v) * q;
    if (v.norm() > 1e-8 * norm0) basis.push_back(v.normalized());
  }
  Eigen::MatrixXd Q(vectors.empty() ? 0 : vectors.front().size(), static_cast<Index>(basis.size()));
  for (std::size_t j = 0; j < basis.size(); ++j) Q.col(static_cast<Index>(j)) = basis[j];
  return Q;
}

/// The subspace of a seed for an oscillator-model method: span{[Re x; 0], [Im x; 0], [0; Re x],
/// [0; Im x]}, x the position part of the eigenvector (a mode's (x, v) plane).
Eigen::MatrixXd oscillator_subspace(const OdeSystem& sys, const EigenPair& p) {
  const Index m = sys.size() / 2;
  std::vector<Vector> parts;
  for (const Vector& part : {Vector(p.vector.real().head(m)), Vector(p.vector.imag().head(m))})
    for (Index block = 0; block < 2; ++block) {
      Vector v = Vector::Zero(sys.size());
      v.segment(block * m, m) = part;
      parts.push_back(std::move(v));
    }
  return orthonormal_basis(parts);
}

/// A seed: its eigenvalue and subspace.
struct Seed {
  std::complex<Real> lambda;
  Eigen::VectorXcd vector;  ///< Dahlquist model: the Rayleigh quotient's eigenvector
  Eigen::MatrixXd basis;    ///< oscillator model: the subspace (empty otherwise)
};

/// The seeds of a state for a method (GrowthLimit contract), in a deterministic order.
std::vector<Seed> select_seeds(const Stepper& method, const OdeSystem& sys,
                               const TrajectoryState& state) {
  const std::size_t n = state.pairs.size();
  if (n == 0) return {};
  Real lambda_max = 0;
  for (const EigenPair& p : state.pairs) lambda_max = std::max(lambda_max, std::abs(p.lambda));
  std::vector<Real> limit(n, inf);
  for (std::size_t i = 0; i < n; ++i)
    if (std::abs(state.pairs[i].lambda) > zero_mode_floor * lambda_max)
      limit[i] = mode_limit(method, state.pairs[i].lambda);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return limit[a] < limit[b]; });
  std::vector<std::size_t> chosen(order.begin(),
                                  order.begin() + std::min<std::size_t>(n, growth_limiting_modes));
  std::size_t largest = 0, most_growing = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (std::abs(state.pairs[i].lambda) > std::abs(state.pairs[largest].lambda)) largest = i;
    if (state.pairs[i].lambda.real() > state.pairs[most_growing].lambda.real()) most_growing = i;
  }
  for (const std::size_t extra : {largest, most_growing})
    if (std::find(chosen.begin(), chosen.end(), extra) == chosen.end()) chosen.push_back(extra);
  const bool oscillator =
      method.stability_model() == Stepper::StabilityModel::oscillator && sys.is_second_order();
  std::vector<Seed> seeds;
  for (const std::size_t i : chosen)
    seeds.push_back({state.pairs[i].lambda, state.pairs[i].vector,
                     oscillator ? oscillator_subspace(sys, state.pairs[i]) : Eigen::MatrixXd()});
  return seeds;
}

}  // namespace

std::vector<TrajectoryState> trajectory_states(const Problem& problem, Real t_end,
                                               const SpectrumOptions& options, Index dense_limit) {
  const OdeSystem& sys = *problem.system;
  std::vector<TrajectoryState> states;
  states.push_back(make_state(sys, problem.t0, problem.y0, options, dense_limit));
  std::vector<Real> times;
  for (int i = 1; i <= trajectory_state_count; ++i)
    times.push_back(i == trajectory_state_count
                        ? t_end
                        : problem.t0 + (t_end - problem.t0) * i / trajectory_state_count);
  Vector y(sys.size());
  if (problem.exact) {
    for (const Real t : times) {
      problem.exact->exact(t, y);
      states.push_back(make_state(sys, t, y, options, dense_limit));
    }
    return states;
  }
  IntegratorOptions o;
  o.rtol = 1e-8;
  o.atol = 1e-10 * std::max<Real>(1, problem.y0.lpNorm<Eigen::Infinity>());
  const std::unique_ptr<Integrator> integrator = make_integrator(trajectory_method(), o);
  integrator->init(sys, problem.t0, problem.y0);
  for (const Real t : times) {
    try {
      integrator->advance_to(t);
    } catch (const SolverError&) {
      break;  // the states reached so far
    }
    if (!integrator->state().allFinite()) break;
    states.push_back(make_state(sys, t, integrator->state(), options, dense_limit));
  }
  return states;
}

namespace {

/// M q for one direction q (unit norm): central differences of the step at eps and eps/2,
/// combined by Richardson extrapolation (truncation O(eps^4) instead of O(eps^2)).
Vector linearised_step(Stepper& stepper, const OdeSystem& sys, Real t, ConstVectorRef y,
                       const Vector& q, Real h) {
  const Index n = sys.size();
  const Real eps = growth_fd_step * std::max<Real>(1, y.lpNorm<Eigen::Infinity>());
  Vector yp(n), plus(n), minus(n);
  auto central = [&](Real e) {
    yp = y + e * q;
    stepper.step(sys, t, h, yp, plus);
    yp = y - e * q;
    stepper.step(sys, t, h, yp, minus);
    return Vector((plus - minus) / (2 * e));
  };
  return (4 * central(eps / 2) - central(eps)) / 3;
}

/// The exact flow over one step h, to well below tau: RK4 in substeps of |h lambda_max| <= 0.02
/// (its relative error per substep, |z|^5 / 120 ~ 3e-11, times at most a few hundred substeps
/// near the explicit limits stays below 1e-8). Its linearisation is the flow's own variational
/// map, which on a moving nonlinear state differs from exp(h J(y*)) by O(h^2 J' f).
class FlowStepper final : public Stepper {
 public:
  explicit FlowStepper(Real lambda_max) : lambda_max_(lambda_max) {}
  std::string_view name() const override { return "exact-flow"; }
  int order() const override { return 4; }
  int stages() const override { return 4; }
  void init(const OdeSystem& sys) override {
    rk4_->init(sys);
    z_.resize(sys.size());
  }
  void step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) override {
    const auto n = static_cast<std::int64_t>(std::ceil(std::abs(h) * lambda_max_ / 0.02));
    const std::int64_t substeps = std::max<std::int64_t>(1, n);
    const Real dt = h / static_cast<Real>(substeps);
    y_next = y;
    for (std::int64_t i = 0; i < substeps; ++i) {
      rk4_->step(sys, t + static_cast<Real>(i) * dt, dt, y_next, z_);
      y_next = z_;
    }
  }

 private:
  Real lambda_max_;
  std::unique_ptr<Stepper> rk4_ = make_stepper("rk4");
  Vector z_;
};

}  // namespace

Real step_amplification(Stepper& stepper, const OdeSystem& sys, Real t, ConstVectorRef y,
                        const Eigen::MatrixXd& Q, Real h) {
  const Index d = Q.cols();
  if (d == 0) return 0;
  Eigen::MatrixXd MQ(sys.size(), d);
  for (Index j = 0; j < d; ++j) MQ.col(j) = linearised_step(stepper, sys, t, y, Q.col(j), h);
  const Eigen::MatrixXd B = Q.transpose() * MQ;
  if (!B.allFinite()) return inf;
  return Eigen::EigenSolver<Eigen::MatrixXd>(B, false).eigenvalues().cwiseAbs().maxCoeff();
}

std::complex<Real> step_multiplier(Stepper& stepper, const OdeSystem& sys, Real t, ConstVectorRef y,
                                   const Eigen::VectorXcd& v, Real h) {
  const Vector re = v.real(), im = v.imag();
  Eigen::VectorXcd Mv = linearised_step(stepper, sys, t, y, re, h).cast<std::complex<Real>>();
  if (im.squaredNorm() > 0)
    Mv += std::complex<Real>(0, 1) * linearised_step(stepper, sys, t, y, im, h);
  return v.dot(Mv) / v.squaredNorm();  // dot() conjugates its first argument
}

GrowthLimit growth_h_max(const OdeSystem& sys, const TrajectoryState& state,
                         const std::string& method, const IntegratorOptions& method_options,
                         Real h_start, Real h_min, Real h_cap, const MeasureOptions& options) {
  GrowthLimit g;
  const std::unique_ptr<Stepper> stepper = make_stepper(method, method_options);
  stepper->init(sys);
  const std::vector<Seed> seeds = select_seeds(*stepper, sys, state);
  g.seeds = static_cast<int>(seeds.size());
  Real lambda_max = 0;
  for (const EigenPair& p : state.pairs) lambda_max = std::max(lambda_max, std::abs(p.lambda));
  FlowStepper flow_stepper(lambda_max);
  flow_stepper.init(sys);
  auto amplification = [&](Stepper& s, const Seed& seed, Real h) {
    return seed.basis.cols() > 0
               ? step_amplification(s, sys, state.t, state.y, seed.basis, h)
               : std::abs(step_multiplier(s, sys, state.t, state.y, seed.vector, h));
  };
  auto not_amplified = [&](Real h) {
    try {
      for (const Seed& seed : seeds) {
        const Real rho = amplification(*stepper, seed, h);
        if (rho <= std::max<Real>(1, std::exp(h * seed.lambda.real())) * (1 + growth_tolerance))
          continue;
        // Above the linear flow: confirm against the flow's own variational map (only here,
        // it costs up to a few hundred RK4 substeps).
        if (!(rho <=
              std::max<Real>(1, amplification(flow_stepper, seed, h)) * (1 + growth_tolerance)))
          return false;
      }
    } catch (const SolverError&) {
      return false;
    }
    return true;
  };
  const MeasuredLimit m = search_h_max(not_amplified, h_start, h_min, h_cap, options);
  g.h_max = m.h_max;
  g.capped = m.capped;
  g.trials = m.runs;
  return g;
}

}  // namespace ordo
