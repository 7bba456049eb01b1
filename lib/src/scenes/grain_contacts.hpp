// SPDX-License-Identifier: BSD-3-Clause
// Private: GrainSystem's contact law and contact loop (shared by the forces, energy and
// Jacobian files), and the hash of a contact list that names a Jacobian pattern.
#pragma once

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "ordo/scenes/grains.hpp"

namespace ordo {
namespace detail {

/// @brief FNV-1a over the pairs' indices, finished by splitmix64's mixer: equal lists give
/// equal keys; different lists collide with probability about 2^-64.
inline std::uint64_t hash_pairs(const std::vector<std::pair<Index, Index>>& pairs) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](std::uint64_t value) {
    for (int b = 0; b < 8; ++b) {
      h ^= (value >> (8 * b)) & 0xffu;
      h *= 1099511628211ull;
    }
  };
  mix(pairs.size());
  for (const auto& [i, j] : pairs) {
    mix(static_cast<std::uint64_t>(i));
    mix(static_cast<std::uint64_t>(j));
  }
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ull;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebull;
  return h ^ (h >> 31);
}

}  // namespace detail

inline GrainSystem::LawValue GrainSystem::law(Real delta, Real rate, Real m_eff, Real r_eff) const {
  const ContactModel& c = scene_.contact;
  if (c.law == ContactLaw::linear) {
    const Real k = c.stiffness;
    const Real damping = 2 * c.damping_ratio * std::sqrt(m_eff * k);
    return {k * delta + damping * rate, k, damping, damping, k * delta * delta / 2};
  }
  const Real k_h = Real(4) / 3 * c.stiffness * std::sqrt(r_eff);
  const Real root = std::sqrt(delta);    // delta^(1/2)
  const Real quarter = std::sqrt(root);  // delta^(1/4)
  const Real c_h = alpha_ * std::sqrt(m_eff * k_h);
  const Real c_eff = c_h * quarter;
  const Real f_delta = Real(1.5) * k_h * root + (c_eff / (4 * delta)) * rate;
  return {k_h * delta * root + c_eff * rate, f_delta, c_eff, c_eff,
          Real(0.4) * k_h * delta * delta * root};
}

template <class Pair, class Plane>
void GrainSystem::for_each_contact(const Real* x, const Real* v, const Pair& pair,
                                   const Plane& plane) const {
  const auto& grains = scene_.grains;
  const Index n = grain_count();
  // gated: only with overlap (the default); else (an active mode) at any overlap.
  auto visit_pair = [&](Index i, Index j, bool gated) {
    const Grain& gi = grains[static_cast<std::size_t>(i)];
    const Grain& gj = grains[static_cast<std::size_t>(j)];
    const Eigen::Vector3d d =
        Eigen::Map<const Eigen::Vector3d>(x + 3 * j) - Eigen::Map<const Eigen::Vector3d>(x + 3 * i);
    const Real reach = gi.radius + gj.radius;
    const Real l2 = d.squaredNorm();
    if (gated && !(l2 < reach * reach)) return;
    const Real l = std::sqrt(l2);
    const Eigen::Vector3d normal = d / l;
    const Eigen::Vector3d w = v == nullptr
                                  ? Eigen::Vector3d::Zero()
                                  : Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(v + 3 * j) -
                                                    Eigen::Map<const Eigen::Vector3d>(v + 3 * i));
    const Real m_eff = gi.mass * gj.mass / (gi.mass + gj.mass);
    const Real r_eff = gi.radius * gj.radius / reach;
    pair(i, j, normal, l, w, law(reach - l, -w.dot(normal), m_eff, r_eff));
  };
  auto visit_plane = [&](const ContactPlane& p, Index i, bool gated) {
    const Grain& g = grains[static_cast<std::size_t>(i)];
    const Real delta =
        g.radius - (Eigen::Map<const Eigen::Vector3d>(x + 3 * i) - p.point).dot(p.normal);
    if (gated && !(delta > 0)) return;
    const Real rate =
        v == nullptr ? Real(0) : -Eigen::Map<const Eigen::Vector3d>(v + 3 * i).dot(p.normal);
    plane(i, p.normal, law(delta, rate, g.mass, g.radius));
  };
  if (modes_) {
    for (const auto& [i, j] : active_pairs_) visit_pair(i, j, false);
    for (const auto& [p, i] : active_planes_)
      visit_plane(scene_.planes[static_cast<std::size_t>(p)], i, false);
    return;
  }
  cells_.build(x, n, cell_);
  cells_.for_each_pair([&](Index i, Index j) { visit_pair(i, j, true); });
  for (const ContactPlane& p : scene_.planes) {
    for (Index i = 0; i < n; ++i) visit_plane(p, i, true);
  }
}

}  // namespace ordo
