// SPDX-License-Identifier: BSD-3-Clause
// Spectrum estimates of a Jacobian: restarted Arnoldi with full reorthogonalisation, and the
// reduction of second-order systems with proportional damping to their stiffness block.
#include "ordo/studies/spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseLU>

namespace ordo {
namespace {

/// splitmix64: a portable, deterministic pseudo-random start vector in [-1, 1]^n.
Vector start_vector(Index n, std::uint64_t seed) {
  Vector v(n);
  std::uint64_t state = seed * 0x9E3779B97F4A7C15ULL + 0x632BE59BD9B4E019ULL;
  for (Index i = 0; i < n; ++i) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    v[i] = 2.0 * (static_cast<double>(z >> 11) * 0x1.0p-53) - 1.0;
  }
  return v;
}

constexpr Real converged_residual = 1e-6;  // relative residual of a Ritz pair kept as converged
constexpr Real snap_real_part = 1e-10;     // |Re lambda| <= this |lambda|: on the imaginary axis

/// The converged Ritz values of an estimate, and always the one of largest magnitude.
std::vector<std::complex<Real>> converged_values(const RitzEstimate& r) {
  std::vector<std::complex<Real>> out;
  std::size_t i_max = 0;
  for (std::size_t i = 0; i < r.values.size(); ++i)
    if (std::abs(r.values[i]) > std::abs(r.values[i_max])) i_max = i;
  for (std::size_t i = 0; i < r.values.size(); ++i)
    if (i == i_max || r.exact || r.residuals[i] <= converged_residual) out.push_back(r.values[i]);
  return out;
}

Real largest_residual(const RitzEstimate& r) {
  if (r.exact || r.values.empty()) return 0;
  std::size_t i_max = 0;
  for (std::size_t i = 0; i < r.values.size(); ++i)
    if (std::abs(r.values[i]) > std::abs(r.values[i_max])) i_max = i;
  return r.residuals[i_max];
}

/// The blocks K = da/dx and C = da/dv of J = [[0, I], [K, C]]; false when J lacks that form.
bool split_second_order(const SparseMatrix& J, SparseMatrix& K, SparseMatrix& C) {
  const Index n = J.rows();
  if (n % 2 != 0 || J.cols() != n) return false;
  const Index m = n / 2;
  std::vector<Eigen::Triplet<Real, std::int64_t>> k, c;
  Index identity = 0;
  for (Index col = 0; col < J.outerSize(); ++col)
    for (SparseMatrix::InnerIterator it(J, col); it; ++it) {
      const Index r = it.row();
      const Real v = it.value();
      if (r < m) {
        if (col == r + m) {
          if (v != 1.0) return false;
          ++identity;
        } else if (v != 0.0) {
          return false;
        }
      } else if (col < m) {
        k.emplace_back(r - m, col, v);
      } else {
        c.emplace_back(r - m, col - m, v);
      }
    }
  if (identity != m) return false;
  K.resize(m, m);
  C.resize(m, m);
  K.setFromTriplets(k.begin(), k.end());
  C.setFromTriplets(c.begin(), c.end());
  K.prune(0.0);
  C.prune(0.0);
  return true;
}

bool is_diagonal(const SparseMatrix& A) {
  for (Index col = 0; col < A.outerSize(); ++col)
    for (SparseMatrix::InnerIterator it(A, col); it; ++it)
      if (it.row() != col) return false;
  return true;
}

/// Least-squares C ~ alpha K + beta I; true when the relative residual is <= 1e-9.
bool fit_proportional(const SparseMatrix& K, const SparseMatrix& C, Real& alpha, Real& beta) {
  const Index m = K.rows();
  alpha = beta = 0;
  const Real cc = C.squaredNorm();
  if (cc == 0) return true;
  const Real kk = K.squaredNorm(), ck = C.cwiseProduct(K).sum();
  const Real tk = K.diagonal().sum(), tc = C.diagonal().sum();
  const Real det = kk * static_cast<Real>(m) - tk * tk;
  if (std::abs(det) > 1e-12 * kk * static_cast<Real>(m)) {
    alpha = (ck * static_cast<Real>(m) - tk * tc) / det;
    beta = (kk * tc - tk * ck) / det;
  } else if (kk > 0) {  // K is a multiple of I: take the stiffness-proportional fit
    alpha = ck / kk;
  } else {
    beta = tc / static_cast<Real>(m);
  }
  SparseMatrix I(m, m);
  I.setIdentity();
  const SparseMatrix R = C - alpha * K - beta * I;
  return R.norm() <= 1e-9 * std::sqrt(cc);
}

void snap(std::vector<std::complex<Real>>& values) {
  for (auto& l : values)
    if (std::abs(l.real()) <= snap_real_part * std::abs(l)) l = {0.0, l.imag()};
}

void finish(Spectrum& s) {
  snap(s.eigenvalues);
  s.lambda_max = 0;
  for (const auto& l : s.eigenvalues) s.lambda_max = std::max(s.lambda_max, std::abs(l));
  s.omega_max = 0;
  s.damping_ratio = 0;
  if (!s.modes.empty()) {
    for (const auto& mode : s.modes)
      if (mode.kappa < 0 && std::sqrt(-mode.kappa) > s.omega_max) {
        s.omega_max = std::sqrt(-mode.kappa);
        s.damping_ratio = -mode.gamma / (2 * s.omega_max) + 0.0;  // no -0
      }
  } else {
    for (const auto& l : s.eigenvalues) s.omega_max = std::max(s.omega_max, std::abs(l.imag()));
  }
}

}  // namespace

std::vector<std::complex<Real>> mode_eigenvalues(const OscillatorMode& mode) {
  const Real g = mode.gamma, k = mode.kappa;
  const Real disc = g * g + 4 * k;
  if (disc < 0) {
    const Real im = std::sqrt(-disc) / 2;
    return {{g / 2, im}, {g / 2, -im}};
  }
  // Real roots, computed without cancellation: r1 has the larger magnitude, r1 r2 = -kappa.
  const Real r1 = (g + std::copysign(std::sqrt(disc), g)) / 2;
  const Real r2 = r1 != 0 ? -k / r1 : 0.0;
  return {{r1, 0.0}, {r2, 0.0}};
}

RitzEstimate arnoldi(const std::function<void(const Vector&, Vector&)>& apply, Index n,
                     const SpectrumOptions& options) {
  RitzEstimate est;
  if (n < 1) return est;
  const Index m = std::min<Index>(n, std::max(1, options.krylov_dim));
  Vector start = start_vector(n, options.seed);
  start.normalize();
  Eigen::MatrixXd V(n, m + 1), H(m + 1, m);
  Vector w(n), v(n);
  for (int cycle = 1; cycle <= std::max(1, options.max_cycles); ++cycle) {
    V.col(0) = start;
    H.setZero();
    Index k = m;
    bool breakdown = false;
    for (Index j = 0; j < m; ++j) {
      v = V.col(j);
      apply(v, w);
      const Real wnorm = w.norm();
      for (int pass = 0; pass < 2; ++pass) {  // classical Gram-Schmidt, twice
        const Vector c = V.leftCols(j + 1).transpose() * w;
        w.noalias() -= V.leftCols(j + 1) * c;
        H.col(j).head(j + 1) += c;
      }
      const Real beta = w.norm();
      H(j + 1, j) = beta;
      if (!(beta > 1e-12 * std::max(wnorm, H.topLeftCorner(j + 1, j + 1).norm()))) {
        k = j + 1;  // invariant subspace: the Ritz values are eigenvalues
        breakdown = true;
        break;
      }
      V.col(j + 1) = w / beta;
    }
    const Eigen::EigenSolver<Eigen::MatrixXd> es(H.topLeftCorner(k, k));
    const Eigen::VectorXcd theta = es.eigenvalues();
    const Eigen::MatrixXcd S = es.eigenvectors();
    Index i_max = 0;
    for (Index i = 0; i < k; ++i)
      if (std::abs(theta[i]) > std::abs(theta[i_max])) i_max = i;
    const Real scale = std::max(std::abs(theta[i_max]), std::numeric_limits<Real>::min());
    est.values.assign(theta.data(), theta.data() + k);
    est.residuals.resize(static_cast<std::size_t>(k));
    for (Index i = 0; i < k; ++i)
      est.residuals[static_cast<std::size_t>(i)] =
          breakdown ? 0.0 : std::abs(H(k, k - 1)) * std::abs(S(k - 1, i)) / scale;
    est.dim = static_cast<int>(k);
    est.cycles = cycle;
    est.exact = breakdown;
    const bool last = breakdown || est.residuals[static_cast<std::size_t>(i_max)] <= options.tol ||
                      cycle >= options.max_cycles;
    const Eigen::VectorXcd x = V.leftCols(k) * S.col(i_max);
    start = x.real() + x.imag();
    if (last || !(start.norm() > 0)) {
      est.vectors = V.leftCols(k) * S;
      est.vectors.colwise().normalize();
      break;
    }
    start.normalize();
  }
  return est;
}

namespace {

/// Second-order structure: the modes from K and C when they are diagonal or proportional with a
/// real stiffness spectrum; s.estimator stays empty when neither holds.
void estimate_modes(const SparseMatrix& J, const SpectrumOptions& options, Spectrum& s) {
  SparseMatrix K, C;
  if (!split_second_order(J, K, C)) return;
  if (is_diagonal(K) && is_diagonal(C)) {
    s.estimator = "diagonal-modes";
    const Vector kd = K.diagonal(), cd = C.diagonal();
    for (Index i = 0; i < K.rows(); ++i) s.modes.push_back({kd[i], cd[i]});
  } else if (Real alpha = 0, beta = 0; fit_proportional(K, C, alpha, beta)) {
    const RitzEstimate r =
        arnoldi([&K](const Vector& x, Vector& out) { out = K * x; }, K.rows(), options);
    Real max_im = 0, max_abs = 0;
    for (const auto& v : r.values) {
      max_im = std::max(max_im, std::abs(v.imag()));
      max_abs = std::max(max_abs, std::abs(v));
    }
    if (max_im <= 1e-8 * max_abs) {  // a real stiffness spectrum: the mode map is exact
      s.estimator = "stiffness-arnoldi";
      s.alpha = alpha;
      s.beta = beta;
      s.krylov_dim = r.dim;
      s.cycles = r.cycles;
      s.residual = largest_residual(r);
      for (const auto& v : converged_values(r))
        s.modes.push_back({v.real(), alpha * v.real() + beta});
    }
  }
  for (const auto& mode : s.modes)
    for (const auto& l : mode_eigenvalues(mode)) s.eigenvalues.push_back(l);
}

/// J x at one state: the analytic sparse Jacobian, or a difference quotient of f.
std::function<void(const Vector&, Vector&)> jacobian_operator(const OdeSystem& sys, Real t,
                                                              ConstVectorRef y,
                                                              const SparseMatrix* J) {
  if (J) return [J](const Vector& x, Vector& out) { out = *J * x; };
  const Index n = sys.size();
  auto f0 = std::make_shared<Vector>(n), f1 = std::make_shared<Vector>(n);
  auto yc = std::make_shared<Vector>(y);
  sys.rhs(t, y, *f0);
  const Real e =
      std::sqrt(std::numeric_limits<Real>::epsilon()) * std::max<Real>(1, y.size() ? y.norm() : 0);
  return [&sys, t, n, e, f0, f1, yc](const Vector& x, Vector& out) {
    const Real xn = x.norm();
    if (xn == 0) {
      out.setZero(n);
      return;
    }
    const Vector yp = *yc + (e / xn) * x;
    sys.rhs(t, yp, *f1);
    out = (*f1 - *f0) * (xn / e);
  };
}

/// Arnoldi on the Jacobian (analytic, or J x by a difference quotient of f); for a second-order
/// system the modes read off the eigenvalues.
void estimate_jacobian_spectrum(const OdeSystem& sys, Real t, ConstVectorRef y,
                                const SparseMatrix* J, const SpectrumOptions& options,
                                Spectrum& s) {
  s.estimator = "jacobian-arnoldi";
  const auto apply = jacobian_operator(sys, t, y, J);
  const RitzEstimate r = arnoldi(apply, sys.size(), options);
  s.krylov_dim = r.dim;
  s.cycles = r.cycles;
  s.residual = largest_residual(r);
  s.eigenvalues = converged_values(r);
  snap(s.eigenvalues);
  if (sys.is_second_order())
    for (const auto& l : s.eigenvalues) {
      if (l.imag() < 0) continue;  // the conjugate partner gives the same mode
      const Real a = std::abs(l);
      if (l.imag() > 0)
        s.modes.push_back({-a * a, 2 * l.real()});
      else if (l.real() < 0)
        s.modes.push_back({-a * a, -2 * a});  // critically damped at w = |lambda|
    }
}

}  // namespace

Spectrum estimate_spectrum(const OdeSystem& sys, Real t, ConstVectorRef y,
                           const SpectrumOptions& options) {
  Spectrum s;
  s.size = sys.size();
  SparseMatrix J;
  const bool analytic = sys.has_jacobian();
  if (analytic) {
    sys.jacobian_pattern_at(t, y, J);
    sys.jacobian(t, y, J);
  }
  if (analytic && sys.is_second_order()) estimate_modes(J, options, s);  // work on the modes
  if (s.estimator.empty())
    estimate_jacobian_spectrum(sys, t, y, analytic ? &J : nullptr, options, s);
  finish(s);
  return s;
}

Eigen::MatrixXd dense_jacobian(const OdeSystem& sys, Real t, ConstVectorRef y) {
  const Index n = sys.size();
  if (sys.has_jacobian()) {
    SparseMatrix J;
    sys.jacobian_pattern_at(t, y, J);
    sys.jacobian(t, y, J);
    return Eigen::MatrixXd(J);
  }
  Eigen::MatrixXd J(n, n);
  Vector yp = y, fp(n), fm(n);
  for (Index j = 0; j < n; ++j) {
    const Real e =
        std::sqrt(std::numeric_limits<Real>::epsilon()) * std::max<Real>(1, std::abs(y[j]));
    yp[j] = y[j] + e;
    sys.rhs(t, yp, fp);
    yp[j] = y[j] - e;
    sys.rhs(t, yp, fm);
    yp[j] = y[j];
    J.col(j) = (fp - fm) / (2 * e);
  }
  return J;
}

namespace {

/// The Ritz pairs of shift-invert Arnoldi on (J - sigma I)^{-1}: the eigenvalues of J nearest
/// sigma, lambda = sigma + 1/theta, kept when their own residual ||J v - lambda v|| / (|lambda|
/// ||v||) is <= converged_residual. Those are the soft, lightly damped modes near the imaginary
/// axis and the growing ones of a buckling sheet, which Arnoldi on J itself (converging at the
/// stiff end) never sees. Empty when the shifted matrix cannot be factored.
std::vector<EigenPair> eigenpairs_near(const SparseMatrix& J, Real sigma,
                                       const SpectrumOptions& options) {
  const Index n = J.rows();
  SparseMatrix shifted = J;
  for (Index i = 0; i < n; ++i) shifted.coeffRef(i, i) -= sigma;
  shifted.makeCompressed();
  Eigen::SparseLU<SparseMatrix> lu;
  lu.compute(shifted);
  if (lu.info() != Eigen::Success) return {};
  const RitzEstimate r =
      arnoldi([&lu](const Vector& x, Vector& out) { out = lu.solve(x); }, n, options);
  std::vector<EigenPair> out;
  for (std::size_t i = 0; i < r.values.size(); ++i) {
    if (!(std::abs(r.values[i]) > 0)) continue;
    const std::complex<Real> lambda = sigma + 1.0 / r.values[i];
    if (lambda.imag() < 0) continue;  // one per conjugate pair
    const Eigen::VectorXcd v = r.vectors.col(static_cast<Index>(i));
    const Eigen::VectorXcd Jv = J.cast<std::complex<Real>>() * v;
    const Real residual = (Jv - lambda * v).norm() / (std::abs(lambda) * v.norm());
    if (residual <= converged_residual) out.push_back({lambda, v, residual});
  }
  return out;
}

}  // namespace

std::vector<EigenPair> jacobian_eigenpairs(const OdeSystem& sys, Real t, ConstVectorRef y,
                                           const SpectrumOptions& options, Index dense_limit) {
  std::vector<EigenPair> out;
  const Index n = sys.size();
  if (n <= dense_limit) {
    const Eigen::EigenSolver<Eigen::MatrixXd> es(dense_jacobian(sys, t, y));
    for (Index i = 0; i < n; ++i)
      if (es.eigenvalues()[i].imag() >= 0)
        out.push_back({es.eigenvalues()[i], es.eigenvectors().col(i).normalized()});
    return out;
  }
  SparseMatrix J;
  if (sys.has_jacobian()) {
    sys.jacobian_pattern_at(t, y, J);
    sys.jacobian(t, y, J);
  }
  const RitzEstimate r =
      arnoldi(jacobian_operator(sys, t, y, sys.has_jacobian() ? &J : nullptr), n, options);
  std::size_t i_max = 0;
  for (std::size_t i = 0; i < r.values.size(); ++i)
    if (std::abs(r.values[i]) > std::abs(r.values[i_max])) i_max = i;
  for (std::size_t i = 0; i < r.values.size(); ++i)
    if (r.values[i].imag() >= 0 && (i == i_max || r.exact || r.residuals[i] <= converged_residual))
      out.push_back(
          {r.values[i], r.vectors.col(static_cast<Index>(i)), r.exact ? 0.0 : r.residuals[i]});
  return out;
}

std::vector<EigenPair> soft_eigenpairs(const OdeSystem& sys, Real t, ConstVectorRef y,
                                       Real lambda_max, const SpectrumOptions& options) {
  if (!sys.has_jacobian() || !(lambda_max > 0)) return {};
  SparseMatrix J;
  sys.jacobian_pattern_at(t, y, J);
  sys.jacobian(t, y, J);
  // just right of 0: zero modes are common at rest, so sigma = 0 would be singular
  return eigenpairs_near(J, 1e-4 * lambda_max, options);
}

}  // namespace ordo
