// SPDX-License-Identifier: BSD-3-Clause
// Stability stress tests: the largest stable fixed step of a method on a problem, measured (runs
// judged by a growth criterion, bracketing and bisection) and predicted (the method's stability
// function on the estimated spectrum), with parameter sweeps, and the work adaptive and implicit
// methods need instead. Method, criterion and limits: docs/stability.md.
#pragma once

#include <complex>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ordo/core/stats.hpp"
#include "ordo/integrate/integrator.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/steppers/stepper.hpp"
#include "ordo/studies/parameter_sweep.hpp"  // ParameterSweep (ordo stability --sweep)
#include "ordo/studies/spectrum.hpp"

namespace ordo {

/// @name Stability regions
/// A stability interval along a ray shorter than this (in |h lambda| or h w) is below what the
/// arithmetic resolves; it is reported as "unstable for every h".
inline constexpr Real stability_interval_floor = 1e-6;

/// @brief Is a Dahlquist-model method stable at z = h lambda, |R(z)| <= 1?
/// Decided on |R|^2 - 1 = 2 Re w + |w|^2, w = R(z) - 1, up to 16 eps (2 |Re w| + |w|^2).
bool dahlquist_stable(const Stepper& method, std::complex<Real> z);

/// @brief Is an oscillator-model method stable on x'' = -w^2 x - 2 zeta w x' at h w?
/// The spectral radius of M = I + E is <= 1 iff (Jury, real coefficients) with
/// T = tr E, D = det E: T + D <= 0, T + D >= -2, D >= 0 and 4 + 2 T + D >= 0 (up to round-off).
bool oscillator_stable(const Stepper& method, Real hw, Real zeta);

/// @brief The stability limit along a ray: the largest s such that the method is stable at
/// s' e^{i theta} for every s' in (0, s] (Dahlquist model).
/// @param[in] direction e^{i theta} (normalised internally), Re <= 0
/// @return 0 when the interval is shorter than stability_interval_floor (unstable for every h);
///         +infinity when no exit is found up to |z| = 8 stages^2 + 8
/// Contract: a grid (geometric from 1e-9 to 1e-2, then steps of max(1e-3, 1e-3 s)) finds the
/// first unstable point, bisection (80 halvings) the boundary before it.
/// @param[in] tolerance 0: the strict test dahlquist_stable(); tau > 0: the growth criterion's
///            test |R(z)| <= max(1, |exp(z)|) (1 + tau) (growth_h_max's per-mode limit)
Real ray_limit(const Stepper& method, std::complex<Real> direction, Real tolerance = 0);

/// @brief The stability limit in h w on the oscillator with damping ratio zeta (oscillator
/// model), as ray_limit(); +infinity when no exit is found up to h w = 100.
/// @param[in] tolerance 0: oscillator_stable(); tau > 0: spectral radius of M <= 1 + tau
Real oscillator_limit(const Stepper& method, Real zeta, Real tolerance = 0);

/// @brief A predicted largest stable step.
struct PredictedLimit {
  bool applicable = false;    ///< the method declares a stability model usable on the spectrum
  std::optional<Real> h_max;  ///< null when unstable for every h or when no eigenvalue limits h
  bool unstable_for_every_h = false;
  /// The eigenvalue (Dahlquist) or mode eigenvalue (oscillator) that sets the limit.
  std::complex<Real> limiting_eigenvalue = 0;
};

/// @brief The largest h with the method stable for every estimated eigenvalue (or mode).
/// Contract:
/// - Dahlquist model: h_max = min over lambda with Re lambda <= 0, lambda != 0, of
///   ray_limit(lambda / |lambda|) / |lambda|; eigenvalues with Re lambda > 0 grow in the exact
///   solution too and are left out.
/// - Oscillator model (needs spectrum.modes): min over modes with kappa < 0 and gamma <= 0 of
///   oscillator_limit(zeta) / w; modes with kappa >= 0 (no restoring force) are left out.
/// - unstable_for_every_h when some limit is 0; h_max null then, and when nothing limits h.
PredictedLimit predict_h_max(const Stepper& method, const Spectrum& spectrum);

/// @name The measured limit
///@{
/// @brief When a run counts as unstable (docs/stability.md).
struct StabilityCriterion {
  enum class Kind { energy, norm };
  Kind kind = Kind::norm;
  Real growth = 10;
  /// energy: E0; the run is unstable when E - E0 > growth * scale.
  Real e0 = 0;
  /// energy: the scene's energy scale, KE0 + SE0 + M |g| D (D the diameter of the initial
  /// positions' bounding box); norm: max(|y0|, max_t |y_exact(t)|) (2-norms).
  Real scale = 1;
  /// energy: E0 + growth * scale; norm: growth * scale.
  Real bound() const;
  /// "energy" or "norm".
  std::string kind_name() const;
};

/// @brief The criterion for a problem over [t0, t_end].
/// Contract:
/// - particle scenes (MassSpringSystem): energy; a scale of 0 (no gravity, no motion, no
///   stretch) is replaced by 1 J;
/// - other problems: norm, with the exact solution sampled at 2001 uniform times when the
///   problem has one; a scale of 0 is replaced by 1.
StabilityCriterion make_criterion(const Problem& problem, Real growth, Real t_end);

/// @brief The outcome of one run judged by a criterion.
struct TrialRun {
  bool stable = false;
  bool solver_failed = false;  ///< SolverError (step budget, SUNDIALS failure): not stable
  Real t = 0;                  ///< the time reached (where instability was detected)
  std::string message;         ///< why it is not stable; empty when stable
  IntegrationStats stats;
};

/// @brief Integrates problem from t0 to t_end with a method and judges the run.
/// @param[in] options the integrator options (h for fixed-step methods)
/// Contract: after every step the state must be finite and below the criterion's bound (energy
/// or 2-norm); the run stops at the first violation.
TrialRun run_trial(const Problem& problem, const std::string& method,
                   const IntegratorOptions& options, const StabilityCriterion& criterion,
                   Real t_end);

struct MeasureOptions {
  Real rel_tol = 1e-3;  ///< bisect until h_unstable / h_stable - 1 <= rel_tol
  /// The smallest step tried is (t_end - t0) / max_steps: a run never exceeds this many steps.
  std::int64_t max_steps = 2'000'000;
  int max_runs = 200;  ///< budget of runs for one search
};

struct MeasuredLimit {
  std::optional<Real> h_max;  ///< the largest stable h found; null if unstable down to h_min
  Real h_unstable = 0;        ///< the smallest unstable h found (0 if none)
  bool capped = false;        ///< stable even at h = t_end - t0 (one step): h_max is that
  int runs = 0;
};

/// @brief Brackets and bisects the largest stable fixed step.
/// @param[in] h_start the first step tried (the prediction, when there is one); 0: (t_end -
///            t0) / 1000
/// Contract: raises h from h_start by factors of 1.25 four times, then 2 (or halves it) until a
/// stable and an unstable step bracket the limit, then bisects geometrically to rel_tol. Within
/// a bracket stability is assumed monotone in h (one transition): a band of instability
/// narrower than the 1.25 steps past the first boundary can be missed (growth_h_max, which
/// measures the step itself, sees it); a run that fails in the solver counts as unstable.
/// @param[in] method_options the method's options; h is set per run
MeasuredLimit measure_h_max(const Problem& problem, const std::string& method,
                            const StabilityCriterion& criterion, Real t_end,
                            const MeasureOptions& options, Real h_start = 0,
                            const IntegratorOptions& method_options = {});

/// @brief The bracketing and bisection of measure_h_max() on any stability test.
/// @param[in] is_stable the test at a step h
/// @param[in] h_start the first step tried (0: h_cap / 1000), clamped to [h_min, h_cap]
/// Contract: as measure_h_max(); capped when stable at h_cap; h_max null when unstable down to
/// h_min; runs counts the calls of is_stable.
MeasuredLimit search_h_max(const std::function<bool(Real)>& is_stable, Real h_start, Real h_min,
                           Real h_cap, const MeasureOptions& options);
///@}

/// @name The growth limit (growth_limit.cpp)
/// The largest fixed step at which one step of the method, linearised at a state y*, amplifies
/// no seeded mode more than the exact flow does (docs/stability.md, "Growth limit").
///@{
/// The finite-difference step of the linearisation, relative to max(1, |y*|_inf): the central
/// differences at eps and eps/2 are Richardson-combined, so the truncation error is O(eps^4) and
/// the round-off u |Phi(y*)| / eps. Measured against M = I + h J (Euler, dense J) on the
/// rope, membrane, soft body and cloth N = 8 at their five trajectory states, |h lambda_max| in
/// [0.3, 3]: the largest error of |mu| is 2e-9 at 3e-4 (7e-9 at 1e-4 from round-off, 2e-8 at
/// 1e-3 on the rope from truncation).
inline constexpr Real growth_fd_step = 3e-4;
/// tau: a mode is amplified when |mu| > max(1, |exp(h lambda)|) (1 + tau). 50x the largest
/// finite-difference error measured (above), so round-off never trips it (a zero mode's mu = 1
/// neither); small enough that Euler's limit on the cloth's stiffest mode at rest (|R| - 1 =
/// 2 zeta^2 delta at h = (1 + delta) h*, zeta = 0.007) is resolved to delta = 1e-3. A mode whose
/// excess amplification past its limit stays below tau (damping ratio below about 1e-3 for
/// Euler: |R| - 1 = 2 zeta^2 delta) is seen only where it exceeds tau (docs/stability.md).
inline constexpr Real growth_tolerance = 1e-7;
/// The seeds of one state: this many modes with the smallest linear limits of the method, plus
/// the one of largest |lambda| and the one of largest Re lambda.
inline constexpr int growth_limiting_modes = 8;
/// J has an eigenvalue the physics grows with when Re lambda > this times max |lambda| (a dense
/// eigen-decomposition resolves the cloth's defective zero modes to about 1e-8 max |lambda|).
inline constexpr Real physics_growth_floor = 1e-6;
/// Eigenvalues with |lambda| <= this times max |lambda| are zero modes and limit nothing (a dense
/// eigen-decomposition returns the cloth's defective x'' = 0 modes at about 1e-8 max |lambda|,
/// off the imaginary axis by round-off).
inline constexpr Real zero_mode_floor = 1e-6;
/// The states along the trajectory beside t0.
inline constexpr int trajectory_state_count = 4;

/// @brief A state along the trajectory, with the spectrum estimate and eigenpairs of J there.
struct TrajectoryState {
  Real t = 0;
  Vector y;
  Spectrum spectrum;
  std::vector<EigenPair> pairs;  ///< jacobian_eigenpairs() (Im lambda >= 0)
  bool dense = false;            ///< pairs from a dense eigen-decomposition (else Ritz pairs)
  std::complex<Real> max_real_eigenvalue = 0;  ///< of the pairs, the largest Re lambda
  /// True when max Re lambda > physics_growth_floor max |lambda|: the exact flow grows.
  bool physics_grows = false;
};

/// @brief (t0, y0) and trajectory_state_count states at t0 + (t_end - t0) i / count along the
/// problem's trajectory, each with its spectrum and eigenpairs.
/// Contract: the exact solution where the problem has one; else a tight adaptive run (cvode-bdf
/// rtol 1e-8, atol 1e-10 max(1, |y0|_inf), or rk4-adaptive without SUNDIALS) landing on each
/// time; a run that fails keeps the states reached before.
std::vector<TrajectoryState> trajectory_states(const Problem& problem, Real t_end,
                                               const SpectrumOptions& options,
                                               Index dense_limit = dense_eigen_limit);

/// @brief The largest amplification of one step over a subspace: the spectral radius of
/// Q^T M Q, with M the stepper's one-step linearisation at (t, y) (M q by central differences
/// at eps = growth_fd_step max(1, |y|_inf) and eps/2, Richardson-combined) and Q orthonormal
/// columns.
Real step_amplification(Stepper& stepper, const OdeSystem& sys, Real t, ConstVectorRef y,
                        const Eigen::MatrixXd& Q, Real h);

/// @brief The multiplier of one step on an eigenvector: mu = v^H M v / v^H v, M v = M Re v +
/// i M Im v (M as step_amplification()). For a linear problem and a Runge-Kutta method M =
/// R(h J), so mu = R(h lambda) exactly; linear in M, so an ill-conditioned (nearly defective)
/// eigenvector does not amplify the finite-difference error.
std::complex<Real> step_multiplier(Stepper& stepper, const OdeSystem& sys, Real t, ConstVectorRef y,
                                   const Eigen::VectorXcd& v, Real h);

/// @brief The growth limit at one state.
struct GrowthLimit {
  std::optional<Real> h_max;  ///< null when amplified down to h_min
  bool capped = false;        ///< not amplified even at h_cap
  int trials = 0;             ///< steps h tried
  int seeds = 0;              ///< modes seeded
};

/// @brief The largest h in [h_min, h_cap] at which no seed is amplified more than the flow.
/// Contract:
/// - seeds: the growth_limiting_modes pairs of the state with the smallest per-mode limits under
///   the growth criterion (ray_limit / oscillator_limit with tolerance tau, zero modes left out) by
///   the method's stability model, plus the largest |lambda| and the largest Re lambda;
/// - a seed's amplification: |step_multiplier()| on its eigenvector v (Dahlquist model and
///   methods without a model), or for oscillator-model methods on second-order systems
///   step_amplification() on span{[Re x; 0], [Im x; 0], [0; Re x], [0; Im x]}, x the position
///   part of v (their M is not a function of J: the eigenvector of J is not one of M, but a
///   mode's (x, v) plane is invariant under both when the damping is modal);
/// - unstable at h when some seed's amplification > max(1, exp(h Re lambda))(1 + tau) and >
///   max(1, the same amplification by the exact flow)(1 + tau), the flow taken as RK4 in
///   substeps of |h lambda_max| <= 0.02 (its variational map: on a moving nonlinear state it
///   differs from exp(h J(y*)) by O(h^2 J' f));
///   a SolverError in a step counts as unstable; search_h_max() from h_start.
GrowthLimit growth_h_max(const OdeSystem& sys, const TrajectoryState& state,
                         const std::string& method, const IntegratorOptions& method_options,
                         Real h_start, Real h_min, Real h_cap, const MeasureOptions& options);
///@}

/// @name Studies
///@{
struct StabilityOptions {
  Real growth = 10;
  std::optional<Real> t_end;  ///< default: the problem's
  MeasureOptions measure;
  /// Method options shared by the methods: rtol, atol and max_steps of the adaptive ones, the
  /// linear solver, ordering, Newton settings, table and max order where a method takes them
  /// (options_for()); fixed-step runs get h from the search.
  IntegratorOptions method_options;
  SpectrumOptions spectrum;
  /// Threads, in [1, 256]: the methods (and the problems of a sweep) are studied in parallel,
  /// each thread on its own instance (Problem::rebuild). The measurements are untimed; results
  /// do not depend on jobs (wall_s of the work runs aside).
  int jobs = 1;
};

/// @brief One method's result on one problem.
struct MethodStability {
  std::string method;
  bool adaptive = false;
  std::optional<Real> measured_h_max, predicted_h_max, ratio;  ///< ratio = measured / predicted
  bool unstable_for_every_h = false;                           ///< predicted: no h is stable
  bool measured_capped = false;
  int runs = 0;
  std::optional<TrialRun> work;  ///< adaptive and implicit methods: their one run
  /// The growth limit: the minimum over the trajectory states (null when amplified down to
  /// h_min at some state, or for adaptive methods); growth_capped when no state limits it.
  std::optional<Real> growth_h_max;
  bool growth_capped = false;
  std::optional<Real> growth_t;     ///< the state's time that set growth_h_max
  std::optional<Real> predicted_t;  ///< the state's time that set predicted_h_max
  /// Per trajectory state (as ProblemStability::states): predicted and growth limits.
  std::vector<std::optional<Real>> state_predicted, state_growth;
  int growth_trials = 0;  ///< steps h tried by the growth searches, all states
};

/// @brief All methods on one problem.
struct ProblemStability {
  std::map<std::string, Real> params;
  Spectrum spectrum;
  StabilityCriterion criterion;
  Real t_end = 0;
  Real h_min = 0;  ///< the smallest step the searches try
  /// t0 (spectrum is its estimate) and the states along the trajectory (trajectory_states()).
  std::vector<TrajectoryState> states;
  std::vector<MethodStability> methods;
};

/// @brief Measures and predicts the limits of every method on one problem.
/// Contract: the spectrum and eigenpairs are computed at t0 and at the trajectory states
/// (trajectory_states()); fixed-step ordo methods get their predicted and growth limits at every
/// state (the minima reported, with the times that set them) and are measured (starting from the
/// minimum prediction); adaptive methods run once with options.method_options.
ProblemStability study_stability(const Problem& problem, const std::vector<std::string>& methods,
                                 const StabilityOptions& options);

/// @brief study_stability() of several problems (the points of a sweep), in their order: one
/// task per problem (criterion, spectrum), then one per (problem, method), on options.jobs
/// threads.
/// @throws OptionError on "methods", "jobs" (out of range, or > 1 with a problem that has no
///         rebuild), or from study_methods(), before any run
std::vector<ProblemStability> study_stability(const std::vector<const Problem*>& problems,
                                              const std::vector<std::string>& methods,
                                              const StabilityOptions& options);

///@}

}  // namespace ordo
