// SPDX-License-Identifier: BSD-3-Clause
// Reference solutions: exact, SUNDIALS (checked at 10x the tolerance), stored states, and
// Richardson extrapolation.
#include "ordo/studies/reference_solution.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>

#include "ordo/core/errors.hpp"
#include "ordo/core/format.hpp"
#include "ordo/methods/registry.hpp"
#include "studies/reference_detail.hpp"
#include "studies/study_setup.hpp"
#include "studies/worker_pool.hpp"

namespace ordo {

std::string_view to_string(ReferenceKind kind) {
  switch (kind) {
    case ReferenceKind::analytic:
      return "analytic";
    case ReferenceKind::precise:
      return "precise";
    case ReferenceKind::sundials:
      return "sundials";
    case ReferenceKind::richardson:
      return "richardson";
    case ReferenceKind::file:
      return "file";
  }
  return "unknown";
}

void ReferenceOptions::validate() const {
  if (kind == ReferenceKind::sundials || kind == ReferenceKind::precise) {
    const auto& all = methods();
    const auto info =
        std::find_if(all.begin(), all.end(), [&](const MethodInfo& m) { return m.name == method; });
    if (info == all.end()) throw OptionError("reference.method", "unknown method '" + method + "'");
    if (!info->adaptive)
      throw OptionError("reference.method",
                        method + " is a fixed-step method; give an adaptive one");
  }
  if (!(std::isfinite(rtol) && rtol > 0)) throw OptionError("reference.rtol", "must be > 0");
  if (!(std::isfinite(atol) && atol >= 0)) throw OptionError("reference.atol", "must be >= 0");
  if (!std::isnan(file_error) && !(std::isfinite(file_error) && file_error >= 0))
    throw OptionError("reference.file_error", "must be >= 0");
}

bool ReferenceOptions::is_valid(std::string* why) const {
  return detail::valid_by_validate(*this, why);
}

Real ReferenceOptions::scaled_atol(ConstVectorRef y0) const {
  if (atol > 0) return atol;
  const Real scale = y0.size() ? std::max(Real(1), y0.cwiseAbs().maxCoeff()) : Real(1);
  return 1e-2 * rtol * scale;
}

ReferenceSolution ReferenceSolution::analytic(const Problem& problem) {
  if (!problem.exact)
    throw OptionError("reference",
                      "analytic needs an exact solution; problem '" + problem.name + "' has none");
  ReferenceSolution r;
  r.kind_ = ReferenceKind::analytic;
  r.description_ = "exact solution";
  r.exact_ = problem.exact;
  r.accuracy_.max = r.accuracy_.wrms = r.accuracy_.max_times = 0;
  r.accuracy_.scd = std::numeric_limits<Real>::infinity();
  if (problem.measure == ErrorMeasure::particle_position) r.accuracy_.position = 0;
  return r;
}

ReferenceSolution ReferenceSolution::from_states(ReferenceKind kind, std::string description,
                                                 std::vector<Real> times,
                                                 std::vector<Vector> states) {
  if (times.size() != states.size())
    throw std::invalid_argument("reference: times and states differ in number");
  for (const auto& s : states)
    if (s.size() != states.front().size())
      throw std::invalid_argument("reference: states of different sizes");
  std::vector<std::size_t> order(times.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return times[a] < times[b]; });
  ReferenceSolution r;
  r.kind_ = kind;
  r.description_ = std::move(description);
  for (std::size_t i : order) {
    r.times_.push_back(times[i]);
    r.states_.push_back(std::move(states[i]));
  }
  const Real span = r.times_.empty() ? 1 : std::max(std::abs(r.times_.back()), Real(1));
  r.match_tol_ = 1e-9 * span;
  return r;
}

const Vector* ReferenceSolution::find(Real t) const {
  if (times_.empty()) return nullptr;
  auto it = std::lower_bound(times_.begin(), times_.end(), t - match_tol_);
  if (it == times_.end() || std::abs(*it - t) > match_tol_) return nullptr;
  // the closest stored time within the tolerance
  auto best = it;
  for (auto j = it; j != times_.end() && *j <= t + match_tol_; ++j)
    if (std::abs(*j - t) < std::abs(*best - t)) best = j;
  return &states_[static_cast<std::size_t>(best - times_.begin())];
}

bool ReferenceSolution::has(Real t) const { return exact_ || find(t); }

bool ReferenceSolution::state(Real t, VectorRef y) const {
  if (exact_) {
    exact_->exact(t, y);
    return true;
  }
  const Vector* s = find(t);
  if (!s) return false;
  y = *s;
  return true;
}

ReferenceSolution ReferenceSolution::materialized(const std::vector<Real>& times,
                                                  Index size) const {
  if (!exact_) return *this;
  std::vector<Vector> states;
  for (Real t : times) {
    Vector y(size);
    exact_->exact(t, y);
    states.push_back(std::move(y));
  }
  ReferenceSolution r = from_states(kind_, description_, times, std::move(states));
  r.accuracy_ = accuracy_;
  return r;
}

namespace detail {

std::vector<Real> clean_times(std::vector<Real> times, Real t0, Real t_end) {
  times.push_back(t_end);
  std::sort(times.begin(), times.end());
  const Real tol = 1e-12 * std::max(std::abs(t_end), Real(1));
  std::vector<Real> out;
  for (Real t : times) {
    if (!(t > t0) || t > t_end + tol) continue;
    if (!out.empty() && t - out.back() <= tol) continue;
    out.push_back(std::min(t, t_end));
  }
  return out;
}

Vector perturbed(ConstVectorRef y0, Real rel, Real abs) {
  Vector y = y0;
  for (Index i = 0; i < y.size(); ++i) {
    const Real u = 2 * (std::sin(12.9898 * static_cast<Real>(i + 1)) * 43758.5453 -
                        std::floor(std::sin(12.9898 * static_cast<Real>(i + 1)) * 43758.5453)) -
                   1;
    y[i] += u * std::max(rel * std::abs(y0[i]), abs);
  }
  return y;
}

ErrorMeasures run_differences(const Problem& problem, const std::vector<Vector>& check,
                              const std::vector<Vector>& run, ConstVectorRef floors) {
  ErrorMeasures d = final_errors(problem, check.back(), run.back(), floors);
  d.max_times = 0;
  for (std::size_t i = 0; i < run.size(); ++i)
    d.max_times = std::max(d.max_times, measure_error(problem, check[i], run[i]));
  return d;
}

}  // namespace detail

namespace {

std::vector<Vector> run_reference(const Problem& problem, const std::string& method,
                                  IntegratorOptions options, const std::vector<Real>& times,
                                  bool perturb) {
  std::vector<Vector> states;
  states.reserve(times.size());
  try {
    const auto integrator = make_integrator(method, options);
    integrator->init(
        *problem.system, problem.t0,
        perturb ? detail::perturbed(problem.y0, options.rtol, options.atol) : problem.y0);
    for (Real t : times) {
      integrator->advance_to(t);
      if (!integrator->state().allFinite())
        throw SolverError("the state became non-finite at t = " + format_number(t, 6));
      states.push_back(integrator->state());
    }
  } catch (const SolverError& e) {
    throw SolverError("reference run (" + method + ", rtol " + format_number(options.rtol, 6) +
                      ") failed: " + e.what());
  }
  return states;
}

}  // namespace

ReferenceSolution sundials_reference(const Problem& problem, const ReferenceOptions& options,
                                     std::vector<Real> times, bool parallel) {
  ReferenceOptions checked = options;
  checked.kind = ReferenceKind::sundials;
  checked.validate();
  const MethodInfo& info = method_info(options.method);
  if (info.needs_split && !problem.system->has_split())
    throw OptionError("reference.method",
                      info.name + " needs a split of f; " + problem.name + " has none");
  times = detail::clean_times(std::move(times), problem.t0, problem.t_end);

  IntegratorOptions tight;
  tight.rtol = options.rtol;
  tight.atol = options.scaled_atol(problem.y0);
  tight.linsol = options.linsol;
  IntegratorOptions loose = tight;
  loose.rtol *= 10;
  loose.atol *= 10;

  // Task 0 the tight run, task 1 the loose one; in parallel each on its own problem instance.
  const std::size_t workers = parallel ? 2 : 1;
  const std::vector<Problem> instances = detail::worker_instances(problem, workers);
  std::vector<Vector> tight_states, loose_states;
  detail::for_each_task(2, workers, [&](std::size_t task, std::size_t worker) {
    const Problem& p = instances[worker];
    if (task == 0)
      tight_states = run_reference(p, options.method, tight, times, false);
    else
      loose_states = run_reference(p, options.method, loose, times, true);
  });

  const ErrorMeasures accuracy =
      detail::run_differences(problem, loose_states, tight_states, options.error_floors);

  std::string description = options.method + " rtol " + format_number(tight.rtol, 6) + " atol " +
                            format_number(tight.atol, 6) + " (checked against rtol " +
                            format_number(loose.rtol, 6) + " from a perturbed y0)";
  ReferenceSolution r = ReferenceSolution::from_states(
      ReferenceKind::sundials, std::move(description), std::move(times), std::move(tight_states));
  r.set_accuracy(accuracy);
  return r;
}

Real richardson_order(Real h0, Real h1, Real h2, Real d01, Real d12) {
  if (!(d01 > 0) || !(d12 > 0) || !std::isfinite(d01) || !std::isfinite(d12)) return NAN;
  if (!(h0 > h1 && h1 > h2 && h2 > 0)) return NAN;
  const Real target = std::log(d01 / d12);
  // g(p) = log((h0^p - h1^p) / (h1^p - h2^p)), increasing in p; scaled by h1 to avoid
  // under/overflow
  auto g = [&](Real p) {
    const Real a = std::pow(h0 / h1, p), c = std::pow(h2 / h1, p);
    return std::log((a - 1) / (1 - c));
  };
  Real lo = 1e-6, hi = 30;
  if (target <= g(lo) || target >= g(hi)) return NAN;
  for (int i = 0; i < 200 && hi - lo > 1e-13; ++i) {
    const Real mid = 0.5 * (lo + hi);
    (g(mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Vector richardson_extrapolate(ConstVectorRef y_coarse, ConstVectorRef y_fine, Real h_coarse,
                              Real h_fine, Real p) {
  const Real factor = std::pow(h_coarse / h_fine, p) - 1;
  return y_fine + (y_fine - y_coarse) / factor;
}

namespace {

/// FNV-1a over the bytes of the values: a hash of their exact bits.
std::uint64_t bits_hash(const Real* values, std::size_t count) {
  std::uint64_t h = 14695981039346656037ull;
  const auto* bytes = reinterpret_cast<const unsigned char*>(values);
  for (std::size_t i = 0; i < count * sizeof(Real); ++i) h = (h ^ bytes[i]) * 1099511628211ull;
  return h;
}

}  // namespace

std::string reference_key(const Problem& problem, const ReferenceOptions& options,
                          const std::vector<Real>& times) {
  const auto g = [](Real x) { return format_number(x, 17); };
  std::string key = "problem=" + problem.name + ";params=";
  for (const auto& [name, value] : problem.params) key += name + "=" + g(value) + ",";
  key += ";size=" + std::to_string(problem.y0.size()) + ";t0=" + g(problem.t0) +
         ";t_end=" + g(problem.t_end) +
         ";y0=" + std::to_string(bits_hash(problem.y0.data(), problem.y0.size())) +
         ";times=" + std::to_string(times.size()) + ":" +
         std::to_string(bits_hash(times.data(), times.size())) +
         ";kind=" + std::string(to_string(options.kind)) + ";method=" + options.method +
         ";rtol=" + g(options.rtol) + ";atol=" + g(options.atol) +
         ";linsol=" + std::string(to_string(options.linsol)) + ";floors=" +
         std::to_string(bits_hash(options.error_floors.data(), options.error_floors.size()));
  return key;
}

}  // namespace ordo
