#include "pool/mpi.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <thread>

#ifdef SHAKEBOX_HAVE_MPI
#include <mpi.h>
#endif

namespace shakebox::pool {

bool launchedByMpi() {
  // Open MPI's mpirun, PMI (MPICH's hydra, Slurm's srun --mpi=pmi2) and PMIx (srun --mpi=pmix).
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}

#ifdef SHAKEBOX_HAVE_MPI

bool mpiBuiltIn() {
  return true;
}

std::string mpiDescription() {
  char text[MPI_MAX_LIBRARY_VERSION_STRING];
  int length = 0;
  MPI_Get_library_version(text, &length);
  std::string version(text, static_cast<std::size_t>(length));
  if (const auto end = version.find_first_of(",\n"); end != std::string::npos) version.resize(end);
  return "MPI: " + version;
}

bool onEveryRank(bool ok) {
  int mine = ok ? 1 : 0, all = 0;
  MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD);
  return all != 0;
}

void broadcast(std::vector<int>& values) {
  int count = static_cast<int>(values.size());
  MPI_Bcast(&count, 1, MPI_INT, 0, MPI_COMM_WORLD);
  values.resize(static_cast<std::size_t>(count));
  MPI_Bcast(values.data(), count, MPI_INT, 0, MPI_COMM_WORLD);
}

void largestOnEveryRank(std::vector<int>& values) {
  std::vector<int> mine = values;
  MPI_Allreduce(mine.data(), values.data(), static_cast<int>(values.size()), MPI_INT, MPI_MAX,
                MPI_COMM_WORLD);
}

void abortEveryRank(int code) {
  std::fflush(nullptr);
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);  // MPI_Abort does not return; in case it does
}

void sleepingBarrier() {
  MPI_Request request;
  MPI_Ibarrier(MPI_COMM_WORLD, &request);
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

MpiSession::MpiSession(int* argc, char*** argv) {
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  if (!abandoned_) MPI_Finalize();
}

#else

bool mpiBuiltIn() {
  return false;
}

std::string mpiDescription() {
  return "MPI: not built in (configure with -DSHAKEBOX_MPI=ON where Open MPI is installed)";
}

bool onEveryRank(bool ok) {
  return ok;
}
void broadcast(std::vector<int>&) {}
void largestOnEveryRank(std::vector<int>&) {}
void abortEveryRank(int code) {
  std::fflush(nullptr);
  std::_Exit(code);
}
void sleepingBarrier() {}

MpiSession::MpiSession(int*, char***) {
  throw std::runtime_error("this shakebox was built without MPI (" + mpiDescription() + ")");
}

MpiSession::~MpiSession() = default;

#endif

}  // namespace shakebox::pool
