#pragma once
// The executor of a Plan on this machine: a pool of worker threads, one job
// each at a time, each job after the packing it starts from, the longest
// chains first. A finished job's trajectory is moved into the cache under
// its hash, so that a second call finds it and an interrupted call resumes
// (a run cut short goes on from its checkpoint). Another executor (an MPI
// pool) takes the same Plan and returns the same outcomes.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "study/plan.h"

namespace shakebox::study {

struct JobOutcome {
  bool cached = false;  // the trajectory was already there
  bool ok = false;      // the trajectory exists and the run did not go bad
  double wall_s = 0.0;  // time this call spent on it
  std::string failure;  // why not ok
  std::string summary;  // one line: particles, steps, frames
  double max_overlap_ratio = 0.0;
  double particle_steps = 0.0;        // simulated by this call
  std::int64_t resumed_at_step = -1;  // shaking step it went on from a checkpoint; -1: not
};

struct PoolOptions {
  int workers = 1;
  // A progress line (jobs done/total, the running jobs' progress, elapsed,
  // ETA) at least this often while jobs run, whether or not stderr is a
  // terminal; 0: only the lines of jobs starting and finishing.
  double heartbeat_s = 5.0;
  std::function<void(const std::string&)> log;  // may be empty
};

// Runs job k of the plan into its cache file (plan.jobs[k].trajectory),
// starting from its packing's file, which must exist: written aside and
// renamed when complete, resumed from a checkpoint left by an earlier call.
// `progress` (may be empty) gets the fraction of the run done, from the
// engine's thread. Never throws: a failure is in the outcome. What an
// executor on other machines (an MPI rank) calls for each job it is given.
JobOutcome runJob(const Plan& plan, std::size_t k,
                  const std::function<void(double)>& progress = {});

// Runs every job whose trajectory is not cached yet. Outcomes are indexed
// like plan.jobs; a failed job does not stop the others (the runs that
// start from a failed packing are not run and say so).
std::vector<JobOutcome> runPlan(const Plan& plan, const PoolOptions& options);

// The order a pool should start ready jobs in: each job's cost plus the
// largest such sum over the jobs that start from it (the longest chain
// first keeps the workers busy to the end).
std::vector<double> chainCost(const Plan& plan);

// Appends the job's speed to cache_dir/speed.tsv (what measuredSpeed reads)
// when it simulated anything; `workers`: jobs running at once;
// `trajectory`: the job's cache file, whose name the line ends with.
void recordSpeed(const std::string& cache_dir, const std::string& trajectory,
                 const JobOutcome& outcome, int workers);

// The wall time each cache file's simulation took when it was simulated
// (the last line of cache_dir/speed.tsv naming it): what a report says of a
// run that a later call found cached.
class RecordedWallTimes {
 public:
  explicit RecordedWallTimes(const std::string& cache_dir);
  // False when no line names the trajectory's file (wall_s unchanged).
  bool find(const std::string& trajectory, double& wall_s) const;

 private:
  std::map<std::string, double> by_file_;
};

// Measured speed of this machine: particle-steps per second of one worker,
// from the jobs this cache has run (cache_dir/speed.tsv, written by
// runPlan); 0 when it holds none.
double measuredSpeed(const std::string& cache_dir);

// Particle-steps per second of one thread on this machine now, measured by
// running `config`'s freshly built system for about `seconds` (no output).
double calibrateSpeed(const Config& config, double seconds = 1.0);

// Wall time the jobs not cached yet would take on `workers` threads at
// `speed` particle-steps/s each, scheduled as runPlan does.
double estimatedWallTime(const Plan& plan, int workers, double speed);

// "m:ss" or "h:mm:ss".
std::string clockText(double seconds);

}  // namespace shakebox::study
