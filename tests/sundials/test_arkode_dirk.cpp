// SPDX-License-Identifier: BSD-3-Clause
// ordo's DIRK stepper against ARKODE as an independent oracle: the `trbdf2` tableau is ARKODE's
// ARKODE_TRBDF2_3_3_2 (coefficients to the ulp, order confirmed by ARKODE's checker), and ordo's
// fixed-step `trbdf2` follows ARKStep with that table at the same fixed step, step by step, to
// near the Newton tolerance on a small stiff nonlinear problem; both converge at order 2.
#define BOOST_TEST_MODULE arkode_dirk
#include "ordo/steppers/dirk.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_butcher_dirk.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sundials/sundials_context.hpp>

#include "arkode_tables.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"
#include "sundials/detail/nvector_eigen.hpp"

namespace {

using namespace ordo;
using sundials_test::TablePtr;
using sundials_test::VectorPtr;

constexpr Real eps = std::numeric_limits<Real>::epsilon();

struct ArkstepDeleter {
  void operator()(void* mem) const noexcept { ARKStepFree(&mem); }
};

/// Van der Pol's oscillator, stiff (Hairer, Wanner, Solving ODEs II, sec. IV.1):
///   y1' = y2,  y2' = mu ((1 - y1^2) y2 - y1),  mu = 1000,  y(0) = (2, -2/3) (on the slow
///   manifold y2 = y1 / (1 - y1^2)). Nonlinear; on [0, 0.5] y1 creeps from 2 to about 1.6 while
///   the fast eigenvalue -mu (y1^2 - 1) goes from -3000 to -1600. No exact solution.
class VanDerPol final : public OdeSystem {
 public:
  static constexpr Real mu = 1000;
  Index size() const override { return 2; }
  std::string_view name() const override { return "van-der-pol"; }
  void rhs(Real, ConstVectorRef y, VectorRef ydot) const override {
    ydot[0] = y[1];
    ydot[1] = mu * ((1 - y[0] * y[0]) * y[1] - y[0]);
  }
  bool has_jacobian() const override { return true; }
  void jacobian_pattern(SparseMatrix& J) const override {
    J.resize(2, 2);
    const Eigen::Triplet<Real, std::int64_t> t[] = {{0, 1, 0.0}, {1, 0, 0.0}, {1, 1, 0.0}};
    J.setFromTriplets(std::begin(t), std::end(t));
    J.makeCompressed();
  }
  void jacobian(Real, ConstVectorRef y, SparseMatrix& J) const override {
    J.coeffRef(0, 1) = 1;
    J.coeffRef(1, 0) = mu * (-2 * y[0] * y[1] - 1);
    J.coeffRef(1, 1) = mu * (1 - y[0] * y[0]);
  }
};

/// The states after each of n fixed steps of h from (t0, y0).
using Trajectory = std::vector<Vector>;

/// ordo's `trbdf2` on the grid t0 + i h, with Newton to newton_tol.
Trajectory ordo_run(const OdeSystem& sys, Real t0, const Vector& y0, Real h, int n,
                    Real newton_tol) {
  IntegratorOptions options;
  options.newton.tol = newton_tol;
  const auto stepper = make_stepper("trbdf2", options);
  stepper->init(sys);
  Trajectory states;
  Vector y = y0, y_next(y0.size());
  for (int i = 0; i < n; ++i) {
    stepper->step(sys, t0 + i * h, h, y, y_next);
    y.swap(y_next);
    states.push_back(y);
  }
  return states;
}

/// ARKStep, f implicit, with ARKODE's own ARKODE_TRBDF2_3_3_2 at the fixed step h (its embedding
/// unused), one step per ARKStepEvolve (ARK_ONE_STEP: every state is a step's own solution, never
/// an interpolant). Newton with a dense difference-quotient Jacobian (ARKODE's own) to a tight
/// tolerance: WRMS weights 1 / (rtol |y| + rtol / 100), nonlinear coefficient 1e-2, up to 20
/// iterations. The stage derivatives are deduced from the stage solutions (k_i = z_i / (h a_ii),
/// ARKStepSetDeduceImplicitRhs), as ordo computes them.
Trajectory arkstep_run(const OdeSystem& sys, Real t0, const Vector& y0, Real h, int n,
                       Real rtol = 1e-12) {
  sundials::Context context;
  const auto size = static_cast<sunindextype>(y0.size());
  VectorPtr y(N_VNew_Serial(size, context));
  BOOST_REQUIRE(y);
  Eigen::Map<Vector> y_map(N_VGetArrayPointer(y.get()), y0.size());
  y_map = y0;
  std::unique_ptr<void, ArkstepDeleter> mem(
      ARKStepCreate(nullptr, sundials_test::rhs, t0, y.get(), context));
  BOOST_REQUIRE(mem);
  void* m = mem.get();
  BOOST_REQUIRE(ARKStepSetUserData(m, const_cast<OdeSystem*>(&sys)) == ARK_SUCCESS);
  BOOST_REQUIRE(ARKStepSStolerances(m, rtol, rtol / 100) == ARK_SUCCESS);
  BOOST_REQUIRE(ARKStepSetTableNum(m, ARKODE_TRBDF2_3_3_2, ARKODE_ERK_NONE) == ARK_SUCCESS);
  BOOST_REQUIRE(ARKStepSetFixedStep(m, h) == ARK_SUCCESS);
  const sundials_detail::MatrixPtr A(SUNDenseMatrix(size, size, context));
  const sundials_detail::LinearSolverPtr LS(SUNLinSol_Dense(y.get(), A.get(), context));
  BOOST_REQUIRE(ARKStepSetLinearSolver(m, LS.get(), A.get()) == ARKLS_SUCCESS);
  BOOST_REQUIRE(ARKStepSetNonlinConvCoef(m, 1e-2) == ARK_SUCCESS);
  BOOST_REQUIRE(ARKStepSetMaxNonlinIters(m, 20) == ARK_SUCCESS);
  BOOST_REQUIRE(ARKStepSetDeduceImplicitRhs(m, SUNTRUE) == ARK_SUCCESS);
  Trajectory states;
  sunrealtype t = t0;
  for (int i = 1; i <= n; ++i) {
    BOOST_REQUIRE(ARKStepEvolve(m, t0 + n * h, y.get(), &t, ARK_ONE_STEP) == ARK_SUCCESS);
    BOOST_REQUIRE(std::abs(t - (t0 + i * h)) <= 4 * i * eps * std::abs(t0 + i * h));
    states.push_back(y_map);
  }
  return states;
}

/// The largest difference of two trajectories, relative to 1 + |y|_inf at each step.
Real largest_difference(const Trajectory& a, const Trajectory& b) {
  Real d = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    d = std::max(d, (a[i] - b[i]).lpNorm<Eigen::Infinity>() / (1 + b[i].lpNorm<Eigen::Infinity>()));
  return d;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(arkode_dirk)

// ordo's tableau is ARKODE's, coefficient by coefficient (ordo writes them in sqrt 2, ARKODE in
// decimals: a few ulps), and ARKODE's order checker, independent of validate(), gives order 2
// and refutes 3.
BOOST_AUTO_TEST_CASE(trbdf2_is_arkodes_table_with_arkodes_order) {
  const ButcherTableau& ours = trbdf2_3_2();
  const TablePtr theirs(ARKodeButcherTable_LoadDIRK(ARKODE_TRBDF2_3_3_2));
  BOOST_REQUIRE(theirs);
  BOOST_REQUIRE(theirs->stages == ours.stages());
  BOOST_TEST(theirs->q == ours.order);
  for (int i = 0; i < ours.stages(); ++i) {
    BOOST_TEST(std::abs(theirs->b[i] - ours.b(i)) <= 2 * eps, "b " << i);
    BOOST_TEST(std::abs(theirs->c[i] - ours.c(i)) <= 2 * eps, "c " << i);
    for (int j = 0; j < ours.stages(); ++j)
      BOOST_TEST(std::abs(theirs->A[i][j] - ours.A(i, j)) <= 2 * eps, "A " << i << j);
  }
  BOOST_TEST(ours.stiffly_accurate());
  int q = -1, p = -1;
  BOOST_TEST(
      ARKodeButcherTable_CheckOrder(sundials_test::to_arkode(ours, 2).get(), &q, &p, nullptr) == 0);
  BOOST_TEST(q == 2);
  q = -1;
  BOOST_TEST(
      ARKodeButcherTable_CheckOrder(sundials_test::to_arkode(ours, 3).get(), &q, &p, nullptr) != 0);
  BOOST_TEST(q == 2);
}

// Van der Pol over [0, 0.5] with h = 5e-3 (100 steps; h times the fast eigenvalue from -15 to
// -8, where every explicit method is unstable). Each method solves each stage to its Newton
// tolerance, ordo's 1e-12 (1 + |y|) on the max norm of the correction, ARKODE's 1e-2 of a WRMS
// norm with weights 1 / (rtol |y| + rtol / 100); the trajectories then differ by about the
// looser of the two. Tightening ARKODE's tolerance shrinks the difference with it (measured:
// 7.5e-13, 7.8e-14, 7.3e-15 for rtol = 1e-10, 1e-11, 1e-12), so what is left is ARKODE's Newton
// error, and ordo's steps are ARKODE's to 1e-14 of the state.
BOOST_AUTO_TEST_CASE(ordo_trbdf2_follows_arkstep_on_stiff_van_der_pol) {
  const VanDerPol sys;
  const Vector y0{{2.0, -2.0 / 3}};
  const Real h = 5e-3;
  const int n = 100;
  const Trajectory a = ordo_run(sys, 0, y0, h, n, 1e-12);
  Real previous = 0;
  for (const Real rtol : {1e-10, 1e-11, 1e-12}) {
    const Real d = largest_difference(a, arkstep_run(sys, 0, y0, h, n, rtol));
    BOOST_TEST_MESSAGE("van der pol, 100 steps of 5e-3, ARKODE rtol "
                       << rtol << ": max |y_ordo - y_arkode| / (1 + |y|) = " << d);
    BOOST_TEST(d <= 100 * rtol, "rtol " << rtol << ": " << d);
    if (previous > 0) BOOST_TEST(d < previous / 3, "rtol " << rtol << ": " << d);
    previous = d;
  }
  BOOST_TEST(previous <= 1e-13);
  BOOST_TEST_MESSAGE("y(0.5) = " << a.back().transpose());
}

// The global order on stiff-decay (y' = lambda (y - cos t) - sin t, lambda = -1e4, y = cos t) in
// the stiff range h |lambda| = 500 ... 62.5: stiffly accurate with stage order 2, TR-BDF2 keeps
// order 2 there. ordo and ARKODE have the same errors to near the Newton tolerance.
BOOST_AUTO_TEST_CASE(order_2_on_stiff_decay_with_arkodes_errors) {
  const Problem p = make_problem("stiff-decay");
  std::vector<Real> e_ordo, e_arkode;
  for (const int n : {20, 40, 80, 160}) {
    const Real h = (p.t_end - p.t0) / n;
    const Vector a = ordo_run(*p.system, p.t0, p.y0, h, n, 1e-12).back();
    const Vector b = arkstep_run(*p.system, p.t0, p.y0, h, n).back();
    e_ordo.push_back(std::abs(a[0] - std::cos(p.t_end)));
    e_arkode.push_back(std::abs(b[0] - std::cos(p.t_end)));
    BOOST_TEST(std::abs(a[0] - b[0]) <= 1e-12, "n = " << n);
  }
  for (std::size_t i = 1; i < e_ordo.size(); ++i) {
    const Real q = std::log(e_ordo[i - 1] / e_ordo[i]) / std::log(2.0);
    const Real q_arkode = std::log(e_arkode[i - 1] / e_arkode[i]) / std::log(2.0);
    BOOST_TEST_MESSAGE("n = " << (20 << i) << ": error " << e_ordo[i] << ", observed order " << q
                              << " (ARKODE " << q_arkode << ")");
    BOOST_TEST(std::abs(q - 2) <= 0.2);
    BOOST_TEST(std::abs(q_arkode - 2) <= 0.2);
  }
}

BOOST_AUTO_TEST_SUITE_END()
