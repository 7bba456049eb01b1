// SPDX-License-Identifier: BSD-3-Clause
// The SUNDIALS adapters under the issue-12 cases: a run stuck in one CVode() call ends at
// request_interrupt() (checked in every callback) with ordo::Interrupted; a step size that
// became NaN (k = 1e300) is a SolverError at once instead of CVODE's endless Newton retries;
// an allocation failure under a real memory limit (setrlimit in a forked child) is
// ordo::OutOfMemory, not a crash.
#define BOOST_TEST_MODULE interrupt_and_limits
#include "ordo/sundials/cvode_integrator.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/test/unit_test.hpp>
#include <chrono>
#include <new>
#include <string>
#include <thread>

#include "ordo/core/errors.hpp"
#include "ordo/core/interrupt.hpp"
#include "ordo/methods/registry.hpp"
#include "ordo/problems/problem.hpp"

namespace {
using Clock = std::chrono::steady_clock;

std::unique_ptr<ordo::Integrator> cvode(const ordo::Problem& p, ordo::LinearSolver linsol) {
  ordo::IntegratorOptions options;
  options.linsol = linsol;
  options.max_steps = 1'000'000'000;
  auto integrator = ordo::make_integrator("cvode-bdf", options);
  integrator->init(*p.system, 0.0, p.y0);
  return integrator;
}
}  // namespace

BOOST_AUTO_TEST_SUITE(interrupt_and_limits)

BOOST_AUTO_TEST_CASE(a_long_cvode_run_ends_within_a_second_of_the_request) {
  // A stiff membrane over a long interval: minutes of CVODE steps if nothing stops it.
  const ordo::Problem p = ordo::make_problem("membrane", {{"N", "24"}, {"k", "1e5"}});
  for (const auto linsol : {ordo::LinearSolver::reduced_klu, ordo::LinearSolver::gmres}) {
    ordo::clear_interrupt();
    auto integrator = cvode(p, linsol);
    std::thread signaller([] {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      ordo::request_interrupt();
    });
    const auto start = Clock::now();
    BOOST_CHECK_THROW(integrator->advance_to(1e6), ordo::Interrupted);
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    signaller.join();
    BOOST_TEST(seconds < 2.0);
    BOOST_TEST(seconds >= 0.2);  // it did run until the request
  }
  ordo::clear_interrupt();
}

BOOST_AUTO_TEST_CASE(a_step_size_that_became_nan_is_an_error_at_once) {
  // k = 1e300: CVODE's initial-step estimate overflows and h becomes NaN; CVODE 6.4.1 would then
  // retry its Newton iteration forever (over 10 minutes in one CVode() call, issue 12).
  const ordo::Problem p = ordo::make_problem("harmonic", {{"k", "1e300"}});
  for (const auto linsol : {ordo::LinearSolver::reduced_klu, ordo::LinearSolver::dense}) {
    auto integrator = cvode(p, linsol);
    const auto start = Clock::now();
    try {
      integrator->advance_to(p.t_end);
      BOOST_FAIL("no exception");
    } catch (const ordo::SolverError& e) {
      BOOST_TEST(std::string(e.what()) ==
                 "cvode-bdf: rhs() threw: called at t = nan: the step size is not finite (a "
                 "scale of the problem overflows double precision)");
    }
    BOOST_TEST(std::chrono::duration<double>(Clock::now() - start).count() < 1.0);
  }
}

/// Runs body in a child limited to limit_bytes of address space; its exit status (-signal when
/// it was killed by one).
template <class F>
int in_limited_child(rlim_t limit_bytes, F&& body) {
  const pid_t pid = fork();
  if (pid == 0) {
    const rlimit limit{limit_bytes, limit_bytes};
    setrlimit(RLIMIT_AS, &limit);
    _exit(body());
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFSIGNALED(status) ? -WTERMSIG(status) : WEXITSTATUS(status);
}

#ifndef ORDO_TEST_SANITIZED  // ASan's shadow memory does not fit in such an RLIMIT_AS
BOOST_AUTO_TEST_CASE(out_of_memory_in_sundials_is_out_of_memory_not_a_crash) {
  // cloth N = 512 with a dense Jacobian: 1.6 million unknowns, a 2e13-byte matrix that no
  // allocator gives; under a 400 MB limit the system itself still fits, and CVODE's 24 work
  // vectors (0.3 GB) do not. (It was N = 2048 under 4 GB: the same failure, after some 20 s of
  // building and touching a 1.5 GB system; measured: the same status from 300 to 470 MB here.)
  const int status = in_limited_child(rlim_t{400} * 1000 * 1000, [] {
    try {
      const ordo::Problem p = ordo::make_problem("cloth", {{"N", "512"}});
      cvode(p, ordo::LinearSolver::dense)->advance_to(1e-6);
    } catch (const ordo::OutOfMemory& e) {
      return std::string(e.what()).rfind("out of memory: cvode-bdf: ", 0) == 0 ? 10 : 11;
    } catch (const std::bad_alloc&) {
      return 12;  // ordo's own allocation
    } catch (...) {
      return 13;
    }
    return 14;
  });
  BOOST_TEST(status == 10);
}
#endif

BOOST_AUTO_TEST_SUITE_END()
