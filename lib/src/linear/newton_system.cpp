// SPDX-License-Identifier: BSD-3-Clause
// NewtonSystem: (I - gamma J) dy = r by dense LU or KLU on the full matrix, or for y = [x; v] by
// the reduced 3n x 3n matrix A = I - gamma C - gamma^2 K with KLU or block-Jacobi preconditioned
// CG. J is the system's sparse or dense analytic Jacobian (linear/sparse_jacobian.hpp).
#include "ordo/linear/newton_system.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "linear/klu_factorization.hpp"
#include "linear/sparse_jacobian.hpp"
#include "ordo/core/errors.hpp"

namespace ordo {
namespace {

using StorageIndex = SparseMatrix::StorageIndex;

/// CG iterations before a solve falls back to LU: enough for the reduced sheets at the steps
/// where CG pays (docs/performance.md), few enough that a hopeless solve costs less than an LU.
Index max_cg_iterations(Index m) { return std::clamp<Index>(2 * m, 25, 500); }

/// A CSC pattern with sorted rows, built column by column.
struct Pattern {
  std::vector<StorageIndex> colptr{0};
  std::vector<StorageIndex> rowind;

  /// Position of (row, col) in the pattern; the entry must exist.
  StorageIndex slot(Index row, Index col) const {
    const auto* begin = rowind.data() + colptr[static_cast<std::size_t>(col)];
    const auto* end = rowind.data() + colptr[static_cast<std::size_t>(col) + 1];
    const auto* it = std::lower_bound(begin, end, static_cast<StorageIndex>(row));
    return static_cast<StorageIndex>(it - rowind.data());
  }
};

/// Rows of column j of a compressed matrix.
template <class F>
void for_each_in_column(const SparseMatrix& A, Index j, const F& f) {
  const StorageIndex* outer = A.outerIndexPtr();
  const StorageIndex* inner = A.innerIndexPtr();
  for (StorageIndex k = outer[j]; k < outer[j + 1]; ++k) f(inner[k], k);
}

void require_same_pattern(const SparseMatrix& A, Index rows, Index nnz, const OdeSystem& sys,
                          const char* what) {
  if (A.rows() != rows || A.cols() != rows || !A.isCompressed() || A.nonZeros() != nnz) {
    throw SolverError("system " + std::string(sys.name()) + ": " + what +
                      " changed the pattern given by its pattern function");
  }
}

}  // namespace

bool is_newton_linear_solver(LinearSolver solver) {
  return solver == LinearSolver::dense || solver == LinearSolver::klu || is_reduced(solver);
}

struct NewtonSystem::Impl {
  const OdeSystem* sys = nullptr;
  LinearSolver kind = LinearSolver::klu;
  JacobianPart part = JacobianPart::full;
  KluOrdering ordering = KluOrdering::amd;
  bool reduced = false;
  bool native_blocks = false;  // K, C from acceleration_jacobian(), not cut out of J
  Index n = 0;                 // full size
  Index m = 0;                 // size of the matrix solved with (n or n/2)

  linear_detail::SparseJacobian jac;  // J (dense, klu; reduced solvers without K, C blocks)
  SparseMatrix K, C;
  Index nnz_j = 0, nnz_k = 0, nnz_c = 0;
  std::vector<StorageIndex> k_of_j, c_of_j;  // J entry -> K / C value (-1: not in that block)

  // The matrix solved with: CSC, values refilled by assemble().
  Pattern a;
  std::vector<Real> a_values;
  std::vector<StorageIndex> slot_diag;       // per column
  std::vector<StorageIndex> slot_j;          // klu: per J entry
  std::vector<StorageIndex> slot_k, slot_c;  // reduced: per K / C entry
  Real gamma_setup = 0;
  Real gamma_assembled = std::numeric_limits<Real>::quiet_NaN();
  bool jacobian_valid = false;

  linear_detail::KluFactorization klu;
  DenseMatrix dense_a;  // dense: the matrix, then its LU factors
  Eigen::PartialPivLU<DenseMatrix> dense_lu;
  bool factored = false;  // klu holds the factorisation of the current a_values

  // The complex matrix I - gamma J (complex gamma) on the same pattern, with its own factors.
  std::vector<Complex> ca_values;
  Complex gamma_complex = 0;
  linear_detail::KluFactorization complex_klu;
  Eigen::MatrixXcd dense_ca;
  Eigen::PartialPivLU<Eigen::MatrixXcd> dense_clu;
  ComplexVector cb;

  // CG: M-inner products, block-Jacobi preconditioner on blocks of `block` unknowns.
  Vector mass;
  Index block = 3;
  std::vector<StorageIndex> block_slots;  // block*block slots per diagonal block (-1: absent)
  std::vector<Real> block_inverse;        // block*block per diagonal block, column-major
  bool preconditioner_ok = false;
  Vector b, res, z, p, q;

  NewtonStats stats;

  // A system whose pattern follows the state: the key of the pattern in use.
  bool varies = false;
  bool key_known = false;
  std::uint64_t key = 0;

  /// The state a pattern is taken at (none: the system's fixed or initial pattern).
  struct State {
    Real t;
    ConstVectorRef y;
  };
  void build_full_pattern(const State* at);
  void build_reduced_pattern(const State* at);
  /// The pattern of the matrix solved with (the Jacobian's, or K's and C's, and the diagonal)
  /// and the slots the Jacobian entries are added into.
  void build_matrix_pattern(const State* at = nullptr);
  /// Rebuilds every pattern at (t, y) when the system's pattern key changed there (or is not
  /// known yet), and drops the analyses made on the old one.
  void follow_pattern(Real t, ConstVectorRef y);
  /// reduced-cg: the mass diagonal, the block-Jacobi slots and CG's vectors.
  void build_cg_workspace();
  void evaluate(Real t, ConstVectorRef y);
  /// Counts a setup and evaluates J at (t, y) unless reuse (and J was evaluated before).
  void refresh_jacobian(Real t, ConstVectorRef y, bool reuse);
  /// The values of I - gamma J (or of the reduced A) on the pattern a, real or complex gamma.
  template <class S>
  void fill_values(S gamma, std::vector<S>& values) const;
  /// The CSC values on the pattern a into a dense m x m matrix.
  template <class S, class M>
  void scatter_dense(const std::vector<S>& values, M& dense) const;
  /// b = r2 + g K r1 (the right-hand side of the reduced system).
  template <class S, class In, class Out>
  void reduced_rhs(S g, const In& r, Out& out) const;
  void assemble(Real gamma);
  void build_preconditioner();
  bool direct_factor();
  bool cg(ConstVectorRef rhs, VectorRef x, Real tol, const Vector* weights);
  void multiply(const Vector& in, Vector& out) const;
};

void NewtonSystem::Impl::build_full_pattern(const State* at) {
  jac.init(*sys, part);
  if (at != nullptr) jac.follow_pattern(at->t, at->y);
  nnz_j = jac.matrix().nonZeros();
}

void NewtonSystem::Impl::follow_pattern(Real t, ConstVectorRef y) {
  if (!varies) return;
  const std::uint64_t now = sys->jacobian_pattern_key(t, y);
  if (key_known && now == key) return;
  if (key_known) ++stats.pattern_changes;
  key = now;
  key_known = true;
  a = Pattern{};
  klu.reset();
  complex_klu.reset();
  factored = false;
  jacobian_valid = false;
  const State at{t, y};
  build_matrix_pattern(&at);
  if (kind == LinearSolver::reduced_cg) build_cg_workspace();
  if (kind == LinearSolver::dense) stats.matrix_nonzeros = m * m;
}

void NewtonSystem::Impl::build_reduced_pattern(const State* at) {
  const auto from_columns = [](Index size, const std::vector<std::vector<StorageIndex>>& cols,
                               SparseMatrix& out) {
    std::vector<StorageIndex> outer{0};
    std::vector<StorageIndex> inner;
    for (const auto& col : cols) {
      inner.insert(inner.end(), col.begin(), col.end());
      outer.push_back(static_cast<StorageIndex>(inner.size()));
    }
    std::vector<Real> zeros(inner.size(), Real(0));
    out = Eigen::Map<const SparseMatrix>(size, size, static_cast<Index>(inner.size()), outer.data(),
                                         inner.data(), zeros.data());
  };
  if (native_blocks) {
    if (at != nullptr) {
      sys->acceleration_jacobian_pattern_at(at->t, at->y, K, C);
    } else {
      sys->acceleration_jacobian_pattern(K, C);
    }
    K.makeCompressed();
    C.makeCompressed();
    if (K.rows() != m || K.cols() != m || C.rows() != m || C.cols() != m) {
      throw InputError("system " + std::string(sys->name()) +
                       ": acceleration_jacobian_pattern() blocks are not " + std::to_string(m) +
                       " x " + std::to_string(m));
    }
  } else {
    // Cut K (rows m.., columns ..m) and C (rows m.., columns m..) out of J = [[0, I], [K, C]].
    build_full_pattern(at);
    std::vector<std::vector<StorageIndex>> kcols(static_cast<std::size_t>(m));
    std::vector<std::vector<StorageIndex>> ccols(static_cast<std::size_t>(m));
    for (Index j = 0; j < n; ++j) {
      for_each_in_column(jac.matrix(), j, [&](StorageIndex row, StorageIndex) {
        const bool x_column = j < m;
        if (row < m && (x_column || row != j - m)) {
          throw InputError("system " + std::string(sys->name()) +
                           ": its Jacobian is not of the form [[0, I], [K, C]] (entry " +
                           std::to_string(row) + ", " + std::to_string(j) + ")");
        }
        if (row >= m) {
          auto& cols = x_column ? kcols : ccols;
          cols[static_cast<std::size_t>(x_column ? j : j - m)].push_back(row - m);
        }
      });
    }
    for (auto* cols : {&kcols, &ccols}) {
      for (auto& col : *cols) {
        std::sort(col.begin(), col.end());
        col.erase(std::unique(col.begin(), col.end()), col.end());
      }
    }
    from_columns(m, kcols, K);
    from_columns(m, ccols, C);
    k_of_j.assign(static_cast<std::size_t>(nnz_j), -1);
    c_of_j.assign(static_cast<std::size_t>(nnz_j), -1);
    for (Index j = 0; j < n; ++j) {
      for_each_in_column(jac.matrix(), j, [&](StorageIndex row, StorageIndex k) {
        if (row < m) return;
        const SparseMatrix& B = j < m ? K : C;
        const Index col = j < m ? j : j - m;
        const StorageIndex* begin = B.innerIndexPtr() + B.outerIndexPtr()[col];
        const StorageIndex* end = B.innerIndexPtr() + B.outerIndexPtr()[col + 1];
        const auto pos =
            static_cast<StorageIndex>(std::lower_bound(begin, end, row - m) - B.innerIndexPtr());
        (j < m ? k_of_j : c_of_j)[static_cast<std::size_t>(k)] = pos;
      });
    }
  }
  nnz_k = K.nonZeros();
  nnz_c = C.nonZeros();
}

void NewtonSystem::Impl::evaluate(Real t, ConstVectorRef y) {
  const bool implicit = part == JacobianPart::implicit_part;
  if (reduced && native_blocks) {
    if (implicit) {
      sys->implicit_acceleration_jacobian(t, y, K, C);
    } else {
      sys->acceleration_jacobian(t, y, K, C);
    }
    require_same_pattern(K, m, nnz_k, *sys, "acceleration_jacobian()");
    require_same_pattern(C, m, nnz_c, *sys, "acceleration_jacobian()");
    return;
  }
  jac.evaluate(t, y);
  if (!reduced) return;
  const Real* jv = jac.matrix().valuePtr();
  Real* kv = K.valuePtr();
  Real* cv = C.valuePtr();
  for (Index k = 0; k < nnz_j; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (k_of_j[i] >= 0) kv[k_of_j[i]] = jv[k];
    if (c_of_j[i] >= 0) cv[c_of_j[i]] = jv[k];
  }
}

void NewtonSystem::Impl::refresh_jacobian(Real t, ConstVectorRef y, bool reuse) {
  ++stats.setups;
  if (reuse && jacobian_valid) return;
  follow_pattern(t, y);
  evaluate(t, y);
  ++stats.jac_evals;
  jacobian_valid = true;
}

template <class S>
void NewtonSystem::Impl::fill_values(S gamma, std::vector<S>& values) const {
  std::fill(values.begin(), values.end(), S(0));
  for (const StorageIndex s : slot_diag) values[static_cast<std::size_t>(s)] = S(1);
  const auto subtract = [&values](const SparseMatrix& B, const std::vector<StorageIndex>& slots,
                                  S factor) {
    const Real* bv = B.valuePtr();
    for (Index k = 0; k < B.nonZeros(); ++k)
      values[static_cast<std::size_t>(slots[static_cast<std::size_t>(k)])] -= factor * bv[k];
  };
  if (reduced) {
    subtract(K, slot_k, gamma * gamma);
    subtract(C, slot_c, gamma);
  } else {
    subtract(jac.matrix(), slot_j, gamma);
  }
}

template <class S, class M>
void NewtonSystem::Impl::scatter_dense(const std::vector<S>& values, M& dense) const {
  dense.setZero();
  for (Index j = 0; j < m; ++j) {
    for (StorageIndex k = a.colptr[static_cast<std::size_t>(j)];
         k < a.colptr[static_cast<std::size_t>(j) + 1]; ++k) {
      dense(a.rowind[static_cast<std::size_t>(k)], j) = values[static_cast<std::size_t>(k)];
    }
  }
}

template <class S, class In, class Out>
void NewtonSystem::Impl::reduced_rhs(S g, const In& r, Out& out) const {
  out = r.tail(m);
  const StorageIndex* outer = K.outerIndexPtr();
  const StorageIndex* inner = K.innerIndexPtr();
  const Real* kv = K.valuePtr();
  for (Index j = 0; j < m; ++j) {
    const S gr = g * r[j];
    for (StorageIndex k = outer[j]; k < outer[j + 1]; ++k) out[inner[k]] += kv[k] * gr;
  }
}

void NewtonSystem::Impl::assemble(Real gamma) {
  fill_values(gamma, a_values);
  if (kind == LinearSolver::dense) scatter_dense(a_values, dense_a);
  gamma_assembled = gamma;
  factored = false;
}

void NewtonSystem::Impl::build_preconditioner() {
  const Index bb = block * block;
  const Index blocks = m / block;
  preconditioner_ok = true;
  const auto entry = [&](Index blk, Index e) {
    const StorageIndex s = block_slots[static_cast<std::size_t>(blk * bb + e)];
    return s < 0 ? Real(0) : a_values[static_cast<std::size_t>(s)];
  };
  for (Index blk = 0; blk < blocks && preconditioner_ok; ++blk) {
    Real* out = block_inverse.data() + blk * bb;
    if (block == 3) {
      Eigen::Matrix3d D;
      for (Index e = 0; e < 9; ++e) D(e % 3, e / 3) = entry(blk, e);
      Eigen::Matrix3d inverse = Eigen::Matrix3d::Zero();
      bool invertible = false;
      D.computeInverseWithCheck(inverse, invertible);
      preconditioner_ok = invertible && inverse.allFinite();
      Eigen::Map<Eigen::Matrix3d> destination(out);
      destination = inverse;
    } else {
      const Real d = entry(blk, 0);
      preconditioner_ok = d != 0 && std::isfinite(1 / d);
      *out = 1 / d;
    }
  }
}

bool NewtonSystem::Impl::direct_factor() {
  if (kind == LinearSolver::dense) {
    dense_lu.compute(dense_a);
    ++stats.factorizations;
    stats.factor_nonzeros = m * m;
    const auto pivots = dense_lu.matrixLU().diagonal();
    factored = pivots.allFinite() && (pivots.array() != 0).all();
    return factored;
  }
  if (!klu.analyzed()) klu.analyze(m, a.colptr.data(), a.rowind.data(), ordering);
  factored = klu.factor(a_values.data());
  ++stats.factorizations;
  stats.factor_nonzeros = klu.factor_nonzeros() + complex_klu.factor_nonzeros();
  return factored;
}

void NewtonSystem::Impl::multiply(const Vector& in, Vector& out) const {
  out.setZero();
  for (Index j = 0; j < m; ++j) {
    const Real xj = in[j];
    for (StorageIndex k = a.colptr[static_cast<std::size_t>(j)];
         k < a.colptr[static_cast<std::size_t>(j) + 1]; ++k) {
      out[a.rowind[static_cast<std::size_t>(k)]] += a_values[static_cast<std::size_t>(k)] * xj;
    }
  }
}

bool NewtonSystem::Impl::cg(ConstVectorRef rhs, VectorRef x, Real tol, const Vector* weights) {
  const auto norm = [&](const Vector& v) {
    return weights != nullptr ? v.cwiseProduct(weights->tail(m)).norm() : v.norm();
  };
  const auto apply_preconditioner = [&](const Vector& in, Vector& out) {
    if (block == 3) {
      for (Index blk = 0; blk < m / 3; ++blk) {
        const Eigen::Map<const Eigen::Matrix3d> inverse(block_inverse.data() + 9 * blk);
        out.segment<3>(3 * blk).noalias() = inverse * in.segment<3>(3 * blk);
      }
    } else {
      out = in.cwiseProduct(Eigen::Map<const Vector>(block_inverse.data(), m));
    }
  };
  const auto m_dot = [&](const Vector& u, const Vector& v) {
    return (u.array() * v.array() * mass.array()).sum();
  };
  x.setZero();
  res = rhs;
  if (norm(res) <= tol) return true;
  if (!preconditioner_ok) return false;
  apply_preconditioner(res, z);
  p = z;
  Real rho = m_dot(res, z);
  const Index max_iterations = max_cg_iterations(m);
  for (Index it = 0; it < max_iterations; ++it) {
    multiply(p, q);
    const Real pq = m_dot(p, q);
    if (!(pq > 0) || !(rho > 0)) return false;  // M A is not positive definite here
    const Real alpha = rho / pq;
    x += alpha * p;
    res -= alpha * q;
    ++stats.cg_iterations;
    if (norm(res) <= tol) return true;
    apply_preconditioner(res, z);
    const Real rho_next = m_dot(res, z);
    p = z + (rho_next / rho) * p;
    rho = rho_next;
  }
  return false;
}

void NewtonSystem::Impl::build_matrix_pattern(const State* at) {
  // Pattern of the matrix solved with: the Jacobian's (or K's and C's) and the diagonal.
  std::vector<std::vector<StorageIndex>> cols(static_cast<std::size_t>(m));
  for (Index j = 0; j < m; ++j) cols[static_cast<std::size_t>(j)].push_back(j);
  if (reduced) {
    build_reduced_pattern(at);
    for (const SparseMatrix* B : {&K, &C}) {
      for (Index j = 0; j < m; ++j) {
        for_each_in_column(*B, j, [&](StorageIndex row, StorageIndex) {
          cols[static_cast<std::size_t>(j)].push_back(row);
        });
      }
    }
  } else {
    build_full_pattern(at);
    for (Index j = 0; j < m; ++j) {
      for_each_in_column(jac.matrix(), j, [&](StorageIndex row, StorageIndex) {
        cols[static_cast<std::size_t>(j)].push_back(row);
      });
    }
  }
  for (auto& col : cols) {
    std::sort(col.begin(), col.end());
    col.erase(std::unique(col.begin(), col.end()), col.end());
    a.rowind.insert(a.rowind.end(), col.begin(), col.end());
    a.colptr.push_back(static_cast<StorageIndex>(a.rowind.size()));
  }
  a_values.assign(a.rowind.size(), Real(0));
  slot_diag.resize(static_cast<std::size_t>(m));
  for (Index j = 0; j < m; ++j) slot_diag[static_cast<std::size_t>(j)] = a.slot(j, j);
  const auto slots_of = [this](const SparseMatrix& B, std::vector<StorageIndex>& slots) {
    slots.resize(static_cast<std::size_t>(B.nonZeros()));
    for (Index j = 0; j < B.cols(); ++j) {
      for_each_in_column(B, j, [&](StorageIndex row, StorageIndex k) {
        slots[static_cast<std::size_t>(k)] = a.slot(row, j);
      });
    }
  };
  if (reduced) {
    slots_of(K, slot_k);
    slots_of(C, slot_c);
  } else {
    slots_of(jac.matrix(), slot_j);
  }
  stats.matrix_nonzeros = static_cast<std::int64_t>(a_values.size());
}

void NewtonSystem::Impl::build_cg_workspace() {
  mass.resize(m);
  sys->mass_diagonal(mass);
  block = m % 3 == 0 ? 3 : 1;
  const Index bb = block * block;
  block_slots.assign(static_cast<std::size_t>(m * block), -1);
  block_inverse.assign(static_cast<std::size_t>(m * block), Real(0));
  for (Index blk = 0; blk < m / block; ++blk) {
    for (Index e = 0; e < bb; ++e) {
      const Index row = blk * block + e % block;
      const Index col = blk * block + e / block;
      const StorageIndex slot = a.slot(row, col);
      const bool present = slot < a.colptr[static_cast<std::size_t>(col) + 1] &&
                           a.rowind[static_cast<std::size_t>(slot)] == row;
      block_slots[static_cast<std::size_t>(blk * bb + e)] = present ? slot : -1;
    }
  }
  for (Vector* v : {&res, &z, &p, &q}) v->resize(m);
}

NewtonSystem::NewtonSystem(const OdeSystem& sys, LinearSolver kind, JacobianPart part,
                           KluOrdering ordering)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  if (!is_newton_linear_solver(kind))
    throw OptionError("linsol", std::string(to_string(kind)) +
                                    " is not a solver of ordo's Newton systems (valid: klu, "
                                    "reduced-klu, reduced-cg)");
  resolve_linear_solver(kind, sys);  // can the system use it
  if (part == JacobianPart::implicit_part && !sys.has_split()) {
    throw InputError("system " + std::string(sys.name()) +
                     " has no explicit/implicit split for an implicit-part Newton matrix");
  }
  s.sys = &sys;
  s.kind = kind;
  s.part = part;
  s.ordering = ordering;
  s.n = sys.size();
  s.reduced = is_reduced(kind);
  s.native_blocks = s.reduced && sys.has_acceleration_jacobian();
  s.m = s.reduced ? s.n / 2 : s.n;
  s.varies = sys.jacobian_pattern_varies();
  s.build_matrix_pattern();
  if (kind == LinearSolver::reduced_cg) s.build_cg_workspace();
  if (kind == LinearSolver::dense) {
    s.dense_a.setZero(s.m, s.m);
    s.dense_lu = Eigen::PartialPivLU<DenseMatrix>(s.m);
    s.stats.matrix_nonzeros = s.m * s.m;
  }
  s.b.resize(s.m);
}

NewtonSystem::~NewtonSystem() = default;
NewtonSystem::NewtonSystem(NewtonSystem&&) noexcept = default;
NewtonSystem& NewtonSystem::operator=(NewtonSystem&&) noexcept = default;

LinearSolver NewtonSystem::kind() const { return impl_->kind; }
KluOrdering NewtonSystem::ordering() const { return impl_->ordering; }
Index NewtonSystem::size() const { return impl_->n; }
Real NewtonSystem::setup_gamma() const { return impl_->gamma_setup; }
const NewtonStats& NewtonSystem::stats() const { return impl_->stats; }

bool NewtonSystem::setup(Real t, ConstVectorRef y, Real gamma, bool reuse_jacobian) {
  Impl& s = *impl_;
  s.refresh_jacobian(t, y, reuse_jacobian);
  s.gamma_setup = gamma;
  s.assemble(gamma);
  if (s.kind == LinearSolver::reduced_cg) {
    s.build_preconditioner();
    return true;  // CG needs no factorisation; a singular A shows in solve()
  }
  return s.direct_factor();
}

bool NewtonSystem::solve(ConstVectorRef r, VectorRef dy, Real gamma, Real tol,
                         const Vector* weights) {
  Impl& s = *impl_;
  ++s.stats.solves;
  const Index m = s.m;
  if (s.kind == LinearSolver::dense) {
    dy = s.dense_lu.solve(r);  // r and dy do not alias (contract): no temporary
    return true;
  }
  if (!s.reduced) {
    dy = r;
    s.klu.solve(dy.data());
    return true;
  }
  const bool cg = s.kind == LinearSolver::reduced_cg;
  const Real g = cg ? gamma : s.gamma_setup;
  s.reduced_rhs(g, r, s.b);
  auto dv = dy.tail(m);
  bool solved = true;
  if (!cg) {
    dv = s.b;
    s.klu.solve(dv.data());
  } else {
    if (g != s.gamma_assembled) {
      s.assemble(g);
      s.build_preconditioner();
    }
    if (!s.factored) {  // no fallback factorisation of this matrix yet: try CG first
      const Real cg_tol = tol > 0 ? tol : 1e-12 * s.b.norm();
      solved = s.cg(s.b, dv, cg_tol, weights);
    }
    if (!solved || s.factored) {
      if (!s.factored) {
        ++s.stats.cg_fallbacks;
        if (!s.direct_factor()) {
          throw SolverError("reduced-cg: CG did not converge and the reduced matrix is singular");
        }
      }
      dv = s.b;
      s.klu.solve(dv.data());
      solved = true;
    }
  }
  dy.head(m) = r.head(m) + g * dv;
  return solved;
}

bool NewtonSystem::setup_complex(Real t, ConstVectorRef y, Complex gamma, bool reuse_jacobian) {
  Impl& s = *impl_;
  s.refresh_jacobian(t, y, reuse_jacobian);
  ++s.stats.complex_setups;
  s.gamma_complex = gamma;
  s.ca_values.resize(s.a_values.size());
  s.fill_values(gamma, s.ca_values);
  ++s.stats.factorizations;
  if (s.kind == LinearSolver::dense) {
    s.dense_ca.resize(s.m, s.m);
    s.scatter_dense(s.ca_values, s.dense_ca);
    s.dense_clu.compute(s.dense_ca);
    const auto pivots = s.dense_clu.matrixLU().diagonal();
    return pivots.allFinite() && (pivots.array() != Complex(0)).all();
  }
  if (!s.complex_klu.analyzed())
    s.complex_klu.analyze(s.m, s.a.colptr.data(), s.a.rowind.data(), s.ordering);
  const bool ok = s.complex_klu.factor(s.ca_values.data());
  s.stats.factor_nonzeros = s.klu.factor_nonzeros() + s.complex_klu.factor_nonzeros();
  return ok;
}

void NewtonSystem::solve_complex(const ComplexVector& r, ComplexVector& dy) {
  Impl& s = *impl_;
  ++s.stats.solves;
  ++s.stats.complex_solves;
  if (s.kind == LinearSolver::dense) {
    dy = s.dense_clu.solve(r);
    return;
  }
  if (!s.reduced) {
    dy = r;
    s.complex_klu.solve(dy.data());
    return;
  }
  const Index m = s.m;
  const Complex g = s.gamma_complex;
  s.reduced_rhs(g, r, s.cb);
  s.complex_klu.solve(s.cb.data());
  dy.tail(m) = s.cb;
  dy.head(m) = r.head(m) + g * s.cb;
}

}  // namespace ordo
