#pragma once
// The steps at which `shakebox run` writes its frames while shaking, computed
// from the config alone: the first step at or after each phase target
// k·2π/frames_per_period (driven box) or each time k·frame_interval_s (box at
// rest), as core/run.cpp schedules them. The LAMMPS deck dumps at the
// strobe frames among them, so that both codes sample the same instants.
#include <cstdint>
#include <vector>

#include "core/config.h"

namespace shakebox::lammps {

// Every frame step of the shaking stage, step 0 first (steps count from the
// start of shaking, as the trajectory's /particles/all/position/step).
std::vector<std::int64_t> frameSteps(const Config& config);

// The strobe frames (phase 0 mod 2π): every frames_per_period-th frame step.
// A box at rest has no phase: then every frame step.
std::vector<std::int64_t> strobeSteps(const Config& config);

// Steps of the shaking stage: llround(run.duration_s / run.dt_s).
std::int64_t shakeSteps(const Config& config);

}  // namespace shakebox::lammps
