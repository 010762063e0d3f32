#pragma once
// A master-worker job pool over MPI: rank 0 hands out tasks (pool/tasks.h:
// longest chain first, a task only after its needs), a worker asks for the
// next one when it finishes one, every task runs exactly once. Over
// MPI_COMM_WORLD of an MpiSession (pool/mpi.h); in a build without MPI,
// runPool throws.
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pool/tasks.h"

namespace shakebox::pool {

// What rank 0 learns of each task (on other ranks: empty vectors).
struct PoolReport {
  std::vector<int> ran_on;          // per task: the rank that ran it, -1 if it did not run
  std::vector<std::string> result;  // per task: what its run returned (sent back to rank 0)
  std::vector<int> failed;          // tasks whose run threw
  std::vector<std::string> why;     // per failed task: the exception's message
  std::vector<int> not_run;         // dependants of failed tasks
  bool ok() const { return failed.empty() && not_run.empty(); }
};

// Rank 0's view as tasks go (called on rank 0 only, in order).
struct PoolEvents {
  std::function<void(int task, int rank)> started;
  // `result`: what the task's run returned (also in PoolReport::result).
  std::function<void(int task, int rank, const std::string& result)> finished;
  std::function<void(int task, int rank, const std::string& why)> failed;
  // Called every few milliseconds while rank 0 waits for a worker (keep it
  // cheap): for a progress line on long runs.
  std::function<void()> waiting;
  // The line rank 0 writes on stderr when a signal stops the pool (see
  // PoolStopped) starts with stop_prefix ("shakebox study: ") and ends with
  // "; " and stop_note when it is not empty.
  std::string stop_prefix;
  std::string stop_note;
};

// Thrown on rank 0 when a signal (mpirun's SIGTERM after a rank died, or the
// user's SIGINT) stopped the pool; what() names the tasks still running and
// their ranks. Rank 0 has already written that line on stderr from the
// signal handler (PoolEvents::stop_prefix, stop_note): mpirun kills it a
// second after its SIGTERM, stuck in MPI or not. The caller should not call
// MPI_Finalize after it: the job is going down (mpi.h's MpiSession::abandon).
class PoolStopped : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Collective over MPI_COMM_WORLD. Rank 0 hands out the tasks; every other rank calls
// run(task) for the tasks it is given; what it returns (an outcome, in any
// text form) comes back to rank 0 in report.result, and a throw is that
// task's failure. With
// one rank, rank 0 runs them all itself in the same order. Returns when every
// task ran or can no longer run.
PoolReport runPool(const std::vector<Task>& tasks, const std::function<std::string(int task)>& run,
                   const PoolEvents& events = {});

}  // namespace shakebox::pool
