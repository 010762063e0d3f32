#pragma once
// SPEC §5.2: the surface height and the convective flux Φ(D) through 80
// height lines; and the per-period flux through one plane used by the ramp.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/results.h"
#include "analysis/strobe.h"

namespace shakebox::analysis {

struct SurfaceOptions {
  double column_cm = 2.0;  // one mean grain diameter
};

// Surface height of one strobe frame: the box width is cut into columns of
// `column_cm` (the last one narrower when W is not a multiple); in each column
// the top of the highest grain (species 0) whose centre lies in it, y + R; the
// frame's surface is the mean of these tops over the non-empty columns.
// Returns 0 when there is no grain.
double frameSurfaceHeight(const StrobeSeries& series, std::size_t strobe,
                          const SurfaceOptions& options);

// The mean and standard deviation of frameSurfaceHeight over the window's
// strobe frames first_period .. first_period + periods (both included).
SurfaceHeight surfaceHeight(const StrobeSeries& series, const Window& window,
                            const SurfaceOptions& options);

// Lines D_k = (k + 1/2) H / lines, k = 0 .. lines-1: evenly spaced by H/lines
// between the floor (D = 0) and the surface H, neither end on a line.
std::vector<double> heightLines(double surface_cm, std::size_t lines);

// +1 when a height goes from y0 to y1 across the line upwards (y0 < D <= y1),
// -1 downwards (y1 < D <= y0), else 0. The half-open rule makes a grain that
// ends exactly on a line and comes back count +1 then -1.
inline int crossing(double y0, double y1, double line_cm) {
  if (y0 < line_cm && line_cm <= y1) return 1;
  if (y1 < line_cm && line_cm <= y0) return -1;
  return 0;
}

struct FluxOptions {
  std::size_t lines = 80;
  double centre_half_width_cm = 0.0;  // 0 = W/4
  std::size_t blocks = 5;             // for the standard error
  bool include_intruder = false;
  double flow_column_cm = 4.0;  // periodic x: width of the columns of FlowBands
};

// Bands without side walls (periodic x), where "centre" and "wall" mean
// nothing: the box width is cut into round(W / column_cm) equal columns
// (at least 1), and a column is "rising" when the mean vertical
// displacement per period of the counted grains whose mean x over the
// period lies in it, over all periods of the window, is > 0; the others
// (sinking or empty) are "sinking". The rising columns play the centre's
// part in the flux, the sinking ones the walls': with walls, where the
// centre rises and the walls' bands sink, both definitions agree.
struct FlowBands {
  double column_cm = 0.0;             // the columns' actual width, W / columns
  std::vector<std::uint8_t> rising;   // per column
  std::vector<double> mean_dy_cm;     // per column: mean y(p+1) - y(p); 0 when empty
  std::vector<std::int64_t> samples;  // per column
  bool rises(double x_cm) const;      // the column of x (wrapped into [0, W)) rises
};
FlowBands flowBands(const StrobeSeries& series, const Window& window, double column_cm,
                    bool include_intruder);

// For each counted particle and period p of the window: its band is decided by
// its mean x over the period, (x(p) + x(p+1)) / 2: central when
// |x - W/2| < half width, else a wall band. With periodic x (no walls) the
// central band is the rising columns of flowBands over the window, the wall
// band the sinking ones, and the mean x is taken by the minimum image. j_centre and j_walls sum
// crossing(y(p), y(p+1), D) over the band's grains; Φ = (j_centre - j_walls)
// / periods. The standard error comes from blockEstimate over the per-period
// values of Φ.
FluxProfile fluxProfile(const StrobeSeries& series, const Window& window,
                        const FluxOptions& options, const SurfaceHeight& surface);

// Convective flux through one plane for each period p = 0 .. periods()-1 of the
// whole series: (centre up - centre down) - (walls up - walls down), bands as
// in fluxProfile (with periodic x: flowBands over the whole series).
std::vector<double> planeFluxPerPeriod(const StrobeSeries& series, double plane_cm,
                                       double centre_half_width_cm, bool include_intruder);

// How the profile's bands were cut, for a console line: "central band
// |x - W/2| < 15 cm", or with periodic x "bands by flow: rising columns
// (centre) and sinking ones (walls), 4 cm wide".
std::string fluxBandsDescription(const FluxProfile& flux);

// The peak of a flux profile and how deep the rolls reach: the largest Φ,
// its standard error and height, and the lowest line D down to which Φ stays
// at or above half the peak, going down from the peak line (the issue's
// "depth below the surface where Φ falls to half its peak" is
// surface_cm - half_depth_cm).
struct FluxPeak {
  double phi = 0.0;         // particles per period
  double stderr_phi = 0.0;  // 0 when the profile has no standard error
  double height_cm = 0.0;   // D of the peak
  double half_depth_cm = 0.0;
  double surface_cm = 0.0;
};
FluxPeak fluxPeak(const FluxProfile& flux);

}  // namespace shakebox::analysis
