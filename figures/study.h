#pragma once
// What the figures are drawn from: every run of the plan with its analysis.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "analysis/results.h"
#include "figures/plan.h"
#include "study/pool.h"

namespace shakebox::figures {

struct RunResult {
  std::string recipe;
  std::string comment;  // the recipe's description
  std::uint64_t seed = 0;
  std::string trajectory;  // the run's trajectory (cache)
  std::string packing;     // the trajectory of the packing it started from
  bool ok = false;         // simulated and analysed
  std::string failure;     // why not
  double wall_s =
      0.0;  // wall time of its simulation: this call's, or an earlier call's when cached
  bool wall_recorded = false;      // cached: wall_s is the earlier call's (cache/speed.tsv)
  double max_overlap_ratio = 0.0;  // largest ξ / min(R) while shaking (0 when cached)
  bool cached = false;
  double frequency_hz = 0.0;        // at t = 0
  double intruder_radius_cm = 0.0;  // 0 = none
  double width_cm = 0.0;
  analysis::AnalysisResults results;  // valid when ok
};

struct Study {
  Profile profile;
  std::vector<RunResult> runs;
  // The run of `recipe` with `seed`, or nullptr when absent or failed.
  const RunResult* find(const std::string& recipe, std::uint64_t seed) const;
  // Every successful run of `recipe`, one per seed.
  std::vector<const RunResult*> all(const std::string& recipe) const;
  // The first successful run of `recipe` (lowest seed), or nullptr.
  const RunResult* first(const std::string& recipe) const;
};

// Analyses every finished run of the plan (writing <analysis_dir>/<job>.h5),
// with the window the profile sets for its length, and the force ring paired
// with the run the recipe names.
Study analysePlan(const Plan& plan, const std::vector<study::JobOutcome>& outcomes,
                  const std::string& analysis_dir,
                  const std::function<void(const std::string&)>& log);

// Reads a study back from analysis files written by analysePlan (for redrawing
// and for the figure regression test): every <dir>/*.h5 whose name is
// recipe@s<seed>.h5; a <name>.packing.h5 beside it is the run's packing.
Study loadStudy(const std::string& analysis_dir, const Profile& profile);

}  // namespace shakebox::figures
