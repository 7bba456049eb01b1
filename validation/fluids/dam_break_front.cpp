// SPDX-License-Identifier: BSD-3-Clause
// Writes the surge front of the `dam-break` problem as CSV (T,Z), the data of
// docs/img/dam_break.png (validation/scripts/plot_dam_break.py runs it):
//   dam_break_front OUT.csv [n [alpha [c [method [cfl]]]]]
// defaults 25 0.02 20 symplectic-euler 0.25 (c: c0 in units of sqrt(2 g a)).
// Bad arguments: one line on stderr naming the argument, exit 2, before any work.
#include <cstdio>
#include <exception>
#include <fstream>
#include <string>

#include "dam_break_study.hpp"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 7) {
    std::fprintf(stderr, "usage: dam_break_front OUT.csv [n [alpha [c [method [cfl]]]]]\n");
    return 2;
  }
  long n = 25;
  double alpha = 0.02, c = 20, cfl = 0.25;
  std::string method = argc > 5 ? argv[5] : "symplectic-euler";
  try {
    if (argc > 2) n = std::stol(argv[2]);
    if (argc > 3) alpha = std::stod(argv[3]);
    if (argc > 4) c = std::stod(argv[4]);
    if (argc > 6) cfl = std::stod(argv[6]);
    if (n < 4 || n > 400) throw std::invalid_argument("n");
    if (!(alpha >= 0) || !(c > 0) || !(cfl > 0 && cfl <= 1))
      throw std::invalid_argument("alpha, c or cfl");
    ordo::method_info(method);
  } catch (const std::exception&) {
    std::fprintf(stderr,
                 "dam_break_front: bad argument (n in [4, 400], alpha >= 0, c > 0, cfl in (0, 1], "
                 "method from `ordo methods`)\n");
    return 2;
  }
  const ordo::validation::DamBreakRun run =
      ordo::validation::run_dam_break(method, {n, alpha, c}, cfl, 3.0, 0.05);
  std::ofstream out(argv[1]);
  if (!out) {
    std::fprintf(stderr, "dam_break_front: %s: cannot be written\n", argv[1]);
    return 2;
  }
  out << "# dam-break n=" << n << " alpha=" << alpha << " c=" << c << " method=" << method
      << " h=" << run.h << " steps=" << run.steps << " rhs=" << run.rhs_evals
      << " particles=" << run.particles << "\nT,Z\n";
  for (const auto& s : run.front) out << s.T << ',' << s.Z << '\n';
  return out ? 0 : 1;
}
