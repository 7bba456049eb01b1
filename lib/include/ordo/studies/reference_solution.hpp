// SPDX-License-Identifier: BSD-3-Clause
// Reference solutions for convergence studies: the exact solution, an explicit extrapolation run
// to round-off checked against runs at 2x and 4x its step, a tight SUNDIALS run checked against
// one at 10x its tolerance, states read from a file (with an error estimate), and the pieces of
// Richardson extrapolation (order from three solutions, extrapolated state).
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ordo/integrate/options.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/studies/error_norms.hpp"

namespace ordo {

/// Where a study's reference comes from (`--reference`).
enum class ReferenceKind {
  analytic,    ///< the problem's exact solution
  precise,     ///< Gragg-Bulirsch-Stoer extrapolation to round-off (precise_reference())
  sundials,    ///< a tight SUNDIALS run (ReferenceOptions::method, rtol, atol)
  richardson,  ///< none: self-convergence from h, h/r, h/r^2 and an extrapolated final state
  file         ///< states read from a file (CSV or JSON, see docs/convergence.md)
};

/// "analytic", "precise", "sundials", "richardson", "file".
std::string_view to_string(ReferenceKind kind);

/// @brief How a reference is computed (the SUNDIALS settings also serve a precise reference that
/// falls back to SUNDIALS, see precise_reference()).
class ReferenceCache;

struct ReferenceOptions {
  ReferenceKind kind = ReferenceKind::analytic;
  std::string method = "cvode-bdf";  ///< any adaptive method of the registry
  Real rtol = 1e-12;                 ///< relative tolerance of the reference run
  Real atol = 0;  ///< absolute tolerance; 0: 1e-2 rtol max(1, |y0|_inf) (scaled_atol())
  LinearSolver linsol = LinearSolver::automatic;  ///< linear solver of an implicit method
  /// The floors of the wrms and scd measures of the reference's accuracy (error_floors()); the
  /// studies set them from their atol ratios; empty: 1 for every component.
  Vector error_floors;
  /// A file reference's estimated error, in the units of the study's fitted norm (every measure
  /// is set to it); NaN: ordo estimates it with a check run (with_estimated_accuracy()).
  Real file_error = std::numeric_limits<Real>::quiet_NaN();

  /// @brief Checks the values (the method only for a sundials or precise reference).
  /// @throws OptionError on "reference.method" (unknown, or not adaptive), "reference.rtol" (not
  ///         > 0), "reference.atol" (not >= 0) or "reference.file_error" (not NaN and not >= 0).
  void validate() const;
  /// @return true when validate() would not throw; otherwise false with its what() in *why.
  bool is_valid(std::string* why) const;
  /// The absolute tolerance used for initial state y0.
  Real scaled_atol(ConstVectorRef y0) const;
  /// Computed references shared between studies (null: none). A precise or sundials reference
  /// is looked up by reference_key() before it is computed, and stored after; analytic and file
  /// references cost nothing to make and are never cached.
  std::shared_ptr<ReferenceCache> cache;
};

/// @brief A reference: states at a sorted set of times, or the exact solution.
///
/// Contract:
/// - state(t, y) writes the reference at t and returns true when it has one there: always for
///   an exact solution, otherwise only at a stored time (matched within 1e-9 of the time span,
///   so a time computed as t0 + i h on another path still matches);
/// - accuracy() estimates the reference's own error per measure (0 for an exact solution; for
///   SUNDIALS the difference to the run at 10x the tolerance; for precise the difference to the
///   run at 2x the step; for a file the user's figure or a check run's; NaN when unknown).
class ReferenceSolution {
 public:
  ReferenceSolution() = default;
  /// The exact solution of problem (which must have one: OptionError on "reference" otherwise).
  static ReferenceSolution analytic(const Problem& problem);
  /// States at the given times (sorted on construction; times and states of the same length).
  /// @throws std::invalid_argument on mismatched lengths or sizes.
  static ReferenceSolution from_states(ReferenceKind kind, std::string description,
                                       std::vector<Real> times, std::vector<Vector> states);

  ReferenceKind kind() const { return kind_; }
  /// What it is, e.g. "cvode-bdf rtol 1e-12 atol 1e-14 (checked against rtol 1e-11)".
  const std::string& description() const { return description_; }
  void set_description(std::string description) { description_ = std::move(description); }
  bool is_exact() const { return exact_ != nullptr; }
  bool state(Real t, VectorRef y) const;
  bool has(Real t) const;
  const std::vector<Real>& times() const { return times_; }
  const std::vector<Vector>& states() const { return states_; }
  const ErrorMeasures& accuracy() const { return accuracy_; }
  void set_accuracy(const ErrorMeasures& accuracy) { accuracy_ = accuracy; }
  /// The same reference with the states of the exact solution (if any) stored at times, so it
  /// can be saved to a file.
  ReferenceSolution materialized(const std::vector<Real>& times, Index size) const;

 private:
  const Vector* find(Real t) const;
  ReferenceKind kind_ = ReferenceKind::analytic;
  std::string description_;
  std::shared_ptr<const ExactSolution> exact_;
  std::vector<Real> times_;
  std::vector<Vector> states_;
  Real match_tol_ = 0;
  ErrorMeasures accuracy_;
};

/// @brief A SUNDIALS reference at the given times, and its check.
///
/// Runs options.method at options.rtol and at 10 rtol (on two threads when parallel is true,
/// the second on its own instance from problem.rebuild: OptionError on "jobs" without one),
/// landing exactly on every time (stop times, nothing interpolated). The check run also starts
/// from y0 perturbed by a fixed pattern of relative size 10 rtol (absolute 10 atol), so that a
/// problem that amplifies perturbations (an unstable, symmetry-breaking mode) shows it even where
/// the solver's own errors keep a symmetry. The returned reference is the
/// tight run; its accuracy() is the difference between the two runs, per measure (max, wrms and
/// position at t_end; max_times the largest difference under the problem's measure over all
/// times), a conservative estimate of the reference's error (tolerance proportionality makes the
/// tight run about 10x better than that).
/// @param[in] times the times needed, each in (t0, t_end]; t_end is always added
/// @throws OptionError on "reference.*" for a method that is not adaptive, needs a split the
///         problem lacks, or bad tolerances; SolverError when a run fails (the message says it
///         was the reference run)
/// @brief A store of computed references, shared by the studies that use it (the tool keeps one
/// in a JSON-lines file: `--reference-cache`, and the results file of `--results`).
/// Thread-safe: the studies' worker threads call it concurrently.
class ReferenceCache {
 public:
  virtual ~ReferenceCache() = default;
  /// @return the reference stored under key, if any
  virtual std::optional<ReferenceSolution> find(const std::string& key) = 0;
  /// @brief Stores a computed reference under key (a second store of one key keeps the first).
  virtual void store(const std::string& key, const ReferenceSolution& reference) = 0;
};

/// @brief The cache key of a reference: what it depends on, as text. The problem's name and
/// resolved parameters, its size, t0, t_end, a hash of the exact bits of y0, the output times
/// (count and hash of their bits), and the reference settings (kind, method, rtol, atol, linear
/// solver, error floors). Not the system's code: a cache holding references of scene files or
/// plugin systems must add their identity (the tool adds the file's content hash).
std::string reference_key(const Problem& problem, const ReferenceOptions& options,
                          const std::vector<Real>& times);

ReferenceSolution sundials_reference(const Problem& problem, const ReferenceOptions& options,
                                     std::vector<Real> times, bool parallel = false);

/// @brief A reference to round-off: Gragg-Bulirsch-Stoer extrapolation, fixed steps, checked.
///
/// Method (Hairer, Norsett, Wanner, Solving ODEs I, II.9; ODEX): each step of size H runs the
/// explicit midpoint rule with n_j = 2, 4, ..., 12 substeps (6 columns) on the increment
/// y - y_n and extrapolates the six increments to H -> 0 in H^2 (Aitken-Neville), order 12, 37
/// evaluations of f a step. The state, the increments and the table are kept in extended
/// precision (long double); f is evaluated in double at the state rounded once. The stability
/// domain holds |z| <= 3.3 around the imaginary axis (|R(z)| <= 1 for damping ratios 0 to 1,
/// measured). Why these choices: docs/convergence.md#references.
///
/// Contract:
/// - the step h comes from the estimated spectrum of J (estimate_spectrum()) at t0 and at the
///   end of the first run: h lambda_max = 0.35, at most (t_end - t0) / 8; every requested time
///   is landed on exactly (each interval between them gets a whole number of equal steps);
/// - three runs at 4h, 2h and h (the same step counts, doubled; the 2h run from y0 perturbed by
///   one ulp); accuracy() is the difference of the 2h and h runs, per measure (max, wrms and
///   position at t_end, max_times over all times): an upper estimate of the h run's error;
/// - the check: the theory says that difference falls 2^12 per halving until it reaches
///   round-off (about eps sqrt(steps) times the solution's size); while it neither falls at
///   order >= 8 nor is at round-off, or stays above 1e-14 times the solution's size, h is halved
///   (up to 4 times, while that halves the difference); the description says how the check
///   ended ("at round-off", "decaying at order ...", "CHECK FAILED ...");
/// - when the runs would cost more than a budget of f evaluations times the state's size (very
///   stiff or large scenes), it returns sundials_reference(problem, options, ...) instead, with
///   a description that says so; the same when a run becomes non-finite;
/// - parallel: the runs on two threads (bit-identical to serial), as sundials_reference().
/// @param[in] times the times needed, each in (t0, t_end]; t_end is always added
/// @throws as sundials_reference() (for the fallback); OptionError on "jobs" as there.
ReferenceSolution precise_reference(const Problem& problem, const ReferenceOptions& options,
                                    std::vector<Real> times, bool parallel = false);

/// @brief A file reference with its estimated error set: options.file_error when it is a number
/// (every measure set to it), otherwise the difference to ordo's own precise_reference() at the
/// file's times that the study needs (`times`, those the file has; t_end always), plus that
/// reference's own estimate. The description says which.
ReferenceSolution with_estimated_accuracy(const Problem& problem, const ReferenceOptions& options,
                                          ReferenceSolution file, const std::vector<Real>& times,
                                          bool parallel = false);

/// @brief The order p of a method from solutions at steps h0 > h1 > h2, self-convergence: solves
/// (h0^p - h1^p) / (h1^p - h2^p) = d01 / d12, with d01 = |y_h0 - y_h1|, d12 = |y_h1 - y_h2|.
/// For a constant ratio r = h0/h1 = h1/h2 this is p = log(d01 / d12) / log(r).
/// @return p, or NaN when there is no solution in (0, 30] (d01 <= d12, zero differences).
Real richardson_order(Real h0, Real h1, Real h2, Real d01, Real d12);

/// @brief Richardson extrapolation: y_fine + (y_fine - y_coarse) / ((h_coarse/h_fine)^p - 1).
Vector richardson_extrapolate(ConstVectorRef y_coarse, ConstVectorRef y_fine, Real h_coarse,
                              Real h_fine, Real p);

}  // namespace ordo
