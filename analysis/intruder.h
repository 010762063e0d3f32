#pragma once
// SPEC §5.3: the intruder's height above the floor, its waiting time and its
// oscillation at the top (whale effect); and the drive reconstruction that
// turns the lab-frame intruder track into heights above the floor.
#include <cstddef>
#include <vector>

#include "analysis/results.h"

namespace shakebox::analysis {

// The drive as written at the frames (/observables/box_offset, box_velocity,
// drive_phase, drive_frequency).
struct DriveSamples {
  std::vector<double> time_s;
  std::vector<double> phase_rad;  // unwrapped
  std::vector<double> frequency_hz;
  std::vector<double> box_offset_cm;
  std::vector<double> box_velocity_cm_per_s;
};

// y_box(t) = A sin φ(t) (SPEC §4), with A fitted to the frames and φ(t)
// interpolated between them.
struct DriveModel {
  DriveSamples samples;
  double amplitude_cm = 0.0;
  // Largest misfit at the frames of box_offset - A sin φ and of
  // box_velocity / (2π f) - A cos φ: ~1e-12 for a shakebox file.
  double max_residual_cm = 0.0;
};

// A = mean over the frames of (y sin φ + (v / 2πf) cos φ), the least-squares
// amplitude of y = A sin φ, v = 2πf A cos φ. At φ = 0 strobe frames this is
// v / 2πf, at any phase it is exact for y_box = A sin φ. Frames with f <= 0 are
// skipped (A = 0 when none is left). Throws analysis::Error when the arrays
// disagree in size or are empty.
DriveModel fitDrive(DriveSamples samples);

// φ(t) by cubic Hermite interpolation between the frames (value φ and slope
// 2πf at each end: exact for a constant f and for a linear ramp); before the
// first or after the last frame, linear extrapolation with the end slope, up
// to one frame interval (or 1 s with a single frame). Returns false outside.
bool drivePhaseAt(const DriveModel& drive, double time_s, double& phase_rad);
bool boxOffsetAt(const DriveModel& drive, double time_s, double& offset_cm);

struct IntruderOptions {
  double threshold_cm = 0.0;  // rise threshold; 0 = two mean grain diameters
  double top_fraction = 0.9;  // the top phase starts at this fraction of the rise
};

// Fills the derived fields of `r` (start, waiting time, top phase, period)
// from r.time_s and r.height_cm; r.threshold_cm must be set (> 0). Throws
// analysis::Error for an empty or unsorted series.
void analyseIntruderHeight(IntruderResult& r, const IntruderOptions& options);

}  // namespace shakebox::analysis
