#pragma once
// The intruder's rise speed (segregation velocity): how fast it climbs once
// it has left the bottom, from its height track (SPEC §5.3 and
// analyseIntruderHeight). A run in which it did not get to the top within
// the run gives no speed: such runs are left out and counted, never given
// the speed of a climb that did not end.
#include <string>

#include "analysis/results.h"

namespace shakebox::analysis {

struct RiseSpeed {
  bool measured = false;
  double speed_cm_per_s = 0.0;  // when measured
  double from_s = 0.0;          // leaving the bottom: time_s[0] + waiting_time_s
  double to_s = 0.0;            // arriving at the top: arrival_time_s
  std::size_t samples = 0;      // track samples in [from_s, to_s]
  std::string why_not;          // when not measured
};

// The least-squares slope of height_cm against time_s over the samples
// from leaving the bottom (the first height above start + threshold) to
// arriving at the top (the top phase's first sample), for a track whose
// derived fields analyseIntruderHeight has filled. Not measured when the
// intruder did not rise, did not reach the top phase, or was still climbing
// there (at_top false: the top is not yet the surface), or when fewer than
// two samples lie in the climb.
RiseSpeed riseSpeed(const IntruderResult& intruder);

}  // namespace shakebox::analysis
