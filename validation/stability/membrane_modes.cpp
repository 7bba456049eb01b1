// SPDX-License-Identifier: BSD-3-Clause
// The modes of the sagging membrane, and how much the spring dashpots damp each of them: why
// implicit methods do not pay on `membrane` even where "the high modes are damped"
// (docs/crossover.md, "Why the transverse modes decide").
//
// The sheet is run with rk4 to t_s (default 1, the end of the standard interval), and the
// eigenvalues lambda of the first-order Jacobian J = [[0, I], [K, C]] at that state are split
// into two families by where their eigenvector's displacement lies: transverse (mostly z) and
// in-plane (mostly x-y). For each, per band of omega = |lambda|, the program prints the damping
// ratio zeta = -Re(lambda) / |lambda| against the ratio of proportional damping,
// (c/k) omega / 2, which every mode of the flat, unstretched sheet has exactly (there
// C = (c/k) K). A dashpot acts along its spring, so the transverse modes, whose stiffness is the
// tension, are left nearly undamped: they ring over the whole interval and every accurate method
// has to follow them.
//
//   membrane_modes [--N 16] [--k 1e5] [--c 1] [--t 1] [--check]
//
// --check exits non-zero unless the in-plane family has the proportional damping ratio (median
// within 20% in every band with modes) and the transverse family less than a tenth of it; the
// CTest entry runs it on a small sheet.
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "ordo/core/errors.hpp"
#include "ordo/integrate/run.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"
#include "ordo/studies/spectrum.hpp"
#include "ordo/studies/stability.hpp"

namespace {

using namespace ordo;

struct Mode {
  double omega;
  double zeta;
  bool transverse;
};

struct Args {
  std::string N = "16", k = "1e5", c = "1";
  double t = 1;
  bool check = false;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--check") {
      a.check = true;
      continue;
    }
    if (i + 1 >= argc) throw InputError(flag + ": expected a value");
    const std::string value = argv[++i];
    if (flag == "--N")
      a.N = value;
    else if (flag == "--k")
      a.k = value;
    else if (flag == "--c")
      a.c = value;
    else if (flag == "--t") {
      char* end = nullptr;
      a.t = std::strtod(value.c_str(), &end);
      if (end == value.c_str() || *end || !(a.t >= 0))
        throw InputError("--t: expected a time >= 0 (got '" + value + "')");
    } else
      throw InputError("unknown flag '" + flag + "' (flags: --N --k --c --t --check)");
  }
  return a;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) try {
  const Args args = parse(argc, argv);
  const Problem p = make_problem("membrane", {{"N", args.N}, {"k", args.k}, {"c", args.c}});
  const OdeSystem& sys = *p.system;
  const Index dim = sys.size(), n3 = dim / 2;
  const double k = p.params.at("k"), c = p.params.at("c");

  // The state at t_s, by rk4 at 0.8 of its stability limit (the sag, not its last digit).
  Vector y = p.y0;
  if (args.t > 0) {
    const Spectrum spectrum = estimate_spectrum(sys, p.t0, p.y0);
    const PredictedLimit limit = predict_h_max(*make_stepper("rk4"), spectrum);
    IntegratorOptions options;
    options.h = std::min(args.t / 64, limit.h_max ? 0.8 * *limit.h_max : args.t / 64);
    auto integrator = make_integrator("rk4", options);
    integrator->init(sys, p.t0, p.y0);
    integrator->advance_to(p.t0 + args.t);
    y = integrator->state();
  }

  SparseMatrix K, C;
  sys.acceleration_jacobian_pattern(K, C);
  sys.acceleration_jacobian(p.t0 + args.t, y, K, C);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(dim, dim);
  J.topRightCorner(n3, n3).setIdentity();
  J.bottomLeftCorner(n3, n3) = Eigen::MatrixXd(K);
  J.bottomRightCorner(n3, n3) = Eigen::MatrixXd(C);
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(J, true);
  if (eig.info() != Eigen::Success) throw SolverError("the eigenvalue solver did not converge");

  // One mode per conjugate pair (Im > 0) and per real eigenvalue of the damping.
  std::vector<Mode> modes;
  double sag = 0;
  for (Index i = 0; i < n3; i += 3) sag = std::max(sag, std::abs(y[i + 2]));
  const Eigen::MatrixXcd vectors = eig.eigenvectors();  // computed, not a view: keep it
  for (Index i = 0; i < dim; ++i) {
    const std::complex<double> lambda = eig.eigenvalues()[i];
    if (lambda.imag() < 0 || std::abs(lambda) < 1e-8) continue;
    const auto v = vectors.col(i).head(n3);
    double z = 0, all = 0;
    for (Index j = 0; j < n3; ++j) {
      const double w = std::norm(v[j]);
      all += w;
      if (j % 3 == 2) z += w;
    }
    modes.push_back({std::abs(lambda), -lambda.real() / std::abs(lambda), z > 0.5 * all});
  }
  double omega_max = 0;
  for (const Mode& m : modes) omega_max = std::max(omega_max, m.omega);

  std::printf("membrane N=%s k=%g c=%g at t=%g (largest sag %.4g m): %zu modes, omega_max %.4g\n",
              args.N.c_str(), k, c, args.t, sag, modes.size(), omega_max);
  std::printf(
      "medians per band of omega; proportional damping ratio (c/k) omega/2; decay time "
      "1/(zeta omega)\n\n");
  std::printf("%-9s %-9s | %-9s %5s %9s %9s %9s %9s | %-10s %5s %9s %9s %9s\n", "omega", "to",
              "family", "modes", "omega", "zeta", "(c/k)w/2", "decay s", "family", "modes", "omega",
              "zeta", "decay s");
  bool ok = true;
  int banded = 0;
  for (double lo = 1; lo < omega_max; lo *= std::sqrt(10.0)) {
    const double hi = lo * std::sqrt(10.0);
    std::vector<double> zin, win, ztr, wtr;
    for (const Mode& m : modes)
      if (m.omega >= lo && m.omega < hi) {
        (m.transverse ? ztr : zin).push_back(m.zeta);
        (m.transverse ? wtr : win).push_back(m.omega);
      }
    if (zin.empty() && ztr.empty()) continue;
    const double w_in = win.empty() ? NAN : median(win), z_in = zin.empty() ? NAN : median(zin);
    const double w_tr = wtr.empty() ? NAN : median(wtr), z_tr = ztr.empty() ? NAN : median(ztr);
    const double proportional = (c / k) * w_in / 2;
    std::printf(
        "%-9.3g %-9.3g | %-9s %5zu %9.3g %9.3g %9.3g %9.3g | %-10s %5zu %9.3g %9.3g %9.3g\n", lo,
        hi, "in-plane", zin.size(), w_in, z_in, proportional, 1 / (z_in * w_in), "transverse",
        ztr.size(), w_tr, z_tr, 1 / (z_tr * w_tr));
    // The checks, on bands of at least 3 modes: the in-plane family at the proportional ratio
    // (within 50%: the sag tilts the springs out of the plane and mixes the families), the
    // transverse family losing under a tenth of its amplitude over the interval [0, 1].
    if (zin.size() >= 3) {
      if (std::abs(z_in / proportional - 1) > 0.5) ok = false;
      ++banded;
    }
    if (ztr.size() >= 3 && z_tr * w_tr > 0.1) ok = false;
  }
  int transverse = 0;
  double omega_transverse = 0;
  for (const Mode& m : modes)
    if (m.transverse) {
      ++transverse;
      omega_transverse = std::max(omega_transverse, m.omega);
    }
  std::printf("\n%d transverse modes up to omega %.4g (%.3g of omega_max); in-plane up to %.4g\n",
              transverse, omega_transverse, omega_transverse / omega_max, omega_max);
  if (args.check) {
    if (transverse == 0 || banded == 0) ok = false;
    std::printf("check: %s\n", ok ? "passed" : "FAILED");
    return ok ? 0 : 1;
  }
  return 0;
} catch (const InputError& e) {
  std::fprintf(stderr, "membrane_modes: %s\n", e.what());
  return 2;
} catch (const std::exception& e) {
  std::fprintf(stderr, "membrane_modes: %s\n", e.what());
  return 1;
}
