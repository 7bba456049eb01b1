// SPDX-License-Identifier: BSD-3-Clause
// Grain problems: the Problem around a grain scene (rebuildable, momentum invariant when free),
// contact events, the head-on collision with its exact solution, the pile and the column.
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ordo/scenes/grains.hpp"
#include "scenes/particle_problem.hpp"

namespace ordo {
namespace {

bool is_free(const GrainScene& scene) {
  return scene.gravity.isZero(0) && scene.drag == 0 && scene.planes.empty();
}

/// momentum = sum_i m_i v_i: pair contact forces are equal and opposite.
Invariant momentum_invariant(const GrainScene& scene) {
  auto mass = std::make_shared<std::vector<Real>>();
  for (const Grain& g : scene.grains) mass->push_back(g.mass);
  const auto n = static_cast<Index>(mass->size());
  return {"momentum", 3, [mass, n](Real, ConstVectorRef y, VectorRef value) {
            Eigen::Vector3d sum = Eigen::Vector3d::Zero();
            for (Index i = 0; i < n; ++i)
              sum += (*mass)[static_cast<std::size_t>(i)] * y.segment<3>(3 * (n + i));
            value = sum;
          }};
}

Problem grain_problem(const std::string& name, const std::shared_ptr<const GrainScene>& scene,
                      Real t_end, bool contact_modes) {
  auto system = std::make_shared<GrainSystem>(*scene, name);
  if (contact_modes) system->set_contact_modes(system->initial_state());
  Problem p = detail::particle_problem(name, system, t_end);
  if (contact_modes) p.events = std::make_shared<const Events>(grain_contact_mode_events(system));
  if (is_free(*scene)) p.invariants = {momentum_invariant(*scene)};
  p.rebuild = [name, scene, t_end, contact_modes] {
    return grain_problem(name, scene, t_end, contact_modes);
  };
  return p;
}

/// The two events of one contact, on one gap function: begin (falling), end (rising).
void add_contact_specs(Events& ev, const std::string& what) {
  ev.specs.push_back({what + " begin", -1, false, true});
  ev.specs.push_back({what + " end", +1, false, true});
}

/// Mass of a sphere of radius r and density 2500 kg/m^3 (glass beads).
Real bead_mass(Real r) { return 2500 * 4 * std::numbers::pi / 3 * r * r * r; }

ContactModel linear_model(Real k, Real zeta) {
  ContactModel c;
  c.law = ContactLaw::linear;
  c.stiffness = k;
  c.damping_ratio = zeta;
  return c;
}

ContactPlane plane(Eigen::Vector3d point, Eigen::Vector3d normal) { return {point, normal}; }

}  // namespace

Problem make_grain_problem(const std::string& name, GrainScene scene, Real t_end,
                           bool contact_modes) {
  if (const std::string defect = grain_scene_defect(scene); !defect.empty())
    throw std::invalid_argument(name + ": " + defect);
  return grain_problem(name, std::make_shared<const GrainScene>(std::move(scene)), t_end,
                       contact_modes);
}

Events grain_contact_mode_events(const std::shared_ptr<GrainSystem>& system) {
  if (!system || !system->contact_modes())
    throw std::invalid_argument("grain_contact_mode_events: the system's contact modes are off");
  const GrainScene& scene = system->scene();
  const Index n = system->grain_count();
  if (n > max_mode_event_grains)
    throw std::invalid_argument("grain_contact_mode_events: " + std::to_string(n) +
                                " grains, at most " + std::to_string(max_mode_event_grains));
  // Slot k of g: pairs (i < j) in lexicographic order, then (plane, grain); each gap g twice
  // (begin, end), so that spec 2k and 2k + 1 share gap k.
  std::vector<std::pair<Index, Index>> pairs, planes;
  Events ev;
  for (Index i = 0; i < n; ++i) {
    for (Index j = i + 1; j < n; ++j) {
      pairs.emplace_back(i, j);
      add_contact_specs(ev, "contact " + std::to_string(i) + " " + std::to_string(j));
    }
  }
  for (Index p = 0; p < static_cast<Index>(scene.planes.size()); ++p) {
    for (Index i = 0; i < n; ++i) {
      planes.emplace_back(p, i);
      add_contact_specs(ev, "plane " + std::to_string(p) + " grain " + std::to_string(i));
    }
  }
  ev.values = [system, pairs, planes](Real, ConstVectorRef y, VectorRef g) {
    const GrainScene& s = system->scene();
    Index k = 0;
    auto put = [&g, &k](Real gap) {
      g[k++] = gap;
      g[k++] = gap;
    };
    for (const auto& [i, j] : pairs) {
      // As the law's delta = reach - l (and grain_contact_events): the same rounding.
      put((y.segment<3>(3 * j) - y.segment<3>(3 * i)).norm() -
          (s.grains[static_cast<std::size_t>(i)].radius +
           s.grains[static_cast<std::size_t>(j)].radius));
    }
    for (const auto& [p, i] : planes) {
      const ContactPlane& plane = s.planes[static_cast<std::size_t>(p)];
      put((y.segment<3>(3 * i) - plane.point).dot(plane.normal) -
          s.grains[static_cast<std::size_t>(i)].radius);
    }
  };
  ev.reset = [system, pairs, planes](std::size_t index, Real, VectorRef) {
    const std::size_t pair_count = pairs.size();
    const std::size_t slot = index / 2;
    const bool begins = index % 2 == 0;
    if (slot < pair_count) {
      system->set_pair_contact(pairs[slot].first, pairs[slot].second, begins);
    } else {
      const auto& [p, i] = planes[slot - pair_count];
      system->set_plane_contact(p, i, begins);
    }
  };
  return ev;
}

Events grain_contact_events(const GrainScene& scene, Index i, Index j) {
  const auto count = static_cast<Index>(scene.grains.size());
  if (i < 0 || j < 0 || i >= count || j >= count || i == j)
    throw std::invalid_argument("grain_contact_events: grain indices out of range or equal");
  const Real reach = scene.grains[static_cast<std::size_t>(i)].radius +
                     scene.grains[static_cast<std::size_t>(j)].radius;
  const std::string pair = std::to_string(i) + " " + std::to_string(j);
  Events ev;
  ev.specs = {{"contact " + pair + " begin", -1, false, true},
              {"contact " + pair + " end", +1, false, true}};
  ev.values = [i, j, reach](Real, ConstVectorRef y, VectorRef g) {
    const Real gap = (y.segment<3>(3 * j) - y.segment<3>(3 * i)).norm() - reach;
    g[0] = gap;
    g[1] = gap;
  };
  ev.reset = [](std::size_t, Real, VectorRef) {};  // identity: only the restart matters
  return ev;
}

GrainCollision::GrainCollision(ContactLaw law, Real stiffness, Real zeta, Real speed,
                               Real restitution)
    : law_(law), k_(stiffness), zeta_(zeta), speed_(speed), e_(restitution) {
  if (!(stiffness > 0 && speed > 0 && zeta >= 0 && zeta < 1 && restitution > 0 && restitution <= 1))
    throw std::invalid_argument("GrainCollision: parameters out of range");
}

Real GrainCollision::restitution(Real zeta) {
  return std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta));
}

Real GrainCollision::contact_duration() const {
  const Real omega = std::sqrt(k_ / (mass / 2));
  return std::numbers::pi / (omega * std::sqrt(1 - zeta_ * zeta_));
}

Real GrainCollision::t_end() const {
  if (law_ == ContactLaw::linear) return 2 * contact_begin() + contact_duration();
  // Hertz's duration of an elastic impact, 2.87 (m*^2 / (R* E*^2 v))^(1/5) (Johnson 1985,
  // sec. 11.1), with a margin for the damped law.
  const Real m_eff = mass / 2;
  const Real r_eff = radius / 2;
  const Real duration = 2.87 * std::pow(m_eff * m_eff / (r_eff * k_ * k_ * speed_), 0.2);
  return 2 * contact_begin() + 5 * duration;
}

GrainScene GrainCollision::scene() const {
  GrainScene s;
  const Real x0 = radius + gap / 2;
  s.grains = {{{-x0, 0, 0}, {speed_ / 2, 0, 0}, radius, mass},
              {{x0, 0, 0}, {-speed_ / 2, 0, 0}, radius, mass}};
  s.contact = linear_model(k_, zeta_);
  if (law_ == ContactLaw::hertz) {
    s.contact.law = ContactLaw::hertz;
    s.contact.restitution = e_;
  }
  s.gravity.setZero();
  return s;
}

void GrainCollision::exact(Real t, VectorRef y) const {
  if (law_ != ContactLaw::linear)
    throw std::logic_error("GrainCollision: no exact solution for the Hertz law");
  const Real t_begin = contact_begin();
  const Real duration = contact_duration();
  Real s = 0;      // centre distance
  Real s_dot = 0;  // its rate
  if (t <= t_begin) {
    s = 2 * radius + gap - speed_ * t;
    s_dot = -speed_;
  } else if (t < t_begin + duration) {
    const Real omega = std::sqrt(k_ / (mass / 2));
    const Real omega_d = omega * std::sqrt(1 - zeta_ * zeta_);
    const Real tau = t - t_begin;
    const Real decay = std::exp(-zeta_ * omega * tau);
    const Real delta = speed_ / omega_d * decay * std::sin(omega_d * tau);
    const Real delta_dot =
        speed_ / omega_d * decay *
        (omega_d * std::cos(omega_d * tau) - zeta_ * omega * std::sin(omega_d * tau));
    s = 2 * radius - delta;
    s_dot = -delta_dot;
  } else {
    const Real out = restitution(zeta_) * speed_;
    s = 2 * radius + out * (t - t_begin - duration);
    s_dot = out;
  }
  y.setZero();
  y[0] = -s / 2;
  y[3] = s / 2;
  y[6] = -s_dot / 2;
  y[9] = s_dot / 2;
}

GrainScene make_grain_pile(const GrainPileParams& params) {
  if (params.n < 1) throw std::invalid_argument("make_grain_pile: n must be >= 1");
  constexpr Real r = 0.01;  // nominal radius (m)
  constexpr Real pitch = 2.3 * r;
  const auto side = static_cast<Index>(std::ceil(std::sqrt(static_cast<Real>(params.n) / 8)));
  const Index per_layer = std::max<Index>(side, 1) * std::max<Index>(side, 1);
  const Real width = pitch * static_cast<Real>(std::max<Index>(side, 1)) + r;
  GrainScene s;
  for (Index i = 0; i < params.n; ++i) {
    const Index layer = i / per_layer;
    const Index in_layer = i % per_layer;
    // Odd layers shifted by a quarter pitch, so that no grain sits exactly on another.
    const Real shift = (layer % 2) * pitch / 4;
    // Radii spread over [0.9, 1.1] r by the golden-ratio sequence (deterministic, no crystal).
    const Real frac = std::fmod(static_cast<Real>(i) * 0.6180339887498949, 1.0);
    const Real radius = r * (0.9 + 0.2 * frac);
    const Eigen::Vector3d position{pitch * (0.5 + static_cast<Real>(in_layer % side)) + shift,
                                   pitch * (0.5 + static_cast<Real>(in_layer / side)) + shift,
                                   2 * r + pitch * static_cast<Real>(layer)};
    s.grains.push_back({position, Eigen::Vector3d::Zero(), radius, bead_mass(radius)});
  }
  s.planes = {plane({0, 0, 0}, {0, 0, 1}), plane({0, 0, 0}, {1, 0, 0}),
              plane({width, 0, 0}, {-1, 0, 0}), plane({0, 0, 0}, {0, 1, 0}),
              plane({0, width, 0}, {0, -1, 0})};
  s.contact = linear_model(params.stiffness, params.zeta);
  s.drag = params.drag;
  return s;
}

GrainScene make_grain_column(const GrainColumnParams& params) {
  if (params.columns < 1 || !(params.aspect > 0))
    throw std::invalid_argument("make_grain_column: columns >= 1 and aspect > 0");
  constexpr Real r = 0.01;
  constexpr Real spacing = 2 * r * 1.001;  // a 0.1% gap: no contact at t = 0
  const Real row_height = spacing * std::sqrt(3.0) / 2;
  const Real width = spacing * static_cast<Real>(params.columns);
  const auto rows =
      std::max<Index>(1, static_cast<Index>(std::lround(params.aspect * width / row_height)));
  GrainScene s;
  for (Index row = 0; row < rows; ++row) {
    // Hexagonal rows: odd rows shifted by half a spacing (and one grain shorter), so that each
    // grain rests in the hollow between two below and the column pushes outwards as it settles.
    const bool odd = row % 2 == 1;
    const Index count = odd ? std::max<Index>(1, params.columns - 1) : params.columns;
    for (Index c = 0; c < count; ++c) {
      const Eigen::Vector3d position{r + spacing * (static_cast<Real>(c) + (odd ? 0.5 : 0.0)), 0,
                                     r * 1.001 + row_height * static_cast<Real>(row)};
      s.grains.push_back({position, Eigen::Vector3d::Zero(), r, bead_mass(r)});
    }
  }
  s.planes = {plane({0, 0, 0}, {0, 0, 1}), plane({0, 0, 0}, {1, 0, 0})};
  s.contact = linear_model(params.stiffness, params.zeta);
  return s;
}

}  // namespace ordo
