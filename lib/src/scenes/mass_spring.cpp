// SPDX-License-Identifier: BSD-3-Clause
// MassSpringSystem: spring forces by stencil runs (regular spring families: no index arrays,
// no per-spring data) and structure-of-arrays loops for the rest (free-free and free-pinned
// springs apart), damping compiled in or out; the analytic Jacobian refilled in place, the IMEX
// split and the energy. Equations in ordo/scenes/mass_spring.hpp.
#include "ordo/scenes/mass_spring.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "problems/sparse_pattern.hpp"

namespace ordo {
namespace {

using StorageIndex = SparseMatrix::StorageIndex;
using Matrix3 = Eigen::Matrix3d;

constexpr Index min_run_length = 4;  ///< shorter runs go to the general loop
constexpr Index run_piece = 128;     ///< springs per piece: the force buffer stays in L1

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

std::vector<DistanceConstraint> MassSpringSystem::distance_constraints() const {
  // Built on demand (xpbd's init() takes them once): a copy kept in the system would double the
  // spring data of every scene, whatever the method.
  std::vector<DistanceConstraint> out;
  for (const Spring& s : scene_.springs) {
    const Index sa = slot(s.a), sb = slot(s.b);
    if (sa < 0 && sb < 0) continue;
    DistanceConstraint c{.k = s.k, .rest = s.rest, .damping = s.damping};
    if (sa >= 0 && sb >= 0) {
      c.a = 3 * sa;
      c.b = 3 * sb;
    } else {
      c.a = 3 * (sa >= 0 ? sa : sb);
      c.anchor = scene_.particles[static_cast<std::size_t>(sa >= 0 ? s.b : s.a)].position;
    }
    out.push_back(c);
  }
  return out;
}

MassSpringSystem::MassSpringSystem(Scene scene, std::string name, ForcePath path)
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
    if (sa < 0 && sb < 0) continue;  // both ends pinned: a constant, only in the energy
    if (sa >= 0 && sb >= 0) {
      ff_a_.push_back(3 * sa);
      ff_b_.push_back(3 * sb);
      ff_k_.push_back(s.k);
      ff_rest_.push_back(s.rest);
      ff_c_.push_back(s.damping);
    } else {
      const Index free_end = sa >= 0 ? sa : sb;
      const Vector3& anchor =
          scene_.particles[static_cast<std::size_t>(sa >= 0 ? s.b : s.a)].position;
      fp_a_.push_back(3 * free_end);
      fp_anchor_.insert(fp_anchor_.end(), anchor.data(), anchor.data() + 3);
      fp_k_.push_back(s.k);
      fp_rest_.push_back(s.rest);
      fp_c_.push_back(s.damping);
    }
    damped_ = damped_ || s.damping > 0;
  }
  if (!mass_.empty() &&
      std::all_of(mass_.begin(), mass_.end(), [&](Real m) { return m == mass_.front(); })) {
    uniform_inv_mass_ = inv_mass_.front();
  }
  build_runs(path);
}

void MassSpringSystem::build_runs(ForcePath path) {
  const std::size_t n_ff = ff_a_.size();
  std::vector<char> in_run(n_ff, 0);
  if (path == ForcePath::automatic && n_ff > 0) {
    // Each spring with its lower end first (the force law is symmetric in the ends), grouped by
    // (offset, k, rest, c) and sorted by first end: a run is a stretch of consecutive particles.
    struct Key {
      Index offset, a;
      Real k, rest, c;
      std::size_t s;
    };
    std::vector<Key> keys;
    keys.reserve(n_ff);
    for (std::size_t s = 0; s < n_ff; ++s) {
      const Index a = std::min(ff_a_[s], ff_b_[s]);
      const Index b = std::max(ff_a_[s], ff_b_[s]);
      keys.push_back({b - a, a, ff_k_[s], ff_rest_[s], ff_c_[s], s});
    }
    const auto family = [](const Key& e) { return std::tie(e.offset, e.k, e.rest, e.c); };
    std::sort(keys.begin(), keys.end(), [&](const Key& l, const Key& r) {
      return std::tie(l.offset, l.k, l.rest, l.c, l.a, l.s) <
             std::tie(r.offset, r.k, r.rest, r.c, r.a, r.s);
    });
    for (std::size_t i = 0; i < keys.size();) {
      std::size_t j = i + 1;
      while (j < keys.size() && family(keys[j]) == family(keys[i]) &&
             keys[j].a == keys[j - 1].a + 3) {
        ++j;
      }
      const auto count = static_cast<Index>(j - i);
      if (count >= min_run_length) {
        for (std::size_t q = i; q < j; ++q) in_run[keys[q].s] = 1;
        for (Index first = 0; first < count; first += run_piece) {
          const Key& e = keys[i + static_cast<std::size_t>(first)];
          runs_.push_back({e.a, e.offset, std::min(run_piece, count - first), e.k, e.rest, e.c});
        }
        stencil_springs_ += count;
      }
      i = j;
    }
    std::sort(runs_.begin(), runs_.end(), [](const SpringRun& l, const SpringRun& r) {
      return std::tie(l.a0, l.offset) < std::tie(r.a0, r.offset);
    });
  }
  for (std::size_t s = 0; s < n_ff; ++s) {
    if (in_run[s]) continue;
    gen_a_.push_back(ff_a_[s]);
    gen_b_.push_back(ff_b_[s]);
    gen_k_.push_back(ff_k_[s]);
    gen_rest_.push_back(ff_rest_[s]);
    gen_c_.push_back(ff_c_[s]);
  }
}

// ---------------------------------------------------------------------------------------------
// Forces

// The run kernel is compiled for AVX-512, AVX2 and baseline x86-64, picked at load time (GCC's
// target_clones on glibc), without FMA contraction, so that every clone and the general loop
// round each spring's force alike. Its square roots go through sqrt_in_place, picked once by
// CPU: GCC does not vectorise std::sqrt without -fno-math-errno (errno for negative input),
// and a function attribute cannot turn that off. Not under ThreadSanitizer: a target_clones
// resolver runs during relocation, before TSan's runtime is up, and its instrumentation crashes.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    !defined(__SANITIZE_THREAD__)
#define ORDO_RUN_KERNEL \
  __attribute__((target_clones("avx512f", "avx2", "default"), optimize("fp-contract=off")))

namespace {
/// x[i] = sqrt(x[i]) for i < m; x 64-byte aligned (the kernel's buffers). Correctly rounded,
/// like std::sqrt.
__attribute__((target("avx512f"))) void sqrt_avx512(Real* x, Index m) {
  Index i = 0;
  for (; i + 8 <= m; i += 8) {
    const __m512d v = _mm512_load_pd(x + i);
    // the masked form: _mm512_sqrt_pd trips GCC 12's -Wmaybe-uninitialized in its header
    _mm512_store_pd(x + i, _mm512_mask_sqrt_pd(v, 0xFF, v));
  }
  for (; i < m; ++i) _mm_store_sd(x + i, _mm_sqrt_sd(_mm_setzero_pd(), _mm_load_sd(x + i)));
}
__attribute__((target("avx2"))) void sqrt_avx2(Real* x, Index m) {
  Index i = 0;
  for (; i + 4 <= m; i += 4) _mm256_store_pd(x + i, _mm256_sqrt_pd(_mm256_load_pd(x + i)));
  for (; i < m; ++i) _mm_store_sd(x + i, _mm_sqrt_sd(_mm_setzero_pd(), _mm_load_sd(x + i)));
}
void sqrt_sse2(Real* x, Index m) {
  Index i = 0;
  for (; i + 2 <= m; i += 2) _mm_store_pd(x + i, _mm_sqrt_pd(_mm_load_pd(x + i)));
  for (; i < m; ++i) _mm_store_sd(x + i, _mm_sqrt_sd(_mm_setzero_pd(), _mm_load_sd(x + i)));
}
using SqrtFn = void (*)(Real*, Index);
SqrtFn pick_sqrt() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return sqrt_avx512;
  if (__builtin_cpu_supports("avx2")) return sqrt_avx2;
  return sqrt_sse2;
}
const SqrtFn sqrt_in_place = pick_sqrt();
}  // namespace
#else
#define ORDO_RUN_KERNEL
namespace {
void sqrt_in_place(Real* x, Index m) {
  for (Index i = 0; i < m; ++i) x[i] = std::sqrt(x[i]);
}
}  // namespace
#endif

ORDO_RUN_KERNEL
void MassSpringSystem::add_run_forces(const SpringRun* runs, std::size_t n_runs, bool damped,
                                      const Real* x, const Real* v, Real* f) {
  // The arithmetic of add_spring_forces, per run: spring s joins a = a0 + 3 s and b = a + offset.
  // Split into short loops over L1-resident buffers so that each vectorises: the differences
  // (stride-3 loads), the square roots, then magnitudes and force vectors, then two contiguous
  // updates of f.
  alignas(64) Real d[3 * run_piece];  // x_b - x_a, interleaved as x
  alignas(64) Real w[3 * run_piece];  // (v_b - v_a) * d, componentwise, when damped
  alignas(64) Real len[run_piece];
  alignas(64) Real scale[run_piece];
  alignas(64) Real F[3 * run_piece];
  for (std::size_t r = 0; r < n_runs; ++r) {
    const SpringRun& run = runs[r];
    const Index m = run.count;
    const Index m3 = 3 * m;
    const Real* xa = x + run.a0;
    const Real* xb = xa + run.offset;
    for (Index i = 0; i < m3; ++i) d[i] = xb[i] - xa[i];
    for (Index s = 0; s < m; ++s) {
      len[s] = d[3 * s] * d[3 * s] + d[3 * s + 1] * d[3 * s + 1] + d[3 * s + 2] * d[3 * s + 2];
    }
    sqrt_in_place(len, m);
    const Real k = run.k;
    const Real rest = run.rest;
    if (damped) {
      const Real* va = v + run.a0;
      const Real* vb = va + run.offset;
      for (Index i = 0; i < m3; ++i) w[i] = (vb[i] - va[i]) * d[i];
      const Real c = run.c;
      for (Index s = 0; s < m; ++s) {
        const Real inv_len = 1 / len[s];
        const Real dot = w[3 * s] + w[3 * s + 1] + w[3 * s + 2];
        scale[s] = (k * (len[s] - rest) + c * inv_len * dot) * inv_len;
      }
    } else {
      for (Index s = 0; s < m; ++s) scale[s] = k * (len[s] - rest) * (1 / len[s]);
    }
    for (Index s = 0; s < m; ++s) {
      F[3 * s] = scale[s] * d[3 * s];
      F[3 * s + 1] = scale[s] * d[3 * s + 1];
      F[3 * s + 2] = scale[s] * d[3 * s + 2];
    }
    Real* fa = f + run.a0;
    Real* fb = fa + run.offset;
    for (Index i = 0; i < m3; ++i) fa[i] += F[i];
    for (Index i = 0; i < m3; ++i) fb[i] -= F[i];
  }
}

template <bool Damped>
void MassSpringSystem::add_spring_forces(const Real* x, const Real* v, Real* f) const {
  // F on end a = (k (l - r) + c (v_b - v_a).u) u = (k (l - r) + c (v_b - v_a).u) d / l.
  const std::size_t n_ff = gen_a_.size();
  const Index* ia = gen_a_.data();
  const Index* ib = gen_b_.data();
  const Real* kk = gen_k_.data();
  const Real* rr = gen_rest_.data();
  const Real* cc = gen_c_.data();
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

template <class Finish>
void MassSpringSystem::spring_forces(const Real* x, const Real* v, Real* f,
                                     const Finish& finish) const {
  const Index n3 = dofs();
  std::fill(f, f + n3, Real(0));
  if (damped_) {
    add_spring_forces<true>(x, v, f);
  } else {
    add_spring_forces<false>(x, v, f);
  }
  // Runs in increasing a0 touch only f[a0, ...): once the runs before a0 are done, f[0, a0) is
  // final and is finished while it is still in cache (no separate pass over the arrays).
  constexpr Index min_finish = 3 * 64;
  Index done = 0;
  for (std::size_t r = 0; r < runs_.size(); ++r) {
    add_run_forces(runs_.data() + r, 1, damped_, x, v, f);
    const Index next = r + 1 < runs_.size() ? runs_[r + 1].a0 : n3;
    if (next - done >= min_finish) {
      finish(done, next);
      done = next;
    }
  }
  if (done < n3) finish(done, n3);
}

void MassSpringSystem::finish_accelerations(Index i0, Index i1, const Real* v, Real* a) const {
  const Index p0 = i0 / 3;
  const Index p1 = i1 / 3;
  const Real* im = inv_mass_.data();
  const Real gx = gravity_[0];
  const Real gy = gravity_[1];
  const Real gz = gravity_[2];
  if (uniform_inv_mass_ > 0) {  // the sheets: no per-particle mass to read
    const Real s = uniform_inv_mass_;
    if (drag_ > 0) {
      const Real sd = drag_ * s;
      for (Index i = p0; i < p1; ++i) {
        Real* ai = a + 3 * i;
        const Real* vi = v + 3 * i;
        ai[0] = ai[0] * s + gx - sd * vi[0];
        ai[1] = ai[1] * s + gy - sd * vi[1];
        ai[2] = ai[2] * s + gz - sd * vi[2];
      }
    } else {
      for (Index i = p0; i < p1; ++i) {
        Real* ai = a + 3 * i;
        ai[0] = ai[0] * s + gx;
        ai[1] = ai[1] * s + gy;
        ai[2] = ai[2] * s + gz;
      }
    }
    return;
  }
  if (drag_ > 0) {
    for (Index i = p0; i < p1; ++i) {
      const Real s = im[i];
      const Real sd = drag_ * s;
      Real* ai = a + 3 * i;
      const Real* vi = v + 3 * i;
      ai[0] = ai[0] * s + gx - sd * vi[0];
      ai[1] = ai[1] * s + gy - sd * vi[1];
      ai[2] = ai[2] * s + gz - sd * vi[2];
    }
  } else {
    for (Index i = p0; i < p1; ++i) {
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
  const Real* x = y.data();
  const Real* v = y.data() + n3;
  Real* xdot = ydot.data();
  Real* a = ydot.data() + n3;
  spring_forces(x, v, a, [&](Index i0, Index i1) {
    std::copy(v + i0, v + i1, xdot + i0);  // x' = v
    finish_accelerations(i0, i1, v, a);
  });
}

void MassSpringSystem::acceleration(Real, ConstVectorRef x, ConstVectorRef v, VectorRef a) const {
  spring_forces(x.data(), v.data(), a.data(),
                [&](Index i0, Index i1) { finish_accelerations(i0, i1, v.data(), a.data()); });
}

void MassSpringSystem::rhs_implicit(Real, ConstVectorRef y, VectorRef f_implicit) const {
  const Index n3 = dofs();
  const Real* v = y.data() + n3;
  Real* xdot = f_implicit.data();
  Real* a = f_implicit.data() + n3;
  const Real* im = inv_mass_.data();
  spring_forces(y.data(), v, a, [&](Index i0, Index i1) {
    std::copy(v + i0, v + i1, xdot + i0);
    for (Index i = i0 / 3; i < i1 / 3; ++i) {
      a[3 * i] *= im[i];
      a[3 * i + 1] *= im[i];
      a[3 * i + 2] *= im[i];
    }
  });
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

std::vector<std::vector<Index>> MassSpringSystem::coupled_particles() const {
  const Index nf = free_count();
  // Free particles coupled through a spring (each with itself, so every x column is non-empty).
  std::vector<std::vector<Index>> nbr(static_cast<std::size_t>(nf));
  for (Index p = 0; p < nf; ++p) nbr[static_cast<std::size_t>(p)].push_back(p);
  for (std::size_t s = 0; s < ff_a_.size(); ++s) {
    const Index pa = ff_a_[s] / 3;
    const Index pb = ff_b_[s] / 3;
    nbr[static_cast<std::size_t>(pa)].push_back(pb);
    nbr[static_cast<std::size_t>(pb)].push_back(pa);
  }
  for (auto& list : nbr) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  return nbr;
}

void MassSpringSystem::jacobian_pattern(SparseMatrix& J) const {
  const Index nf = free_count();
  const Index n3 = 3 * nf;
  const Index n = 2 * n3;
  const auto nbr = coupled_particles();
  std::size_t nnz_x = 0;
  for (const auto& list : nbr) nnz_x += 9 * list.size();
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

void MassSpringSystem::acceleration_jacobian_pattern(SparseMatrix& K, SparseMatrix& C) const {
  const Index nf = free_count();
  const Index n3 = 3 * nf;
  const auto nbr = coupled_particles();
  std::vector<StorageIndex> outer(static_cast<std::size_t>(n3) + 1);
  std::vector<StorageIndex> inner;
  for (Index q = 0; q < nf; ++q) {
    for (int c = 0; c < 3; ++c) {
      outer[static_cast<std::size_t>(3 * q + c)] = static_cast<StorageIndex>(inner.size());
      for (const Index p : nbr[static_cast<std::size_t>(q)]) {
        for (int r = 0; r < 3; ++r) inner.push_back(3 * p + r);
      }
    }
  }
  outer[static_cast<std::size_t>(n3)] = static_cast<StorageIndex>(inner.size());
  detail::set_pattern(K, n3, outer, inner);
  if (damped_) {
    C = K;  // the same particle blocks
  } else {
    // The drag diagonal, or no entries at all.
    const Index per_column = drag_ > 0 ? 1 : 0;
    std::vector<StorageIndex> c_outer(static_cast<std::size_t>(n3) + 1);
    std::vector<StorageIndex> c_inner;
    for (Index j = 0; j < n3; ++j) {
      c_outer[static_cast<std::size_t>(j)] = static_cast<StorageIndex>(c_inner.size());
      if (per_column > 0) c_inner.push_back(j);
    }
    c_outer[static_cast<std::size_t>(n3)] = static_cast<StorageIndex>(c_inner.size());
    detail::set_pattern(C, n3, c_outer, c_inner);
  }
}

void MassSpringSystem::mass_diagonal(VectorRef m) const {
  if (m.size() != dofs()) throw std::invalid_argument("MassSpringSystem::mass_diagonal: bad size");
  for (Index i = 0; i < free_count(); ++i)
    m.segment<3>(3 * i).setConstant(mass_[static_cast<std::size_t>(i)]);
}

template <class AddBlocks, class AddDrag>
void MassSpringSystem::accumulate_jacobian(ConstVectorRef y, bool with_drag, const AddBlocks& add,
                                           const AddDrag& add_drag) const {
  const Index n3 = dofs();
  const bool damped = damped_;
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
    for (Index i = 0; i < free_count(); ++i) {
      add_drag(3 * i, drag_ * inv_mass_[static_cast<std::size_t>(i)]);
    }
  }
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
  const auto add_drag = [&](Index row, Real sd) {
    const Index rel = damped ? locate(row, row) : 0;
    for (int c = 0; c < 3; ++c) {
      // Damped: the diagonal of the self C block; otherwise the entry after the identity.
      const StorageIndex k = outer[n3 + row + c] + 1 + rel + (damped ? c : 0);
      if (inner[k] != n3 + row + c) bad_pattern();
      val[k] -= sd;
    }
  };
  accumulate_jacobian(y, with_drag, add, add_drag);
}

void MassSpringSystem::fill_blocks(ConstVectorRef y, SparseMatrix& K, SparseMatrix& C,
                                   bool with_drag) const {
  const Index n3 = dofs();
  if (y.size() != 2 * n3 || K.rows() != n3 || K.cols() != n3 || !K.isCompressed() ||
      C.rows() != n3 || C.cols() != n3 || !C.isCompressed()) {
    bad_pattern();
  }
  const StorageIndex* outer = K.outerIndexPtr();
  const StorageIndex* inner = K.innerIndexPtr();
  const bool damped = damped_;
  const Index nnz_c = damped ? K.nonZeros() : (drag_ > 0 ? n3 : 0);
  if (C.nonZeros() != nnz_c) bad_pattern();
  Real* kval = K.valuePtr();
  Real* cval = C.valuePtr();
  std::fill(kval, kval + K.nonZeros(), Real(0));
  std::fill(cval, cval + C.nonZeros(), Real(0));
  const auto locate = [&](Index row, Index col) -> Index {
    const StorageIndex* begin = inner + outer[col];
    const StorageIndex* end = inner + outer[col + 1];
    const StorageIndex* it = std::lower_bound(begin, end, static_cast<StorageIndex>(row));
    if (it == end || *it != row || end - it < 3) bad_pattern();
    return it - begin;
  };
  const auto add = [&](Index row, Index col, const Matrix3& Kd, const Matrix3& Cd, Real s) {
    const Index rel = locate(row, col);
    for (int c = 0; c < 3; ++c) {
      Real* kcol = kval + outer[col + c] + rel;
      for (int r = 0; r < 3; ++r) kcol[r] += s * Kd(r, c);
    }
    if (damped) {  // C has K's pattern
      for (int c = 0; c < 3; ++c) {
        Real* ccol = cval + outer[col + c] + rel;
        for (int r = 0; r < 3; ++r) ccol[r] += s * Cd(r, c);
      }
    }
  };
  const auto add_drag = [&](Index row, Real sd) {
    for (int c = 0; c < 3; ++c) {
      const Index j = row + c;
      if (damped) {
        cval[outer[j] + locate(row, row) + c] -= sd;
      } else {
        cval[j] -= sd;  // C is the diagonal
      }
    }
  };
  accumulate_jacobian(y, with_drag, add, add_drag);
}

void MassSpringSystem::jacobian(Real, ConstVectorRef y, SparseMatrix& J) const {
  fill_jacobian(y, J, true);
}

void MassSpringSystem::implicit_jacobian(Real, ConstVectorRef y, SparseMatrix& J) const {
  fill_jacobian(y, J, false);
}

void MassSpringSystem::acceleration_jacobian(Real, ConstVectorRef y, SparseMatrix& K,
                                             SparseMatrix& C) const {
  fill_blocks(y, K, C, true);
}

void MassSpringSystem::implicit_acceleration_jacobian(Real, ConstVectorRef y, SparseMatrix& K,
                                                      SparseMatrix& C) const {
  fill_blocks(y, K, C, false);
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

std::vector<std::string> MassSpringSystem::dissipation_mechanisms() const {
  std::vector<std::string> names;
  if (damped_) names.emplace_back("spring_damping");
  if (drag_ > 0) names.emplace_back("drag");
  return names;
}

void MassSpringSystem::dissipation_rates(Real, ConstVectorRef y, VectorRef power) const {
  // A damper c along u takes out c ((v_b - v_a) . u)^2; drag takes out c_drag |v|^2 per free
  // particle (a pinned end has zero velocity). dE/dt = -(their sum) exactly
  // (docs/energy_ledger.md).
  const Index n3 = dofs();
  const auto position = [&](Index p) -> Vector3 {
    const Index s = slot(p);
    if (s < 0) return scene_.particles[static_cast<std::size_t>(p)].position;
    return y.segment<3>(3 * s);
  };
  const auto velocity = [&](Index p) -> Vector3 {
    const Index s = slot(p);
    return s < 0 ? Vector3::Zero() : Vector3(y.segment<3>(n3 + 3 * s));
  };
  Index m = 0;
  if (damped_) {
    Real damping = 0;
    for (const Spring& s : scene_.springs) {
      if (s.damping == 0 || (slot(s.a) < 0 && slot(s.b) < 0)) continue;
      const Vector3 u = (position(s.b) - position(s.a)).normalized();
      const Real rate = (velocity(s.b) - velocity(s.a)).dot(u);
      damping += s.damping * rate * rate;
    }
    power[m++] = damping;
  }
  if (drag_ > 0) power[m++] = drag_ * y.tail(n3).squaredNorm();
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
