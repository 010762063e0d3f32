#pragma once
// `study` and `figures` under mpirun or srun: the shared planner's jobs
// (study/plan.h) run on MPI ranks through the job pool (pool/mpi_pool.h),
// rank 0 handing them out and the other ranks running one each on one
// thread (docs/mpi.md). Without a launcher nothing here is used.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pool/mpi.h"
#include "pool/tasks.h"
#include "study/plan.h"
#include "study/pool.h"

namespace shakebox::app {

// The MPI job this process is one rank of.
class Ranks {
 public:
  // Null when no launcher started this process: the command then runs as
  // without MPI. Under a launcher, refuses (exit 2, said once) a build
  // without MPI and `--jobs` (each rank runs one job at a time on one
  // thread; -np chooses how many run at once).
  static std::unique_ptr<Ranks> join(const std::string& command, int jobs);
  // Every rank waits (without spinning) until all are done, then ends MPI.
  ~Ranks();
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;

  int rank() const { return session_.rank(); }
  int size() const { return session_.size(); }
  bool master() const { return rank() == 0; }
  // Jobs running at once: size - 1 (rank 0 hands out), or 1 on one rank.
  int workers() const { return pool::workersOfRanks(size()); }
  // " on 3 MPI ranks (rank 0 hands the jobs out, ranks 1-2 run them, one
  // thread each)", for the command's first line.
  std::string description() const;

  // Collective: each rank passes its exit code so far (0: fine). When one is
  // not 0 every rank throws CommandExit with the largest; a rank that failed
  // where rank 0 did not then prints what it held back (sayError).
  void agree(int code);
  // Runs `step` on this rank (it may throw CommandExit), then agree().
  void each(const std::function<void()>& step);

  // Collective: rank 0 creates `cache_dir`, then every rank creates, writes
  // and removes a file of its own there. A rank that cannot says so (rank,
  // host, why), and every rank exits 2 before any job runs.
  void checkCacheWritable(const std::string& command, const std::string& cache_dir);

  // Collective: rank 0 hands out the jobs whose trajectory is not cached
  // (rank 0's view of the shared folder decides), the others run them
  // (study::runJob, one thread); rank 0 logs each start and finish, appends
  // who ran each job to <cache>/ranks.tsv (job, rank, host, wall seconds)
  // and returns one outcome per plan job; other ranks return nothing. On
  // rank 0, throws CommandExit{1} after naming the jobs that were running
  // when a rank died (mpirun's SIGTERM) or the job was cancelled.
  std::vector<study::JobOutcome> run(const std::string& command, const study::Plan& plan,
                                     const std::function<void(const std::string&)>& log);

 private:
  Ranks(int jobs_refused, const std::string& command);
  pool::MpiSession session_;
  bool abandoned_ = false;
};

// `step` on every rank under MPI (Ranks::each: a refusal on one rank ends
// all), or just `step` without (ranks null).
void eachRank(Ranks* ranks, const std::function<void()>& step);

// An error line ("<command>: error: <message>"): printed at once without MPI
// and on rank 0; on other ranks held back for Ranks::agree (every rank
// usually refuses alike, and one line says it).
void sayError(const std::string& command, const std::string& message);

// --plan --ranks N: the makespan predicted on N ranks (N - 1 running jobs,
// rank 0 handing them out; 1 on one rank) by list scheduling of the jobs not
// cached yet in the pool's order, against the ideal total / workers and the
// longest chain of a packing and its run.
std::string ranksPlanText(const study::Plan& plan, int ranks);

// The plan's jobs not cached yet as pool tasks (cost: particle-steps; needs:
// the packing when it is to run too); job[i] is task i's plan job.
struct PlanTasks {
  std::vector<pool::Task> tasks;
  std::vector<std::size_t> job;
};
PlanTasks tasksOf(const study::Plan& plan, const std::vector<int>& to_run);
std::vector<int> jobsToRun(const study::Plan& plan);

}  // namespace shakebox::app
