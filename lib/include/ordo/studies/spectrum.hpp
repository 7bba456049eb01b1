// SPDX-License-Identifier: BSD-3-Clause
// Estimates of the spectrum of a system's Jacobian at a state, for predicted stability limits:
// restarted Arnoldi (Lanczos for symmetric operators) on the sparse Jacobian, or, for second-order
// systems y' = [v; a] whose damping is proportional to the stiffness, on the stiffness block
// K = da/dx alone, giving the oscillator modes x'' = kappa x + gamma x'. Method: docs/stability.md.
#pragma once

#include <complex>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ordo/core/ode_system.hpp"

namespace ordo {

/// @brief One mode x'' = kappa x + gamma x' of a linear second-order system: undamped frequency
/// w = sqrt(-kappa) (kappa < 0), damping ratio zeta = -gamma / (2 w). Its two eigenvalues of
/// J = [[0, 1], [kappa, gamma]] are the roots of lambda^2 - gamma lambda - kappa = 0.
struct OscillatorMode {
  Real kappa = 0;
  Real gamma = 0;
};

/// @brief Options of the Krylov eigenvalue estimate.
struct SpectrumOptions {
  int krylov_dim = 80;     ///< Arnoldi basis per cycle (capped at the operator's size)
  int max_cycles = 30;     ///< restarts, each from the Ritz vector of the largest |theta|
  Real tol = 1e-10;        ///< stop when that Ritz pair's relative residual is below this
  std::uint64_t seed = 1;  ///< the deterministic pseudo-random start vector
};

/// @brief Ritz values of an operator from restarted Arnoldi.
struct RitzEstimate {
  std::vector<std::complex<Real>> values;  ///< all Ritz values of the last cycle
  std::vector<Real> residuals;             ///< ||A x - theta x|| / max|theta| for each, ||x|| = 1
  int dim = 0;                             ///< Krylov dimension of the last cycle
  int cycles = 0;                          ///< cycles run
  bool exact = false;  ///< an invariant subspace was found (the values are exact)
  /// The Ritz vectors of the last cycle (n x dim, unit columns), one per value.
  Eigen::MatrixXcd vectors;
};

/// @brief Restarted Arnoldi with full (twice iterated Gram-Schmidt) reorthogonalisation.
/// @param[in] apply y = A x for vectors of size n
/// @param[in] n the operator's size, >= 1
/// Contract:
/// - each cycle builds an Arnoldi basis of dimension min(n, krylov_dim) and computes the
///   eigenvalues of the Hessenberg matrix (Eigen::EigenSolver);
/// - the next cycle starts from the (real part plus imaginary part of the) Ritz vector of the
///   largest |theta|; the loop stops when its residual is below tol, an invariant subspace is
///   found, or after max_cycles cycles;
/// - for a symmetric A this is Lanczos with full reorthogonalisation: real Ritz values that
///   converge first at both ends of the spectrum.
RitzEstimate arnoldi(const std::function<void(const Vector&, Vector&)>& apply, Index n,
                     const SpectrumOptions& options = {});

/// @brief The estimated spectrum of J = df/dy at one state.
struct Spectrum {
  /// How it was obtained: "diagonal-modes" (K and C diagonal: exact modes), "stiffness-arnoldi"
  /// (C = alpha K + beta I: Arnoldi on K, exact mode map), "jacobian-arnoldi" (Arnoldi on J).
  std::string estimator;
  Index size = 0;  ///< size of J
  /// Estimated eigenvalues of J: the converged Ritz values (relative residual <= 1e-6) and the
  /// one of largest magnitude, with |Re| <= 1e-10 |lambda| snapped to the imaginary axis.
  std::vector<std::complex<Real>> eigenvalues;
  /// Oscillator modes (second-order systems): exact under the first two estimators; for
  /// "jacobian-arnoldi" derived from the eigenvalues (w = |lambda|, zeta = -Re lambda / |lambda|,
  /// exact for underdamped modes of a real system; a real lambda < 0 is taken as critically
  /// damped).
  std::vector<OscillatorMode> modes;
  Real lambda_max = 0;  ///< max |lambda|
  /// Largest undamped frequency sqrt(-kappa) over the modes (second-order systems), otherwise
  /// the largest |Im lambda|.
  Real omega_max = 0;
  Real damping_ratio = 0;    ///< zeta of the mode of omega_max (0 without modes)
  Real alpha = 0, beta = 0;  ///< "stiffness-arnoldi": C = alpha K + beta I
  Real residual = 0;         ///< relative residual of the largest Ritz pair (0 when exact)
  int krylov_dim = 0;        ///< Arnoldi dimension (0 for "diagonal-modes")
  int cycles = 0;            ///< Arnoldi cycles
};

/// @brief Estimates the spectrum of the system's Jacobian at (t, y).
/// @param[in] sys the system; its analytic Jacobian is used when it has one, otherwise
///            difference quotients J v ~ (f(y + e v) - f(y)) / e (e = sqrt(eps) max(1, |y|))
/// Contract:
/// - second-order systems whose J is [[0, I], [K, C]]: if K and C are diagonal the modes are read
///   off exactly; else if C = alpha K + beta I (least-squares fit, relative residual <= 1e-9)
///   Arnoldi runs on K (half the size, real spectrum for mass-weighted symmetric stiffness) and
///   each Ritz value kappa gives the mode (kappa, alpha kappa + beta) and its two eigenvalues;
/// - otherwise Arnoldi runs on J itself.
/// - deterministic: the same system and state give the same estimate.
Spectrum estimate_spectrum(const OdeSystem& sys, Real t, ConstVectorRef y,
                           const SpectrumOptions& options = {});

/// @name Eigenpairs of the Jacobian (the seeds of the growth limit, stability.hpp)
///@{
/// Systems up to this size get a dense eigen-decomposition (Eigen::EigenSolver on the dense J);
/// larger ones the Ritz pairs of restarted Arnoldi. Measured with eigenvectors (Release, on a
/// machine shared with other builds, so noisy): cloth n = 372 0.3 s, 588 1.3 s, 852 4.0 s,
/// 1524 124 s per state, against 0.05-0.3 s for Arnoldi; a study takes five states.
inline constexpr Index dense_eigen_limit = 600;

/// @brief An eigenvalue of J and its eigenvector (unit 2-norm).
struct EigenPair {
  std::complex<Real> lambda;
  Eigen::VectorXcd vector;
  Real residual = 0;  ///< Ritz pairs: relative residual (RitzEstimate::residuals); dense: 0
};

/// @brief The Jacobian at (t, y) as a dense matrix: the analytic one when the system has it,
/// otherwise central differences column by column (step sqrt(eps) max(1, |y_j|)).
Eigen::MatrixXd dense_jacobian(const OdeSystem& sys, Real t, ConstVectorRef y);

/// @brief Eigenpairs of J at (t, y), one per conjugate pair (Im lambda >= 0).
/// Contract:
/// - sys.size() <= dense_limit: every eigenpair, from Eigen::EigenSolver on dense_jacobian();
/// - otherwise the Ritz pairs of arnoldi() on J (analytic, or J v by a difference quotient)
///   whose relative residual is <= 1e-6, and the one of largest |theta| (with its residual);
/// - deterministic: the same system and state give the same pairs.
std::vector<EigenPair> jacobian_eigenpairs(const OdeSystem& sys, Real t, ConstVectorRef y,
                                           const SpectrumOptions& options = {},
                                           Index dense_limit = dense_eigen_limit);

/// @brief The soft end of J's spectrum at (t, y): the Ritz pairs of shift-invert Arnoldi on
/// (J - sigma I)^-1 (Eigen's SparseLU of the analytic Jacobian), sigma = 1e-4 lambda_max, kept
/// when ||J v - lambda v|| / (|lambda| ||v||) <= 1e-6; one per conjugate pair. These are the
/// eigenvalues nearest 0, where a buckling sheet's growing modes and its lightly damped
/// transverse ones lie and which Arnoldi on J (converging at the stiff end) does not find.
/// Empty without an analytic Jacobian or when J - sigma I cannot be factored.
std::vector<EigenPair> soft_eigenpairs(const OdeSystem& sys, Real t, ConstVectorRef y,
                                       Real lambda_max, const SpectrumOptions& options = {});
///@}

/// @brief The two eigenvalues of a mode: the roots of lambda^2 - gamma lambda - kappa = 0.
std::vector<std::complex<Real>> mode_eigenvalues(const OscillatorMode& mode);

}  // namespace ordo
