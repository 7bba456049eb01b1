// SPDX-License-Identifier: BSD-3-Clause
// GrainSystem: contact forces found through the cell list, energy and dissipation by mechanism
// (the equations are in ordo/scenes/grains.hpp). The Jacobian is in grain_jacobian.cpp.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "ordo/core/format.hpp"
#include "ordo/scenes/grains.hpp"
#include "scenes/grain_contacts.hpp"

namespace ordo {
namespace {

bool finite3(const Eigen::Vector3d& v) { return v.allFinite(); }

constexpr Real max_grain_radius = 1e150;

std::string grain_defect(const Grain& g, std::size_t i) {
  const std::string at = "grain " + std::to_string(i) + ": ";
  if (!finite3(g.position)) return at + "position must be finite";
  if (!finite3(g.velocity)) return at + "velocity must be finite";
  if (!(std::isfinite(g.radius) && g.radius > 0))
    return at + "radius must be > 0, got " + setting_text(g.radius);
  // The cell side 2 r and the squared reach (2 r)^2 must stay finite.
  if (g.radius > max_grain_radius)
    return at + "radius must be <= " + setting_text(max_grain_radius) + ", got " +
           setting_text(g.radius);
  if (!(std::isfinite(g.mass) && g.mass > 0))
    return at + "mass must be > 0, got " + setting_text(g.mass);
  return {};
}

std::string contact_defect(const ContactModel& c) {
  if (!(std::isfinite(c.stiffness) && c.stiffness > 0))
    return "contact: stiffness must be > 0, got " + setting_text(c.stiffness);
  if (c.law == ContactLaw::linear && !(c.damping_ratio >= 0 && c.damping_ratio < 1))
    return "contact: damping ratio zeta must be in [0, 1), got " + setting_text(c.damping_ratio);
  if (c.law == ContactLaw::hertz && !(c.restitution > 0 && c.restitution <= 1))
    return "contact: restitution must be in (0, 1], got " + setting_text(c.restitution);
  return {};
}

}  // namespace

std::string grain_scene_defect(const GrainScene& scene) {
  if (scene.grains.empty()) return "no grain";
  for (std::size_t i = 0; i < scene.grains.size(); ++i) {
    if (std::string d = grain_defect(scene.grains[i], i); !d.empty()) return d;
  }
  for (std::size_t p = 0; p < scene.planes.size(); ++p) {
    const ContactPlane& plane = scene.planes[p];
    const std::string at = "plane " + std::to_string(p) + ": ";
    if (!finite3(plane.point)) return at + "point must be finite";
    if (!finite3(plane.normal) || std::abs(plane.normal.norm() - 1) > 1e-9)
      return at + "normal must be a unit vector";
  }
  if (std::string d = contact_defect(scene.contact); !d.empty()) return d;
  if (!finite3(scene.gravity)) return "gravity must be finite";
  if (!(std::isfinite(scene.drag) && scene.drag >= 0))
    return "drag must be >= 0, got " + setting_text(scene.drag);
  return {};
}

Real hertz_damping_factor(Real restitution) {
  const Real log_e = std::log(restitution);
  return std::sqrt(Real(5)) * std::abs(log_e) /
         std::sqrt(log_e * log_e + std::numbers::pi * std::numbers::pi);
}

GrainSystem::GrainSystem(GrainScene scene, std::string name)
    : scene_(std::move(scene)), name_(std::move(name)) {
  if (const std::string defect = grain_scene_defect(scene_); !defect.empty())
    throw std::invalid_argument("GrainSystem: " + defect);
  Real max_radius = 0;
  for (const Grain& g : scene_.grains) max_radius = std::max(max_radius, g.radius);
  cell_ = 2 * max_radius;
  const ContactModel& c = scene_.contact;
  damped_ = c.law == ContactLaw::linear ? c.damping_ratio > 0 : c.restitution < 1;
  if (c.law == ContactLaw::hertz) alpha_ = hertz_damping_factor(c.restitution);
}

void GrainSystem::acceleration(Real, ConstVectorRef x, ConstVectorRef v, VectorRef a) const {
  a.setZero();
  Real* f = a.data();
  for_each_contact(
      x.data(), v.data(),
      [f](Index i, Index j, const Eigen::Vector3d& n, Real, const Eigen::Vector3d&,
          const LawValue& value) {
        Eigen::Map<Eigen::Vector3d>(f + 3 * j) += value.f * n;
        Eigen::Map<Eigen::Vector3d>(f + 3 * i) -= value.f * n;
      },
      [f](Index i, const Eigen::Vector3d& n, const LawValue& value) {
        Eigen::Map<Eigen::Vector3d>(f + 3 * i) += value.f * n;
      });
  const Real drag = scene_.drag;
  for (Index i = 0; i < grain_count(); ++i) {
    const Real inv_m = 1 / scene_.grains[static_cast<std::size_t>(i)].mass;
    a.segment<3>(3 * i) = inv_m * a.segment<3>(3 * i) + scene_.gravity;
    if (drag > 0) a.segment<3>(3 * i) -= (drag * inv_m) * v.segment<3>(3 * i);
  }
}

void GrainSystem::mass_diagonal(VectorRef m) const {
  for (Index i = 0; i < grain_count(); ++i)
    m.segment<3>(3 * i).setConstant(scene_.grains[static_cast<std::size_t>(i)].mass);
}

Vector GrainSystem::initial_state() const {
  const Index n = grain_count();
  Vector y(6 * n);
  for (Index i = 0; i < n; ++i) {
    const Grain& g = scene_.grains[static_cast<std::size_t>(i)];
    y.segment<3>(3 * i) = g.position;
    y.segment<3>(3 * (n + i)) = g.velocity;
  }
  return y;
}

Real GrainSystem::energy(Real, ConstVectorRef y) const {
  const Index n = grain_count();
  if (y.size() != size()) throw std::invalid_argument("GrainSystem::energy: wrong state size");
  Real e = 0;
  for (Index i = 0; i < n; ++i) {
    const Grain& g = scene_.grains[static_cast<std::size_t>(i)];
    e += g.mass *
         (y.segment<3>(3 * (n + i)).squaredNorm() / 2 - scene_.gravity.dot(y.segment<3>(3 * i)));
  }
  Real contact = 0;
  for_each_contact(
      y.data(), y.data() + 3 * n,
      [&contact](Index, Index, const Eigen::Vector3d&, Real, const Eigen::Vector3d&,
                 const LawValue& value) { contact += value.potential; },
      [&contact](Index, const Eigen::Vector3d&, const LawValue& value) {
        contact += value.potential;
      });
  return e + contact;
}

std::vector<std::string> GrainSystem::dissipation_mechanisms() const {
  std::vector<std::string> names;
  if (damped_) names.emplace_back("contact_damping");
  if (scene_.drag > 0) names.emplace_back("drag");
  return names;
}

void GrainSystem::dissipation_rates(Real, ConstVectorRef y, VectorRef power) const {
  const Index n = grain_count();
  const auto mechanisms = static_cast<Index>(damped_) + static_cast<Index>(scene_.drag > 0);
  if (y.size() != size() || power.size() != mechanisms)
    throw std::invalid_argument("GrainSystem::dissipation_rates: wrong state or power size");
  Index slot = 0;
  if (damped_) {
    Real p = 0;
    // The damping force c_eff delta' along the normal does work -c_eff delta'^2 on the pair.
    for_each_contact(
        y.data(), y.data() + 3 * n,
        [&p](Index, Index, const Eigen::Vector3d& normal, Real, const Eigen::Vector3d& w,
             const LawValue& value) {
          const Real rate = -w.dot(normal);
          p += value.c_eff * rate * rate;
        },
        [&p, &y, n](Index i, const Eigen::Vector3d& normal, const LawValue& value) {
          const Real rate = -y.segment<3>(3 * (n + i)).dot(normal);
          p += value.c_eff * rate * rate;
        });
    power[slot++] = p;
  }
  if (scene_.drag > 0) power[slot] = scene_.drag * y.tail(3 * n).squaredNorm();
}

void GrainSystem::collect_pairs(const Real* x) const {
  pairs_.clear();
  for_each_contact(
      x, nullptr,
      [this](Index i, Index j, const Eigen::Vector3d&, Real, const Eigen::Vector3d&,
             const LawValue&) { pairs_.emplace_back(i, j); },
      [](Index, const Eigen::Vector3d&, const LawValue&) {});
  std::sort(pairs_.begin(), pairs_.end());
}

std::vector<std::pair<Index, Index>> GrainSystem::contact_pairs(ConstVectorRef y) const {
  if (y.size() != size()) throw std::invalid_argument("GrainSystem: wrong state size");
  collect_pairs(y.data());
  return pairs_;
}

void GrainSystem::set_contact_modes(ConstVectorRef y) {
  if (scene_.contact.law != ContactLaw::linear)
    throw std::invalid_argument("GrainSystem: contact modes need the linear contact law");
  if (y.size() != size()) throw std::invalid_argument("GrainSystem: wrong state size");
  modes_ = false;  // the pairs with overlap at y, found as without modes
  collect_pairs(y.data());
  active_pairs_ = pairs_;
  active_planes_.clear();
  for (std::size_t p = 0; p < scene_.planes.size(); ++p) {
    const ContactPlane& plane = scene_.planes[p];
    for (Index i = 0; i < grain_count(); ++i) {
      const Real delta = scene_.grains[static_cast<std::size_t>(i)].radius -
                         (y.segment<3>(3 * i) - plane.point).dot(plane.normal);
      if (delta > 0) active_planes_.emplace_back(static_cast<Index>(p), i);
    }
  }
  modes_ = true;
}

namespace {

/// Inserts (active) or removes key in the sorted vector set.
void switch_contact(std::vector<std::pair<Index, Index>>& set, std::pair<Index, Index> key,
                    bool active) {
  const auto it = std::lower_bound(set.begin(), set.end(), key);
  const bool present = it != set.end() && *it == key;
  if (active && !present) set.insert(it, key);
  if (!active && present) set.erase(it);
}

}  // namespace

void GrainSystem::set_pair_contact(Index i, Index j, bool active) {
  if (!modes_) throw std::logic_error("GrainSystem::set_pair_contact: the contact modes are off");
  if (i < 0 || j < 0 || i >= grain_count() || j >= grain_count() || i == j)
    throw std::invalid_argument("GrainSystem::set_pair_contact: grain indices out of range");
  switch_contact(active_pairs_, {std::min(i, j), std::max(i, j)}, active);
}

void GrainSystem::set_plane_contact(Index plane, Index i, bool active) {
  if (!modes_) throw std::logic_error("GrainSystem::set_plane_contact: the contact modes are off");
  if (plane < 0 || plane >= static_cast<Index>(scene_.planes.size()) || i < 0 || i >= grain_count())
    throw std::invalid_argument("GrainSystem::set_plane_contact: index out of range");
  switch_contact(active_planes_, {plane, i}, active);
}

std::uint64_t GrainSystem::jacobian_pattern_key(Real, ConstVectorRef y) const {
  collect_pairs(y.data());
  return detail::hash_pairs(pairs_);
}

}  // namespace ordo
