// SPDX-License-Identifier: BSD-3-Clause
// "An explicit run allocates no Jacobian", shown two ways on membrane N=128 (98 304 unknowns):
// every explicit method of the registry runs a few steps on a system that counts calls of
// jacobian_pattern() and jacobian() (must stay 0), and the peak resident memory (getrusage
// maxrss) after all explicit runs is compared with its growth in one cvode-bdf + klu run, which
// does build the Jacobian. Exits non-zero if an explicit method touched the Jacobian or grew the
// peak by more than its workspace (the most stages' derivatives and 8 state vectors) and a quarter
// of the Jacobian's size. Prints a small table.
#include <sys/resource.h>
#include <algorithm>

#include <cstdio>
#include <string>

#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"

namespace {

using namespace ordo;

/// Forwards everything to a system and counts the Jacobian requests.
class JacobianSpy final : public OdeSystem {
 public:
  explicit JacobianSpy(const OdeSystem& sys) : sys_(sys) {}
  Index size() const override { return sys_.size(); }
  void rhs(Real t, ConstVectorRef y, VectorRef ydot) const override { sys_.rhs(t, y, ydot); }
  std::string_view name() const override { return sys_.name(); }
  bool has_jacobian() const override { return sys_.has_jacobian(); }
  void jacobian_pattern(SparseMatrix& J) const override {
    ++pattern_calls_;
    sys_.jacobian_pattern(J);
  }
  void jacobian(Real t, ConstVectorRef y, SparseMatrix& J) const override {
    ++jacobian_calls_;
    sys_.jacobian(t, y, J);
  }
  bool has_split() const override { return sys_.has_split(); }
  void rhs_explicit(Real t, ConstVectorRef y, VectorRef f) const override {
    sys_.rhs_explicit(t, y, f);
  }
  void rhs_implicit(Real t, ConstVectorRef y, VectorRef f) const override {
    sys_.rhs_implicit(t, y, f);
  }
  void implicit_jacobian(Real t, ConstVectorRef y, SparseMatrix& J) const override {
    ++jacobian_calls_;
    sys_.implicit_jacobian(t, y, J);
  }
  bool is_second_order() const override { return sys_.is_second_order(); }
  void acceleration(Real t, ConstVectorRef x, ConstVectorRef v, VectorRef a) const override {
    sys_.acceleration(t, x, v, a);
  }
  bool acceleration_depends_on_velocity() const override {
    return sys_.acceleration_depends_on_velocity();
  }
  bool has_energy() const override { return sys_.has_energy(); }
  Real energy(Real t, ConstVectorRef y) const override { return sys_.energy(t, y); }

  long pattern_calls() const { return pattern_calls_; }
  long jacobian_calls() const { return jacobian_calls_; }

 private:
  const OdeSystem& sys_;
  mutable long pattern_calls_ = 0;
  mutable long jacobian_calls_ = 0;
};

long peak_rss_kb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;  // kilobytes on Linux
}

}  // namespace

int main() {
  const Problem p = make_problem("membrane", {{"N", "128"}});
  const long start_kb = peak_rss_kb();  // the problem and its state, nothing else yet
  bool ok = true;
  std::printf("membrane N=128: %ld unknowns\n", static_cast<long>(p.system->size()));
  std::printf("%-18s %8s %10s %14s\n", "method", "pattern", "jacobian", "peak RSS kB");
  int max_stages = 0;
  for (const MethodInfo& info : methods()) {
    if (info.kind != MethodKind::explicit_method) continue;
    if (info.needs_distance_constraints) continue;  // the spy does not pass the springs on
    max_stages = std::max(max_stages, info.stages);
    IntegratorOptions options;
    options.h = 1e-5;
    JacobianSpy spy(*p.system);
    auto integrator = make_integrator(info.name, options);
    integrator->init(spy, 0.0, p.y0);
    integrator->advance_to(info.adaptive ? 1e-4 : 5e-5);
    const bool clean = spy.pattern_calls() == 0 && spy.jacobian_calls() == 0;
    ok = ok && clean;
    std::printf("%-18s %8ld %10ld %14ld%s\n", info.name.c_str(), spy.pattern_calls(),
                spy.jacobian_calls(), peak_rss_kb(), clean ? "" : "  <- touched the Jacobian");
  }
  const long explicit_kb = peak_rss_kb();
  {
    IntegratorOptions options;
    options.linsol = ordo::parse_linear_solver("klu");
    JacobianSpy spy(*p.system);
    auto integrator = make_integrator("cvode-bdf", options);
    integrator->init(spy, 0.0, p.y0);
    integrator->step(1e-4);  // one step: the Jacobian, its SUNDIALS copy and one factorisation
    std::printf("%-18s %8ld %10ld %14ld  (implicit, one step, for comparison)\n", "cvode-bdf+klu",
                spy.pattern_calls(), spy.jacobian_calls(), peak_rss_kb());
  }
  const long implicit_kb = peak_rss_kb();
  SparseMatrix pattern;  // built last, so that it cannot hide growth of the runs above
  p.system->jacobian_pattern(pattern);
  const double jacobian_kb = static_cast<double>(pattern.nonZeros()) *
                             (sizeof(Real) + sizeof(SparseMatrix::StorageIndex)) / 1024.0;
  std::printf("Jacobian: %ld nonzeros, %.0f kB as CSC (values + row indices)\n",
              static_cast<long>(pattern.nonZeros()), jacobian_kb);
  const long explicit_growth = explicit_kb - start_kb;
  // The explicit methods' own workspace is allowed: the stage derivatives of the method with the
  // most stages (vern8: 13 vectors of n, 10 MB here) and up to 8 more state vectors (the
  // drivers' copies, the interpolant's derivatives).
  const double workspace_kb = static_cast<double>(max_stages + 8) *
                              static_cast<double>(p.system->size()) * sizeof(Real) / 1024.0;
  std::printf(
      "peak RSS growth: explicit runs %ld kB (workspace allowance %.0f kB), cvode-bdf+klu "
      "%ld kB more\n",
      explicit_growth, workspace_kb, implicit_kb - explicit_kb);
  if (static_cast<double>(explicit_growth) > workspace_kb + jacobian_kb / 4) {
    std::printf(
        "FAIL: explicit runs grew the peak by more than their workspace and a quarter of "
        "the Jacobian\n");
    ok = false;
  }
  std::printf("%s\n", ok ? "OK: no explicit method built a Jacobian" : "FAIL");
  return ok ? 0 : 1;
}
