#pragma once
// Convection rolls (issue 39, wide boxes): the vertical velocity of the
// period-averaged velocity field (SPEC §5.1) along a horizontal band at
// mid-height of the packing; the rolls from its sign changes (each roll
// centre is a zero crossing), their widths, and the line's dominant Fourier
// mode. Definitions and the noise threshold: analysis/README.md.
#include <cstddef>
#include <vector>

#include "analysis/results.h"

namespace shakebox::analysis {

struct RollOptions {
  double line_y_cm = 0.0;  // the line's height; must be > 0 (studies: half the surface height)
  // Rows of cells whose centre lies within line_y_cm ± band_cm / 2 are
  // averaged (at least the row holding the line).
  double band_cm = 0.0;
  bool periodic = false;        // the sides wrap: the line is a circle of length W
  double noise_sigmas = 3.0;    // a lobe counts once |vy| exceeds this many standard errors
  double relative_floor = 0.1;  // ... and this fraction of the line's largest |vy|
};

struct Rolls {
  // The line: column centres with at least one unmasked cell in the band,
  // their mean vy over those cells, and the cells averaged.
  std::vector<double> x_cm;
  std::vector<double> vy_cm_per_s;
  std::vector<int> cells;
  double line_y_cm = 0.0;
  double band_low_cm = 0.0, band_high_cm = 0.0;  // the rows averaged
  // The standard error of a column's mean, pooled over the line from the
  // spread between the band's rows (0 with one row), and the threshold
  // max(noise_sigmas * it, relative_floor * max |vy|).
  double stderr_cm_per_s = 0.0;
  double threshold_cm_per_s = 0.0;
  // Rolls: one per zero crossing between lobes beyond the threshold (with
  // walls; around the circle when periodic). centres_cm: the crossings;
  // widths_cm: the distance between the centres (|vy|-weighted) of the up-
  // and downflow beside each, a wall standing for the flow along it.
  std::size_t count = 0;
  std::vector<double> centres_cm;
  std::vector<double> widths_cm;
  double mean_width_cm = 0.0;  // W / count (the rolls tile the line); 0 without rolls
  double max_width_cm = 0.0;   // the widest roll; 0 without rolls
  // The Fourier mode of the line with the most power, as a number of rolls:
  // cos(k pi x / W) is k rolls with walls, exp(2 pi i m x / W) 2m rolls
  // periodic; its share of the power of the modes up to the line's
  // resolution (k or 2m up to its columns / 2), and its amplitude.
  std::size_t mode_rolls = 0;  // 0: no flow on the line
  double mode_power_fraction = 0.0;
  double mode_amplitude_cm_per_s = 0.0;
};

// Throws analysis::Error when the field is empty, the line lies outside it
// or no column has a value on it.
Rolls measureRolls(const VelocityField& field, const RollOptions& options);

}  // namespace shakebox::analysis
