// SPDX-License-Identifier: BSD-3-Clause
// Private: what the convergence and the work-precision studies set up alike before any run --
// the checks of the option fields they share, the interval, the error measure, the reference
// (exact, SUNDIALS or a file, with its checks), the solution's scale and the methods
// (study_methods()). The stability study shares the interval.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "ordo/core/errors.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/studies/error_norms.hpp"
#include "ordo/studies/reference_solution.hpp"

namespace ordo::detail {

/// @brief The option fields both sweep studies have (ConvergenceOptions, WorkPrecisionOptions),
/// by reference.
struct SweepFields {
  const std::vector<std::string>& methods;
  const std::vector<Real>& steps;
  const std::vector<Real>& tolerances;
  Real atol_ratio;
  const Vector& atol_ratios;
  const std::optional<Real>& t_end;
  const std::optional<ErrorNorm>& norm;
  const ReferenceOptions& reference;
  const IntegratorOptions& method_options;
};

/// The shared fields of a study's options.
template <class StudyOptions>
SweepFields sweep_fields(const StudyOptions& o) {
  return {o.methods, o.steps, o.tolerances, o.atol_ratio,    o.atol_ratios,
          o.t_end,   o.norm,  o.reference,  o.method_options};
}

/// @brief Checks the shared fields on their own (not against a problem): at least one method,
/// each once; every step finite and > 0; every tolerance finite, > 0 and < max_tolerance;
/// atol_ratio finite and >= 0; t_end finite; the reference options (ReferenceOptions::validate).
/// @throws OptionError naming the field ("methods", "steps", "tolerances", "atol_ratio", ...).
void validate_sweep_fields(const SweepFields& fields,
                           Real max_tolerance = std::numeric_limits<Real>::infinity());

/// @brief is_valid() of a study's options from their validate(): false with OptionError's
/// what() ("<field>: <message>") in *why.
template <class Options>
bool valid_by_validate(const Options& options, std::string* why) {
  try {
    options.validate();
    return true;
  } catch (const OptionError& e) {
    if (why) *why = e.what();
    return false;
  }
}

/// @brief The end of a study's interval: t_end when given, else the problem's.
/// @throws OptionError on "t_end" unless it is after t0; on "problem" for a problem whose events
/// end the run or reset the state (the studies do not apply events).
Real study_t_end(const Problem& problem, const std::optional<Real>& t_end);

/// @brief What a sweep study starts from.
struct StudySetup {
  Problem problem;                         ///< the problem on the study's interval (study_t_end())
  ErrorNorm norm = ErrorNorm::max;         ///< the options' measure or default_norm()
  std::vector<const MethodInfo*> methods;  ///< study_methods(): each applies, options checked
};

/// @brief The checks of a study against its problem, before any run: the interval, the measure
/// (position only for particle scenes), the reference's source (an exact solution for analytic,
/// a file for file) and the methods.
/// @param[in] richardson whether the study offers a richardson reference (named in the advice)
/// @throws OptionError on "t_end", "norm", "reference", or from study_methods().
StudySetup setup_study(const Problem& problem, const SweepFields& fields,
                       const ReferenceSolution* file_reference, bool richardson);

/// @brief The study's reference at the given times: the exact solution, a precise or SUNDIALS
/// run (precise_reference(), sundials_reference()) or the file's states, checked to have a state
/// at t_end and the problem's size, with their estimated error (with_estimated_accuracy()); an
/// empty reference for richardson (the study makes its own).
/// @throws OptionError on "reference" for a file that fails the checks; as sundials_reference().
/// A precise or sundials reference is taken from options.cache when it holds reference_key()
/// (*cached, when given, says so) and stored there after it is computed.
ReferenceSolution make_reference(const Problem& problem, const ReferenceOptions& options,
                                 const ReferenceSolution* file_reference,
                                 const std::vector<Real>& times, bool parallel,
                                 bool* cached = nullptr);

/// @brief The solution's size under the measure, for the round-off floor and "no correct digit":
/// the largest |component| of y0 and y_end (positions only for the position measure); 1 for
/// wrms (its weights make it relative) and when that size is 0 or not finite.
Real solution_scale(const Problem& problem, ErrorNorm norm, ConstVectorRef y_end);

}  // namespace ordo::detail
