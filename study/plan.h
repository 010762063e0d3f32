#pragma once
// The shared planner of `shakebox study` and `shakebox figures`: the runs a
// caller wants (fully resolved configs) become a list of jobs with their
// dependencies, costs and cache files. Every run starts from a settled
// packing; runs whose configs differ only in what acts after settling (the
// drive, the run's length, the output) share one packing job, and identical
// runs are one job. Planning only: a Plan says what to run; an executor
// (study/pool.h, or another one) runs it.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/config.h"

namespace shakebox::study {

// One simulation the caller wants.
struct WantedRun {
  std::string name;                 // unique job name, e.g. "rise_r2.0@s3"
  std::string group;                // what it is a realisation of: a recipe, a study's case
  std::string packing_name;         // the name its packing job gets, e.g. "packing_r2.0@s3"
  std::string packing_group;        // and its group
  std::string description;          // one line, for progress and reports
  std::string packing_description;  // the same for its packing ("" = "settled packing for <group>")
  Config config;                    // fully resolved, seed included
  std::string pair;  // name of another wanted run analysed with it (force ring), or ""
};

struct Job {
  enum class Kind { Packing, Run };
  Kind kind = Kind::Run;
  std::string name;
  std::string group;
  std::string description;
  std::uint64_t seed = 0;
  Config config;
  std::string config_toml;  // toToml(config)
  int packing_job = -1;     // run: the job whose last frame it starts from
  int pair_job = -1;        // run: the paired run, or -1
  // 16 hex digits of the engine revision, the config (comment lines left
  // out) and, for a run, its packing's hash: the cache key.
  std::string hash;
  std::string trajectory;            // the cache file of the finished job
  std::size_t particles = 0;         // grains, intruder and walls
  double cost_particle_steps = 0.0;  // estimate: steps times particles
  double trajectory_bytes = 0.0;     // estimate of the file's size
};

struct Plan {
  std::string cache_dir;
  std::vector<Job> jobs;  // every packing before the runs that start from it
  // What was asked for: wanted run k is jobs[job_of_wanted[k]] (identical
  // runs wanted under two names are one job; its name is the first's).
  std::vector<WantedRun> wanted;
  std::vector<int> job_of_wanted;
  // Jobs of one group, in plan order.
  std::vector<const Job*> jobsOf(const std::string& group) const;
  int find(const std::string& job_name) const;        // -1 when absent
  int findWanted(const std::string& run_name) const;  // -1 when absent
};

// Throws ConfigError when a pair names no wanted run, when two wanted runs
// share a name but not a config, or when a packing cannot be built.
Plan planRuns(const std::vector<WantedRun>& wanted, const std::string& cache_dir);

// The config of the packing a run starts from: the run's config with every
// key that acts only after settling (actsAfterSettling) set to its default
// and run.duration_s = 0.
Config packingConfigOf(const Config& run);
// box.amplitude_cm, box.frequency_hz, box.ramp_*, run.duration_s and every
// output.* key: the keys a packing does not depend on.
bool actsAfterSettling(std::string_view qualified_key);

// FNV-1a, 64 bits, as 16 hex digits.
std::string hashText(const std::string& text);

// The cost estimate of one job, in particle-steps (settling is assumed to
// stop after a third of run.settle_s, which is typical).
double estimateCost(const Config& config, bool packing, std::size_t particles);

}  // namespace shakebox::study
