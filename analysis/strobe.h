#pragma once
// The in-memory input of the strobe-based measurements (SPEC §5.1, 5.2, 5.5):
// the packing once per drive period, in the box frame. Built from a
// trajectory by analysis/load.h, or by hand in tests.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/results.h"

namespace shakebox::analysis {

struct StrobeSeries {
  double box_width_cm = 0.0;
  // x periodic with period box_width_cm (box.sides = "periodic"): x of the
  // frames wrapped into [0, W), no side walls.
  bool periodic_x = false;
  std::vector<double> radius_cm;      // [N]
  std::vector<std::int32_t> species;  // [N], traj::Species values
  std::vector<double> time_s;         // [S] time of each strobe frame
  std::vector<double> frequency_hz;   // [S] drive frequency there; empty when unknown
  // [S][N*2]: x as in the file, y above the floor line (lab y - box offset).
  std::vector<std::vector<double>> position_cm;
  std::vector<std::size_t> frame;  // [S] source frame index (tests may leave it empty)
  int frames_per_period = 1;
  std::size_t strobe_offset = 0;

  std::size_t strobes() const { return time_s.size(); }
  std::size_t particles() const { return species.size(); }
  std::size_t periods() const { return strobes() < 2 ? 0 : strobes() - 1; }
  double x(std::size_t s, std::size_t i) const { return position_cm[s][2 * i]; }
  double y(std::size_t s, std::size_t i) const { return position_cm[s][2 * i + 1]; }
};

// Particle i's x displacement over period p (strobe p to p + 1) and its
// mean x over it. With periodic x both by the minimum image, the mean
// wrapped into [0, W): a grain that crossed the seam moved a little, not
// across the box.
double displacementX(const StrobeSeries& series, std::size_t p, std::size_t i);
double meanX(const StrobeSeries& series, std::size_t p, std::size_t i);

// Throws analysis::Error when the arrays disagree in size.
void validate(const StrobeSeries& series);

// Whether particle i enters the velocity field and the flux: grains always,
// the intruder only on request, walls never.
bool countsAsGrain(std::int32_t species, bool include_intruder);

// Frame indices of the strobe frames: offset, offset + k, offset + 2k, ...
// below frame_count. Throws analysis::Error when offset >= k or k < 1.
std::vector<std::size_t> strobeFrameIndices(std::size_t frame_count, int frames_per_period,
                                            std::size_t offset);

// Picks periods [first, first + count) of the series. When the series is
// shorter, it uses what is there (the tail after `first`; or all periods when
// even `first` is out of reach), sets `shortened` and appends a warning that
// says what was asked and what is used. Throws analysis::MissingInput when the
// series has no period at all.
Window chooseWindow(const StrobeSeries& series, std::size_t first, std::size_t count,
                    std::vector<std::string>& warnings);

}  // namespace shakebox::analysis
