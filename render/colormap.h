#pragma once
// Perceptually uniform colour maps, interpolated linearly from a 256-entry table.
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "render/color.h"

namespace shakebox::render {

class Colormap {
 public:
  // viridis (van der Walt, Smith & Firing 2015, matplotlib's default; CC0):
  // lightness rises monotonically from dark blue to yellow.
  static const Colormap& viridis();
  // Diverging, blue (negative) through light grey (0) to red (positive).
  static const Colormap& coolwarm();
  // "viridis" or "coolwarm"; throws std::invalid_argument listing the known names otherwise.
  static const Colormap& byName(std::string_view name);

  // t in [0, 1], clamped; a NaN t gives mid grey, so that a missing value is visible.
  Color operator()(double t) const;
  const std::string& name() const { return name_; }

 private:
  Colormap(std::string name, std::vector<std::array<float, 3>> table);
  std::string name_;
  std::vector<std::array<float, 3>> table_;
};

// A value range mapped onto a colour map: lo gives map(0), hi gives map(1).
struct ColorScale {
  const Colormap* map = &Colormap::viridis();
  double lo = 0.0;
  double hi = 1.0;
  Color operator()(double value) const { return (*map)(hi > lo ? (value - lo) / (hi - lo) : 0.5); }
};

}  // namespace shakebox::render
