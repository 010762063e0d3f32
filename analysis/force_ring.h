#pragma once
// SPEC §5.4: mean |F| and granular temperature of the small grains in a ring
// around the intruder, whole ring and lower / upper halves, and the relative
// excess over a paired run without the intruder.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "analysis/results.h"

namespace shakebox::analysis {

struct RingOptions {
  double inner_cm = 4.5;  // grains with inner <= |r - r_big| <= outer
  double outer_cm = 8.0;
  std::size_t blocks = 5;  // block standard error over the frames
};

// One frame's ring: per region, the grains in it, their mean |F| and their
// granular temperature <|v - v_mean|^2> with v_mean the region's mean velocity
// in that frame. Lower half: y < y_big; upper half: y >= y_big.
struct RingRegionSample {
  std::size_t grains = 0;
  double mean_force_dyn = 0.0;
  double temperature_cm2_per_s2 = 0.0;
};
struct RingSample {
  double time_s = 0.0;
  RingRegionSample whole, lower, upper;
};

// Positions, velocities and forces are [N][2] in one frame of reference (lab
// or box: only differences enter); only species 0 (grains) count.
RingSample ringSample(double time_s, std::span<const double> position_cm,
                      std::span<const double> velocity_cm_per_s, std::span<const double> force_dyn,
                      std::span<const std::int32_t> species, double centre_x_cm, double centre_y_cm,
                      const RingOptions& options);

// Time averages over the frames in which a region holds at least one grain
// (each such frame weighs the same), with block standard errors.
RingValues summariseRegion(const std::vector<RingSample>& samples,
                           RingRegionSample RingSample::*region, std::size_t blocks);

// whole / lower / upper, the per-frame series, frames and blocks.
ForceRingResult summariseRing(const std::vector<RingSample>& samples, const RingOptions& options);

// 100 (with / without - 1) with the relative errors added in quadrature:
// σ = 100 (with / without) sqrt((σ_w / with)^2 + (σ_o / without)^2). A zero
// reference gives 0 % and 0 error (the caller notes it).
RingExcess relativeExcess(const RingValues& with, const RingValues& without);

// Adds the paired run's values and the excesses to `result`.
void addPair(ForceRingResult& result, const std::vector<RingSample>& pair_samples,
             const std::string& pair_source);

}  // namespace shakebox::analysis
