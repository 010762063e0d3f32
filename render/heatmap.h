#pragma once
// A heat map on a categorical grid (a phase diagram over two parameters):
// one cell per pair of values, coloured by its value on a colour map with a
// colour bar, the value written in the cell, cells without a value grey,
// marked cells hatched (e.g. where some runs were censored).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "render/colormap.h"
#include "render/plot.h"

namespace shakebox::render {

struct HeatMapData {
  std::size_t nx = 0, ny = 0;
  std::vector<double> values;  // ny × nx, cell (i, j) at j * nx + i; NaN: no value
  // Empty, or one text per cell written in it ('\n' breaks lines); empty
  // strings leave the cell blank.
  std::vector<std::string> texts;
  std::vector<std::uint8_t> marked;   // empty, or one per cell: non-zero hatched
  std::vector<std::string> x_labels;  // nx: the columns' values
  std::vector<std::string> y_labels;  // ny: the rows' values
};

struct HeatMapOptions {
  std::optional<ColorScale> scale;  // default: viridis over the values' range
  std::string colorbar_label;
  Color missing = Color{0.85f, 0.85f, 0.85f, 1.0f};
  double text_px = 12.0;  // shrinks to fit a cell
};

// Validates (std::invalid_argument naming the array: sizes that do not
// match nx × ny, labels that do not match nx or ny, an infinite value), sets
// up `axes` (ticks at the cells' centres with the labels, limits at the
// cells' edges, the colour bar) and adds the cells as a layer.
void addHeatMap(Axes& axes, const HeatMapData& data, const HeatMapOptions& options = {});

}  // namespace shakebox::render
