// SPDX-License-Identifier: BSD-3-Clause
// The tool's MPI: started by mpirun, `ordo bench|converge|stability` spread their units of work
// over the ranks (study_units.hpp); rank 0 writes the results file and the report. Built
// without MPI (ORDO_MPI off or no MPI found), every function here is that of one rank, and a
// start by mpirun with more than one rank is refused. docs/scaling.md.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace ordo::cli::mpi {

/// Whether the tool was built with MPI.
bool built_with_mpi();

/// @brief The number of ranks a launcher (mpirun, mpiexec, srun) started, from its environment
/// (OMPI_COMM_WORLD_SIZE, PMI_SIZE, PMIX_SIZE... ); 1 when started directly.
int launched_ranks();

/// @brief MPI_Init (MPI_THREAD_SERIALIZED: one thread at a time calls MPI, rank 0's coordinator
/// while it runs) when launched with more than one rank and built with MPI; nothing otherwise. On
/// ranks other than 0, std::cerr is silenced: what every rank finds alike (bad input) is said once,
/// by rank 0; speak() lets a rank say what only it knows (its unit failed).
/// @throws InputError when launched with several ranks but built without MPI
void init(int* argc, char*** argv);
/// Restores std::cerr on this rank.
void speak();
/// MPI_Finalize when init() started MPI (after every pending send completed).
void finalize();
/// Whether init() started MPI.
bool active();
int rank();  ///< 0 without MPI
int size();  ///< 1 without MPI

/// @brief Every rank's word on whether it passed its checks, so that no rank waits in the study
/// for one that has stopped (MPI_Allgather). The first call on each rank is the collective one:
/// open_results() and run_units() call it with true, main() with false for a rank that failed
/// before either. Later calls return the first answer.
/// @return the ranks that failed (empty: all passed; always empty without MPI)
std::vector<int> agree(bool passed);
/// Whether agree() was called on this rank.
bool agreed();
/// MPI_Barrier (nothing without MPI): after each run_units(), so that the requests of one
/// study's units never meet the coordinator of the one before.
void barrier();

/// The host name of this process (gethostname).
std::string host();

/// One message between ranks: its sender, tag and text.
struct Message {
  int source = 0, tag = 0;
  std::string text;
};
/// @brief Sends text to rank dest without waiting for the receiver (MPI_Isend; the buffer is
/// kept until it completes, checked on every later call here and at finalize()).
void send(int dest, int tag, std::string text);
/// Lets the pending sends progress (MPI_Test), receiving nothing.
void progress();
/// A message that has arrived, if any (MPI_Iprobe, then its MPI_Recv).
std::optional<Message> poll();
/// @brief The next message, waiting for it: poll() with 0.2 ms sleeps in between, so that a
/// waiting rank leaves its core to others when ranks outnumber cores (mpirun --oversubscribe).
Message wait();
/// @brief Ends the whole job at once with status (MPI_Abort): after a failure on one rank that
/// the others cannot know about.
[[noreturn]] void abort(int status);

}  // namespace ordo::cli::mpi
