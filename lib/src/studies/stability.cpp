// SPDX-License-Identifier: BSD-3-Clause
// Stability stress tests: stability regions along rays, predicted limits on an estimated
// spectrum, the growth criterion, and the bracketing/bisection search for the measured limit.
#include "ordo/studies/stability.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>

#include <Eigen/Eigenvalues>

#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"
#include "ordo/integrate/run.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/scenes/mass_spring.hpp"
#include "studies/study_setup.hpp"
#include "studies/worker_pool.hpp"

namespace ordo {
namespace {

constexpr Real eps = std::numeric_limits<Real>::epsilon();
constexpr Real inf = std::numeric_limits<Real>::infinity();

/// The first exit of stable(s) from s = 0+: a grid finds the first unstable point, bisection
/// the boundary before it.
template <class Stable>
Real first_exit(const Stable& stable, Real s_cap) {
  const Real geometric = std::pow(10.0, 1.0 / 20);
  Real prev = 0, s = 1e-9;
  bool exit_found = false;
  while (s <= s_cap) {
    if (!stable(s)) {
      exit_found = true;
      break;
    }
    prev = s;
    s = s < 1e-2 ? s * geometric : s + std::max(1e-3, 1e-3 * s);
  }
  if (!exit_found) return inf;
  Real lo = prev, hi = s;
  for (int i = 0; i < 80 && hi - lo > 4 * eps * hi; ++i) {
    const Real mid = (lo + hi) / 2;
    (stable(mid) ? lo : hi) = mid;
  }
  return lo < stability_interval_floor ? 0.0 : lo;
}

/// Energy scale of a scene: KE0 + SE0 + M |g| D.
Real scene_energy_scale(const MassSpringSystem& sys, ConstVectorRef y0) {
  const Scene& scene = sys.scene();
  const Eigen::Matrix3Xd x = sys.all_positions(y0);
  const Index nf = sys.free_count();
  const auto v = y0.tail(3 * nf);
  Real kinetic = 0, mass = 0;
  for (Index i = 0; i < nf; ++i) {
    const Real m = scene.particles[static_cast<std::size_t>(sys.free_particles()[i])].mass;
    kinetic += 0.5 * m * v.segment<3>(3 * i).squaredNorm();
    mass += m;
  }
  Real spring = 0;
  for (const Spring& s : scene.springs) {
    const Real stretch = (x.col(s.b) - x.col(s.a)).norm() - s.rest;
    spring += 0.5 * s.k * stretch * stretch;
  }
  const Real diameter = x.cols() ? (x.rowwise().maxCoeff() - x.rowwise().minCoeff()).norm() : 0;
  return kinetic + spring + mass * scene.gravity.norm() * diameter;
}

/// Judges every step of a run against the criterion.
class CriterionObserver final : public Observer {
 public:
  CriterionObserver(const OdeSystem& sys, const StabilityCriterion& c) : sys_(sys), c_(c) {}
  bool observe(std::int64_t step, Real t, const Vector& y) override {
    if (step == 0) return true;
    const Real value = c_.kind == StabilityCriterion::Kind::energy ? sys_.energy(t, y) : y.norm();
    if (value <= c_.bound()) return true;  // NaN fails too
    message_ = std::string(c_.kind == StabilityCriterion::Kind::energy ? "energy" : "|y|") + " " +
               format_number(value, 6) + " exceeds the bound " + format_number(c_.bound(), 6) +
               " at t = " + format_number(t, 6) + ", step " + std::to_string(step);
    t_ = t;
    return false;
  }
  const std::string& message() const { return message_; }
  Real t() const { return t_; }

 private:
  const OdeSystem& sys_;
  const StabilityCriterion& c_;
  std::string message_;
  Real t_ = 0;
};

}  // namespace

bool dahlquist_stable(const Stepper& method, std::complex<Real> z) {
  const std::complex<Real> w = method.stability_increment(z);
  const Real d = 2 * w.real() + std::norm(w);
  return d <= 16 * eps * (2 * std::abs(w.real()) + std::norm(w));  // false for NaN
}

bool oscillator_stable(const Stepper& method, Real hw, Real zeta) {
  const Eigen::Matrix2d e = method.oscillator_increment(hw, zeta);
  const Real tr = e.trace();
  const Real p = e(0, 0) * e(1, 1), q = e(0, 1) * e(1, 0);
  const Real det = p - q;
  const Real tol = 16 * eps * (std::abs(e(0, 0)) + std::abs(e(1, 1)) + std::abs(p) + std::abs(q));
  return tr + det <= tol && tr + det >= -2 - tol && det >= -tol && 4 + 2 * tr + det >= -tol;
}

Real ray_limit(const Stepper& method, std::complex<Real> direction, Real tolerance) {
  const std::complex<Real> u = direction / std::abs(direction);
  const Real s_cap = 8.0 * method.stages() * method.stages() + 8;
  if (tolerance <= 0)
    return first_exit([&](Real s) { return dahlquist_stable(method, s * u); }, s_cap);
  return first_exit(
      [&](Real s) {
        const Real flow = std::max<Real>(1, std::exp(s * u.real()));
        return std::abs(method.stability_function(s * u)) <= flow * (1 + tolerance);
      },
      s_cap);
}

Real oscillator_limit(const Stepper& method, Real zeta, Real tolerance) {
  if (tolerance <= 0)
    return first_exit([&](Real s) { return oscillator_stable(method, s, zeta); }, 100.0);
  return first_exit(
      [&](Real s) {
        const Eigen::Matrix2d m = method.amplification_matrix(s, zeta);
        return Eigen::EigenSolver<Eigen::Matrix2d>(m, false).eigenvalues().cwiseAbs().maxCoeff() <=
               1 + tolerance;
      },
      100.0);
}

PredictedLimit predict_h_max(const Stepper& method, const Spectrum& spectrum) {
  PredictedLimit p;
  Real best = inf;
  if (method.stability_model() == Stepper::StabilityModel::dahlquist) {
    p.applicable = true;
    for (const auto& l : spectrum.eigenvalues) {
      const Real a = std::abs(l);
      if (!(a > 0) || l.real() > 0) continue;
      const Real h = ray_limit(method, l) / a;
      if (h < best) {
        best = h;
        p.limiting_eigenvalue = l;
      }
    }
  } else if (method.stability_model() == Stepper::StabilityModel::oscillator &&
             !spectrum.modes.empty()) {
    p.applicable = true;
    std::map<Real, Real> limit_of_zeta;  // many modes share a damping ratio
    for (const auto& mode : spectrum.modes) {
      if (!(mode.kappa < 0) || mode.gamma > 0) continue;
      const Real w = std::sqrt(-mode.kappa);
      const Real zeta = -mode.gamma / (2 * w);
      auto it = limit_of_zeta.find(zeta);
      if (it == limit_of_zeta.end())
        it = limit_of_zeta.emplace(zeta, oscillator_limit(method, zeta)).first;
      const Real h = it->second / w;
      if (h < best) {
        best = h;
        p.limiting_eigenvalue = {-zeta * w, w * std::sqrt(std::max<Real>(0, 1 - zeta * zeta))};
      }
    }
  }
  if (best == 0) {
    p.unstable_for_every_h = true;
  } else if (std::isfinite(best)) {
    p.h_max = best;
  }
  return p;
}

Real StabilityCriterion::bound() const {
  return kind == Kind::energy ? e0 + growth * scale : growth * scale;
}

std::string StabilityCriterion::kind_name() const {
  return kind == Kind::energy ? "energy" : "norm";
}

StabilityCriterion make_criterion(const Problem& problem, Real growth, Real t_end) {
  StabilityCriterion c;
  c.growth = growth;
  const OdeSystem& sys = *problem.system;
  if (const auto* scene = dynamic_cast<const MassSpringSystem*>(&sys)) {
    c.kind = StabilityCriterion::Kind::energy;
    c.e0 = sys.energy(problem.t0, problem.y0);
    c.scale = scene_energy_scale(*scene, problem.y0);
    if (!(c.scale > 0)) c.scale = 1;
    return c;
  }
  c.kind = StabilityCriterion::Kind::norm;
  c.scale = problem.y0.norm();
  if (problem.exact) {
    Vector y(sys.size());
    constexpr int samples = 2000;
    for (int i = 0; i <= samples; ++i) {
      const Real t = problem.t0 + (t_end - problem.t0) * i / samples;
      problem.exact->exact(t, y);
      c.scale = std::max(c.scale, y.norm());
    }
  }
  if (!(c.scale > 0)) c.scale = 1;
  return c;
}

TrialRun run_trial(const Problem& problem, const std::string& method,
                   const IntegratorOptions& options, const StabilityCriterion& criterion,
                   Real t_end) {
  TrialRun trial;
  const std::unique_ptr<Integrator> integrator = make_integrator(method, options);
  integrator->init(*problem.system, problem.t0, problem.y0);
  CriterionObserver observer(*problem.system, criterion);
  RunOptions run_options;
  run_options.divergence_factor = inf;  // only non-finite states; the observer does the bound
  RunResult result;
  try {
    result = run_to(*integrator, t_end, &observer, run_options);
    trial.t = result.t;
  } catch (const SolverError& e) {
    trial.solver_failed = true;
    trial.message = e.what();
    trial.t = integrator->time();
  }
  trial.stats = integrator->stats();
  if (trial.solver_failed) return trial;
  if (result.diverged) {
    trial.message = result.message;
  } else if (result.stopped_by_observer) {
    trial.message = observer.message();
    trial.t = observer.t();
  } else {
    trial.stable = true;
  }
  return trial;
}

MeasuredLimit search_h_max(const std::function<bool(Real)>& is_stable, Real h_start, Real h_min,
                           Real h_cap, const MeasureOptions& options) {
  constexpr int fine_expansions = 4;  // 1.25^4 = 2.4: the first boundary is rarely further
  MeasuredLimit m;
  auto stable = [&](Real h) {
    ++m.runs;
    return is_stable(h);
  };
  Real h = h_start > 0 ? h_start : h_cap / 1000;
  h = std::clamp(h, h_min, h_cap);
  Real lo = 0, hi = 0;
  if (stable(h)) {
    lo = h;
    // Up from h_start (usually the prediction) in steps of 1.25 first, then 2: a method whose
    // stable set is not one interval (compositions such as yoshida6 have bands of instability
    // past their first boundary and stable steps beyond them) would otherwise be bracketed
    // across a band, and bisection would find a later boundary instead of the first.
    for (int expansions = 0; hi == 0; ++expansions) {
      if (lo >= h_cap) {
        m.capped = true;
        m.h_max = lo;
        return m;
      }
      if (m.runs >= options.max_runs) break;
      h = std::min((expansions < fine_expansions ? 1.25 : 2.0) * lo, h_cap);
      (stable(h) ? lo : hi) = h;
    }
  } else {
    hi = h;
    while (lo == 0) {
      if (hi <= h_min || m.runs >= options.max_runs) {
        m.h_unstable = hi;
        return m;  // unstable down to the smallest step tried
      }
      h = std::max(hi / 2, h_min);
      (stable(h) ? lo : hi) = h;
    }
  }
  while (hi > 0 && hi / lo - 1 > options.rel_tol && m.runs < options.max_runs) {
    const Real mid = std::sqrt(lo * hi);
    (stable(mid) ? lo : hi) = mid;
  }
  m.h_max = lo;
  m.h_unstable = hi;
  return m;
}

MeasuredLimit measure_h_max(const Problem& problem, const std::string& method,
                            const StabilityCriterion& criterion, Real t_end,
                            const MeasureOptions& options, Real h_start,
                            const IntegratorOptions& method_options) {
  const Real span = t_end - problem.t0;
  const Real h_min = span / static_cast<Real>(std::max<std::int64_t>(1, options.max_steps));
  return search_h_max(
      [&](Real h) {
        IntegratorOptions o = method_options;
        o.h = h;
        return run_trial(problem, method, o, criterion, t_end).stable;
      },
      h_start, h_min, span, options);
}

namespace {

/// A problem's study before its methods: the interval, the criterion and the spectrum.
ProblemStability stability_setup(const Problem& problem, const StabilityOptions& options) {
  ProblemStability out;
  out.params = problem.params;
  out.t_end = detail::study_t_end(problem, options.t_end);
  out.h_min = (out.t_end - problem.t0) /
              static_cast<Real>(std::max<std::int64_t>(1, options.measure.max_steps));
  out.criterion = make_criterion(problem, options.growth, out.t_end);
  out.states = trajectory_states(problem, out.t_end, options.spectrum);
  out.spectrum = out.states.front().spectrum;
  return out;
}

/// The predicted and growth limits of a fixed-step method at every trajectory state, and their
/// minima with the times that set them.
void trajectory_limits(const Problem& problem, const MethodInfo& info, const Stepper& stepper,
                       const ProblemStability& setup, const StabilityOptions& options,
                       MethodStability& r) {
  const IntegratorOptions method_options = options_for(info, options.method_options);
  bool growth_unbounded = true, amplified_always = false;
  for (const TrajectoryState& state : setup.states) {
    const PredictedLimit p = predict_h_max(stepper, state.spectrum);
    r.state_predicted.push_back(p.h_max);
    r.unstable_for_every_h = r.unstable_for_every_h || p.unstable_for_every_h;
    if (p.h_max && (!r.predicted_h_max || *p.h_max < *r.predicted_h_max)) {
      r.predicted_h_max = p.h_max;
      r.predicted_t = state.t;
    }
    const GrowthLimit g =
        growth_h_max(*problem.system, state, info.name, method_options, p.h_max.value_or(0),
                     setup.h_min, setup.t_end - problem.t0, options.measure);
    r.state_growth.push_back(g.h_max);
    r.growth_trials += g.trials;
    if (!g.capped) growth_unbounded = false;
    if (amplified_always) continue;
    if (!g.h_max) {  // amplified down to h_min: the method's growth limit is null
      amplified_always = true;
      r.growth_h_max.reset();
      r.growth_t = state.t;
    } else if (!r.growth_h_max || *g.h_max < *r.growth_h_max) {
      r.growth_h_max = g.h_max;
      r.growth_t = state.t;
    }
  }
  r.growth_capped = growth_unbounded;
  if (r.unstable_for_every_h) {
    r.predicted_h_max.reset();
    r.predicted_t.reset();
  }
}

/// One method on a problem: measured and predicted (fixed step), or its one run.
MethodStability method_stability(const Problem& problem, const MethodInfo& info,
                                 const ProblemStability& setup, const StabilityOptions& options) {
  const IntegratorOptions method_options = options_for(info, options.method_options);
  MethodStability r;
  r.method = info.name;
  r.adaptive = info.adaptive;
  if (!info.adaptive && info.provider == Provider::ordo) {
    const std::unique_ptr<Stepper> stepper = make_stepper(info.name, method_options);
    trajectory_limits(problem, info, *stepper, setup, options, r);
    const MeasuredLimit m =
        measure_h_max(problem, info.name, setup.criterion, setup.t_end, options.measure,
                      r.predicted_h_max.value_or(0), method_options);
    r.measured_h_max = m.h_max;
    r.measured_capped = m.capped;
    r.runs = m.runs;
    if (r.measured_h_max && r.predicted_h_max) r.ratio = *r.measured_h_max / *r.predicted_h_max;
  } else {
    r.work = run_trial(problem, info.name, method_options, setup.criterion, setup.t_end);
    r.runs = 1;
  }
  return r;
}

}  // namespace

std::vector<ProblemStability> study_stability(const std::vector<const Problem*>& problems,
                                              const std::vector<std::string>& methods,
                                              const StabilityOptions& options) {
  if (methods.empty()) throw OptionError("methods", "no method given");
  if (options.jobs < 1 || options.jobs > 256)
    throw OptionError("jobs", "must be an integer in [1, 256]");
  std::vector<const MethodInfo*> infos;
  for (const Problem* problem : problems) {
    detail::require_rebuild(*problem, options.jobs);
    infos = study_methods(methods, *problem->system, options.method_options);
  }
  const std::size_t n_methods = infos.size(), tasks = problems.size() * n_methods;
  const std::size_t workers = detail::worker_count(options.jobs, tasks);
  const auto instances = detail::worker_instances(problems, workers);
  std::vector<ProblemStability> out(problems.size());
  detail::for_each_task(problems.size(), workers, [&](std::size_t i, std::size_t w) {
    out[i] = stability_setup(instances[w][i], options);
    out[i].methods.resize(n_methods);
  });
  detail::for_each_task(tasks, workers, [&](std::size_t task, std::size_t w) {
    const std::size_t i = task / n_methods, m = task % n_methods;
    out[i].methods[m] = method_stability(instances[w][i], *infos[m], out[i], options);
  });
  return out;
}

ProblemStability study_stability(const Problem& problem, const std::vector<std::string>& methods,
                                 const StabilityOptions& options) {
  return std::move(
      study_stability(std::vector<const Problem*>{&problem}, methods, options).front());
}

}  // namespace ordo
