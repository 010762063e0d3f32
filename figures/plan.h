#pragma once
// The figures pipeline's plan: recipes (figures/recipes/*.toml, one per
// scenario, each a set of config overrides on recipes/base.toml) and a profile
// (figures/profiles/<name>.toml: window lengths, rise and ramp durations,
// seeds) become the wanted runs of the shared planner (study/plan.h), each
// with its fully resolved engine config.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/config.h"
#include "study/plan.h"

namespace shakebox::figures {

struct Profile {
  std::string name;
  std::vector<std::uint64_t> seeds;        // every case, unless a rule below gives others
  std::vector<std::uint64_t> onset_seeds;  // cases near the onset (recipe onset = true)
  // Seeds by the run's length ([window], [rise], [ramp] seeds = [...]) and
  // by recipe ([recipe_seeds] name = [...]); the most specific rule wins:
  // recipe, then length, then onset, then `seeds`.
  std::map<std::string, std::vector<std::uint64_t>> length_seeds;
  std::map<std::string, std::vector<std::uint64_t>> recipe_seeds;
  int skip_periods = 20;     // window runs: transient skipped
  int average_periods = 50;  // window runs: periods averaged
  double rise_s = 90.0;      // rise runs
  double ramp_s = 120.0;     // each branch of the ramp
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

// The seeds `profile` gives the runs of `recipe`.
const std::vector<std::uint64_t>& seedsFor(const Profile& profile, const Recipe& recipe);

// The paper's recipes as a study: every run of every recipe and seed,
// planned by the shared planner (study/plan.h). A job's group is its
// recipe's name; packing jobs are named after their packing recipe.
struct Plan : study::Plan {
  Profile profile;
  std::map<std::string, Recipe> recipes;
  std::string figures_dir;
  const Recipe& recipeOf(const study::Job& job) const { return recipes.at(job.group); }
};

// Throws ConfigError naming the file, key and value on any bad recipe or
// profile. `only` (recipe names) restricts the plan to those runs and what
// they need; empty = all.
Profile loadProfile(const std::string& figures_dir, const std::string& name);
Plan makePlan(const std::string& figures_dir, const std::string& profile,
              const std::string& cache_dir, const std::vector<std::string>& only_recipes = {});

using study::hashText;
using study::Job;

}  // namespace shakebox::figures
