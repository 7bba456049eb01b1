// SPDX-License-Identifier: BSD-3-Clause
// The order fit of a convergence sweep: the points below the floors and above the solution's
// size are excluded, then the fine end approaching round-off and the coarse pre-asymptotic end;
// the order is the least-squares slope of log error over log h on what remains.
// How it works: docs/convergence.md.
#include "studies/order_fit.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "ordo/core/format.hpp"
#include "ordo/studies/convergence.hpp"

namespace ordo {
namespace detail {

LineFit least_squares(const std::vector<Real>& x, const std::vector<Real>& y) {
  LineFit fit;
  const std::size_t n = x.size();
  if (n < 2 || y.size() != n) return fit;
  Real mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= static_cast<Real>(n);
  my /= static_cast<Real>(n);
  Real sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Real dx = x[i] - mx;
    sxx += dx * dx;
    sxy += dx * (y[i] - my);
  }
  if (sxx > 0) {
    fit.slope = sxy / sxx;
    fit.intercept = my - fit.slope * mx;
  }
  return fit;
}

Real log_slope(Real h0, Real e0, Real h1, Real e1) {
  if (!(e0 > 0) || !(e1 > 0) || !std::isfinite(e0) || !std::isfinite(e1) || h0 == h1)
    return ErrorMeasures::none;
  return std::log(e0 / e1) / std::log(h0 / h1);
}

}  // namespace detail

namespace {

using detail::log_slope;

/// How far a local slope may stray from the steady one and still count as asymptotic.
constexpr Real slope_deviation = 0.2;
/// Errors below this multiple of the floor may show round-off in their local slopes.
constexpr Real near_floor_factor = 10;

std::string num(Real x) { return format_measured(x, 3); }

/// The sweep and what is known of it while points are cut.
struct Sweep {
  const std::vector<Real>& h;
  const std::vector<Real>& error;
  Real slope(std::size_t a, std::size_t b) const {
    return log_slope(h[a], error[a], h[b], error[b]);
  }
};

/// Marks the points without a finite error, at a floor or without a correct digit; sets
/// fit.all_at_floor.
void exclude_by_size(const Sweep& s, Real machine_floor, Real reference_floor, Real scale,
                     OrderFit& fit) {
  std::size_t measured = 0, at_floor = 0;
  for (std::size_t i = 0; i < s.error.size(); ++i) {
    ExclusionReason& why = fit.excluded[i];
    if (why) continue;
    const Real e = s.error[i];
    if (!std::isfinite(e)) {
      why = {Exclusion::no_finite_error, "no finite error"};
      continue;
    }
    ++measured;
    if (e <= machine_floor) {
      ++at_floor;
      why = {Exclusion::round_off,
             e == 0 ? "error is exactly 0: at the round-off floor"
                    : "at the round-off floor (error <= " + num(machine_floor) + ")"};
    } else if (e <= reference_floor) {
      why = {Exclusion::reference_accuracy,
             "at the reference's accuracy (error <= its estimated error " + num(reference_floor) +
                 ")"};
    } else if (e >= scale) {
      why = {Exclusion::no_correct_digit, "no correct digit: error >= the solution's size " +
                                              num(scale) + " (unstable or unresolved step)"};
    }
  }
  fit.all_at_floor = measured > 0 && at_floor == measured;
}

/// The fine end: a local slope that falls while the error nears the floor is round-off.
void cut_round_off_end(const Sweep& s, Real near_floor, std::vector<std::size_t>& cand,
                       OrderFit& fit) {
  while (cand.size() >= 3) {
    const std::size_t a = cand[cand.size() - 3], b = cand[cand.size() - 2], c = cand.back();
    const Real s_prev = s.slope(a, b), s_last = s.slope(b, c);
    if (!(std::isfinite(s_prev) && std::isfinite(s_last))) break;
    if (!(s_last < s_prev - slope_deviation && s.error[c] <= near_floor)) break;
    fit.excluded[c] = {Exclusion::approaching_floor,
                       "approaching the round-off floor: the local slope falls from " +
                           num(s_prev) + " to " + num(s_last)};
    cand.pop_back();
  }
}

/// The coarse end: walking from the finest pair, stop where the local slope leaves the steady one.
void cut_pre_asymptotic_end(const Sweep& s, std::vector<std::size_t>& cand, OrderFit& fit) {
  if (cand.size() < 3) return;
  std::vector<Real> steady;
  const Real s0 = s.slope(cand[cand.size() - 2], cand.back());
  if (std::isfinite(s0)) steady.push_back(s0);
  for (std::size_t j = cand.size() - 2; j-- > 0;) {
    const Real slope = s.slope(cand[j], cand[j + 1]);
    if (!std::isfinite(slope)) continue;
    if (steady.empty()) {
      steady.push_back(slope);
      continue;
    }
    const Real ref =
        std::accumulate(steady.begin(), steady.end(), 0.0) / static_cast<Real>(steady.size());
    if (std::abs(slope - ref) <= slope_deviation) {
      steady.push_back(slope);
      continue;
    }
    for (std::size_t k = 0; k <= j; ++k)
      fit.excluded[cand[k]] = {
          Exclusion::pre_asymptotic,
          "pre-asymptotic: the local slope " + num(slope) + " is far from the steady " + num(ref)};
    fit.pre_asymptotic = true;
    cand.erase(cand.begin(), cand.begin() + static_cast<std::ptrdiff_t>(j + 1));
    return;
  }
}

}  // namespace

OrderFit fit_order(const std::vector<Real>& h, const std::vector<Real>& error,
                   std::vector<ExclusionReason> pre_excluded, Real machine_floor,
                   Real reference_floor, Real scale, bool detect_pre_asymptotic) {
  const std::size_t n = h.size();
  if (error.size() != n) throw std::invalid_argument("fit_order: h and error differ in length");
  const Sweep sweep{h, error};
  OrderFit fit;
  fit.excluded = std::move(pre_excluded);
  fit.excluded.resize(n);
  fit.local_slopes.assign(n, ErrorMeasures::none);
  for (std::size_t i = 1; i < n; ++i) fit.local_slopes[i] = sweep.slope(i - 1, i);

  exclude_by_size(sweep, machine_floor, reference_floor, scale, fit);
  std::vector<std::size_t> cand;
  for (std::size_t i = 0; i < n; ++i)
    if (!fit.excluded[i]) cand.push_back(i);
  cut_round_off_end(sweep, near_floor_factor * std::max(machine_floor, reference_floor), cand, fit);
  if (detect_pre_asymptotic) cut_pre_asymptotic_end(sweep, cand, fit);

  fit.used = static_cast<int>(cand.size());
  std::vector<Real> log_h, log_e;
  for (std::size_t i : cand) {
    log_h.push_back(std::log(h[i]));
    log_e.push_back(std::log(error[i]));
  }
  const detail::LineFit line = detail::least_squares(log_h, log_e);  // NaN for < 2 points
  fit.order = line.slope;
  fit.constant = std::exp(line.intercept);
  return fit;
}

}  // namespace ordo
