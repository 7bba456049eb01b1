// SPDX-License-Identifier: BSD-3-Clause
// The generic splitting stepper (kick/drift coefficient lists) and its coefficient sets.
#include "ordo/steppers/composition.hpp"

#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "steppers/require_second_order.hpp"

namespace ordo {
namespace {

constexpr Real sum_tolerance = 1e-14;

Real sum(const std::vector<Real>& values) {
  return std::accumulate(values.begin(), values.end(), Real(0));
}

bool fail(std::string* why, const std::string& what) {
  if (why) *why = what;
  return false;
}

}  // namespace

bool SplittingCoefficients::validate(std::string* why) const {
  if (drifts.empty()) return fail(why, name + ": no drift");
  if (kicks.size() != drifts.size() + 1)
    return fail(why, name + ": " + std::to_string(kicks.size()) + " kicks for " +
                         std::to_string(drifts.size()) + " drifts (need one more kick)");
  for (const auto* list : {&kicks, &drifts})
    for (Real c : *list)
      if (!std::isfinite(c)) return fail(why, name + ": a coefficient is not finite");
  if (std::abs(sum(drifts) - 1) > sum_tolerance)
    return fail(why, name + ": the drifts sum to " + std::to_string(sum(drifts)) + ", not 1");
  if (std::abs(sum(kicks) - 1) > sum_tolerance)
    return fail(why, name + ": the kicks sum to " + std::to_string(sum(kicks)) + ", not 1");
  if (order < 1) return fail(why, name + ": the order must be >= 1");
  return true;
}

int SplittingCoefficients::evaluations() const {
  int n = 0;
  for (Real b : kicks) n += b != 0;
  return n;
}

bool SplittingCoefficients::first_same_as_last() const {
  return !kicks.empty() && kicks.front() != 0 && kicks.back() != 0;
}

SplittingCoefficients verlet_composition(std::string name, int order,
                                         const std::vector<Real>& gammas) {
  SplittingCoefficients c;
  c.name = std::move(name);
  c.order = order;
  c.drifts = gammas;
  c.kicks.assign(gammas.size() + 1, 0);
  for (std::size_t i = 0; i < gammas.size(); ++i) {
    c.kicks[i] += gammas[i] / 2;
    c.kicks[i + 1] += gammas[i] / 2;
  }
  return c;
}

const SplittingCoefficients& yoshida4_coefficients() {
  static const SplittingCoefficients c = [] {
    const Real g1 = 1 / (2 - std::cbrt(Real(2)));
    return verlet_composition("yoshida4", 4, {g1, 1 - 2 * g1, g1});
  }();
  return c;
}

const SplittingCoefficients& yoshida6_coefficients() {
  static const SplittingCoefficients c = [] {
    // Yoshida (1990), Table 1, solution A, to the digits of double precision.
    const Real w1 = -1.17767998417887100, w2 = 0.235573213359358133, w3 = 0.784513610477557264;
    const Real w0 = 1 - 2 * (w1 + w2 + w3);
    return verlet_composition("yoshida6", 6, {w3, w2, w1, w0, w1, w2, w3});
  }();
  return c;
}

const SplittingCoefficients& blanes_moan_coefficients() {
  static const SplittingCoefficients c = [] {
    const Real a1 = 0.0792036964311957, a2 = 0.353172906049774, a3 = -0.0420650803577195;
    const Real a4 = 1 - 2 * (a1 + a2 + a3);
    const Real b1 = 0.209515106613362, b2 = -0.143851773179818, b3 = Real(0.5) - (b1 + b2);
    SplittingCoefficients s;
    s.name = "blanes-moan";
    s.order = 4;
    s.drifts = {a1, a2, a3, a4, a3, a2, a1};
    s.kicks = {0, b1, b2, b3, b3, b2, b1, 0};
    return s;
  }();
  return c;
}

CompositionStepper::CompositionStepper(SplittingCoefficients coefficients)
    : c_(std::move(coefficients)) {
  std::string why;
  if (!c_.validate(&why)) throw std::invalid_argument("CompositionStepper: " + why);
  last_kick_ = last_kick();
}

void CompositionStepper::init(const OdeSystem& sys) {
  const Index n = detail::require_second_order(*this, sys);
  a_.resize(n);
  velocity_dependent_ = sys.acceleration_depends_on_velocity();
  v_pred_.resize(velocity_dependent_ ? n : 0);
  x_cache_.resize(velocity_dependent_ ? 0 : n);
  cache_valid_ = false;
  rhs_evals_ = 0;
}

int CompositionStepper::last_kick() const {
  int last = -1;
  for (std::size_t i = 0; i < c_.kicks.size(); ++i)
    if (c_.kicks[i] != 0) last = static_cast<int>(i);
  return last;
}

Real CompositionStepper::predictor_weight(KickPlace place) {
  switch (place) {
    case KickPlace::first:
      return 0;  // a(x, v): explicit
    case KickPlace::middle:
      return 0.5;  // a(x, v + b h/2 a_prev): the kick's midpoint
    case KickPlace::last:
      return 1;  // a(x, v + b h a_prev): velocity Verlet's end
  }
  return 0;
}

void CompositionStepper::kick(const OdeSystem& sys, Real tk, Real b, Real h, VectorRef x,
                              VectorRef v, KickPlace place) {
  if (velocity_dependent_) {
    if (place == KickPlace::first) {
      sys.acceleration(tk, x, v, a_);
    } else {
      v_pred_ = v + (predictor_weight(place) * b * h) * a_;  // a_: the step's previous evaluation
      sys.acceleration(tk, x, v_pred_, a_);
    }
    rhs_evals_ += 1;
  } else {
    // The driver computes t_{n+1} as t0 + (n+1) h, which may differ from the t_n + h cached by an
    // ulp or two of t: the cached acceleration is accepted within that (as velocity_verlet).
    const Real t_slack = 4 * std::numeric_limits<Real>::epsilon() * (std::abs(tk) + std::abs(h));
    const bool reuse = place == KickPlace::first && cache_valid_ &&
                       std::abs(tk - t_cache_) <= t_slack && x == x_cache_;
    if (!reuse) {
      sys.acceleration(tk, x, v, a_);  // v is not read
      rhs_evals_ += 1;
    }
  }
  v += (b * h) * a_;
}

CompositionStepper::KickPlace CompositionStepper::place_of(std::size_t i, bool first) const {
  if (first) return KickPlace::first;
  return static_cast<int>(i) == last_kick_ ? KickPlace::last : KickPlace::middle;
}

void CompositionStepper::step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y,
                              VectorRef y_next) {
  const Index n = a_.size();
  y_next = y;
  auto x = y_next.head(n);
  auto v = y_next.tail(n);
  const std::size_t s = c_.drifts.size();
  Real elapsed = 0;  // drifted fraction of h: the time of x is t + elapsed h
  bool first = true;
  for (std::size_t i = 0; i <= s; ++i) {
    if (c_.kicks[i] != 0) {
      const Real tk = i == s ? t + h : t + elapsed * h;
      kick(sys, tk, c_.kicks[i], h, x, v, place_of(i, first));
      first = false;
    }
    if (i < s) {
      x += (c_.drifts[i] * h) * v;
      elapsed += c_.drifts[i];
    }
  }
  cache_valid_ = !velocity_dependent_ && c_.kicks.back() != 0;
  if (cache_valid_) {
    x_cache_ = x;
    t_cache_ = t + h;
  }
}

Eigen::Matrix2d CompositionStepper::oscillator_increment(Real s, Real zeta) const {
  // In (X, V) = (x, v/w) a kick b is V += b A with A = h a / w = -s X - 2 zeta s V_pred, a drift
  // a is X += a s V. The state after each operation is (I + E) (X0, V0); E is updated by the
  // operation's increment alone, so it never is the difference of two numbers near 1. It is
  // accumulated in long double: the substeps of a high-order composition (negative weights) pass
  // through entries larger than the result's, and for zeta = 0 det M = 1 must hold to the
  // round-off that oscillator_stable() allows at the edge tr M = 2.
  using Wide = long double;
  using Row = Eigen::Matrix<Wide, 1, 2>;
  Eigen::Matrix<Wide, 2, 2> e = Eigen::Matrix<Wide, 2, 2>::Zero();
  Row accel = Row::Zero();  // A of the previous kick
  const Row unit_x(1, 0), unit_v(0, 1);
  const Wide hw = s, damping = 2 * static_cast<Wide>(zeta) * hw;
  bool first = true;
  const std::size_t n = c_.drifts.size();
  for (std::size_t i = 0; i <= n; ++i) {
    const Wide b = c_.kicks[i];
    if (b != 0) {
      // The velocity a is evaluated at: v, or the predictor of kick(). Its weight is 0 for the
      // first kick, whose (zero) accel then does not matter.
      const Wide predictor = predictor_weight(place_of(i, first));
      const Row v_row = unit_v + e.row(1) + (predictor * b) * accel;
      accel = -hw * (unit_x + e.row(0)) - damping * v_row;
      e.row(1) += b * accel;
      first = false;
    }
    if (i < n) e.row(0) += (static_cast<Wide>(c_.drifts[i]) * hw) * (unit_v + e.row(1));
  }
  return e.cast<Real>();
}

}  // namespace ordo
