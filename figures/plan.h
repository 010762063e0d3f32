#pragma once
// The figures pipeline's plan: recipes (figures/recipes/*.toml, one per
// scenario, each a set of config overrides on recipes/base.toml) and a profile
// (figures/profiles/<name>.toml: window lengths, rise and ramp durations,
// seeds) become a list of jobs, each with its fully resolved engine config.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/config.h"

namespace shakebox::figures {

struct Profile {
  std::string name;
  std::vector<std::uint64_t> seeds;        // every case
  std::vector<std::uint64_t> onset_seeds;  // cases near the onset (recipe onset = true)
  int skip_periods = 20;                   // window runs: transient skipped
  int average_periods = 50;                // window runs: periods averaged
  double rise_s = 90.0;                    // rise runs
  double ramp_s = 120.0;                   // each branch of the ramp
  // [override] "section.key" = value: applied to every recipe after its own
  // keys (the CI fixture profile shrinks the box this way).
  std::vector<std::string> overrides;
};

struct Recipe {
  std::string name;  // file stem
  std::string path;
  std::string kind;                    // "packing" or "run"
  std::string packing;                 // run: the packing recipe it starts from
  std::string length;                  // run: "window", "rise" or "ramp"
  std::string pair;                    // run: the run without the intruder, for the force ring
  bool onset = false;                  // near the onset: the profile's onset_seeds
  std::string comment;                 // the recipe's leading comment lines
  std::vector<std::string> overrides;  // section.key=value, in file order
};

struct Job {
  std::string name;  // recipe@s<seed>
  const Recipe* recipe = nullptr;
  std::uint64_t seed = 0;
  Config config;
  std::string config_toml;           // toToml(config)
  int packing_job = -1;              // run: index of the job whose last frame it starts from
  int pair_job = -1;                 // run: the paired run (force ring)
  std::string hash;                  // 16 hex digits: engine revision, config, packing's hash
  std::string trajectory;            // cache file of the finished job
  double cost_particle_steps = 0.0;  // estimate, for the ETA
};

struct Plan {
  Profile profile;
  std::map<std::string, Recipe> recipes;
  std::vector<Job> jobs;  // packings before the runs that use them
  std::string figures_dir;
  // Jobs of a recipe, one per seed, by name.
  std::vector<const Job*> jobsOf(const std::string& recipe) const;
};

// Throws ConfigError naming the file, key and value on any bad recipe or
// profile. `only` (recipe names) restricts the plan to those runs and what
// they need; empty = all.
Profile loadProfile(const std::string& figures_dir, const std::string& name);
Plan makePlan(const std::string& figures_dir, const std::string& profile,
              const std::string& cache_dir, const std::vector<std::string>& only_recipes = {});

// FNV-1a, 64 bits, as 16 hex digits.
std::string hashText(const std::string& text);

}  // namespace shakebox::figures
