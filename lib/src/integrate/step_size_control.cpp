// SPDX-License-Identifier: BSD-3-Clause
#include "integrate/step_size_control.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/weighted_norm.hpp"
#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"

namespace ordo::detail {

Real starting_step(const OdeSystem& sys, Real t, ConstVectorRef y, ConstVectorRef f0, Real t_stop,
                   int p, Real rtol, const Vector& atol, Vector& y1, Vector& f1,
                   std::int64_t& evals) {
  const auto norm = [&](const auto& v) { return weighted_rms(v, y.cwiseAbs(), rtol, atol); };
  const Real d0 = norm(y), d1 = norm(f0);
  Real h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
  // Norms that overflow (rtol = atol = 1e-300 makes every weight 1e300) give inf / inf: fall
  // back to the estimate for tiny norms, and let the error control shrink it from there.
  if (!(h0 > 0) || !std::isfinite(h0)) h0 = 1e-6;
  h0 = std::min(h0, t_stop - t);
  y1 = y + h0 * f0;
  sys.rhs(t + h0, y1, f1);
  ++evals;
  const Real d2 = norm(f1 - f0) / h0;
  const Real dmax = std::max(d1, d2);
  const Real h1 = dmax <= 1e-15 ? std::max(1e-6, h0 * 1e-3) : std::pow(0.01 / dmax, 1.0 / (p + 1));
  const Real h = std::min(100 * h0, h1);
  return h > 0 && std::isfinite(h) ? h : h0;
}

void check_attainable_accuracy(std::string_view method, Real t, const Vector& y, Real rtol,
                               Real atol) {
  // CVODE's test (tolsf, CV_TOO_MUCH_ACC), in the max norm (its RMS would square ratios of
  // up to 1e284): roundoff in y alone, eps |y|, must be within the tolerance, else steps shrink
  // until their differences round to 0 and the budget runs out. eps |y_i| > atol + rtol |y_i|
  // needs rtol < eps (atol > 0): otherwise no component can fail, and the pass over y is skipped.
  if (rtol >= std::numeric_limits<Real>::epsilon()) return;
  Real tolsf = 0;
  for (Index i = 0; i < y.size(); ++i) {
    const Real size = std::abs(y[i]);
    tolsf = std::max(tolsf, std::numeric_limits<Real>::epsilon() * size / (atol + rtol * size));
  }
  if (!(tolsf > 1)) return;
  throw SolverError(std::string(method) + ": the tolerances (rtol " + format_number(rtol, 3) +
                    ", atol " + format_number(atol, 3) +
                    ") are below the rounding error of the state at t = " + format_number(t, 6) +
                    ": scale them up by at least " + format_number(tolsf, 3));
}

void check_step_size(std::string_view method, Real t, Real h_next, Real h_tried, Real err,
                     Real atol) {
  // h_next is NaN only when the error was: factor = safety * err^(-1/(p+1)) with err = inf gives
  // 0, and 0 * clamp(...) is 0, so a NaN or a zero both mean the step cannot go on shrinking.
  const Real floor = 1e-14 * std::max(std::abs(t), Real(1));
  if (h_next > floor) return;
  const std::string estimate =
      std::isfinite(err) ? "error estimate " + format_number(err, 3) : "no finite error estimate";
  throw SolverError(std::string(method) + ": step size underflow at t = " + format_number(t, 6) +
                    ": the step h = " + format_number(h_tried, 6) + " was rejected (" + estimate +
                    ") and the next would be below " + format_number(floor, 3) +
                    (atol == 0 ? " (atol = 0: a component near 0 needs ever smaller steps)" : ""));
}

IntegrationStats adaptive_stats(const Stepper& stepper, std::int64_t steps, std::int64_t failed,
                                std::int64_t extra_evals, std::int64_t dense_evals, double wall_s) {
  IntegrationStats s;
  s.steps = steps;
  s.failed_steps = failed;
  s.rhs_evals = stepper.rhs_evals() + extra_evals;
  s.dense_output_evals = dense_evals;
  stepper.linear_stats(s);
  s.wall_s = wall_s;
  return s;
}

void interpolate_step(std::string_view method, const Stepper& stepper, HermiteInterpolant& dense,
                      const OdeSystem& sys, Real t0, ConstVectorRef y0, Real t1, ConstVectorRef y1,
                      Real t, VectorRef y) {
  check_in_step(method, t, t0, t1);
  if (t0 == t1) {
    y = y1;
  } else if (stepper.interpolant_order() > 0) {
    stepper.interpolate((t - t0) / (t1 - t0), y);
  } else {
    dense.evaluate(sys, t0, y0, t1, y1, t, y);
  }
}

int dense_order_of(const Stepper& stepper) {
  const int own = stepper.interpolant_order();
  return own > 0 ? own : std::min(stepper.order(), 3);
}

void check_in_step(std::string_view method, Real t, Real t0, Real t1) {
  if (t >= t0 && t <= t1) return;
  throw std::invalid_argument(std::string(method) + ": interpolate(" + format_number(t, 17) +
                              ") outside the last step [" + format_number(t0, 17) + ", " +
                              format_number(t1, 17) + "]");
}

}  // namespace ordo::detail
