// SPDX-License-Identifier: BSD-3-Clause
// SphSystem: kernels, the scene's checks, summation density and the Tait pressure, the pair
// forces (pressure and artificial viscosity), the energy and the viscous power.
#include "ordo/scenes/sph.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace ordo {

SphKernelFunction::SphKernelFunction(SphKernel kind, int dimension, Real h) : kind_(kind), h_(h) {
  if (dimension != 2 && dimension != 3)
    throw std::invalid_argument("SPH kernel: the dimension must be 2 or 3");
  if (!(std::isfinite(h) && h > 0))
    throw std::invalid_argument("SPH kernel: the smoothing length h must be finite and > 0");
  const Real pi = std::numbers::pi;
  if (kind == SphKernel::wendland_c2) {
    norm_ = dimension == 2 ? 7 / (4 * pi * h * h) : 21 / (16 * pi * h * h * h);
  } else {
    norm_ = dimension == 2 ? 10 / (7 * pi * h * h) : 1 / (pi * h * h * h);
  }
}

Real SphKernelFunction::value(Real r) const {
  const Real q = r / h_;
  if (q >= 2) return 0;
  if (kind_ == SphKernel::wendland_c2) {
    const Real s = 1 - q / 2;
    return norm_ * s * s * s * s * (2 * q + 1);
  }
  if (q < 1) return norm_ * (1 - 1.5 * q * q + 0.75 * q * q * q);
  const Real s = 2 - q;
  return norm_ * 0.25 * s * s * s;
}

Real SphKernelFunction::derivative(Real r) const {
  const Real q = r / h_;
  if (q >= 2) return 0;
  if (kind_ == SphKernel::wendland_c2) {
    const Real s = 1 - q / 2;
    return norm_ / h_ * (-5 * q) * s * s * s;
  }
  if (q < 1) return norm_ / h_ * (-3 * q + 2.25 * q * q);
  const Real s = 2 - q;
  return norm_ / h_ * (-0.75 * s * s);
}

Real SphScene::particle_mass() const {
  if (mass > 0) return mass;
  return rho0 * (dimension == 3 ? spacing * spacing * spacing : spacing * spacing);
}

Real sph_lattice_mass(SphKernel kernel, int dimension, Real h, Real dx, Real rho0) {
  const SphKernelFunction w(kernel, dimension, h);
  if (!(std::isfinite(dx) && dx > 0)) throw std::invalid_argument("SPH: dx must be > 0");
  const auto reach = static_cast<int>(std::ceil(w.support() / dx));
  const int reach_z = dimension == 3 ? reach : 0;
  Real sum = 0;
  for (int i = -reach; i <= reach; ++i)
    for (int j = -reach; j <= reach; ++j)
      for (int k = -reach_z; k <= reach_z; ++k)
        sum += w.value(dx * std::sqrt(i * i + j * j + k * k));
  return rho0 / sum;
}

namespace {

bool finite(const Vector3& v) { return v.allFinite(); }

std::string parameter_defect(const SphScene& s) {
  if (s.dimension != 2 && s.dimension != 3) return "the dimension must be 2 or 3";
  auto positive = [](Real v) { return std::isfinite(v) && v > 0; };
  if (!positive(s.spacing)) return "the spacing must be finite and > 0";
  if (!(std::isfinite(s.mass) && s.mass >= 0)) return "the mass must be finite and >= 0";
  if (!positive(s.rho0)) return "rho0 must be finite and > 0";
  if (!positive(s.c0)) return "c0 must be finite and > 0";
  if (!positive(s.h)) return "the smoothing length h must be finite and > 0";
  if (!(std::isfinite(s.gamma) && s.gamma > 1)) return "gamma must be finite and > 1";
  if (!(std::isfinite(s.alpha) && s.alpha >= 0)) return "alpha must be finite and >= 0";
  if (!finite(s.gravity)) return "the gravity must be finite";
  if (s.dimension == 2 && s.gravity.y() != 0) return "in 2-D the gravity's y component must be 0";
  return "";
}

std::string particle_defect(const SphScene& s) {
  if (s.position.empty()) return "there is no fluid particle";
  if (s.velocity.size() != s.position.size()) return "position and velocity have different sizes";
  for (std::size_t i = 0; i < s.position.size(); ++i) {
    const std::string at = "fluid particle " + std::to_string(i);
    if (!finite(s.position[i]) || !finite(s.velocity[i])) return at + " is not finite";
    if (s.dimension == 2 && (s.position[i].y() != 0 || s.velocity[i].y() != 0))
      return at + " has a y coordinate or velocity in 2-D";
  }
  for (std::size_t i = 0; i < s.boundary.size(); ++i) {
    const std::string at = "wall particle " + std::to_string(i);
    if (!finite(s.boundary[i])) return at + " is not finite";
    if (s.dimension == 2 && s.boundary[i].y() != 0) return at + " has a y coordinate in 2-D";
  }
  return "";
}

/// "" or which two particles coincide (fluid 0..n-1, then walls), by the cell list.
std::string coincidence_defect(const SphScene& s) {
  const std::size_t n = s.position.size();
  std::vector<Real> x;
  for (const Vector3& p : s.position) x.insert(x.end(), p.data(), p.data() + 3);
  for (const Vector3& p : s.boundary) x.insert(x.end(), p.data(), p.data() + 3);
  CellList cells;
  cells.build(x.data(), static_cast<Index>(x.size() / 3), s.spacing);
  std::string defect;
  cells.for_each_pair([&](Index a, Index b) {
    if (!defect.empty()) return;
    const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    if (x[3 * ua] == x[3 * ub] && x[3 * ua + 1] == x[3 * ub + 1] && x[3 * ua + 2] == x[3 * ub + 2])
      defect = "particles " + std::to_string(a) + " and " + std::to_string(b) +
               " are at the same place (fluid 0.." + std::to_string(n - 1) + ", then walls)";
  });
  return defect;
}

}  // namespace

std::string sph_scene_defect(const SphScene& scene) {
  std::string defect = parameter_defect(scene);
  if (defect.empty()) defect = particle_defect(scene);
  if (defect.empty()) defect = coincidence_defect(scene);
  return defect.empty() ? "" : "SPH scene: " + defect;
}

namespace {
SphScene checked(SphScene scene) {
  const std::string defect = sph_scene_defect(scene);
  if (!defect.empty()) throw std::invalid_argument(defect);
  return scene;
}
}  // namespace

SphSystem::SphSystem(SphScene scene, std::string name)
    : scene_(checked(std::move(scene))),
      name_(std::move(name)),
      kernel_(scene_.kernel, scene_.dimension, scene_.h),
      mass_(scene_.particle_mass()) {
  const Index n = fluid_count(), total = n + wall_count();
  pos_.resize(3 * total);
  rho_.resize(total);
  p_.resize(total);
  for (Index a = 0; a < total; ++a) {
    const Vector3& x = a < n ? scene_.position[static_cast<std::size_t>(a)]
                             : scene_.boundary[static_cast<std::size_t>(a - n)];
    pos_.segment<3>(3 * a) = x;
  }
  // The walls' own contribution to their density: constant, summed once.
  wall_self_density_ = Vector::Constant(wall_count(), mass_ * kernel_.value(0));
  cells_.build(pos_.data(), total, kernel_.support());
  cells_.for_each_pair([&](Index a, Index b) {
    if (a < n || b < n) return;
    const Real r = (pos_.segment<3>(3 * a) - pos_.segment<3>(3 * b)).norm();
    const Real w = mass_ * kernel_.value(r);
    wall_self_density_[a - n] += w;
    wall_self_density_[b - n] += w;
  });
}

template <class Visit>
void SphSystem::for_each_interacting_pair(const Visit& visit) const {
  const Index n = fluid_count();
  const Real support = kernel_.support();
  cells_.for_each_pair([&](Index a, Index b) {
    if (a >= n && b >= n) return;
    const Vector3 r = pos_.segment<3>(3 * a) - pos_.segment<3>(3 * b);
    const Real d = r.norm();
    if (d < support) visit(a, b, r, d);
  });
}

Real SphSystem::tait_pressure(Real rho) const {
  const Real p = scene_.tait_b() * (std::pow(rho / scene_.rho0, scene_.gamma) - 1);
  return scene_.clamp_negative_pressure && p < 0 ? Real(0) : p;
}

Real SphSystem::internal_energy(Real rho) const {
  // e = int_rho0^rho B ((s/rho0)^gamma - 1)/s^2 ds
  //   = B [ (rho^(gamma-1) - rho0^(gamma-1)) / ((gamma-1) rho0^gamma) + 1/rho - 1/rho0 ];
  // with the clamp, p = 0 and so e = 0 below rho0.
  const Real rho0 = scene_.rho0, g = scene_.gamma;
  if (scene_.clamp_negative_pressure && rho <= rho0) return 0;
  const Real ratio = rho / rho0;
  return scene_.tait_b() * ((std::pow(ratio, g - 1) - 1) / ((g - 1) * rho0) + 1 / rho - 1 / rho0);
}

void SphSystem::evaluate_density(ConstVectorRef x) const {
  const Index n = fluid_count(), total = n + wall_count();
  if (x.size() != 3 * n) throw std::invalid_argument("SphSystem: x has the wrong size");
  pos_.head(3 * n) = x;
  cells_.build(pos_.data(), total, kernel_.support());
  rho_.head(n).setConstant(mass_ * kernel_.value(0));
  rho_.tail(total - n) = wall_self_density_;
  for_each_interacting_pair([&](Index a, Index b, const Vector3&, Real d) {
    const Real w = mass_ * kernel_.value(d);
    rho_[a] += w;
    rho_[b] += w;
  });
  for (Index a = 0; a < total; ++a) p_[a] = tait_pressure(rho_[a]);
}

Vector3 SphSystem::velocity_of(ConstVectorRef v, Index a) const {
  return a < fluid_count() ? Vector3(v.segment<3>(3 * a)) : Vector3::Zero();
}

Real SphSystem::viscosity_term(Index a, Index b, const Vector3& r, const Vector3& v_ab) const {
  const Real vr = v_ab.dot(r);
  if (scene_.alpha == 0 || vr >= 0) return 0;
  const Real h = kernel_.h();
  const Real mu = h * vr / (r.squaredNorm() + 0.01 * h * h);
  return -scene_.alpha * scene_.c0 * mu / (0.5 * (rho_[a] + rho_[b]));
}

void SphSystem::acceleration(Real, ConstVectorRef x, ConstVectorRef v, VectorRef a) const {
  const Index n = fluid_count();
  evaluate_density(x);
  for (Index i = 0; i < n; ++i) a.segment<3>(3 * i) = scene_.gravity;
  for_each_interacting_pair([&](Index i, Index j, const Vector3& r, Real d) {
    const Real pi_ij = viscosity_term(i, j, r, velocity_of(v, i) - velocity_of(v, j));
    const Real coef = p_[i] / (rho_[i] * rho_[i]) + p_[j] / (rho_[j] * rho_[j]) + pi_ij;
    // grad_i W_ij = W'(d) r / d; d > 0 (no two particles coincide: checked at t0, and a
    // collision in a run gives non-finite values, which the run loop reports).
    const Vector3 f = (mass_ * coef * kernel_.derivative(d) / d) * r;
    if (i < n) a.segment<3>(3 * i) -= f;
    if (j < n) a.segment<3>(3 * j) += f;
  });
}

Real SphSystem::energy(Real, ConstVectorRef y) const {
  const Index n = fluid_count();
  evaluate_density(y.head(3 * n));
  Real e = 0;
  for (Index i = 0; i < n; ++i) {
    e += mass_ *
         (0.5 * y.segment<3>(3 * (n + i)).squaredNorm() - scene_.gravity.dot(y.segment<3>(3 * i)));
  }
  for (Index a = 0; a < rho_.size(); ++a) e += mass_ * internal_energy(rho_[a]);
  return e;
}

void SphSystem::dissipation_rates(Real, ConstVectorRef y, VectorRef power) const {
  const Index n = fluid_count();
  evaluate_density(y.head(3 * n));
  const auto v = y.tail(3 * n);
  Real sum = 0;
  for_each_interacting_pair([&](Index i, Index j, const Vector3& r, Real d) {
    const Vector3 v_ij = velocity_of(v, i) - velocity_of(v, j);
    const Real pi_ij = viscosity_term(i, j, r, v_ij);
    sum += mass_ * mass_ * pi_ij * (kernel_.derivative(d) / d) * v_ij.dot(r);
  });
  power[0] = sum;
}

Vector SphSystem::initial_state() const {
  const Index n = fluid_count();
  Vector y(6 * n);
  for (Index i = 0; i < n; ++i) {
    y.segment<3>(3 * i) = scene_.position[static_cast<std::size_t>(i)];
    y.segment<3>(3 * (n + i)) = scene_.velocity[static_cast<std::size_t>(i)];
  }
  return y;
}

}  // namespace ordo
