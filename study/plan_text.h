#pragma once
// What `--plan` prints (study and figures alike): every job with its
// estimated cost and time, cached or to run, and what it is; the totals; and
// the time estimated for this machine.
#include <string>

#include "study/plan.h"

namespace shakebox::study {

// The speed is the median of the jobs this cache has run (pool.h's
// measuredSpeed), else one second of the first job to run measured now.
std::string planText(const Plan& plan, int workers);

}  // namespace shakebox::study
