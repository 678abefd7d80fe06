#include "parallel/communicator.hpp"

#include <cstdlib>

#ifdef MLSALE_MPI
#include <mpi.h>
#endif

namespace mlsale::parallel {

#ifdef MLSALE_MPI

namespace {
bool initialised() {
  int flag = 0, finalised = 0;
  MPI_Initialized(&flag);
  MPI_Finalized(&finalised);
  return flag && !finalised;
}
MPI_Comm world = MPI_COMM_WORLD;
}  // namespace

bool mpi_built() { return true; }

// Whether a process manager started us (mpirun/mpiexec of Open MPI, PMIx or MPICH's hydra set
// these). A plain serial start does not call MPI_Init: Open MPI's singleton start-up costs about
// 0.35 s of wall time per run (measured on the Taylor-Green default, 1.07 s against 1.44 s),
// which every small serial run and test would pay. MLSALE_MPI_INIT=1 forces the call.
bool launched_by_mpirun() {
  for (const char* v :
       {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE", "MLSALE_MPI_INIT"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

Session::Session(int* argc, char*** argv) {
  if (initialised() || !launched_by_mpirun()) return;
  MPI_Init(argc, argv);
  owns_ = true;
}

Session::~Session() {
  if (owns_ && initialised()) MPI_Finalize();
}

int world_rank() {
  if (!initialised()) return 0;
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int world_size() {
  if (!initialised()) return 1;
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

void abort_all(int code) {
  if (world_size() > 1) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

Real global_min(Real x) {
  if (world_size() == 1) return x;
  Real r = x;
  MPI_Allreduce(&x, &r, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  return r;
}

Real global_max(Real x) {
  if (world_size() == 1) return x;
  Real r = x;
  MPI_Allreduce(&x, &r, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return r;
}

int global_max(int x) {
  if (world_size() == 1) return x;
  int r = x;
  MPI_Allreduce(&x, &r, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return r;
}

void broadcast(Real* data, int count, int root) {
  if (world_size() > 1) MPI_Bcast(data, count, MPI_DOUBLE, root, MPI_COMM_WORLD);
}

std::vector<Real> all_ranks(const std::vector<Real>& mine) {
  std::vector<Real> all(mine.size() * static_cast<std::size_t>(world_size()));
  if (world_size() == 1) return mine;
  MPI_Allgather(mine.data(), static_cast<int>(mine.size()), MPI_DOUBLE, all.data(),
                static_cast<int>(mine.size()), MPI_DOUBLE, MPI_COMM_WORLD);
  return all;
}

const void* world_communicator() { return &world; }

#else  // one rank, no MPI

bool mpi_built() { return false; }
Session::Session(int*, char***) {}
Session::~Session() = default;
int world_rank() { return 0; }
int world_size() { return 1; }
void abort_all(int code) { std::exit(code); }
Real global_min(Real x) { return x; }
Real global_max(Real x) { return x; }
int global_max(int x) { return x; }
void broadcast(Real*, int, int) {}
std::vector<Real> all_ranks(const std::vector<Real>& mine) { return mine; }
const void* world_communicator() { return nullptr; }

#endif

}  // namespace mlsale::parallel
