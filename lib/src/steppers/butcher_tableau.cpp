// SPDX-License-Identifier: BSD-3-Clause
// The tableaux ordo runs (explicit: Euler, midpoint, Ralston, SSPRK3, RK4; diagonally implicit:
// TR-BDF2), and the check of their order conditions (Butcher, Numerical Methods for ODEs, 2016,
// sec. 31: the eight conditions up to order 4, which hold for any Runge-Kutta matrix A).
#include "ordo/steppers/butcher_tableau.hpp"

#include <cmath>
#include <cstdio>

namespace ordo {
namespace {

ButcherTableau make(std::string name, int order, std::initializer_list<double> a,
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

ButcherTableau make_dirk(std::string name, int order, std::initializer_list<double> a,
                         std::initializer_list<double> b) {
  ButcherTableau t = make(std::move(name), order, a, b);
  t.diagonally_implicit = true;
  return t;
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
  if (order < 1 || order > 4) return fail("order must be in 1..4 to be checked");
  if (has_embedding() && (b_embedded.size() != s || embedded_order < 1 || embedded_order >= order))
    return fail("the embedding needs s weights and an order in 1..order-1");
  constexpr double tol = 1e-14;
  for (int i = 0; i < s; ++i) {
    for (int j = diagonally_implicit ? i + 1 : i; j < s; ++j)
      if (A(i, j) != 0.0)
        return fail(diagonally_implicit ? "A is not lower triangular"
                                        : "A is not strictly lower triangular");
    if (std::abs(c(i) - A.row(i).sum()) > tol) return fail("row-sum condition c_i = sum_j a_ij");
  }
  const Vector Ac = A * c, c2 = c.cwiseProduct(c), c3 = c2.cwiseProduct(c);
  const Vector cAc = c.cwiseProduct(Ac), Ac2 = A * c2, AAc = A * Ac;
  struct Condition {
    int order;
    const Vector* phi;  // sum_i w_i phi_i = rhs; nullptr: phi_i = 1
    double rhs;
    const char* text;
  };
  const Condition conditions[] = {
      {1, nullptr, 1.0, "sum b_i = 1"},
      {2, &c, 1.0 / 2, "sum b_i c_i = 1/2"},
      {3, &c2, 1.0 / 3, "sum b_i c_i^2 = 1/3"},
      {3, &Ac, 1.0 / 6, "sum b_i a_ij c_j = 1/6"},
      {4, &c3, 1.0 / 4, "sum b_i c_i^3 = 1/4"},
      {4, &cAc, 1.0 / 8, "sum b_i c_i a_ij c_j = 1/8"},
      {4, &Ac2, 1.0 / 12, "sum b_i a_ij c_j^2 = 1/12"},
      {4, &AAc, 1.0 / 24, "sum b_i a_ij a_jk c_k = 1/24"},
  };
  const auto holds = [&](const Vector& w, int p, const char* which) {
    for (const auto& cond : conditions) {
      const double lhs = cond.phi ? w.dot(*cond.phi) : w.sum();
      if (cond.order <= p && std::abs(lhs - cond.rhs) > tol)
        return fail(std::string(which) + "order condition " + cond.text + " fails");
    }
    return true;
  };
  return holds(b, order, "") &&
         (!has_embedding() || holds(b_embedded, embedded_order, "embedded "));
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
