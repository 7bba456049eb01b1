// SPDX-License-Identifier: BSD-3-Clause
// The studies never share a system object between threads: a system whose acceleration() and
// exact() go through a deliberately thread-unsafe `mutable` scratch buffer (and which counts
// calls that overlap on one instance) is studied with jobs 1 and jobs 2, and every reported
// number must be the same bit for bit (wall times aside); with jobs > 1 a problem without
// Problem::rebuild is refused. Built-in and scene problems rebuild to identical, independent
// instances. Label `threads`; also run under ThreadSanitizer (`ctest --preset tsan`).
#define BOOST_TEST_MODULE threads
#include "ordo/studies/convergence.hpp"

#include <unistd.h>

#include <atomic>
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <ios>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "ordo/core/errors.hpp"
#include "ordo/scenes/mass_spring.hpp"
#include "ordo/scenes/scene_file.hpp"
#include "ordo/studies/crossover.hpp"
#include "ordo/studies/stability.hpp"
#include "ordo/studies/work_precision.hpp"

using ordo::Real;
using ordo::Vector;

namespace {

/// Calls of acceleration()/exact() that entered an instance while another call was inside it.
std::atomic<int> overlapping_calls{0};

/// Counts a call that enters an instance while another call is inside it.
class OverlapGuard {
 public:
  explicit OverlapGuard(std::atomic<int>& inside) : inside_(inside) {
    if (inside_.fetch_add(1) != 0) overlapping_calls.fetch_add(1);
  }
  ~OverlapGuard() { inside_.fetch_sub(1); }
  OverlapGuard(const OverlapGuard&) = delete;
  OverlapGuard& operator=(const OverlapGuard&) = delete;

 private:
  std::atomic<int>& inside_;
};

/// Three uncoupled oscillators x_i'' = -w_i^2 x_i, w_i = i w (i = 1, 2, 3), x(0) = 1, v(0) = 0;
/// exact x_i = cos(w_i t), v_i = -w_i sin(w_i t); energy sum (v_i^2 + w_i^2 x_i^2) / 2.
/// acceleration() and exact() write their result into a member buffer and read it back: two
/// threads on one instance would overwrite each other's intermediate values (and TSan reports
/// the race), which is what a user's allocation-free rhs with a mutable workspace looks like.
class ScratchOscillators final : public ordo::SecondOrderSystem, public ordo::ExactSolution {
 public:
  explicit ScratchOscillators(Real w) : w_{w, 2 * w, 3 * w}, scratch_(3), exact_scratch_(6) {}
  ordo::Index dofs() const override { return 3; }
  std::string_view name() const override { return "scratch-oscillators"; }
  void acceleration(Real, ordo::ConstVectorRef x, ordo::ConstVectorRef,
                    ordo::VectorRef a) const override {
    const OverlapGuard guard(inside_);
    for (int i = 0; i < 3; ++i) scratch_[i] = -w_[i] * w_[i] * x[i];
    a = scratch_;
  }
  bool acceleration_depends_on_velocity() const override { return false; }
  bool has_energy() const override { return true; }
  Real energy(Real, ordo::ConstVectorRef y) const override {
    Real e = 0;
    for (int i = 0; i < 3; ++i) e += 0.5 * (y[3 + i] * y[3 + i] + w_[i] * w_[i] * y[i] * y[i]);
    return e;
  }
  void exact(Real t, ordo::VectorRef y) const override {
    const OverlapGuard guard(inside_);
    for (int i = 0; i < 3; ++i) {
      exact_scratch_[i] = std::cos(w_[i] * t);
      exact_scratch_[3 + i] = -w_[i] * std::sin(w_[i] * t);
    }
    y = exact_scratch_;
  }

 private:
  Real w_[3];
  mutable Vector scratch_, exact_scratch_;
  mutable std::atomic<int> inside_{0};
};

ordo::Problem scratch_problem(Real w) {
  auto sys = std::make_shared<ScratchOscillators>(w);
  ordo::Problem p;
  p.name = "scratch-oscillators";
  p.y0 = Vector::Zero(6);
  p.y0.head(3).setOnes();
  p.t_end = 2;
  p.exact = sys;
  p.system = sys;
  p.params = {{"w", w}};
  p.rebuild = [w] { return scratch_problem(w); };
  return p;
}

// ------------------------------------------------------------- every number, bit for bit

/// Writes numbers exactly (hexadecimal floating point) and text as is.
class Print {
 public:
  Print() { out_ << std::hexfloat; }
  template <class T>
  Print& operator<<(const T& value) {
    out_ << value << ' ';
    return *this;
  }
  Print& operator<<(const Vector& v) {
    for (Real x : v) out_ << x << ' ';
    return *this << '|';
  }
  Print& operator<<(const ordo::ErrorMeasures& e) {
    return *this << e.max << e.wrms << e.max_times << e.position;
  }
  Print& operator<<(const ordo::IntegrationStats& s) {  // every counter; not wall_s
    return *this << s.steps << s.failed_steps << s.rhs_evals << s.jac_evals << s.lin_setups
                 << s.lin_solves << s.factorizations << s.lin_iters << s.lin_fallbacks
                 << s.matrix_nonzeros << s.factor_nonzeros;
  }
  template <class T>
  Print& operator<<(const std::optional<T>& v) {
    if (!v) return *this << "none";
    return *this << *v;
  }
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

std::string fingerprint(const ordo::ConvergenceResult& r) {
  Print p;
  p << r.problem << r.reference_description << r.t0 << r.t_end << r.error_floor
    << r.reference_accuracy << r.ill_conditioned;
  for (const auto& w : r.warnings) p << w;
  for (const auto& m : r.methods) {
    p << m.method << m.expected_order << m.observed_order << m.constant
      << ordo::to_string(m.verdict) << m.note << m.fitted_points << m.self_convergence_order
      << m.extrapolated;
    if (m.tolerance)
      p << m.tolerance->slope << m.tolerance->error_over_tol_max
        << m.tolerance->error_over_tol_median << m.tolerance->points
        << ordo::to_string(m.tolerance->verdict) << m.tolerance->note;
    for (const auto& q : m.points)  // everything but wall_s
      p << q.h << q.requested_h << q.tolerance << q.errors << q.error << q.steps << q.failed_steps
        << q.rhs_evals << q.energy_drift << q.energy_drift_max << q.tolerance_ratio << q.diverged
        << ordo::to_string(q.excluded.kind) << q.excluded.detail << q.local_slope;
  }
  for (std::size_t i = 0; i < r.reference_solution.times().size(); ++i)
    p << r.reference_solution.times()[i] << r.reference_solution.states()[i];
  return p.str();
}

std::string fingerprint(const ordo::WorkPrecisionResult& r) {
  Print p;  // the clock is injected: the times are reproducible too
  p << r.problem << r.reference_description << r.reference_accuracy << r.scale << r.target_error;
  for (const auto& m : r.methods) {
    p << m.method;
    for (const auto& [key, value] : m.settings) p << key << value;
    for (const auto& q : m.points) {
      p << q.h << q.rtol << q.atol << q.errors << q.error << q.median_s << q.min_s << q.max_s
        << q.steps << q.failed_steps << q.rhs_evals << q.jac_evals << q.lin_setups << q.lin_solves;
      for (double t : q.times_s) p << t;
    }
  }
  for (const auto& o : r.omitted) p << o.method << o.setting << o.reason << o.over_budget;
  for (const auto& ref : r.pareto) p << ref.method << ref.point;
  for (const auto& ref : r.cheapest) p << ref.method << ref.point;
  for (const auto& w : r.warnings) p << w;
  return p.str();
}

std::string fingerprint(const ordo::ProblemStability& s) {
  Print p;
  for (const auto& [key, value] : s.params) p << key << value;
  p << s.spectrum.estimator << s.spectrum.lambda_max << s.spectrum.omega_max
    << s.spectrum.damping_ratio << s.criterion.kind_name() << s.criterion.scale << s.criterion.e0
    << s.t_end << s.h_min;
  for (const auto& l : s.spectrum.eigenvalues) p << l.real() << l.imag();
  for (const auto& state : s.states)
    p << state.t << state.max_real_eigenvalue.real() << state.physics_grows << state.y;
  for (const auto& m : s.methods) {
    p << m.method << m.measured_h_max << m.predicted_h_max << m.ratio << m.unstable_for_every_h
      << m.measured_capped << m.runs << m.growth_h_max << m.growth_capped << m.growth_t
      << m.predicted_t << m.growth_trials;
    for (const auto& g : m.state_growth) p << g;
    if (m.work)
      p << m.work->stable << m.work->solver_failed << m.work->t << m.work->message << m.work->stats;
  }
  return p.str();
}

std::string fingerprint(const std::vector<ordo::ProblemStability>& all) {
  std::string s;
  for (const auto& one : all) s += fingerprint(one) + "\n";
  return s;
}

std::string fingerprint(const ordo::CrossoverResult& r) {
  std::string s;
  for (const auto& point : r.points) {
    s += fingerprint(point.study);
    for (const auto& a : point.answers)
      s += (a.cheapest ? a.cheapest->method + " " + a.cheapest->setting : std::string("-")) + ";";
  }
  for (const auto& line : r.lines) s += line.summary + "\n";
  return s;
}

constexpr int repeats = 20;  ///< runs with jobs 2, each compared with the jobs-1 run

/// The study with jobs 1, then `repeats` times with jobs 2: every result identical, and no call
/// ever overlapped another on one instance.
void check_jobs_do_not_matter(const std::function<std::string(int)>& run_study) {
  overlapping_calls = 0;
  const std::string serial = run_study(1);
  BOOST_TEST_REQUIRE(!serial.empty());
  for (int k = 0; k < repeats; ++k) {
    const std::string parallel = run_study(2);
    BOOST_TEST_REQUIRE(parallel == serial, "repeat " << k << " with jobs 2 differs");
  }
  BOOST_TEST(overlapping_calls.load() == 0);
}

/// A clock that advances by 1 ms per call: reproducible only if the timed runs, its only
/// callers, run one at a time in one order (an unsynchronised counter: TSan would see two
/// threads).
std::function<double()> counting_clock() {
  auto now = std::make_shared<double>(0);
  return [now] { return *now += 1e-3; };
}

bool names_jobs(const ordo::OptionError& e) { return e.field() == "jobs"; }

}  // namespace

BOOST_AUTO_TEST_SUITE(threads)

BOOST_AUTO_TEST_CASE(convergence_with_an_analytic_reference_does_not_depend_on_jobs) {
  const ordo::Problem problem = scratch_problem(1.0);
  check_jobs_do_not_matter([&](int jobs) {
    ordo::ConvergenceOptions o;
    o.methods = {"euler", "midpoint", "rk4", "verlet", "rk4-adaptive"};
    o.steps = {0.04, 0.02, 0.01, 0.005};
    o.tolerances = {1e-4, 1e-5, 1e-6};
    o.jobs = jobs;
    const ordo::ConvergenceResult r = ordo::run_convergence_study(problem, o);
    BOOST_TEST(r.methods[2].method == "rk4");  // and the numbers are right: order 4
    BOOST_TEST((r.methods[2].verdict == ordo::Verdict::pass));
    return fingerprint(r);
  });
}

BOOST_AUTO_TEST_CASE(convergence_with_a_sundials_reference_does_not_depend_on_jobs) {
  const ordo::Problem problem = scratch_problem(1.0);
  check_jobs_do_not_matter([&](int jobs) {
    ordo::ConvergenceOptions o;
    o.methods = {"rk4", "cvode-bdf"};
    o.steps = {0.04, 0.02, 0.01};
    o.tolerances = {1e-4, 1e-5, 1e-6};
    o.reference.kind = ordo::ReferenceKind::sundials;  // its two runs on two threads
    o.reference.rtol = 1e-10;
    o.jobs = jobs;
    return fingerprint(ordo::run_convergence_study(problem, o));
  });
}

// Grains: each worker's own GrainSystem (its cell list and contact workspace are mutable) and
// cvode-bdf's KLU following the contact pattern per thread; the exact solution as reference.
BOOST_AUTO_TEST_CASE(grain_collision_convergence_does_not_depend_on_jobs) {
  const ordo::Problem problem = ordo::make_problem("grain-collision");
  check_jobs_do_not_matter([&](int jobs) {
    ordo::ConvergenceOptions o;
    o.methods = {"rk4", "cvode-bdf"};
    o.steps = {2e-4, 1e-4, 5e-5};
    o.tolerances = {1e-5, 1e-6, 1e-7};
    o.method_options.linsol = ordo::LinearSolver::klu;
    o.jobs = jobs;
    return fingerprint(ordo::run_convergence_study(problem, o));
  });
}

BOOST_AUTO_TEST_CASE(richardson_local_errors_do_not_depend_on_jobs) {
  const ordo::Problem problem = scratch_problem(1.0);
  check_jobs_do_not_matter([&](int jobs) {
    ordo::ConvergenceOptions o;
    o.methods = {"midpoint", "rk4"};
    o.steps = {0.04, 0.02, 0.01};
    o.error = ordo::ErrorKind::local;
    o.reference.kind = ordo::ReferenceKind::richardson;
    o.jobs = jobs;
    return fingerprint(ordo::run_convergence_study(problem, o));
  });
}

BOOST_AUTO_TEST_CASE(work_precision_does_not_depend_on_jobs) {
  const ordo::Problem problem = scratch_problem(1.0);
  check_jobs_do_not_matter([&](int jobs) {
    ordo::WorkPrecisionOptions o;
    o.methods = {"rk4", "verlet", "cvode-bdf"};  // default steps: spectrum estimates in parallel
    o.tolerances = {1e-4, 1e-6};
    o.reference.kind = ordo::ReferenceKind::sundials;  // its two runs in parallel
    o.reference.rtol = 1e-10;
    o.repeat = 2;
    o.warmup = 1;
    o.isolate = false;
    o.clock = counting_clock();
    o.jobs = jobs;
    const ordo::WorkPrecisionResult r = ordo::run_work_precision(problem, o);
    // the clock is read twice per run, so every run takes 1 ms
    BOOST_TEST(r.methods[0].points.front().median_s == 1e-3, boost::test_tools::tolerance(1e-9));
    return fingerprint(r);
  });
}

BOOST_AUTO_TEST_CASE(stability_over_several_problems_does_not_depend_on_jobs) {
  const ordo::Problem a = scratch_problem(1.0), b = scratch_problem(4.0), c = scratch_problem(8.0);
  check_jobs_do_not_matter([&](int jobs) {
    ordo::StabilityOptions o;
    o.jobs = jobs;
    o.method_options.rtol = 1e-6;
    const auto r = ordo::study_stability({&a, &b, &c}, {"euler", "rk4", "verlet", "cvode-bdf"}, o);
    // verlet is stable for h w_max <= 2: on b, w_max = 3 * 4, so h_max = 1/6
    BOOST_TEST(*r[1].methods[2].predicted_h_max == 2.0 / 12.0, boost::test_tools::tolerance(1e-6));
    // measured by a 10x growth within t_end = 2 (a dozen steps): just above the limit the
    // growth is slow, so the measured limit lies a few percent above the predicted one
    BOOST_TEST(*r[1].methods[2].measured_h_max >= 2.0 / 12.0);
    BOOST_TEST(*r[1].methods[2].measured_h_max <= 1.05 * 2.0 / 12.0);
    return fingerprint(r);
  });
}

BOOST_AUTO_TEST_CASE(crossover_does_not_depend_on_jobs) {
  check_jobs_do_not_matter([&](int jobs) {
    ordo::CrossoverOptions o;
    o.sweeps = {ordo::parse_sweep("k=1:100:3")};
    o.study.methods = {"rk4", "cvode-bdf"};
    o.study.tolerances = {1e-4, 1e-6};
    o.study.repeat = 1;
    o.study.warmup = 0;
    o.study.isolate = false;
    o.study.clock = counting_clock();
    o.study.jobs = jobs;
    o.target_errors = {1e-4};
    return fingerprint(ordo::run_crossover("harmonic", {}, o));
  });
}

BOOST_AUTO_TEST_CASE(more_than_one_job_needs_rebuild) {
  ordo::Problem problem = scratch_problem(1.0);
  problem.rebuild = nullptr;
  ordo::ConvergenceOptions c;
  c.methods = {"rk4"};
  c.steps = {0.1, 0.05};
  c.jobs = 2;
  BOOST_CHECK_EXCEPTION(ordo::run_convergence_study(problem, c), ordo::OptionError, names_jobs);
  c.jobs = 1;
  BOOST_CHECK_NO_THROW(ordo::run_convergence_study(problem, c));
  ordo::WorkPrecisionOptions w;
  w.methods = {"rk4"};
  w.steps = {0.1};
  w.jobs = 2;
  BOOST_CHECK_EXCEPTION(ordo::run_work_precision(problem, w), ordo::OptionError, names_jobs);
  ordo::StabilityOptions s;
  s.jobs = 2;
  BOOST_CHECK_EXCEPTION(ordo::study_stability(problem, {"rk4"}, s), ordo::OptionError, names_jobs);
  ordo::ReferenceOptions r;
  r.kind = ordo::ReferenceKind::sundials;
  BOOST_CHECK_EXCEPTION(ordo::sundials_reference(problem, r, {1.0}, true), ordo::OptionError,
                        names_jobs);
}

BOOST_AUTO_TEST_CASE(built_in_and_scene_problems_rebuild_to_identical_independent_instances) {
  std::vector<ordo::Problem> problems;
  for (const std::string& name : ordo::problem_names()) {
    ordo::ParamMap params;  // small scenes; a parameter off its default where there is one
    if (name == "cloth" || name == "membrane" || name == "rope") params = {{"N", "4"}};
    if (name == "softbody") params = {{"N", "2"}};
    if (name == "sph-column" || name == "dam-break") params = {{"n", "6"}};
    if (name == "harmonic") params = {{"k", "3"}};
    problems.push_back(ordo::make_problem(name, params));
  }
  ordo::Scene scene;  // a spring pendulum: one pinned and one free particle
  scene.particles.resize(2);
  scene.particles[0].pinned = true;
  scene.particles[1].position.x() = 1;
  scene.particles[1].velocity.y() = 0.5;
  scene.particles[1].mass = 2;
  scene.springs = {{0, 1, 50.0, 1.0, 0.1}};
  problems.push_back(ordo::make_scene_problem("pendulum", scene, 3.0));
  const std::string file = (std::filesystem::temp_directory_path() /
                            ("ordo_threads_" + std::to_string(::getpid()) + ".toml"))
                               .string();
  {
    std::ofstream out(file);
    out << "name = \"file-pendulum\"\nt_end = 0.5\ndrag = 0.02\n"
           "[[particle]]\nposition = [0.0, 0.0, 0.0]\nmass = 1.0\npinned = true\n"
           "[[particle]]\nposition = [0.5, 0.0, 0.0]\nmass = 0.1\n"
           "[[spring]]\na = 0\nb = 1\nk = 100.0\n";
  }
  problems.push_back(ordo::load_scene_file(file));
  std::filesystem::remove(file);
  BOOST_TEST(problems.back().params.at("drag") == 0.02);
  for (const ordo::Problem& p : problems) {
    BOOST_TEST_CONTEXT(p.name) {
      BOOST_TEST_REQUIRE(static_cast<bool>(p.rebuild));
      const ordo::Problem q = p.rebuild();
      BOOST_TEST((q.system != p.system));
      BOOST_TEST((q.exact == nullptr) == (p.exact == nullptr));
      if (p.exact) BOOST_TEST((q.exact != p.exact));
      BOOST_TEST(q.name == p.name);
      BOOST_TEST(q.t0 == p.t0);
      BOOST_TEST(q.t_end == p.t_end);
      BOOST_TEST((q.measure == p.measure));
      BOOST_TEST((q.params == p.params));
      BOOST_TEST_REQUIRE(q.y0.size() == p.y0.size());
      BOOST_TEST((q.y0 == p.y0));
      Vector f(p.y0.size()), g(p.y0.size());
      const Vector y = p.y0 + Vector::LinSpaced(p.y0.size(), 0.1, 0.3);
      p.system->rhs(0.2, y, f);
      q.system->rhs(0.2, y, g);
      BOOST_TEST((f == g));  // bit for bit
      BOOST_TEST(static_cast<bool>(q.rebuild));
    }
  }
}

BOOST_AUTO_TEST_SUITE_END()
