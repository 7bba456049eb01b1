// SPDX-License-Identifier: BSD-3-Clause
// ordo's explicit Butcher tableaux (Euler, midpoint, Ralston, SSPRK3, RK4) as custom ARKODE
// tables: ARKODE's own order checker confirms their orders, and ERKStep with a fixed step
// reproduces the explicit Runge-Kutta formula evaluated by hand to round-off. SUNDIALS 6.4 has
// none of these tables built in, so a custom table is the only way to cross-check ordo's steppers
// against ARKODE. (The DIRK tableau: test_arkode_dirk.cpp.)
#define BOOST_TEST_MODULE arkode_custom_tables
#include "ordo/steppers/butcher_tableau.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <memory>
#include <type_traits>
#include <vector>

#include <arkode/arkode_butcher.h>
#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.hpp>

#include "arkode_tables.hpp"
#include "sundials_test_systems.hpp"

namespace {

using namespace ordo;
using sundials_test::rhs;
using sundials_test::TablePtr;
using sundials_test::to_arkode;
using sundials_test::VectorPtr;

struct ErkDeleter {
  void operator()(void* mem) const noexcept { ERKStepFree(&mem); }
};
using ErkPtr = std::unique_ptr<void, ErkDeleter>;

/// One explicit Runge-Kutta step, by hand from the tableau:
///   k_i = f(t + c_i h, y + sum_j (h a_ij) k_j),  y_next = y + sum_i (h b_i) k_i,
/// summed in ARKODE's order (its N_VLinearCombination with coefficients h a_ij and h b_i).
Vector rk_step(const ButcherTableau& tableau, const OdeSystem& sys, Real t, Real h,
               const Vector& y) {
  const int s = tableau.stages();
  std::vector<Vector> k(static_cast<std::size_t>(s), Vector(y.size()));
  for (int i = 0; i < s; ++i) {
    Vector z = y;
    for (int j = 0; j < i; ++j) z += (h * tableau.A(i, j)) * k[static_cast<std::size_t>(j)];
    sys.rhs(t + tableau.c(i) * h, z, k[static_cast<std::size_t>(i)]);
  }
  Vector y_next = y;
  for (int i = 0; i < s; ++i) y_next += (h * tableau.b(i)) * k[static_cast<std::size_t>(i)];
  return y_next;
}

/// Advances ERKStep with ordo's tableau and fixed step h for n_steps steps (ARK_ONE_STEP, so
/// every value is a step's own solution, never an interpolant) and returns the largest
/// difference to the formula by hand. With `reset`, ERKStep is reset to its own solution before
/// each step: SUNDIALS 6.4's ERKStep wrongly reuses the last stage as the next first stage when
/// c_s = 1 (llnl/sundials#311; RK4 has c_4 = 1 but is not FSAL), and a reset makes it evaluate
/// the first stage afresh, as ordo's ArkodeIntegrator does.
Real compare_with_hand_loop(const ButcherTableau& tableau, const OdeSystem& sys, Real h,
                            int n_steps, bool reset, long* rhs_evals) {
  const Real t0 = 0.0;
  sundials::Context context;
  VectorPtr y(N_VNew_Serial(2, context));
  BOOST_REQUIRE(y);
  Eigen::Map<Vector> y_map(N_VGetArrayPointer(y.get()), 2);
  y_map << 1.0, 0.2;
  Vector y_hand = y_map;

  ErkPtr mem(ERKStepCreate(rhs, t0, y.get(), context));
  BOOST_REQUIRE(mem);
  BOOST_REQUIRE(ERKStepSetUserData(mem.get(), const_cast<OdeSystem*>(&sys)) == ARK_SUCCESS);
  BOOST_REQUIRE(ERKStepSetFixedStep(mem.get(), h) == ARK_SUCCESS);
  const TablePtr table = to_arkode(tableau, tableau.order);
  BOOST_REQUIRE(ERKStepSetTable(mem.get(), table.get()) == ARK_SUCCESS);  // ERKStep copies it

  Real max_difference = 0;
  sunrealtype t = t0;
  for (int n = 1; n <= n_steps; ++n) {
    if (reset && n > 1) BOOST_REQUIRE(ERKStepReset(mem.get(), t, y.get()) == ARK_SUCCESS);
    BOOST_REQUIRE(ERKStepEvolve(mem.get(), t0 + n_steps * h, y.get(), &t, ARK_ONE_STEP) ==
                  ARK_SUCCESS);
    BOOST_TEST(std::abs(t - (t0 + n * h)) < 1e-14);
    y_hand = rk_step(tableau, sys, t0 + (n - 1) * h, h, y_hand);
    max_difference = std::max(max_difference, (y_map - y_hand).lpNorm<Eigen::Infinity>());
  }
  BOOST_REQUIRE(ERKStepGetNumRhsEvals(mem.get(), rhs_evals) == ARK_SUCCESS);
  return max_difference;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(arkode_custom_tables)

// ARKODE checks the order conditions independently of ordo's validate() (up to order 6): each
// tableau must have exactly its declared order, and a claim one too high must be refuted.
BOOST_AUTO_TEST_CASE(arkode_check_order_confirms_every_order) {
  for (const ButcherTableau* tableau : tableaux()) {
    BOOST_TEST_CONTEXT(tableau->name) {
      const TablePtr table = to_arkode(*tableau, tableau->order);
      BOOST_REQUIRE(table);
      int q = -1;
      int p = -1;
      const int retval = ARKodeButcherTable_CheckOrder(table.get(), &q, &p, nullptr);
      BOOST_TEST(retval == 0);
      BOOST_TEST(q == tableau->order);

      const TablePtr overclaimed = to_arkode(*tableau, tableau->order + 1);
      q = -1;
      BOOST_TEST(ARKodeButcherTable_CheckOrder(overclaimed.get(), &q, &p, nullptr) != 0);
      BOOST_TEST(q == tableau->order);
    }
  }
  BOOST_TEST(euler_1_1().order == 1);
  BOOST_TEST(midpoint_2_2().order == 2);
  BOOST_TEST(rk4_4_4().order == 4);
}

// ERKStep with ordo's tableau and a fixed step against the formula by hand on a nonlinear,
// non-autonomous problem (which exercises A, b and c). Both evaluate the same arithmetic in the
// same order; the only differences are the times (ARKODE accumulates t += h, the hand loop uses
// t0 + n h: O(n eps) apart) and possible ulp differences in the vector kernels, so after 40
// steps the states agree to a few ulps of |y| = O(1); 1e-14 allows ~50 ulps (measured: <= 1 ulp).
BOOST_AUTO_TEST_CASE(erkstep_reproduces_runge_kutta_formula_with_ordo_tableaux) {
  const sundials_test::ForcedPendulum sys;
  const Real h = 0.05;
  const int n_steps = 40;
  for (const ButcherTableau* tableau : tableaux()) {
    BOOST_TEST_CONTEXT(tableau->name) {
      // the tableaux ERKStep 6.4 miscomputes: c_s = 1 without being FSAL (RK4)
      const int last = tableau->stages() - 1;
      const bool hit_by_bug =
          tableau->c(last) == 1.0 && tableau->A.row(last) != tableau->b.transpose();
      long nfe = 0;
      const Real difference = compare_with_hand_loop(*tableau, sys, h, n_steps, hit_by_bug, &nfe);
      BOOST_TEST(difference < 1e-14);
      BOOST_TEST_MESSAGE(tableau->name << ": max |y_arkode - y_hand| = " << difference);
      // s evaluations of f per step (no error estimate with a fixed step), plus one at the end
      // when ERKStep evaluates f(t_n+1, y_n+1) after each step; an FSAL tableau (Bogacki-
      // Shampine) reuses its last stage: s - 1 per step after the first, 1 + (s - 1) n in all
      const long s = tableau->stages();
      const long s_n = tableau->first_same_as_last() ? 1 + (s - 1) * n_steps : s * n_steps;
      BOOST_TEST((nfe == s_n || nfe == s_n + 1), "nfe " << nfe);
    }
  }
}

// Documents why the reset is there: without it SUNDIALS 6.4's ERKStep computes another, lower
// order method for RK4 (a warning, not a failure, so that a fixed SUNDIALS passes; the adapter
// keys its workaround on the version in lib/src/sundials/detail/compat.hpp).
BOOST_AUTO_TEST_CASE(erkstep_without_reset_shows_the_fsal_bug_on_rk4) {
  const sundials_test::ForcedPendulum sys;
  long nfe = 0;
  const Real difference = compare_with_hand_loop(rk4_4_4(), sys, 0.05, 40, false, &nfe);
  BOOST_TEST_MESSAGE("rk4 without reset: max |y_arkode - y_hand| = " << difference << ", " << nfe
                                                                     << " evaluations");
  BOOST_WARN_MESSAGE(
      difference < 1e-14,
      "ERKStep reuses the last RK4 stage (llnl/sundials#311): difference " << difference);
}

BOOST_AUTO_TEST_SUITE_END()
