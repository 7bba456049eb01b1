// SPDX-License-Identifier: BSD-3-Clause
// Every hand-written entry of the method table against what its stepper does: check_entry()
// measures the global order on problems with exact solutions, the f evaluations of a step and
// whether the next step reuses one (FSAL), the need for second-order structure, the names, and
// validate() of a tableau method's tableau, and lists every disagreement with the entry. It is
// tested both ways: no mismatch on the real entries, the right mismatch on deliberately wrong ones.
#define BOOST_TEST_MODULE method_table
#include "ordo/methods/registry.hpp"

#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <functional>
#include <iomanip>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ordo/core/errors.hpp"
#include "ordo/integrate/fixed_step_integrator.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/steppers/dirk.hpp"
#include "ordo/steppers/explicit_rk.hpp"

namespace bdata = boost::unit_test::data;
using ordo::Real;
using ordo::Vector;

namespace {

using Factory = std::function<std::unique_ptr<ordo::Stepper>()>;

constexpr Real order_tolerance = 0.2;
/// Errors below this are left out of an order measurement: round-off (~ n eps |y| after n steps,
/// n <= 8192) is then under 1 % of the error.
constexpr Real error_floor = 1e-10;
constexpr const char* adaptive_suffix = "-adaptive";

/// Global error at t_end of n fixed steps; nullopt when a step fails (Newton on a coarse grid)
/// or the result is not finite.
std::optional<Real> global_error(const Factory& make, const ordo::Problem& p, std::int64_t n) {
  try {
    ordo::FixedStepIntegrator integrator(make(), (p.t_end - p.t0) / static_cast<Real>(n));
    integrator.init(*p.system, p.t0, p.y0);
    integrator.advance_to(p.t_end);
    Vector exact(p.y0.size());
    p.exact->exact(p.t_end, exact);
    const Real e = ordo::measure_error(p, integrator.state(), exact);
    if (std::isfinite(e)) return e;
  } catch (const ordo::SolverError&) {
  }
  return std::nullopt;
}

/// @brief The observed global order log(e_1 / e_2) / log(h_1 / h_2) of the finest pair of grids
/// n, 2n (n = 2, 4, ..., 4096) whose errors are both above error_floor: the pair closest to
/// the asymptotic range that round-off does not disturb (the coarse grids are there for the
/// fifth- and sixth-order collocation methods, below the floor on stiff-decay from n = 16).
/// nullopt when no pair qualifies.
std::optional<Real> observed_order(const Factory& make, const ordo::Problem& p) {
  std::optional<Real> order;
  std::optional<Real> previous;
  for (std::int64_t n = 2; n <= 8192; n *= 2) {
    const std::optional<Real> e = global_error(make, p, n);
    if (previous && e && *previous > error_floor && *e > error_floor)
      order = std::log(*previous / *e) / std::log(2.0);  // h_1 / h_2 = (T / (n/2)) / (T / n) = 2
    previous = e;
  }
  return order;
}

/// The f evaluations of the first step from init(), and of the nine steps after it.
struct Evaluations {
  std::int64_t first = 0, next_nine = 0;
};

Evaluations count_evaluations(ordo::Stepper& stepper, const ordo::Problem& p) {
  stepper.init(*p.system);
  const Real h = (p.t_end - p.t0) / 1000;
  Vector y = p.y0, y_next(p.y0.size());
  Evaluations counted;
  for (int i = 0; i < 10; ++i) {
    stepper.step(*p.system, p.t0 + i * h, h, y, y_next);
    y.swap(y_next);
    if (i == 0) counted.first = stepper.rhs_evals();
  }
  counted.next_nine = stepper.rhs_evals() - counted.first;
  return counted;
}

/// The tableau of a tableau-driven stepper, null for the others.
const ordo::ButcherTableau* tableau_of(const ordo::Stepper& stepper) {
  if (const auto* s = dynamic_cast<const ordo::ExplicitRk*>(&stepper)) return &s->tableau();
  if (const auto* s = dynamic_cast<const ordo::Dirk*>(&stepper)) return &s->tableau();
  return nullptr;
}

template <class A, class B>
void mismatch(std::vector<std::string>& mismatches, const std::string& what, const A& entry,
              const B& measured) {
  std::ostringstream s;
  s << what << ": the entry says " << entry << ", the stepper " << measured;
  mismatches.push_back(s.str());
}

template <class A, class B>
void expect(std::vector<std::string>& mismatches, const std::string& what, const A& entry,
            const B& measured) {
  if (!(entry == measured)) mismatch(mismatches, what, entry, measured);
}

/// "1.98" or "not measurable".
std::string order_text(const std::optional<Real>& q) {
  if (!q) return "not measurable";
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << *q;
  return s.str();
}

/// Measures the order on p, compares it with the entry's, and adds it to the report.
void check_order(std::vector<std::string>& m, std::ostringstream& report,
                 const ordo::MethodInfo& info, const Factory& make, const ordo::Problem& p) {
  const std::optional<Real> q = observed_order(make, p);
  report << "order " << order_text(q) << " on " << p.name << "; ";
  // From order 5 up the finest pair above error_floor is still pre-asymptotic, and the slope
  // approaches p from above (dopri5 5.27 on kepler; Verner's pairs, whose principal error
  // coefficients are tiny, 6.9 and 9.4): the band is [p - tol, p + 1.5] there, and
  // test_embedded_pairs.cpp measures those orders on chosen ranges. On harmonic vern8's slope
  // there is 7.48: its R(z) - e^z = 7.2e-9 z^9 - 3.6e-9 z^10 + ..., the second term of opposite
  // sign still cancels part of the first, so from order 5 up the band is [p - 0.6, p + 1.5].
  const Real above = info.order >= 5 ? 1.5 : order_tolerance;
  const Real below = info.order >= 5 ? 0.6 : order_tolerance;
  if (!q || *q < info.order - below || *q > info.order + above)
    mismatch(m, "order on " + p.name, info.order, order_text(q));
}

/// @brief What the stepper made by `make` does, against what `info` says of it.
/// - name: a fixed-step entry and one adaptive on its own error estimate are named as their
///   stepper; a step-doubling entry is its stepper's name + "-adaptive" (and make_integrator()
///   of a real entry reports the entry's name);
/// - order: entry, stepper's order() and the observed order (observed_order()) on kepler and on
///   stiff-decay (lambda = -1: linear, non-autonomous, so wrong stage times c_i show) or, for the
///   methods that need second-order structure, harmonic; within order_tolerance;
/// - stages and FSAL (explicit methods): the first step after init() costs `stages` evaluations
///   of f, each later step one less when FSAL, as many otherwise (on kepler, whose acceleration
///   does not depend on the velocity, so a reuse conditional on that shows); implicit methods
///   evaluate f once per Newton iteration, so only a tableau's stage count is compared;
/// - kind: implicit exactly when the stepper solves a nonlinear system;
/// - needs_second_order: exactly when init() rejects the first-order stiff-decay;
/// - a tableau-driven stepper: its tableau passes validate() and has the entry's stages.
/// @return one line per disagreement; empty when the entry is right.
std::vector<std::string> check_stepper(const ordo::MethodInfo& info, const Factory& make,
                                       std::string* report = nullptr) {
  std::vector<std::string> m;
  const auto stepper = make();
  const std::string name(stepper->name());
  const bool doubled = info.adaptive && !info.own_error_estimate;
  expect(m, "name", info.name, doubled ? name + adaptive_suffix : name);
  expect(m, "declared order", info.order, stepper->order());
  expect(m, "declared stages", info.stages, stepper->stages());
  expect(m, "declared fsal", info.fsal, stepper->fsal());
  expect(m, "implicit", info.kind == ordo::MethodKind::implicit_method, stepper->is_implicit());

  const ordo::Problem first_order = ordo::make_problem("stiff-decay", {{"lambda", "-1"}});
  bool rejects_first_order = false;
  try {
    make()->init(*first_order.system);
  } catch (const std::invalid_argument&) {
    rejects_first_order = true;
  }
  expect(m, "needs_second_order", info.needs_second_order, rejects_first_order);

  std::ostringstream measured;
  const ordo::Problem kepler = ordo::make_problem("kepler");
  check_order(m, measured, info, make, kepler);
  // From order 5 up stiff-decay's errors are under error_floor already at n = 10: harmonic.
  check_order(
      m, measured, info, make,
      rejects_first_order || info.order >= 5 ? ordo::make_problem("harmonic") : first_order);

  if (!stepper->is_implicit()) {
    const Evaluations e = count_evaluations(*stepper, kepler);
    const bool reuses = e.first > 1 && e.next_nine == 9 * (e.first - 1);
    if (!reuses && e.next_nine != 9 * e.first) {
      std::ostringstream s;
      s << "f evaluations: " << e.first << " in the first step, " << e.next_nine
        << " in the nine after it (neither s per step nor s - 1 per step after the first)";
      m.push_back(s.str());
    }
    expect(m, "stages (f evaluations of a step)", info.stages, e.first);
    expect(m, "fsal (a step after the first costs one evaluation less)", info.fsal, reuses);
    measured << "f evaluations " << e.first << " then " << e.next_nine << " in 9 steps";
  }

  if (const ordo::ButcherTableau* t = tableau_of(*stepper)) {
    std::string why;
    if (!t->validate(&why)) m.push_back("tableau: " + why);
    expect(m, "tableau stages", info.stages, t->stages());
  }
  if (report) *report = measured.str();
  return m;
}

/// @brief check_stepper() on the stepper of a hand-written entry of the table (for a
/// step-doubling entry, the stepper it doubles), and the name of its integrator.
std::vector<std::string> check_entry(const ordo::MethodInfo& info, std::string* report = nullptr) {
  std::string stepper_name = info.name;
  if (info.adaptive && !info.own_error_estimate) {
    const std::size_t cut = info.name.rfind(adaptive_suffix);
    if (cut == std::string::npos || cut + std::string(adaptive_suffix).size() != info.name.size())
      return {"name: the step-doubling entry " + info.name + " does not end in -adaptive"};
    stepper_name = info.name.substr(0, cut);
  }
  std::vector<std::string> m = check_stepper(
      info, [&] { return ordo::make_stepper(stepper_name); }, report);
  ordo::IntegratorOptions options;
  if (!info.adaptive) options.h = 0.1;
  expect(m, "integrator name", info.name,
         std::string(ordo::make_integrator(info.name, options)->name()));
  return m;
}

/// The hand-written entries but the scene-only ones (xpbd: no problem with an exact solution has
/// springs; tests/unit/test_xpbd.cpp checks its order, stages and structure on scenes).
std::vector<std::string> hand_written() {
  std::vector<std::string> names;
  for (const auto& info : ordo::methods())
    if (info.provider == ordo::Provider::ordo && !info.needs_distance_constraints)
      names.push_back(info.name);
  return names;
}

/// True when one of the mismatches starts with `what`.
bool reports(const std::vector<std::string>& mismatches, const std::string& what) {
  for (const auto& s : mismatches)
    if (s.rfind(what, 0) == 0) return true;
  return false;
}

std::string joined(const std::vector<std::string>& mismatches) {
  std::string s;
  for (const auto& line : mismatches) s += "\n  " + line;
  return s;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(method_table)

BOOST_DATA_TEST_CASE(every_hand_written_entry_matches_its_stepper, bdata::make(hand_written()),
                     name) {
  std::string report;
  const auto mismatches = check_entry(ordo::method_info(name), &report);
  BOOST_TEST_MESSAGE(name << ": " << report);
  BOOST_TEST(mismatches.empty(), name << ":" << joined(mismatches));
}

BOOST_AUTO_TEST_CASE(a_wrong_order_is_reported) {
  // rk4's entry claiming order 3: the declaration and both measurements disagree.
  ordo::MethodInfo wrong = ordo::method_info("rk4");
  wrong.order = 3;
  const auto m = check_entry(wrong);
  BOOST_TEST(reports(m, "declared order: the entry says 3, the stepper 4"), joined(m));
  BOOST_TEST(reports(m, "order on kepler: the entry says 3"), joined(m));
  BOOST_TEST(reports(m, "order on stiff-decay: the entry says 3"), joined(m));
  BOOST_TEST(m.size() == 3u, joined(m));
}

BOOST_AUTO_TEST_CASE(wrong_stages_fsal_kind_and_structure_are_reported) {
  ordo::MethodInfo stages = ordo::method_info("ssprk3");
  stages.stages = 4;
  BOOST_TEST(reports(check_entry(stages), "stages (f evaluations of a step): the entry says 4"));
  ordo::MethodInfo fsal = ordo::method_info("rk4");
  fsal.fsal = true;
  BOOST_TEST(reports(check_entry(fsal), "fsal (a step after the first"));
  ordo::MethodInfo kind = ordo::method_info("trbdf2");
  kind.kind = ordo::MethodKind::explicit_method;
  BOOST_TEST(reports(check_entry(kind), "implicit: the entry says 0"));
  ordo::MethodInfo structure = ordo::method_info("verlet");
  structure.needs_second_order = false;
  BOOST_TEST(reports(check_entry(structure), "needs_second_order: the entry says 0"));
  ordo::MethodInfo adaptive = ordo::method_info("rk4-adaptive");
  adaptive.order = 2;
  BOOST_TEST(reports(check_entry(adaptive), "order on kepler: the entry says 2"));
}

BOOST_AUTO_TEST_CASE(a_stepper_under_another_name_is_reported) {
  // rk4's entry built with the midpoint stepper: the name, the order and the stages disagree.
  const auto m =
      check_stepper(ordo::method_info("rk4"), [] { return ordo::make_stepper("midpoint"); });
  BOOST_TEST(reports(m, "name: the entry says rk4, the stepper midpoint"), joined(m));
  BOOST_TEST(reports(m, "order on kepler"), joined(m));
  BOOST_TEST(reports(m, "stages (f evaluations of a step): the entry says 4, the stepper 2"),
             joined(m));
}

BOOST_AUTO_TEST_CASE(a_tableau_that_fails_its_order_conditions_is_reported) {
  // Ralston's tableau with b swapped keeps sum b_i = 1 but breaks sum b_i c_i = 1/2: validate()
  // fails and the method is first order, not the second its entry says.
  ordo::ButcherTableau broken = ordo::ralston_2_2();
  broken.b << 0.75, 0.25;
  const auto m = check_stepper(ordo::method_info("ralston"), [&] {
    return std::make_unique<ordo::ExplicitRk>(broken, "ralston");
  });
  BOOST_TEST(reports(m, "tableau: ralston_2_2: order condition sum b_i c_i = 1/2 fails"),
             joined(m));
  BOOST_TEST(reports(m, "order on kepler"), joined(m));
}

BOOST_AUTO_TEST_SUITE_END()
