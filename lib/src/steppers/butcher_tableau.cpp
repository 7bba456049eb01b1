// SPDX-License-Identifier: BSD-3-Clause
// The tableaux ordo runs (explicit: Euler, midpoint, Ralston, SSPRK3, RK4; diagonally implicit:
// TR-BDF2), and the check of their order conditions (Butcher, Numerical Methods for ODEs, 2016,
// sec. 31: the eight conditions up to order 4, which hold for any Runge-Kutta matrix A).
#include "ordo/steppers/butcher_tableau.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "steppers/tableau_builders.hpp"

namespace ordo {

ButcherTableau detail::make_tableau(std::string name, int order, std::initializer_list<double> a,
                                    std::initializer_list<double> b) {
  const int s = static_cast<int>(b.size());
  ButcherTableau t;
  t.name = std::move(name);
  t.order = order;
  t.A = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      a.begin(), s, s);
  t.b = Eigen::Map<const Vector>(b.begin(), s);
  t.c = t.A.rowwise().sum();
  return t;
}

ButcherTableau detail::make_explicit(
    std::string name, int order, std::initializer_list<std::initializer_list<double>> lower_rows,
    std::initializer_list<double> b, int embedded_order, std::initializer_list<double> b_embedded,
    std::initializer_list<double> c) {
  const int s = static_cast<int>(b.size());
  ButcherTableau t;
  t.name = std::move(name);
  t.order = order;
  t.A.setZero(s, s);
  int i = 0;
  for (const auto& row : lower_rows) {
    int j = 0;
    for (double a : row)
      if (i < s && j < i) t.A(i, j++) = a;
    ++i;
  }
  t.b = Eigen::Map<const Vector>(b.begin(), s);
  if (c.size() == static_cast<std::size_t>(s)) {
    // The published c, and a_i1 = c_i - sum_{j>1} a_ij summed in extended precision: the row
    // sums then hold to half an ulp of a_i1, where the rounded decimals alone miss them by up to
    // 4e-14 on Verner's tables (|a_ij| ~ 200), which b_i ~ 176 turns into a first-order error.
    t.c = Eigen::Map<const Vector>(c.begin(), s);
    for (int r = 1; r < s; ++r) {
      long double rest = 0;
      for (int j = 1; j < r; ++j) rest += static_cast<long double>(t.A(r, j));
      t.A(r, 0) = static_cast<double>(static_cast<long double>(t.c(r)) - rest);
    }
  } else {
    t.c = t.A.rowwise().sum();
  }
  if (embedded_order > 0) {
    t.embedded_order = embedded_order;
    t.b_embedded =
        Eigen::Map<const Vector>(b_embedded.begin(), static_cast<Eigen::Index>(b_embedded.size()));
  }
  return t;
}

namespace {

using detail::make_tableau;
ButcherTableau make(std::string name, int order, std::initializer_list<double> a,
                    std::initializer_list<double> b) {
  return make_tableau(std::move(name), order, a, b);
}

ButcherTableau make_dirk(std::string name, int order, std::initializer_list<double> a,
                         std::initializer_list<double> b) {
  ButcherTableau t = make(std::move(name), order, a, b);
  t.diagonally_implicit = true;
  return t;
}

/// A rooted tree as Butcher's recursion needs it: t = [t_1, ..., t_m] with its children's
/// indices into the list (all earlier), its order |t| and density gamma(t) = |t| prod gamma(t_k).
struct RootedTree {
  int order;
  double gamma;
  std::vector<int> children;
};

/// Appends every tree of order n whose children (indices >= first, non-decreasing) have orders
/// summing to `left`, given the children chosen so far.
void add_trees(std::vector<RootedTree>& trees, std::size_t known, int n, int left,
               std::size_t first, std::vector<int>& children) {
  if (left == 0) {
    double gamma = n;
    for (int k : children) gamma *= trees[static_cast<std::size_t>(k)].gamma;
    trees.push_back({n, gamma, children});
    return;
  }
  for (std::size_t k = first; k < known; ++k) {
    if (trees[k].order > left) continue;
    children.push_back(static_cast<int>(k));
    add_trees(trees, known, n, left - trees[k].order, k, children);
    children.pop_back();
  }
}

/// Every rooted tree with at most 8 vertices (1, 1, 2, 4, 9, 20, 48, 115 of orders 1..8),
/// ordered by order.
const std::vector<RootedTree>& rooted_trees() {
  static const std::vector<RootedTree> trees = [] {
    std::vector<RootedTree> t{{1, 1.0, {}}};
    for (int n = 2; n <= 8; ++n) {
      std::vector<int> children;
      add_trees(t, t.size(), n, n - 1, 0, children);
    }
    return t;
  }();
  return trees;
}

/// Phi(t) for every tree (column k for rooted_trees()[k]): Phi(.) = 1 and
/// Phi([t_1, ..., t_m])_i = prod_k (A Phi(t_k))_i, with A Phi(.) = c; and the same with |A|,
/// the scale of the rounding errors in Phi (used for tolerances).
struct ElementaryWeights {
  Eigen::MatrixXd phi, scale;
};
ElementaryWeights elementary_weights(const Eigen::MatrixXd& A, const Vector& c, int max_order) {
  const auto& trees = rooted_trees();
  std::size_t count = 0;
  while (count < trees.size() && trees[count].order <= max_order) ++count;
  const auto n = static_cast<Eigen::Index>(count);
  ElementaryWeights w{Eigen::MatrixXd::Ones(A.rows(), n), Eigen::MatrixXd::Ones(A.rows(), n)};
  Eigen::MatrixXd a_phi(A.rows(), n), a_scale(A.rows(), n);
  for (std::size_t k = 0; k < count; ++k) {
    const auto col = static_cast<Eigen::Index>(k);
    for (int child : trees[k].children) {
      w.phi.col(col).array() *= a_phi.col(child).array();
      w.scale.col(col).array() *= a_scale.col(child).array();
    }
    a_phi.col(col) = k == 0 ? c : Vector(A * w.phi.col(col));
    a_scale.col(col) = A.cwiseAbs() * w.scale.col(col);
  }
  return w;
}

/// The first tree of order <= max_order for which sum_i w_i Phi_i(t) != scale^|t| / gamma(t)
/// (to 1e-14 relative to sum_i |w_i| Phi_i(t) with |A|: the coefficients' own rounding, about
/// 2^-53 relative, is then never mistaken for a failed condition), or -1.
int failed_condition(const ElementaryWeights& e, const Vector& w, int max_order, double theta) {
  constexpr double tol = 1e-14;
  const auto& trees = rooted_trees();
  for (Eigen::Index k = 0; k < e.phi.cols(); ++k) {
    const RootedTree& t = trees[static_cast<std::size_t>(k)];
    if (t.order > max_order) break;
    const double lhs = w.dot(e.phi.col(k));
    const double rhs = std::pow(theta, t.order) / t.gamma;
    const double size = std::max(1.0, w.cwiseAbs().dot(e.scale.col(k)));
    if (std::abs(lhs - rhs) > tol * size) return static_cast<int>(k);
  }
  return -1;
}

/// Butcher's bracket notation: "t" for the single vertex, [t_1 ... t_m] otherwise.
std::string bracket(int k) {
  const RootedTree& t = rooted_trees()[static_cast<std::size_t>(k)];
  if (t.children.empty()) return "t";
  std::string s = "[";
  for (int child : t.children) {
    if (s.size() > 1) s += ' ';  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on
    s += bracket(child);         // "..." + std::string
  }
  return s + "]";
}

/// The condition of tree k as text: "sum b_i c_i^m = 1/gamma" for the bushy trees, the tree in
/// brackets otherwise.
std::string tree_text(int k) {
  const RootedTree& t = rooted_trees()[static_cast<std::size_t>(k)];
  const std::string rhs = " = 1/" + std::to_string(static_cast<long>(t.gamma));
  const auto m = t.children.size();
  bool bushy = true;
  for (int child : t.children) bushy = bushy && child == 0;
  if (bushy)
    return "order condition sum b_i" +
           (m == 0   ? std::string()
            : m == 1 ? " c_i"
                     : " c_i^" + std::to_string(m)) +
           rhs;
  return "order condition of tree " + bracket(k) + " (order " + std::to_string(t.order) +
         "): sum b_i Phi_i" + rhs;
}

/// The weights b_i(theta) of the continuous extension.
Vector dense_weights(const Eigen::MatrixXd& dense, double theta) {
  Vector w = Vector::Zero(dense.rows());
  double power = theta;
  for (Eigen::Index k = 0; k < dense.cols(); ++k, power *= theta) w += power * dense.col(k);
  return w;
}

}  // namespace

bool ButcherTableau::stiffly_accurate() const {
  const int s = stages();
  return s > 0 && A.rows() == s && A.row(s - 1) == b.transpose();
}

bool ButcherTableau::validate(std::string* why) const {
  auto fail = [&](const std::string& what) {
    if (why) *why = name + ": " + what;
    return false;
  };
  const int s = stages();
  if (s < 1 || A.rows() != s || A.cols() != s || c.size() != s) return fail("inconsistent sizes");
  if (order < 1 || order > 8) return fail("order must be in 1..8 to be checked");
  if (embedded_order < 0 || embedded_order > 8 || (embedded_order > 0 && b_embedded.size() != s))
    return fail("the embedding needs s weights and an order in 1..8");
  if (dense_order < 0 || dense_order > 8 || (dense_order > 0 && dense.rows() != s))
    return fail("the continuous extension needs s rows and an order in 1..8");
  for (int i = 0; i < s; ++i) {
    for (int j = diagonally_implicit ? i + 1 : i; j < s; ++j)
      if (A(i, j) != 0.0)
        return fail(diagonally_implicit ? "A is not lower triangular"
                                        : "A is not strictly lower triangular");
    if (std::abs(c(i) - A.row(i).sum()) > 1e-14 * std::max(1.0, A.row(i).cwiseAbs().sum()))
      return fail("row-sum condition c_i = sum_j a_ij");
  }
  const ElementaryWeights phi =
      elementary_weights(A, c, std::max({order, embedded_order, dense_order}));
  if (const int k = failed_condition(phi, b, order, 1.0); k >= 0)
    return fail(tree_text(k) + " fails");
  if (const int k = failed_condition(phi, b_embedded, embedded_order, 1.0); k >= 0)
    return fail("embedded method: " + tree_text(k) + " fails");
  if (dense_order > 0) {
    if ((dense_weights(dense, 1.0) - b).cwiseAbs().maxCoeff() > 1e-14 * (1 + b.cwiseAbs().sum()))
      return fail("continuous extension: b_i(1) != b_i");
    const auto degree = static_cast<int>(dense.cols());
    for (int m = 1; m <= degree; ++m) {
      const double theta = double(m) / degree;
      if (const int k = failed_condition(phi, dense_weights(dense, theta), dense_order, theta);
          k >= 0)
        return fail("continuous extension at theta = " + std::to_string(theta) + ": " +
                    tree_text(k) + " fails");
    }
  }
  return true;
}

const ButcherTableau& euler_1_1() {
  static const ButcherTableau t = make("euler_1_1", 1, {0.0}, {1.0});
  return t;
}

const ButcherTableau& midpoint_2_2() {
  static const ButcherTableau t = make("midpoint_2_2", 2, {0.0, 0.0, 0.5, 0.0}, {0.0, 1.0});
  return t;
}

const ButcherTableau& ralston_2_2() {
  static const ButcherTableau t =
      make("ralston_2_2", 2, {0.0, 0.0, 2.0 / 3, 0.0}, {1.0 / 4, 3.0 / 4});
  return t;
}

const ButcherTableau& ssprk3_3_3() {
  static const ButcherTableau t = make("ssprk3_3_3", 3,
                                       {0.0, 0.0, 0.0,  //
                                        1.0, 0.0, 0.0,  //
                                        0.25, 0.25, 0.0},
                                       {1.0 / 6, 1.0 / 6, 2.0 / 3});
  return t;
}

const ButcherTableau& rk4_4_4() {
  static const ButcherTableau t =
      make("rk4_4_4", 4,
           {0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0},
           {1.0 / 6, 1.0 / 3, 1.0 / 3, 1.0 / 6});
  return t;
}

const ButcherTableau& bogacki_shampine_4_3_2() {
  static const ButcherTableau t = [] {
    ButcherTableau bs = make("bogacki_shampine_4_3_2", 3,
                             {0.0, 0.0, 0.0, 0.0,      //
                              1.0 / 2, 0.0, 0.0, 0.0,  //
                              0.0, 3.0 / 4, 0.0, 0.0,  //
                              2.0 / 9, 1.0 / 3, 4.0 / 9, 0.0},
                             {2.0 / 9, 1.0 / 3, 4.0 / 9, 0.0});
    bs.b_embedded = (Vector(4) << 7.0 / 24, 1.0 / 4, 1.0 / 3, 1.0 / 8).finished();
    bs.embedded_order = 2;
    return bs;
  }();
  return t;
}

const ButcherTableau& trbdf2_3_2() {
  static const ButcherTableau t = [] {
    const double d = 1 - std::sqrt(2.0) / 2, w = std::sqrt(2.0) / 4;
    return make_dirk("trbdf2_3_2", 2,
                     {0.0, 0.0, 0.0,  //
                      d, d, 0.0,      //
                      w, w, d},
                     {w, w, d});
  }();
  return t;
}

std::vector<const ButcherTableau*> tableaux() {
  return {&euler_1_1(),  &midpoint_2_2(), &ralston_2_2(),
          &ssprk3_3_3(), &rk4_4_4(),      &bogacki_shampine_4_3_2()};
}

std::vector<const ButcherTableau*> dirk_tableaux() { return {&trbdf2_3_2()}; }

}  // namespace ordo

namespace ordo {

std::complex<Real> butcher_stability_increment(const ButcherTableau& tableau,
                                               std::complex<Real> z) {
  const int s = tableau.stages();
  std::vector<std::complex<Real>> g(static_cast<std::size_t>(s));
  std::complex<Real> sum = 0;
  for (int i = 0; i < s; ++i) {
    std::complex<Real> acc = 0;
    for (int j = 0; j < i; ++j) acc += tableau.A(i, j) * g[static_cast<std::size_t>(j)];
    g[static_cast<std::size_t>(i)] = Real(1) + z * acc;
    if (tableau.A(i, i) != 0.0) g[static_cast<std::size_t>(i)] /= Real(1) - z * tableau.A(i, i);
    sum += tableau.b(i) * g[static_cast<std::size_t>(i)];
  }
  return z * sum;
}

}  // namespace ordo
