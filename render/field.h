#pragma once
// Velocity fields: one arrow per grid cell, centred on the cell, length
// proportional to the speed, with a reference arrow giving its value and
// unit; masked cells are left empty. Optionally over a faded snapshot, with
// the intruder drawn.
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "render/canvas.h"
#include "render/plot.h"
#include "render/snapshot.h"

namespace shakebox::render {

struct VectorFieldData {
  std::span<const double> x_edges_cm;   // nx + 1 cell edges, increasing
  std::span<const double> y_edges_cm;   // ny + 1
  std::span<const double> vx_cm_per_s;  // nx × ny, cell (ix, iy) at iy * nx + ix
  std::span<const double> vy_cm_per_s;
  std::span<const std::uint8_t> masked;  // empty, or nx × ny; non-zero: too few samples
};

struct CircleCm {
  double x_cm = 0.0;
  double y_cm = 0.0;
  double radius_cm = 0.0;
};

struct FieldOptions {
  // Arrow length per speed in seconds (cm of arrow per cm/s). Default:
  // autoArrowScale. Give the same value to panels that are to be compared.
  std::optional<double> arrow_scale_s;
  // Speed of the reference arrow; default: the largest 1-2-5 value not above
  // the 95th percentile of the speeds.
  std::optional<double> reference_cm_per_s;
  std::string unit = "cm s^{-1}";
  bool reference_arrow = true;  // the key in the top-right corner
  std::optional<CircleCm> intruder;
  std::optional<SnapshotData> background;  // drawn faded under the arrows
  float background_fade = 0.72f;
  Color arrow_color = colors::kBlack;
};

// Seconds per cm of arrow such that the 95th percentile of the speeds of the
// unmasked cells gives an arrow 0.9 cells long (the smaller cell side).
// Returns 0 when every unmasked cell is at rest. Validates like addVectorField.
double autoArrowScale(const VectorFieldData& field);

// Validates (throws std::invalid_argument naming the array: edges that are
// not increasing or finite, sizes that do not match nx × ny, a NaN velocity
// in an unmasked cell, a non-positive arrow scale), sets up `axes` (equal
// aspect, cm labels, the grid's extent) and adds the arrows as a layer.
void addVectorField(Axes& axes, const VectorFieldData& field, const FieldOptions& options = {});

}  // namespace shakebox::render
