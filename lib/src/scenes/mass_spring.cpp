// SPDX-License-Identifier: BSD-3-Clause
// MassSpringSystem: spring forces in structure-of-arrays loops (free-free and free-pinned
// springs apart, damping compiled in or out), the analytic Jacobian refilled in place, the IMEX
// split and the energy. Equations in ordo/scenes/mass_spring.hpp.
#include "ordo/scenes/mass_spring.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "problems/sparse_pattern.hpp"

namespace ordo {
namespace {

using StorageIndex = SparseMatrix::StorageIndex;
using Matrix3 = Eigen::Matrix3d;

[[noreturn]] void bad_pattern() {
  throw std::invalid_argument(
      "MassSpringSystem::jacobian: the matrix does not have the pattern of jacobian_pattern()");
}

/// The 3x3 blocks of a spring seen from end i towards end o: Kd = dF_i/dx_o, Cd = dF_i/dv_o.
void spring_blocks(const Vector3& d, const Vector3& w, Real k, Real rest, Real c, bool damped,
                   Matrix3& Kd, Matrix3& Cd) {
  const Real len = d.norm();
  const Vector3 u = d / len;
  const Matrix3 uu = u * u.transpose();
  const Matrix3 P = Matrix3::Identity() - uu;
  Kd = k * (uu + (1 - rest / len) * P);
  if (damped) {
    Kd += (c / len) * (u * (P * w).transpose() + u.dot(w) * P);
    Cd = c * uu;
  }
}

}  // namespace

MassSpringSystem::MassSpringSystem(Scene scene, std::string name)
    : scene_(std::move(scene)), name_(std::move(name)) {
  const std::string defect = scene_defect(scene_);
  if (!defect.empty()) throw std::invalid_argument("MassSpringSystem: " + defect);
  gravity_ = scene_.gravity;
  drag_ = scene_.drag;

  const auto np = static_cast<Index>(scene_.particles.size());
  slot_.assign(static_cast<std::size_t>(np), -1);
  for (Index i = 0; i < np; ++i) {
    const Particle& p = scene_.particles[static_cast<std::size_t>(i)];
    if (p.pinned) continue;
    slot_[static_cast<std::size_t>(i)] = static_cast<Index>(free_.size());
    free_.push_back(i);
    mass_.push_back(p.mass);
    inv_mass_.push_back(1 / p.mass);
  }

  for (const Spring& s : scene_.springs) {
    const Index sa = slot(s.a);
    const Index sb = slot(s.b);
    if (sa >= 0 && sb >= 0) {
      ff_a_.push_back(3 * sa);
      ff_b_.push_back(3 * sb);
      ff_k_.push_back(s.k);
      ff_rest_.push_back(s.rest);
      ff_c_.push_back(s.damping);
    } else if (sa >= 0 || sb >= 0) {
      const Index free_end = sa >= 0 ? sa : sb;
      const Vector3& anchor =
          scene_.particles[static_cast<std::size_t>(sa >= 0 ? s.b : s.a)].position;
      fp_a_.push_back(3 * free_end);
      fp_anchor_.insert(fp_anchor_.end(), anchor.data(), anchor.data() + 3);
      fp_k_.push_back(s.k);
      fp_rest_.push_back(s.rest);
      fp_c_.push_back(s.damping);
    } else {
      continue;  // both ends pinned: a constant, only in the energy
    }
    damped_ = damped_ || s.damping > 0;
  }
}

// ---------------------------------------------------------------------------------------------
// Forces

template <bool Damped>
void MassSpringSystem::add_spring_forces(const Real* x, const Real* v, Real* f) const {
  // F on end a = (k (l - r) + c (v_b - v_a).u) u = (k (l - r) + c (v_b - v_a).u) d / l.
  const std::size_t n_ff = ff_a_.size();
  const Index* ia = ff_a_.data();
  const Index* ib = ff_b_.data();
  const Real* kk = ff_k_.data();
  const Real* rr = ff_rest_.data();
  const Real* cc = ff_c_.data();
  for (std::size_t s = 0; s < n_ff; ++s) {
    const Index a = ia[s];
    const Index b = ib[s];
    const Real dx = x[b] - x[a];
    const Real dy = x[b + 1] - x[a + 1];
    const Real dz = x[b + 2] - x[a + 2];
    const Real len = std::sqrt(dx * dx + dy * dy + dz * dz);
    const Real inv_len = 1 / len;
    Real mag = kk[s] * (len - rr[s]);
    if constexpr (Damped) {
      mag += cc[s] * inv_len *
             ((v[b] - v[a]) * dx + (v[b + 1] - v[a + 1]) * dy + (v[b + 2] - v[a + 2]) * dz);
    }
    const Real scale = mag * inv_len;
    const Real fx = scale * dx;
    const Real fy = scale * dy;
    const Real fz = scale * dz;
    f[a] += fx;
    f[a + 1] += fy;
    f[a + 2] += fz;
    f[b] -= fx;
    f[b + 1] -= fy;
    f[b + 2] -= fz;
  }

  // Springs to a pinned anchor p: d = p - x_a, v_p = 0.
  const std::size_t n_fp = fp_a_.size();
  const Index* pa = fp_a_.data();
  const Real* anchor = fp_anchor_.data();
  const Real* pk = fp_k_.data();
  const Real* pr = fp_rest_.data();
  const Real* pc = fp_c_.data();
  for (std::size_t s = 0; s < n_fp; ++s) {
    const Index a = pa[s];
    const Real* p = anchor + 3 * s;
    const Real dx = p[0] - x[a];
    const Real dy = p[1] - x[a + 1];
    const Real dz = p[2] - x[a + 2];
    const Real len = std::sqrt(dx * dx + dy * dy + dz * dz);
    const Real inv_len = 1 / len;
    Real mag = pk[s] * (len - pr[s]);
    if constexpr (Damped) {
      mag -= pc[s] * inv_len * (v[a] * dx + v[a + 1] * dy + v[a + 2] * dz);
    }
    const Real scale = mag * inv_len;
    f[a] += scale * dx;
    f[a + 1] += scale * dy;
    f[a + 2] += scale * dz;
  }
}

void MassSpringSystem::spring_forces(const Real* x, const Real* v, Real* f) const {
  std::fill(f, f + 3 * free_count(), Real(0));
  if (damped_) {
    add_spring_forces<true>(x, v, f);
  } else {
    add_spring_forces<false>(x, v, f);
  }
}

void MassSpringSystem::accelerations(const Real* x, const Real* v, Real* a) const {
  spring_forces(x, v, a);
  const Index nf = free_count();
  const Real* im = inv_mass_.data();
  const Real gx = gravity_[0];
  const Real gy = gravity_[1];
  const Real gz = gravity_[2];
  if (drag_ > 0) {
    for (Index i = 0; i < nf; ++i) {
      const Real s = im[i];
      const Real sd = drag_ * s;
      Real* ai = a + 3 * i;
      const Real* vi = v + 3 * i;
      ai[0] = ai[0] * s + gx - sd * vi[0];
      ai[1] = ai[1] * s + gy - sd * vi[1];
      ai[2] = ai[2] * s + gz - sd * vi[2];
    }
  } else {
    for (Index i = 0; i < nf; ++i) {
      const Real s = im[i];
      Real* ai = a + 3 * i;
      ai[0] = ai[0] * s + gx;
      ai[1] = ai[1] * s + gy;
      ai[2] = ai[2] * s + gz;
    }
  }
}

void MassSpringSystem::rhs(Real, ConstVectorRef y, VectorRef ydot) const {
  const Index n3 = dofs();
  ydot.head(n3) = y.tail(n3);
  accelerations(y.data(), y.data() + n3, ydot.data() + n3);
}

void MassSpringSystem::acceleration(Real, ConstVectorRef x, ConstVectorRef v, VectorRef a) const {
  accelerations(x.data(), v.data(), a.data());
}

void MassSpringSystem::rhs_implicit(Real, ConstVectorRef y, VectorRef f_implicit) const {
  const Index n3 = dofs();
  f_implicit.head(n3) = y.tail(n3);
  Real* a = f_implicit.data() + n3;
  spring_forces(y.data(), y.data() + n3, a);
  const Index nf = free_count();
  for (Index i = 0; i < nf; ++i) {
    const Real s = inv_mass_[static_cast<std::size_t>(i)];
    a[3 * i] *= s;
    a[3 * i + 1] *= s;
    a[3 * i + 2] *= s;
  }
}

void MassSpringSystem::rhs_explicit(Real, ConstVectorRef y, VectorRef f_explicit) const {
  const Index n3 = dofs();
  const Index nf = free_count();
  f_explicit.head(n3).setZero();
  Real* a = f_explicit.data() + n3;
  const Real* v = y.data() + n3;
  for (Index i = 0; i < nf; ++i) {
    const Real sd = drag_ * inv_mass_[static_cast<std::size_t>(i)];
    for (int c = 0; c < 3; ++c) a[3 * i + c] = gravity_[c] - sd * v[3 * i + c];
  }
}

// ---------------------------------------------------------------------------------------------
// Jacobian

void MassSpringSystem::jacobian_pattern(SparseMatrix& J) const {
  const Index nf = free_count();
  const Index n3 = 3 * nf;
  const Index n = 2 * n3;
  // Free particles coupled through a spring (each with itself, so every x column is non-empty).
  std::vector<std::vector<Index>> nbr(static_cast<std::size_t>(nf));
  for (Index p = 0; p < nf; ++p) nbr[static_cast<std::size_t>(p)].push_back(p);
  for (std::size_t s = 0; s < ff_a_.size(); ++s) {
    const Index pa = ff_a_[s] / 3;
    const Index pb = ff_b_[s] / 3;
    nbr[static_cast<std::size_t>(pa)].push_back(pb);
    nbr[static_cast<std::size_t>(pb)].push_back(pa);
  }
  std::size_t nnz_x = 0;
  for (auto& list : nbr) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    nnz_x += 9 * list.size();
  }
  const std::size_t nnz_c = damped_ ? nnz_x : (drag_ > 0 ? static_cast<std::size_t>(n3) : 0);

  std::vector<StorageIndex> outer(static_cast<std::size_t>(n) + 1);
  std::vector<StorageIndex> inner;
  inner.reserve(nnz_x + static_cast<std::size_t>(n3) + nnz_c);
  // x columns: rows n3 + 3p + r of the K blocks.
  for (Index q = 0; q < nf; ++q) {
    for (int c = 0; c < 3; ++c) {
      outer[static_cast<std::size_t>(3 * q + c)] = static_cast<StorageIndex>(inner.size());
      for (const Index p : nbr[static_cast<std::size_t>(q)]) {
        for (int r = 0; r < 3; ++r) inner.push_back(n3 + 3 * p + r);
      }
    }
  }
  // v columns: the identity (row j) first, then the C blocks or the drag diagonal.
  for (Index j = 0; j < n3; ++j) {
    outer[static_cast<std::size_t>(n3 + j)] = static_cast<StorageIndex>(inner.size());
    inner.push_back(j);
    if (damped_) {
      for (const Index p : nbr[static_cast<std::size_t>(j / 3)]) {
        for (int r = 0; r < 3; ++r) inner.push_back(n3 + 3 * p + r);
      }
    } else if (drag_ > 0) {
      inner.push_back(n3 + j);
    }
  }
  outer[static_cast<std::size_t>(n)] = static_cast<StorageIndex>(inner.size());
  detail::set_pattern(J, n, outer, inner);
}

void MassSpringSystem::fill_jacobian(ConstVectorRef y, SparseMatrix& J, bool with_drag) const {
  const Index nf = free_count();
  const Index n3 = 3 * nf;
  const Index n = 2 * n3;
  if (J.rows() != n || J.cols() != n || !J.isCompressed()) bad_pattern();
  const StorageIndex* outer = J.outerIndexPtr();
  const StorageIndex* inner = J.innerIndexPtr();
  Real* val = J.valuePtr();
  const Index nnz_x = outer[n3];
  const Index nnz_c = damped_ ? nnz_x : (drag_ > 0 ? n3 : 0);
  if (J.nonZeros() != nnz_x + n3 + nnz_c) bad_pattern();
  std::fill(val, val + J.nonZeros(), Real(0));

  for (Index j = 0; j < n3; ++j) {
    const StorageIndex k = outer[n3 + j];
    if (inner[k] != j) bad_pattern();
    val[k] = 1;  // dx'/dv = I
  }

  // Position of the block of rows n3 + row (a multiple of 3) within x column col: the same in
  // the three x columns of a particle and, shifted by the identity entry, in its v columns.
  const auto locate = [&](Index row, Index col) -> Index {
    const StorageIndex* begin = inner + outer[col];
    const StorageIndex* end = inner + outer[col + 1];
    const StorageIndex* it = std::lower_bound(begin, end, static_cast<StorageIndex>(n3 + row));
    if (it == end || *it != n3 + row || end - it < 3) bad_pattern();
    return it - begin;
  };
  const bool damped = damped_;
  const auto add = [&](Index row, Index col, const Matrix3& K, const Matrix3& C, Real s) {
    const Index rel = locate(row, col);
    for (int c = 0; c < 3; ++c) {
      Real* kcol = val + outer[col + c] + rel;
      for (int r = 0; r < 3; ++r) kcol[r] += s * K(r, c);
    }
    if (damped) {
      for (int c = 0; c < 3; ++c) {
        Real* ccol = val + outer[n3 + col + c] + 1 + rel;
        for (int r = 0; r < 3; ++r) ccol[r] += s * C(r, c);
      }
    }
  };

  const Real* x = y.data();
  const Real* v = y.data() + n3;
  Matrix3 Kd;
  Matrix3 Cd = Matrix3::Zero();
  for (std::size_t s = 0; s < ff_a_.size(); ++s) {
    const Index a = ff_a_[s];
    const Index b = ff_b_[s];
    const Vector3 d(x[b] - x[a], x[b + 1] - x[a + 1], x[b + 2] - x[a + 2]);
    const Vector3 w(v[b] - v[a], v[b + 1] - v[a + 1], v[b + 2] - v[a + 2]);
    spring_blocks(d, w, ff_k_[s], ff_rest_[s], ff_c_[s], damped, Kd, Cd);
    const Real ima = inv_mass_[static_cast<std::size_t>(a / 3)];
    const Real imb = inv_mass_[static_cast<std::size_t>(b / 3)];
    // dF_a/dx_b = Kd = -dF_a/dx_a; F_b = -F_a (likewise for v and Cd).
    add(a, a, Kd, Cd, -ima);
    add(a, b, Kd, Cd, ima);
    add(b, a, Kd, Cd, imb);
    add(b, b, Kd, Cd, -imb);
  }
  for (std::size_t s = 0; s < fp_a_.size(); ++s) {
    const Index a = fp_a_[s];
    const Real* p = fp_anchor_.data() + 3 * s;
    const Vector3 d(p[0] - x[a], p[1] - x[a + 1], p[2] - x[a + 2]);
    const Vector3 w(-v[a], -v[a + 1], -v[a + 2]);
    spring_blocks(d, w, fp_k_[s], fp_rest_[s], fp_c_[s], damped, Kd, Cd);
    add(a, a, Kd, Cd, -inv_mass_[static_cast<std::size_t>(a / 3)]);
  }

  if (with_drag && drag_ > 0) {
    for (Index i = 0; i < nf; ++i) {
      const Real sd = drag_ * inv_mass_[static_cast<std::size_t>(i)];
      const Index rel = damped ? locate(3 * i, 3 * i) : 0;
      for (int c = 0; c < 3; ++c) {
        // Damped: the diagonal of the self C block; otherwise the entry after the identity.
        const StorageIndex k = outer[n3 + 3 * i + c] + 1 + rel + (damped ? c : 0);
        if (inner[k] != n3 + 3 * i + c) bad_pattern();
        val[k] -= sd;
      }
    }
  }
}

void MassSpringSystem::jacobian(Real, ConstVectorRef y, SparseMatrix& J) const {
  fill_jacobian(y, J, true);
}

void MassSpringSystem::implicit_jacobian(Real, ConstVectorRef y, SparseMatrix& J) const {
  fill_jacobian(y, J, false);
}

// ---------------------------------------------------------------------------------------------
// Energy and state access

Real MassSpringSystem::energy(Real, ConstVectorRef y) const {
  const Index n3 = dofs();
  const auto position = [&](Index p) -> Vector3 {
    const Index s = slot(p);
    if (s < 0) return scene_.particles[static_cast<std::size_t>(p)].position;
    return y.segment<3>(3 * s);
  };
  Real kinetic = 0;
  for (Index i = 0; i < free_count(); ++i) {
    kinetic += 0.5 * mass_[static_cast<std::size_t>(i)] * y.segment<3>(n3 + 3 * i).squaredNorm();
  }
  Real elastic = 0;
  for (const Spring& s : scene_.springs) {
    const Real stretch = (position(s.b) - position(s.a)).norm() - s.rest;
    elastic += 0.5 * s.k * stretch * stretch;
  }
  Real gravitational = 0;
  for (Index p = 0; p < static_cast<Index>(scene_.particles.size()); ++p) {
    gravitational -= scene_.particles[static_cast<std::size_t>(p)].mass * gravity_.dot(position(p));
  }
  return kinetic + elastic + gravitational;
}

Vector MassSpringSystem::initial_state() const {
  const Index n3 = dofs();
  Vector y(2 * n3);
  for (Index i = 0; i < free_count(); ++i) {
    const Particle& p =
        scene_.particles[static_cast<std::size_t>(free_[static_cast<std::size_t>(i)])];
    y.segment<3>(3 * i) = p.position;
    y.segment<3>(n3 + 3 * i) = p.velocity;
  }
  return y;
}

namespace {
void require_state(const MassSpringSystem& sys, ConstVectorRef y) {
  if (y.size() != sys.size()) {
    throw std::invalid_argument("MassSpringSystem: a state of size " + std::to_string(y.size()) +
                                " where " + std::to_string(sys.size()) + " is expected");
  }
}
}  // namespace

Eigen::Matrix3Xd MassSpringSystem::free_positions(ConstVectorRef y) const {
  require_state(*this, y);
  return Eigen::Map<const Eigen::Matrix3Xd>(y.data(), 3, free_count());
}

Eigen::Matrix3Xd MassSpringSystem::all_positions(ConstVectorRef y) const {
  require_state(*this, y);
  const auto np = static_cast<Index>(scene_.particles.size());
  Eigen::Matrix3Xd out(3, np);
  for (Index p = 0; p < np; ++p) {
    const Index s = slot(p);
    out.col(p) = s < 0 ? scene_.particles[static_cast<std::size_t>(p)].position
                       : Vector3(y.segment<3>(3 * s));
  }
  return out;
}

}  // namespace ordo
