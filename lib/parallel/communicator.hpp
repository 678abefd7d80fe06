#pragma once
// The MPI session of a driver and the few collective operations the rest of the library needs
// (issue 21, docs/scaling.md). With MLSALE_MPI off (a build without MPI) every function is the
// one-rank identity, so callers need no #ifdef: world_size() == 1 and the serial path runs.
// This header does not include mpi.h; lib/parallel/*.cpp do.
#include <string>
#include <vector>

#include "core/types.hpp"

namespace mlsale::parallel {

// Whether the build has MPI (MLSALE_MPI).
bool mpi_built();

// RAII: MPI_Init in the constructor (unless MPI is already initialised), MPI_Finalize in the
// destructor of the object that initialised it. A no-op without MLSALE_MPI.
class Session {
 public:
  Session(int* argc, char*** argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

 private:
  bool owns_ = false;
};

// Rank and size of MPI_COMM_WORLD (0 and 1 when MPI is absent or not initialised).
int world_rank();
int world_size();
inline bool is_root() { return world_rank() == 0; }

// Ends every rank of the run: MPI_Abort with this exit code where size > 1 (an error seen by
// one rank only would otherwise leave the others waiting in a collective).
[[noreturn]] void abort_all(int code);

// Collectives over MPI_COMM_WORLD. min/max are exact, so a min over the ranks of per-rank
// minima equals the serial minimum bit for bit.
Real global_min(Real x);
Real global_max(Real x);
int global_max(int x);
void broadcast(Real* data, int count, int root = 0);
// Every rank's `mine` (the same length on all), rank after rank: MPI_Allgather.
std::vector<Real> all_ranks(const std::vector<Real>& mine);

// Address of the MPI_Comm (MPI_COMM_WORLD) the distributed vectors use, as the opaque pointer
// OdeSystem::mpi_communicator() returns; nullptr without MPI.
const void* world_communicator();

}  // namespace mlsale::parallel
