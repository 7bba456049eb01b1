// SPDX-License-Identifier: BSD-3-Clause
// The `ordo` command-line tool: dispatches `ordo <command> [options]` to one file per command
// (cmd_<command>.cpp). Options and exit statuses: docs/cli.md.
//
// Sample runs:
//   ordo --help
//   ordo --version
//   ordo methods
//   ordo methods --format json
//   ordo problems
//   ordo problems --format json
//   ordo run --help
//   ordo run --problem harmonic --method rk4 --dt 1e-2
//   ordo run --problem kepler --param e=0.6 --method verlet --dt 1e-3 --format json
//   ordo run --problem damped --method rk4-adaptive --rtol 1e-8 --out damped.csv --every 10
//   ordo run --problem stiff-decay --method arkode-imex --rtol 1e-6 --format json
//   ordo run --problem rope --method arkode-dirk --linsol klu --t-end 0.2
//   ordo run --problem membrane --param N=8 --method cvode-bdf --linsol klu --out membrane.csv
//   ordo run --scene apps/ordo/samples/spring_pendulum.toml --method verlet --dt 1e-3 --out p.csv
//   ordo run --problem cloth --method cvode-bdf --linsol klu
//   ordo run --problem membrane --param N=8 --method implicit-euler-1 --dt 1e-2 --linsol reduced-cg
//   ordo run --problem stiff-decay --method implicit-midpoint --dt 0.1 --format json
//   ordo run --problem cloth --param N=8 --method xpbd --dt 1e-2 --substeps 20
//   ordo converge --help
//   ordo converge --problem kepler --methods euler,midpoint,rk4 --dt0 1e-2 --levels 5
//   ordo converge --problem harmonic --methods rk4,verlet --dt0 1e-2 --levels 7 --refine 3
//   ordo converge --problem rope --methods fixed --dt0 1e-3 --levels 6 --reference sundials
//   ordo converge --problem cloth --param N=8 --methods rk4 --dt0 2e-3 --reference richardson
//   ordo converge --problem kepler --methods midpoint,rk4 --dt0 4e-2 --levels 4 --error local
//   ordo converge --problem damped --methods rk4-adaptive,cvode-bdf --rtol0 1e-6 --format json
//   ordo converge --problem stiff-decay --methods euler,rk4 --dts 1e-3,2e-4,1e-4,5e-5 --jobs 2
//   ordo stability --help
//   ordo stability --problem harmonic --param k=1e4 --methods rk4,symplectic-euler,verlet
//   ordo stability --problem stiff-decay --methods euler,midpoint,rk4,cvode-bdf --format json
//   ordo stability --problem harmonic --param k=1e4 --methods implicit-euler,implicit-midpoint
//   ordo stability --problem cloth --param N=16 --methods rk4,verlet --sweep k=1e2:1e5:4
//   ordo bench --problem kepler --methods rk4,cvode-bdf --dts 2e-2,1e-2,5e-3 --tols 1e-4:1e-8:3
//   ordo bench --problem harmonic --methods euler,rk4 --dts 1e-2,5e-3 --sweep k=1:9:3 --format csv
//   ordo bench --problem membrane --param N=4 --methods rk4 --sweep k=1e3:1e5:3 --sweep c=0.1:10:2
//   ordo stability --scene apps/ordo/samples/spring_pendulum.toml --methods verlet --format csv
//
// Each line above is registered as a CTest smoke test (label apps) by apps/ordo/CMakeLists.txt,
// which reads them from this comment; paths are relative to the repository root. Keep them real
// and fast (the cloth run, the main job, takes about 20 s); clang-format must not rewrap them.
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

#include "build_info.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "interruption.hpp"
#include "mpi_ranks.hpp"
#include "ordo/core/errors.hpp"

namespace {

using ordo::cli::Invocation;

struct Command {
  std::string_view name;
  std::string_view summary;
  int (*run)(const Invocation&);
};

constexpr Command commands[] = {
    {"methods", "list the registered methods (names, kinds, orders, linear solvers)",
     ordo::cli::cmd_methods},
    {"problems", "list the built-in problems, or a plugin's systems (--system LIB.so)",
     ordo::cli::cmd_problems},
    {"run", "integrate one problem with one method; summary, CSV trajectory", ordo::cli::cmd_run},
    {"converge", "measure the order of convergence of methods against a reference",
     ordo::cli::cmd_converge},
    {"stability", "largest stable step of methods: measured, predicted and per-step growth",
     ordo::cli::cmd_stability},
    {"bench", "work-precision diagram: error against time and work, cheapest method",
     ordo::cli::cmd_bench},
};

void print_usage(std::ostream& out) {
  out << "Usage: ordo <command> [options]\n"
         "       ordo <command> --help\n"
         "       ordo --version\n\n"
         "Commands:\n";
  for (const Command& c : commands)
    out << "  " << c.name << std::string(10 - c.name.size(), ' ') << c.summary << '\n';
  out << "\nExit status: 0 done, 1 solver or other failure, 2 bad input, 3 diverged,\n"
         "130 interrupted.\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> all(argv, argv + argc);
  if (argc < 2) {
    std::cerr << "ordo: missing command (see ordo --help)\n";
    return ordo::cli::exit_usage;
  }
  const std::string first = all[1];
  if (first == "--help" || first == "-h" || first == "help") {
    print_usage(std::cout);
    return ordo::cli::exit_ok;
  }
  if (first == "--version") {
    std::cout << "ordo " << ordo::cli::version() << '\n';
    return ordo::cli::exit_ok;
  }
  for (const Command& c : commands) {
    if (c.name != first) continue;
    const Invocation invocation{first, {all.begin() + 2, all.end()}, all};
    ordo::cli::install_interrupt_handlers(first);
    if (ordo::cli::mpi::launched_ranks() > 1)  // under mpirun: docs/scaling.md
      return ordo::cli::run_guarded(first, [&] {
        if (first != "bench" && first != "converge" && first != "stability")
          throw ordo::InputError("started by mpirun with " +
                                 std::to_string(ordo::cli::mpi::launched_ranks()) +
                                 " ranks: only bench, converge and stability spread over ranks");
        ordo::cli::mpi::init(&argc, &argv);
        try {
          const int status = c.run(invocation);
          ordo::cli::mpi::finalize();
          return status;
        } catch (...) {
          // Failed before the study: tell the ranks waiting for this one. A rank other than 0
          // says why itself when rank 0 passed (else rank 0's message, found alike, is enough).
          if (!ordo::cli::mpi::agreed()) {
            const std::vector<int> failed = ordo::cli::mpi::agree(false);
            if (ordo::cli::mpi::rank() != 0 && failed.front() != 0) ordo::cli::mpi::speak();
          }
          ordo::cli::mpi::finalize();
          throw;
        }
      });
    return ordo::cli::run_guarded(first, [&] { return c.run(invocation); });
  }
  std::cerr << "ordo: unknown command '" << first << "' (commands:";
  for (const Command& c : commands) std::cerr << ' ' << c.name;
  std::cerr << "; see ordo --help)\n";
  return ordo::cli::exit_usage;
}
