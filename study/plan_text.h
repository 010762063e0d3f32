#pragma once
// What `--plan` prints (study and figures alike): every job with its
// estimated cost and time, cached or to run, and what it is; the totals; and
// the time estimated for this machine.
#include <string>

#include "study/plan.h"

namespace shakebox::study {

// The speed is the median of the jobs this cache has run (pool.h's
// measuredSpeed), else one second of the first job to run measured now,
// scaled by loadShareRatio for the machine's load at that moment.
std::string planText(const Plan& plan, int workers);

// A one-thread sample taken while `load` other threads want `cores` cores
// ran at a share min(1, cores / (load + 1)) of a core; `jobs` jobs at once
// will each get min(1, cores / (load + jobs)). Returns the second over the
// first: 1 on an idle machine with jobs <= cores, less when the jobs and the
// load together oversubscribe the cores.
double loadShareRatio(double load, int cores, int jobs);

}  // namespace shakebox::study
