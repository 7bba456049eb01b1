// SPDX-License-Identifier: BSD-3-Clause
// XPBD with substeps on the system's distance constraints (formulas in ordo/steppers/xpbd.hpp).
#include "ordo/steppers/xpbd.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ordo/core/errors.hpp"
#include "steppers/require_second_order.hpp"

namespace ordo {
namespace {

/// @brief Reorders a sweep so that neighbouring constraints rarely share a particle: greedy
/// colouring in the given order (the smallest of 64 colours no constraint at either end has yet;
/// a 65th for the rest), then a stable sort by colour. The sweep stays sequential Gauss-Seidel;
/// the order only lets the processor overlap consecutive projections, which are otherwise one
/// chain of dependent square roots and divisions (measured 1.5-2x faster on cloth).
template <class Projection>
void order_by_colour(std::vector<Projection>& projections, Index particles) {
  std::vector<std::uint64_t> used(static_cast<std::size_t>(particles), 0);
  std::vector<std::pair<int, std::size_t>> keyed;
  keyed.reserve(projections.size());
  for (std::size_t i = 0; i < projections.size(); ++i) {
    const Projection& p = projections[i];
    std::uint64_t& ua = used[static_cast<std::size_t>(p.a / 3)];
    std::uint64_t none = 0;
    std::uint64_t& ub = p.b >= 0 ? used[static_cast<std::size_t>(p.b / 3)] : none;
    const std::uint64_t taken = ua | ub;
    const int colour = taken == ~std::uint64_t{0} ? 64 : std::countr_one(taken);
    if (colour < 64) {
      ua |= std::uint64_t{1} << colour;
      ub |= std::uint64_t{1} << colour;
    }
    keyed.emplace_back(colour, i);
  }
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const auto& l, const auto& r) { return l.first < r.first; });
  std::vector<Projection> sorted;
  sorted.reserve(projections.size());
  for (const auto& [colour, i] : keyed) sorted.push_back(projections[i]);
  projections.swap(sorted);
}

}  // namespace

Xpbd::Xpbd(int substeps) : substeps_(substeps == 0 ? default_substeps : substeps) {
  if (substeps < 0)
    throw OptionError("substeps", "must be >= 1 (got " + std::to_string(substeps) + ")");
}

void Xpbd::init(const OdeSystem& sys) {
  const auto fail = [&](const char* what) {
    throw std::invalid_argument("method 'xpbd' needs " + std::string(what) + "; '" +
                                std::string(sys.name()) + "' has none");
  };
  const Index n = detail::require_second_order(*this, sys);
  if (!sys.has_distance_constraints()) fail("a mass-spring scene (springs as constraints)");
  if (!sys.has_split()) fail("the split f_E = [0; non-spring acceleration]");
  Vector m(n);
  sys.mass_diagonal(m);
  projections_.clear();
  for (const DistanceConstraint& c : sys.distance_constraints()) {
    const bool fixed_b = c.b < 0;
    projections_.push_back({.a = c.a,
                            .b = c.b,
                            .wa = 1 / m[c.a],
                            .wb = fixed_b ? 0 : 1 / m[c.b],
                            .k = c.k,
                            .c = c.damping,
                            .rest = c.rest,
                            .anchor = c.anchor});
  }
  order_by_colour(projections_, n / 3);
  prepared_dt_ = 0;
  x_prev_.resize(n);
  f_explicit_.resize(2 * n);
  rhs_evals_ = 0;
}

void Xpbd::prepare(Real dt) {
  if (dt == prepared_dt_) return;
  for (Projection& p : projections_) {
    p.kdt2 = p.k * dt * dt;
    p.cdt = p.c * dt;
    p.inv_denominator = 1 / ((p.kdt2 + p.cdt) * (p.wa + p.wb) + 1);
  }
  prepared_dt_ = dt;
}

void Xpbd::project(VectorRef x) const {
  const Real* xp = x_prev_.data();
  for (const Projection& p : projections_) {
    const bool fixed_b = p.b < 0;
    const auto xa = x.segment<3>(p.a);
    const Eigen::Vector3d xb = fixed_b ? p.anchor : Eigen::Vector3d(x.segment<3>(p.b));
    const Eigen::Vector3d d = xa - xb;
    const Real len = d.norm();
    const Eigen::Vector3d u = d * (1 / len);
    // u . (x - x_p) over both ends (a fixed end does not move).
    Real moved = u.dot(xa - Eigen::Map<const Eigen::Vector3d>(xp + p.a));
    if (!fixed_b) moved -= u.dot(xb - Eigen::Map<const Eigen::Vector3d>(xp + p.b));
    const Real dlambda = -(p.kdt2 * (len - p.rest) + p.cdt * moved) * p.inv_denominator;
    x.segment<3>(p.a) += (p.wa * dlambda) * u;
    if (!fixed_b) x.segment<3>(p.b) -= (p.wb * dlambda) * u;
  }
}

void Xpbd::step(const OdeSystem& sys, Real t, Real h, ConstVectorRef y, VectorRef y_next) {
  const Index n = x_prev_.size();
  const Real dt = h / substeps_;
  prepare(dt);
  y_next = y;
  auto x = y_next.head(n);
  auto v = y_next.tail(n);
  for (int s = 0; s < substeps_; ++s) {
    sys.rhs_explicit(t + (h * s) / substeps_, y_next, f_explicit_);
    v += dt * f_explicit_.tail(n);
    x_prev_ = x;
    x += dt * v;
    project(x);
    v = (x - x_prev_) / dt;
    rhs_evals_ += 1;
  }
}

std::vector<std::pair<std::string, std::string>> Xpbd::settings() const {
  return {{"substeps", std::to_string(substeps_)}};
}

Eigen::Matrix2d Xpbd::oscillator_increment(Real hw, Real zeta) const {
  // One backward Euler substep in (X, V) = (x, v/w), s = dt w: V1 = V - s X1 - 2 zeta s V1,
  // X1 = X + s V1, so M_BE - I = [[-s^2, s], [-s, -2 zeta s - s^2]] / D, D = 1 + 2 zeta s + s^2.
  const Real s = hw / substeps_;
  const Real d = 1 + 2 * zeta * s + s * s;
  Eigen::Matrix2d sub;
  sub << -s * s / d, s / d,  //
      -s / d, -(2 * zeta * s + s * s) / d;
  Eigen::Matrix2d e = Eigen::Matrix2d::Zero();
  for (int k = 0; k < substeps_; ++k) e = (e + sub + e * sub).eval();
  return e;
}

}  // namespace ordo
