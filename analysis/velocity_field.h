#pragma once
// SPEC §5.1: the period-averaged velocity field on a grid.
#include <cstddef>
#include <cstdint>

#include "analysis/results.h"
#include "analysis/strobe.h"

namespace shakebox::analysis {

struct FieldOptions {
  double cell_cm = 2.0;        // square cells
  double height_cm = 0.0;      // top of the grid; must be > 0 (analyze derives it from the surface)
  std::int64_t min_count = 5;  // cells with fewer samples are masked
  bool include_intruder = false;
};

// Grid edges 0, c, 2c, ... up to `extent_cm`; the last cell is cut at the
// extent when it is not a multiple of c. Throws analysis::Error for c <= 0.
std::vector<double> gridEdges(double extent_cm, double cell_cm);

// For each counted particle and each period p in the window, one sample:
// velocity (r(p+1) - r(p)) / (t(p+1) - t(p)), binned at the mean position
// (r(p) + r(p+1)) / 2 over the grid [0, W] x [0, height]. A sample exactly on
// the top or right edge goes to the last cell; outside the grid it is counted
// in samples_outside. With periodic x, displacement and mean x by the
// minimum image (strobe.h: displacementX, meanX).
VelocityField velocityField(const StrobeSeries& series, const Window& window,
                            const FieldOptions& options);

// The cell holding (x, y) and its values.
struct CellValue {
  bool inside = false;
  std::size_t i = 0, j = 0;
  double vx_cm_per_s = 0.0, vy_cm_per_s = 0.0;
  std::int64_t count = 0;
  bool masked = true;
};
CellValue cellAt(const VelocityField& field, double x_cm, double y_cm);

}  // namespace shakebox::analysis
