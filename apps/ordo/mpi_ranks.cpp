// SPDX-License-Identifier: BSD-3-Clause
// MPI for the tool's studies, or one rank when built without it (ORDO_HAVE_MPI).
#include "mpi_ranks.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <list>
#include <stdexcept>
#include <thread>

#include "ordo/core/errors.hpp"

#ifdef ORDO_HAVE_MPI
#include <mpi.h>
#endif

namespace ordo::cli::mpi {
namespace {

bool started = false;
int my_rank = 0, ranks = 1;
std::streambuf* saved_cerr = nullptr;
bool agreement_made = false;
std::vector<int> failed_ranks;

#ifdef ORDO_HAVE_MPI
/// A send in flight and its buffer.
struct Pending {
  std::string text;
  MPI_Request request = MPI_REQUEST_NULL;
};
std::list<Pending> pending;

/// Drops the sends that completed.
void complete_sends() {
  for (auto it = pending.begin(); it != pending.end();) {
    int done = 0;
    MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
    it = done ? pending.erase(it) : std::next(it);
  }
}
#endif

}  // namespace

bool built_with_mpi() {
#ifdef ORDO_HAVE_MPI
  return true;
#else
  return false;
#endif
}

int launched_ranks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE", "MPI_LOCALNRANKS"})
    if (const char* value = std::getenv(name)) {
      const int n = std::atoi(value);
      if (n > 0) return n;
    }
  return 1;
}

void init(int* argc, char*** argv) {
  if (launched_ranks() <= 1) return;
#ifdef ORDO_HAVE_MPI
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided);
  if (provided < MPI_THREAD_SERIALIZED) {
    MPI_Finalize();
    throw InputError(
        "the MPI library does not give MPI_THREAD_SERIALIZED (rank 0's coordinator "
        "thread needs it)");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &my_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  started = true;
  if (my_rank != 0) saved_cerr = std::cerr.rdbuf(nullptr);
#else
  (void)argc;
  (void)argv;
  throw InputError(
      "started by mpirun with " + std::to_string(launched_ranks()) +
      " ranks, but this ordo was built without MPI (configure with -DORDO_MPI=ON and Open MPI "
      "installed: libopenmpi-dev openmpi-bin); run it without mpirun, or use --jobs");
#endif
}

void finalize() {
#ifdef ORDO_HAVE_MPI
  if (!started) return;
  for (Pending& p : pending) MPI_Wait(&p.request, MPI_STATUS_IGNORE);
  pending.clear();
  MPI_Finalize();
  started = false;
#endif
}

void speak() {
  if (saved_cerr) std::cerr.rdbuf(saved_cerr);
  saved_cerr = nullptr;
}

bool active() { return started; }

std::vector<int> agree(bool passed) {
  if (agreement_made || !started) return failed_ranks;
  agreement_made = true;
#ifdef ORDO_HAVE_MPI
  std::vector<int> all(static_cast<std::size_t>(ranks), 0);
  int mine = passed ? 1 : 0;
  MPI_Allgather(&mine, 1, MPI_INT, all.data(), 1, MPI_INT, MPI_COMM_WORLD);
  for (int r = 0; r < ranks; ++r)
    if (!all[static_cast<std::size_t>(r)]) failed_ranks.push_back(r);
#else
  (void)passed;
#endif
  return failed_ranks;
}

bool agreed() { return agreement_made; }

void barrier() {
#ifdef ORDO_HAVE_MPI
  if (started) MPI_Barrier(MPI_COMM_WORLD);
#endif
}
int rank() { return my_rank; }
int size() { return ranks; }

std::string host() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

#ifdef ORDO_HAVE_MPI
void send(int dest, int tag, std::string text) {
  complete_sends();
  pending.push_back({std::move(text), MPI_REQUEST_NULL});
  Pending& p = pending.back();
  MPI_Isend(p.text.data(), static_cast<int>(p.text.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD,
            &p.request);
}

void progress() { complete_sends(); }

std::optional<Message> poll() {
  complete_sends();
  int flag = 0;
  MPI_Status status;
  MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
  if (!flag) return std::nullopt;
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  Message m{status.MPI_SOURCE, status.MPI_TAG, std::string(static_cast<std::size_t>(count), '\0')};
  MPI_Recv(m.text.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return m;
}

void abort(int status) {
  MPI_Abort(MPI_COMM_WORLD, status);
  std::_Exit(status);
}
#else
void send(int, int, std::string) {}
void progress() {}
std::optional<Message> poll() { return std::nullopt; }
void abort(int status) { std::_Exit(status); }
#endif

Message wait() {
  if (!started) throw std::logic_error("mpi::wait() without MPI");
  for (;;) {
    if (std::optional<Message> m = poll()) return std::move(*m);
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

}  // namespace ordo::cli::mpi
