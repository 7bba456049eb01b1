// SPDX-License-Identifier: BSD-3-Clause
// Two plugin systems for ordo (docs/plugins.md), neither of them among ordo's built-in problems:
//
// robertson  Robertson's autocatalytic reaction A -> B (k1), B + B -> C + B (k2),
//            B + C -> A + C (k3), the classic stiff kinetics test:
//              y1' = -k1 y1 + k3 y2 y3
//              y2' =  k1 y1 - k3 y2 y3 - k2 y2^2
//              y3' =  k2 y2^2
//            k1 = 0.04, k2 = 3e7, k3 = 1e4, y(0) = (1, 0, 0), t in [0, 40]. y1 + y2 + y3 = 1 is
//            conserved; y2 stays below 4e-5, so its absolute tolerance must be far smaller than
//            the others' (default atol (1e-8, 1e-14, 1e-6), as SUNDIALS' cvRoberts_dns example).
//            Dense analytic Jacobian. Sources: H. H. Robertson, "The solution of a set of
//            reaction rate equations", in Numerical Analysis (J. Walsh, ed.), Academic Press
//            1966, pp. 178-182; Hairer & Wanner, Solving ODEs II, sec. IV.1, eq. (1.4).
//
// coupled-oscillators  two masses m, each on a spring k to a wall, joined by a spring kappa:
//              m x1'' = -k x1 - kappa (x1 - x2),  m x2'' = -k x2 - kappa (x2 - x1),
//            x(0) = (1, 0), v(0) = (0, 0), t in [0, 10]. Normal modes x1 + x2 (w1 = sqrt(k/m))
//            and x1 - x2 (w2 = sqrt((k + 2 kappa)/m)) give the exact solution
//              x1 = (cos w1 t + cos w2 t)/2,  x2 = (cos w1 t - cos w2 t)/2,
//            and the energy E = m |v|^2/2 + k |x|^2/2 + kappa (x1 - x2)^2/2 is conserved.
//            Second order (y = [x; v]), so velocity Verlet applies. Source: any mechanics text,
//            e.g. Goldstein, Classical Mechanics, ch. 6 (small oscillations).
#include <cmath>
#include <memory>

#include <ordo/problems/plugin.hpp>

namespace {

using ordo::ConstVectorRef;
using ordo::Real;
using ordo::VectorRef;

class Robertson final : public ordo::OdeSystem {
 public:
  Robertson(Real k1, Real k2, Real k3) : k1_(k1), k2_(k2), k3_(k3) {}
  ordo::Index size() const override { return 3; }
  std::string_view name() const override { return "robertson"; }
  void rhs(Real, ConstVectorRef y, VectorRef ydot) const override {
    const Real r1 = k1_ * y[0], r2 = k2_ * y[1] * y[1], r3 = k3_ * y[1] * y[2];
    ydot[0] = -r1 + r3;
    ydot[1] = r1 - r3 - r2;
    ydot[2] = r2;
  }
  bool has_dense_jacobian() const override { return true; }
  void dense_jacobian(Real, ConstVectorRef y, ordo::DenseMatrixRef J) const override {
    J << -k1_, k3_ * y[2], k3_ * y[1],                   //
        k1_, -k3_ * y[2] - 2 * k2_ * y[1], -k3_ * y[1],  //
        0, 2 * k2_ * y[1], 0;
  }

 private:
  Real k1_, k2_, k3_;
};

class CoupledOscillators final : public ordo::SecondOrderSystem, public ordo::ExactSolution {
 public:
  CoupledOscillators(Real m, Real k, Real kappa)
      : m_(m), k_(k), kappa_(kappa), w1_(std::sqrt(k / m)), w2_(std::sqrt((k + 2 * kappa) / m)) {}
  ordo::Index dofs() const override { return 2; }
  std::string_view name() const override { return "coupled-oscillators"; }
  void acceleration(Real, ConstVectorRef x, ConstVectorRef, VectorRef a) const override {
    a[0] = -(k_ * x[0] + kappa_ * (x[0] - x[1])) / m_;
    a[1] = -(k_ * x[1] + kappa_ * (x[1] - x[0])) / m_;
  }
  bool acceleration_depends_on_velocity() const override { return false; }
  bool has_energy() const override { return true; }
  Real energy(Real, ConstVectorRef y) const override {
    const Real stretch = y[0] - y[1];
    return 0.5 * m_ * (y[2] * y[2] + y[3] * y[3]) + 0.5 * k_ * (y[0] * y[0] + y[1] * y[1]) +
           0.5 * kappa_ * stretch * stretch;
  }
  void exact(Real t, VectorRef y) const override {
    const Real c1 = std::cos(w1_ * t), c2 = std::cos(w2_ * t);
    const Real s1 = w1_ * std::sin(w1_ * t), s2 = w2_ * std::sin(w2_ * t);
    y << 0.5 * (c1 + c2), 0.5 * (c1 - c2), -0.5 * (s1 + s2), -0.5 * (s1 - s2);
  }

 private:
  Real m_, k_, kappa_, w1_, w2_;
};

ordo::Problem make_robertson(const ordo::ResolvedParams& p) {
  ordo::Problem problem;
  problem.system = std::make_shared<Robertson>(p.at("k1"), p.at("k2"), p.at("k3"));
  problem.y0 = ordo::Vector{{1.0, 0.0, 0.0}};
  problem.t_end = 40;
  problem.default_atol = ordo::Vector{{1e-8, 1e-14, 1e-6}};
  problem.component_names = {"A", "B", "C"};
  // An event, reported by `ordo run`: the moment a fifth of A has reacted (A falling through 0.8).
  ordo::Events fifth_reacted;
  fifth_reacted.specs = {{"A=0.8", -1, false, false}};
  fifth_reacted.values = [](Real, ConstVectorRef y, VectorRef g) { g[0] = y[0] - 0.8; };
  problem.events = std::make_shared<const ordo::Events>(std::move(fifth_reacted));
  return problem;
}

ordo::Problem make_coupled_oscillators(const ordo::ResolvedParams& p) {
  auto system = std::make_shared<CoupledOscillators>(p.at("m"), p.at("k"), p.at("kappa"));
  ordo::Problem problem;
  problem.y0 = ordo::Vector{{1.0, 0.0, 0.0, 0.0}};
  problem.t_end = 10;
  problem.exact = system;
  problem.system = std::move(system);
  problem.component_names = {"x1", "x2", "v1", "v2"};
  return problem;
}

}  // namespace

// [plugin_entry]
ORDO_PLUGIN(registry) {
  using ordo::ParamKind;
  registry.add({.name = "robertson",
                .description = "Robertson's stiff kinetics A -> B, 2B -> C + B, B + C -> A + C "
                               "(dense Jacobian, default atol)",
                .params = {{"k1", 0.04, ParamKind::positive},
                           {"k2", 3e7, ParamKind::positive},
                           {"k3", 1e4, ParamKind::positive}},
                .make = make_robertson});
  registry.add({.name = "coupled-oscillators",
                .description = "two masses on springs k, coupled by kappa; exact normal-mode "
                               "solution, second order",
                .params = {{"m", 1.0, ParamKind::positive},
                           {"k", 1.0, ParamKind::positive},
                           {"kappa", 0.5, ParamKind::non_negative}},
                .make = make_coupled_oscillators});
}
// [plugin_entry]
