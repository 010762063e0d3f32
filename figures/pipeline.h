#pragma once
// Runs a plan's simulations: independent jobs in parallel, each job after
// the packing it starts from, results cached by hash so that a second call
// redraws without re-simulating and an interrupted call resumes.
#include <functional>
#include <string>
#include <vector>

#include "figures/plan.h"

namespace shakebox::figures {

struct JobOutcome {
  bool cached = false;  // the trajectory was already there
  bool ok = false;      // the trajectory exists and the run did not go bad
  double wall_s = 0.0;  // time this call spent on it
  std::string failure;  // why not ok
  std::string summary;  // one line: particles, steps, frames
  double max_overlap_ratio = 0.0;
};

// Runs every job of `plan` whose trajectory is not cached yet, `workers` at a
// time; prints one line per job started and finished, with an ETA for the
// whole, to `log` (may be empty). Outcomes are indexed like plan.jobs.
std::vector<JobOutcome> runPlan(const Plan& plan, int workers,
                                const std::function<void(const std::string&)>& log);

}  // namespace shakebox::figures
