#pragma once
// Which numbers of two analysis files (`shakebox analyze`) are compared, and
// with which uncertainty (analysis/consistency.h judges them):
// - flux.phi: Φ(D) line by line (line k of each file: D = (k + 1/2) / L times
//   that file's surface height), with its block standard error.
// - force_ring.{whole,lower,upper}.{mean_force_dyn,temperature_cm2_per_s2},
//   the paired run's values and the excess, with their block standard errors.
// - Reported, not judged (the file holds no uncertainty for them): the
//   surface height (its stored spread is over frames, not an error of the
//   mean), the velocity field and the continuum fields (no per-cell error), the intruder's waiting
//   time and top-phase period (one run), the ramp transitions (their
//   resolution is half the running-mean window, not a standard error).
#include "analysis/consistency.h"
#include "analysis/results.h"

namespace shakebox::analysis {

NumbersComparison compareAnalyses(const AnalysisResults& expected, const AnalysisResults& actual,
                                  const ConsistencyOptions& options);

}  // namespace shakebox::analysis
