#include "render/heatmap.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace shakebox::render {

namespace {

[[noreturn]] void heatError(const std::string& what) {
  throw std::invalid_argument("heat map: " + what);
}

void checkSize(std::size_t size, std::size_t expected, const char* name, bool optional) {
  if ((optional && size == 0) || size == expected) return;
  heatError(std::string(name) + " has " + std::to_string(size) + " entries, expected " +
            std::to_string(expected));
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// Black on light cells, white on dark ones (relative luminance of sRGB).
Color textOn(const Color& c) {
  const double lum = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
  return lum > 0.45 ? colors::kBlack : colors::kWhite;
}

}  // namespace

void addHeatMap(Axes& axes, const HeatMapData& d, const HeatMapOptions& o) {
  if (d.nx == 0 || d.ny == 0) heatError("the grid is empty (nx or ny is 0)");
  const std::size_t cells = d.nx * d.ny;
  checkSize(d.values.size(), cells, "values", false);
  checkSize(d.texts.size(), cells, "texts", true);
  checkSize(d.marked.size(), cells, "marked", true);
  checkSize(d.x_labels.size(), d.nx, "x_labels", true);
  checkSize(d.y_labels.size(), d.ny, "y_labels", true);
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t k = 0; k < cells; ++k) {
    if (std::isinf(d.values[k])) {
      std::ostringstream msg;
      msg << "value of cell (" << k % d.nx << ", " << k / d.nx << ") is " << d.values[k];
      heatError(msg.str());
    }
    if (std::isnan(d.values[k])) continue;
    lo = std::min(lo, d.values[k]);
    hi = std::max(hi, d.values[k]);
  }
  ColorScale scale;
  if (o.scale) {
    scale = *o.scale;
  } else if (lo <= hi) {
    scale.lo = lo;
    scale.hi = hi > lo ? hi : lo + (lo != 0.0 ? 0.1 * std::fabs(lo) : 1.0);
  }
  axes.x.min = -0.5;
  axes.x.max = static_cast<double>(d.nx) - 0.5;
  axes.y.min = -0.5;
  axes.y.max = static_cast<double>(d.ny) - 0.5;
  axes.x.ticks.clear();
  axes.y.ticks.clear();
  for (std::size_t i = 0; i < d.nx; ++i) axes.x.ticks.push_back(static_cast<double>(i));
  for (std::size_t j = 0; j < d.ny; ++j) axes.y.ticks.push_back(static_cast<double>(j));
  axes.x.tick_texts = d.x_labels;
  axes.y.tick_texts = d.y_labels;
  axes.legend = LegendPlace::None;
  if (lo <= hi) axes.colorbar = ColorBar{scale, o.colorbar_label};

  auto data = std::make_shared<HeatMapData>(d);
  const HeatMapOptions options = o;
  axes.addBackgroundLayer(
      [data, options, scale](Canvas& c, const WorldToPixel& map) {
        for (std::size_t j = 0; j < data->ny; ++j)
          for (std::size_t i = 0; i < data->nx; ++i) {
            const std::size_t k = j * data->nx + i;
            const double v = data->values[k];
            const Point a = map({double(i) - 0.5, double(j) + 0.5});
            const Point b = map({double(i) + 0.5, double(j) - 0.5});
            const Rect cell{a.x, a.y, b.x - a.x, b.y - a.y};
            const Color fill = std::isnan(v) ? options.missing : scale(v);
            c.fillRect(cell, fill);
            if (!data->marked.empty() && data->marked[k]) {
              // Hatching: diagonal lines 8 px apart, inside the cell.
              c.pushClip(cell);
              const Stroke hatch{textOn(fill).withAlpha(0.45f), 1.0, Dash::none(), LineCap::Butt};
              for (double s = -cell.h; s < cell.w; s += 8.0)
                c.line({cell.x + s, cell.bottom()}, {cell.x + s + cell.h, cell.y}, hatch);
              c.popClip();
            }
            c.strokeRect(cell, {colors::kWhite, 1.0, Dash::none(), LineCap::Butt});
            if (data->texts.empty() || data->texts[k].empty()) continue;
            const auto text = lines(data->texts[k]);
            double size = options.text_px;
            for (const auto& line : text) {
              const double w = c.measureText(line, size).width_px;
              if (w > 0.9 * cell.w) size = std::max(0.5 * options.text_px, size * 0.9 * cell.w / w);
            }
            const double step = 1.25 * size;
            double y = cell.center().y - 0.5 * step * double(text.size() - 1);
            for (const auto& line : text) {
              c.text({cell.center().x, y}, line,
                     {size, textOn(fill), HAlign::Center, VAlign::Middle});
              y += step;
            }
          }
      },
      Bounds{-0.5, double(d.nx) - 0.5, -0.5, double(d.ny) - 0.5});
}

}  // namespace shakebox::render
