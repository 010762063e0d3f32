#pragma once
// Whether this build has MPI in, whether this process was started by an MPI
// launcher, and the MPI session of a process that was.
#include <string>
#include <vector>

namespace shakebox::pool {

// True when the build has MPI (CMake option SHAKEBOX_MPI).
bool mpiBuiltIn();
// "MPI: Open MPI v4.1.4, ..." or "MPI: not built in (...)" for --version.
std::string mpiDescription();
// True when a launcher (mpirun, mpiexec, srun) started this process: Open
// MPI's, PMI's or PMIx's variables are set. Without one the binary runs
// serially and never touches MPI.
bool launchedByMpi();

// Every rank passes `ok`; true on all when it was true on all (a check each
// rank makes, such as whether it can write the cache, before any run).
bool onEveryRank(bool ok);
// Rank 0's values, on every rank.
void broadcast(std::vector<int>& values);
// Element by element, the largest of every rank's values, on every rank
// (each rank passes as many).
void largestOnEveryRank(std::vector<int>& values);
// Ends every rank of the job now with `code` (MPI_Abort): for a rank that
// failed alone while the others wait for it.
[[noreturn]] void abortEveryRank(int code);
// Waits for every rank without Open MPI's full-speed polling (a barrier
// tested with sleeps): the workers wait so while rank 0 analyses.
void sleepingBarrier();

// MPI_Init_thread (funneled: MPI from the main thread only) and MPI_Finalize.
// Throws std::runtime_error when MPI is not built in.
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  // The job is going down (a rank died): skip MPI_Finalize, which would wait
  // for the dead rank.
  void abandon() { abandoned_ = true; }

 private:
  int rank_ = 0;
  int size_ = 1;
  bool abandoned_ = false;
};

}  // namespace shakebox::pool
