#include "render/scalar_field.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace shakebox::render {

namespace {

[[noreturn]] void fieldError(const std::string& what) {
  throw std::invalid_argument("scalar field: " + what);
}

void checkCentres(std::span<const double> c, double cell, const char* name) {
  if (c.empty()) fieldError(std::string(name) + " is empty");
  for (std::size_t i = 0; i < c.size(); ++i) {
    const bool even = i == 0 || std::fabs(c[i] - c[i - 1] - cell) <= 1e-6 * cell;
    if (!std::isfinite(c[i]) || !even) {
      std::ostringstream msg;
      msg << name << "[" << i << "] = " << c[i] << " is not finite and " << cell
          << " cm after the one before";
      fieldError(msg.str());
    }
  }
}

struct Copy {
  std::vector<double> x, y, values, stress, angle;
  std::vector<std::uint8_t> masked, covered;  // covered: under the intruder
  double cell = 1.0;
  bool shown(std::size_t c) const { return masked.empty() || masked[c] == 0; }
  bool open(std::size_t c) const { return shown(c) && covered[c] == 0; }
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::floor(q * static_cast<double>(v.size() - 1)))];
}

}  // namespace

void addScalarField(Axes& axes, const ScalarFieldData& field, const ScalarFieldOptions& o) {
  if (!(field.cell_cm > 0.0) || !std::isfinite(field.cell_cm))
    fieldError("cell " + std::to_string(field.cell_cm) + " cm must be > 0");
  checkCentres(field.x_cm, field.cell_cm, "x_cm");
  checkCentres(field.y_cm, field.cell_cm, "y_cm");
  const std::size_t nx = field.x_cm.size(), ny = field.y_cm.size(), cells = nx * ny;
  auto sizeCheck = [&](std::size_t size, std::size_t per_cell, const char* name) {
    if (size != cells * per_cell)
      fieldError(std::string(name) + " has " + std::to_string(size) + " values, expected " +
                 std::to_string(cells * per_cell) + " (" + std::to_string(ny) + " x " +
                 std::to_string(nx) + " cells x " + std::to_string(per_cell) + ")");
  };
  sizeCheck(field.values.size(), 1, "values");
  if (!field.masked.empty()) sizeCheck(field.masked.size(), 1, "masked");
  auto c = std::make_shared<Copy>();
  c->x.assign(field.x_cm.begin(), field.x_cm.end());
  c->y.assign(field.y_cm.begin(), field.y_cm.end());
  c->values.assign(field.values.begin(), field.values.end());
  c->masked.assign(field.masked.begin(), field.masked.end());
  c->cell = field.cell_cm;
  c->covered.assign(cells, 0);
  if (o.intruder)
    for (std::size_t k = 0; k < cells; ++k)
      c->covered[k] = std::hypot(c->x[k % nx] - o.intruder->x_cm, c->y[k / nx] - o.intruder->y_cm) <
                      o.intruder->radius_cm;
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t k = 0; k < cells; ++k) {
    if (!c->shown(k)) continue;
    if (!std::isfinite(c->values[k]))
      fieldError("value of cell (ix " + std::to_string(k % nx) + ", iy " + std::to_string(k / nx) +
                 ") is not finite and the cell is not masked");
    if (c->covered[k]) continue;
    lo = std::min(lo, c->values[k]);
    hi = std::max(hi, c->values[k]);
  }
  if (lo > hi) fieldError("every cell is masked");
  lo = o.vmin.value_or(lo);
  hi = o.vmax.value_or(hi);
  if (!(hi > lo)) {
    if (o.vmin && o.vmax) {
      std::ostringstream msg;
      msg << "colour range [" << lo << ", " << hi << "] is empty";
      fieldError(msg.str());
    }
    const double pad = hi != 0.0 ? 0.05 * std::fabs(hi) : 1.0;  // a uniform field
    lo -= pad;
    hi += pad;
  }
  const ColorScale scale{o.map, lo, hi};
  axes.colorbar = ColorBar{scale, o.label};

  double cross_scale = 0.0;
  int every = 1;
  if (o.crosses) {
    sizeCheck(o.crosses->stress.size(), 2, "principal stresses");
    sizeCheck(o.crosses->angle_rad.size(), 1, "principal angles");
    if (o.crosses->every < 1)
      fieldError("crosses every " + std::to_string(o.crosses->every) +
                 " cells: must be at least 1");
    c->stress.assign(o.crosses->stress.begin(), o.crosses->stress.end());
    c->angle.assign(o.crosses->angle_rad.begin(), o.crosses->angle_rad.end());
    every = o.crosses->every;
    std::vector<double> largest;
    for (std::size_t k = 0; k < cells; ++k)
      if (c->open(k)) largest.push_back(std::fabs(c->stress[2 * k]));
    cross_scale = o.crosses->scale.value_or(percentile(largest, 0.95));
    if (o.crosses->scale && !(cross_scale > 0.0 && std::isfinite(cross_scale)))
      fieldError("cross scale " + std::to_string(cross_scale) + " must be > 0");
  }

  const Bounds extent{c->x.front() - 0.5 * c->cell, c->x.back() + 0.5 * c->cell,
                      c->y.front() - 0.5 * c->cell, c->y.back() + 0.5 * c->cell};
  axes.equal_aspect = true;
  axes.x.min = extent.x0;
  axes.x.max = extent.x1;
  axes.y.min = extent.y0;
  axes.y.max = extent.y1;
  if (axes.x.label.empty()) axes.x.label = "x (cm)";
  if (axes.y.label.empty()) axes.y.label = "y (cm)";
  axes.addBackgroundLayer(
      [c, scale, nx, ny](Canvas& canvas, const WorldToPixel& map) {
        const Color pale = Color::rgb8(236, 236, 236);
        for (std::size_t j = 0; j < ny; ++j)
          for (std::size_t i = 0; i < nx; ++i) {
            const std::size_t k = j * nx + i;
            // Cells meet without seams: each from its corner to the next's.
            const Point a = map({c->x[i] - 0.5 * c->cell, c->y[j] + 0.5 * c->cell});
            const Point b = map({c->x[i] + 0.5 * c->cell, c->y[j] - 0.5 * c->cell});
            canvas.fillRect({a.x, a.y, b.x - a.x, b.y - a.y},
                            c->shown(k) ? scale(c->values[k]) : pale);
          }
      },
      extent);
  const double line = o.line_scale;
  if (o.crosses && cross_scale > 0.0) {
    axes.addLayer(
        [c, nx, ny, every, cross_scale, line](Canvas& canvas, const WorldToPixel& map) {
          const double half_spacing = 0.5 * every * c->cell;
          const Stroke compression{colors::kBlack, 1.3 * line, Dash::none(), LineCap::Butt};
          const Stroke tension{Color::rgb8(213, 40, 40), 1.3 * line, Dash::none(), LineCap::Butt};
          const std::size_t start = static_cast<std::size_t>(every / 2);
          for (std::size_t j = start; j < ny; j += static_cast<std::size_t>(every))
            for (std::size_t i = start; i < nx; i += static_cast<std::size_t>(every)) {
              const std::size_t k = j * nx + i;
              if (!c->open(k)) continue;
              for (int axis = 0; axis < 2; ++axis) {
                const double s = c->stress[2 * k + axis];
                const double arm = std::min(1.0, std::fabs(s) / cross_scale) * 0.9 * half_spacing;
                const double a = c->angle[k] + (axis == 0 ? 0.0 : 0.5 * M_PI);
                const double dx = arm * std::cos(a), dy = arm * std::sin(a);
                canvas.line(map({c->x[i] - dx, c->y[j] - dy}), map({c->x[i] + dx, c->y[j] + dy}),
                            s >= 0.0 ? compression : tension);
              }
            }
        },
        extent);
  }
  if (o.intruder) {
    const CircleCm in = *o.intruder;
    axes.addLayer([in, line](Canvas& canvas, const WorldToPixel& map) {
      const double r = in.radius_cm * map.pixelsPerUnitX();
      canvas.disk(map({in.x_cm, in.y_cm}), r, Color::rgb8(225, 225, 225), colors::kBlack,
                  std::clamp(0.05 * r, 1.0, 2.0) * line);
    });
  }
}

}  // namespace shakebox::render
