#pragma once
// SPEC §5.5: the convective flux through one plane per period against the
// drive frequency, split into rising and falling branches, the transition
// frequency of each branch and the hysteresis between them.
#include <cstddef>
#include <span>

#include "analysis/results.h"
#include "analysis/strobe.h"

namespace shakebox::analysis {

struct RampOptions {
  double plane_cm = 0.0;                  // height of the plane above the floor; must be > 0
  std::size_t running_mean_periods = 10;  // M
  double threshold_sigmas = 3.0;          // k
  double reference_fraction = 0.25;       // lowest-f fraction of a branch: the fluctuation level
  double constant_tolerance_hz = 1e-9;    // |Δf| per period at or below this: constant f
  double centre_half_width_cm = 0.0;      // 0 = W/4 (as the flux)
  bool include_intruder = false;
};

// True when the drive frequency of the strobe frames spans more than 1e-6 Hz.
bool hasFrequencyRamp(const StrobeSeries& series);

// Transition of one branch, the periods given as (f, flux) in any order.
// Threshold estimator: order the periods by f (ties by input order); the
// lowest reference_fraction (at least 2 periods) give the fluctuation level:
// mean μ0 and standard deviation σ0 of the per-period flux. R_i is the
// running mean of M consecutive periods i .. i+M-1 in that order; the
// threshold is T = μ0 + k σ0 / √M. The transition is the f of period i+M-1
// (the window's highest f) for the first i at which R stays above T for M
// consecutive windows (or up to the last window); `resolution_hz` is half the
// f span of that window. Step fit: the split of the f-ordered series into two
// constant levels with the least squared error (at least 2 periods a side);
// found only when the upper level is higher; its f is the midpoint between
// the two periods at the split. Needs at least max(2M, 8) periods.
RampTransition findTransition(std::span<const double> frequency_hz,
                              std::span<const double> flux_particles, const RampOptions& options);

// Per period of the whole series: time (middle), f (mean of the two strobe
// frames), plane flux (analysis/flux.h planeFluxPerPeriod) and branch (sign of
// f(p+1) - f(p)); then the transitions of both branches and the hysteresis.
// Throws analysis::Error when the series has no drive frequency.
RampResult rampAnalysis(const StrobeSeries& series, const RampOptions& options);

}  // namespace shakebox::analysis
