// SPDX-License-Identifier: BSD-3-Clause
// Private: what the two adaptive drivers (step doubling, AdaptiveIntegrator) share: the starting
// step estimate, the attainable-accuracy test and the step-size underflow test.
#pragma once

#include <cstdint>
#include <string_view>

#include "ordo/core/ode_system.hpp"
#include "ordo/core/stats.hpp"
#include "ordo/integrate/detail/hermite_interpolant.hpp"
#include "ordo/steppers/stepper.hpp"

namespace ordo::detail {

/// @brief The starting step of Hairer, Norsett, Wanner I, sec. II.4: h0 from ||y0|| / ||f0||,
/// refined by one explicit Euler step, for a method of order p; at most t_stop - t.
/// @param[in] f0 f(t, y), given
/// @param[out] y1, f1 workspace of y's size; one evaluation of f (counted in *evals)
Real starting_step(const OdeSystem& sys, Real t, ConstVectorRef y, ConstVectorRef f0, Real t_stop,
                   int p, Real rtol, const Vector& atol, Vector& y1, Vector& f1,
                   std::int64_t& evals);

/// @brief Throws SolverError when eps |y| exceeds the tolerances (CVODE's CV_TOO_MUCH_ACC test,
/// in the max norm), naming the method and t.
void check_attainable_accuracy(std::string_view method, Real t, const Vector& y, Real rtol,
                               Real atol);

/// @brief Throws SolverError when h_next, the step after a rejection of h_tried (error estimate
/// err), is below 1e-14 max(|t|, 1) or not a number.
void check_step_size(std::string_view method, Real t, Real h_next, Real h_tried, Real err,
                     Real atol);

/// @brief The counters of an adaptive driver: its steps and failed attempts, the stepper's
/// evaluations plus the driver's own (extra_evals), the interpolant's, the stepper's linear-solver
/// counters and the wall time.
IntegrationStats adaptive_stats(const Stepper& stepper, std::int64_t steps, std::int64_t failed,
                                std::int64_t extra_evals, std::int64_t dense_evals, double wall_s);

/// @brief The dense output of a hand-written driver within its last step [t0, t1] (y0, y1 the
/// states there): the stepper's own interpolant where it has one, else the cubic Hermite one.
/// Checks t (check_in_step()); the end states themselves at either end.
void interpolate_step(std::string_view method, const Stepper& stepper, HermiteInterpolant& dense,
                      const OdeSystem& sys, Real t0, ConstVectorRef y0, Real t1, ConstVectorRef y1,
                      Real t, VectorRef y);
/// The order of that dense output: the stepper's interpolant's, else min(p, 3).
int dense_order_of(const Stepper& stepper);

/// Throws std::invalid_argument unless t lies in [t0, t1] (interpolate() outside the last step).
void check_in_step(std::string_view method, Real t, Real t0, Real t1);

}  // namespace ordo::detail
