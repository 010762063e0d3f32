#pragma once
// Scalar fields on a grid of square cells as colour maps with a colour bar
// (density, pressure, shear stress, temperature), masked cells left pale;
// optionally crosses of the principal stresses (each arm along a principal
// axis, its length proportional to that principal stress: black in
// compression, red in tension) and the intruder.
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "render/colormap.h"
#include "render/field.h"
#include "render/plot.h"

namespace shakebox::render {

struct ScalarFieldData {
  std::span<const double> x_cm;  // nx cell centres, cell_cm apart, increasing
  std::span<const double> y_cm;  // ny cell centres
  double cell_cm = 1.0;
  std::span<const double> values;        // [ny][nx] row-major, row j counting up
  std::span<const std::uint8_t> masked;  // empty, or [ny][nx]; non-zero: not drawn
};

struct PrincipalCrosses {
  std::span<const double> stress;     // [ny][nx][2]: σ₁ ≥ σ₂ (positive in compression)
  std::span<const double> angle_rad;  // [ny][nx]: σ₁'s axis from +x
  int every = 2;                      // a cross every this many cells each way
  // Stress whose arm reaches half the crosses' spacing; default the 95th
  // percentile of |σ₁| over the cells drawn.
  std::optional<double> scale;
};

struct ScalarFieldOptions {
  std::string label;                 // colour bar label, with the unit
  std::optional<double> vmin, vmax;  // colour range; default the unmasked cells' range
  const Colormap* map = &Colormap::viridis();
  std::optional<PrincipalCrosses> crosses;
  // Drawn as a pale disk over the field, the cells under it left out of the
  // automatic colour range and without crosses: the intruder's own stress
  // (its contacts' long branches meet at its centre) would swamp the field
  // around it.
  std::optional<CircleCm> intruder;
  double line_scale = 1.0;           // widths of the crosses and the outline (dpi / 100)
};

// Validates (std::invalid_argument naming the array: sizes that do not
// match, centres not increasing evenly, a cell that is not > 0, a NaN value
// in an unmasked cell, an empty explicit range, every cell masked), sets up
// `axes` (equal aspect, cm labels, the grid's extent, the colour bar) and
// adds the cells (and crosses, outline) as layers.
void addScalarField(Axes& axes, const ScalarFieldData& field, const ScalarFieldOptions& options);

}  // namespace shakebox::render
