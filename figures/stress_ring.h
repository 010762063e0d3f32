#pragma once
// Claim 4 (the force ring) seen in the continuum: the coarse-grained contact
// pressure over the ring's region around the intruder (4.5-8 cm from its
// centre, lower and upper halves), with and without the intruder, from the
// window runs that record their contacts (analyze --fields).
#include <string>

#include "figures/study.h"

namespace shakebox::figures {

struct RingPressure {
  bool measured = false;
  std::size_t seeds = 0, frames = 0;  // frames per run
  // Mean over strobe frames of the cells' mean tr σᶜ / 2 in the region
  // (dyn cm⁻¹) and its block standard error (5 blocks), averaged over seeds.
  double with_dyn_per_cm[3] = {0, 0, 0}, with_err[3] = {0, 0, 0};
  double without_dyn_per_cm[3] = {0, 0, 0}, without_err[3] = {0, 0, 0};
  // 100 (with / without − 1), whole, lower, upper; errors propagated.
  double excess_percent[3] = {0, 0, 0}, excess_err[3] = {0, 0, 0};
  // With several seeds: the standard error of the excess between them (0 with
  // one); the readings take the larger of it and the within-run error.
  double excess_seed_err[3] = {0, 0, 0};
  double excessError(int part) const {
    return excess_err[part] > excess_seed_err[part] ? excess_err[part] : excess_seed_err[part];
  }
  std::string why_not;
};

// At frequency `f_hz` (recipes window_f<f>_r4.0 and window_f<f>_none): the
// ring centred, frame by frame, at the intruder's position at that frame's
// time (its track), the same cells in the run without it.
RingPressure ringPressure(const Study& study, double f_hz);

// The report's paragraph: both frequencies, beside the force ring's claim.
std::string ringPressureDiscussion(const Study& study);

}  // namespace shakebox::figures
