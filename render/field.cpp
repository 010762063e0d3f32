#include "render/field.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "render/ticks.h"

namespace shakebox::render {

namespace {

[[noreturn]] void fieldError(const std::string& what) {
  throw std::invalid_argument("vector field: " + what);
}

void checkEdges(std::span<const double> edges, const char* name) {
  if (edges.size() < 2) {
    fieldError(std::string(name) + " has " + std::to_string(edges.size()) +
               " values; it needs at least 2 (one cell)");
  }
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (!std::isfinite(edges[i]) || (i > 0 && !(edges[i] > edges[i - 1]))) {
      std::ostringstream msg;
      msg << name << "[" << i << "] = " << edges[i] << " is not finite and increasing";
      fieldError(msg.str());
    }
  }
}

struct Grid {
  std::size_t nx = 0, ny = 0;
};

Grid validate(const VectorFieldData& f) {
  checkEdges(f.x_edges_cm, "x_edges_cm");
  checkEdges(f.y_edges_cm, "y_edges_cm");
  const Grid g{f.x_edges_cm.size() - 1, f.y_edges_cm.size() - 1};
  const std::size_t cells = g.nx * g.ny;
  auto sizeCheck = [&](std::size_t size, const char* name) {
    if (size != cells) {
      fieldError(std::string(name) + " has " + std::to_string(size) + " values, expected nx*ny = " +
                 std::to_string(g.nx) + "*" + std::to_string(g.ny) + " = " + std::to_string(cells));
    }
  };
  sizeCheck(f.vx_cm_per_s.size(), "vx_cm_per_s");
  sizeCheck(f.vy_cm_per_s.size(), "vy_cm_per_s");
  if (!f.masked.empty()) sizeCheck(f.masked.size(), "masked");
  for (std::size_t i = 0; i < cells; ++i) {
    if (!f.masked.empty() && f.masked[i] != 0) continue;
    if (!std::isfinite(f.vx_cm_per_s[i]) || !std::isfinite(f.vy_cm_per_s[i])) {
      std::ostringstream msg;
      msg << "velocity of cell (ix " << i % g.nx << ", iy " << i / g.nx << ") is ("
          << f.vx_cm_per_s[i] << ", " << f.vy_cm_per_s[i] << ") cm/s and the cell is not masked";
      fieldError(msg.str());
    }
  }
  return g;
}

std::vector<double> speeds(const VectorFieldData& f) {
  std::vector<double> s;
  for (std::size_t i = 0; i < f.vx_cm_per_s.size(); ++i) {
    if (!f.masked.empty() && f.masked[i] != 0) continue;
    s.push_back(std::hypot(f.vx_cm_per_s[i], f.vy_cm_per_s[i]));
  }
  std::sort(s.begin(), s.end());
  return s;
}

double percentile95(const std::vector<double>& sorted) {
  if (sorted.empty()) return 0.0;
  const std::size_t k = static_cast<std::size_t>(std::floor(0.95 * double(sorted.size() - 1)));
  return sorted[k];
}

double smallestCell(const VectorFieldData& f) {
  double cell = 1e300;
  for (std::size_t i = 1; i < f.x_edges_cm.size(); ++i) {
    cell = std::min(cell, f.x_edges_cm[i] - f.x_edges_cm[i - 1]);
  }
  for (std::size_t i = 1; i < f.y_edges_cm.size(); ++i) {
    cell = std::min(cell, f.y_edges_cm[i] - f.y_edges_cm[i - 1]);
  }
  return cell;
}

struct FieldCopy {
  std::vector<double> x_edges, y_edges, vx, vy;
  std::vector<std::uint8_t> masked;
};

// Seconds per cm of arrow that give the 95th-percentile speed 0.9 of a cell.
double scaleFor(double p95_cm_per_s, double cell_cm) {
  return p95_cm_per_s > 0.0 ? 0.9 * cell_cm / p95_cm_per_s : 0.0;
}

}  // namespace

double autoArrowScale(const VectorFieldData& field) {
  validate(field);
  return scaleFor(percentile95(speeds(field)), smallestCell(field));
}

void addVectorField(Axes& axes, const VectorFieldData& field, const FieldOptions& options) {
  const Grid g = validate(field);
  if (options.arrow_scale_s &&
      !(*options.arrow_scale_s > 0.0 && std::isfinite(*options.arrow_scale_s))) {
    fieldError("arrow scale " + std::to_string(*options.arrow_scale_s) + " s must be > 0");
  }
  const double p95 = percentile95(speeds(field));
  const double scale_s = options.arrow_scale_s.value_or(scaleFor(p95, smallestCell(field)));
  double reference = options.reference_cm_per_s.value_or(p95 > 0.0 ? niceFloor(p95) : 0.0);
  if (!options.reference_arrow) reference = 0.0;
  if (options.reference_cm_per_s &&
      !(*options.reference_cm_per_s > 0.0 && std::isfinite(*options.reference_cm_per_s))) {
    fieldError("reference speed " + std::to_string(*options.reference_cm_per_s) +
               " cm/s must be > 0");
  }
  auto f = std::make_shared<FieldCopy>();
  f->x_edges.assign(field.x_edges_cm.begin(), field.x_edges_cm.end());
  f->y_edges.assign(field.y_edges_cm.begin(), field.y_edges_cm.end());
  f->vx.assign(field.vx_cm_per_s.begin(), field.vx_cm_per_s.end());
  f->vy.assign(field.vy_cm_per_s.begin(), field.vy_cm_per_s.end());
  f->masked.assign(field.masked.begin(), field.masked.end());
  const double cell_cm = smallestCell(field);

  const Bounds extent{f->x_edges.front(), f->x_edges.back(), f->y_edges.front(), f->y_edges.back()};
  if (options.background) {
    SnapshotOptions snap;
    snap.fade = options.background_fade;
    snap.view_cm = extent;
    addSnapshot(axes, *options.background, snap);
  }
  axes.equal_aspect = true;
  axes.x.min = extent.x0;
  axes.x.max = extent.x1;
  axes.y.min = extent.y0;
  axes.y.max = extent.y1;
  if (axes.x.label.empty()) axes.x.label = "x (cm)";
  if (axes.y.label.empty()) axes.y.label = "y (cm)";
  if (options.intruder) {
    const CircleCm c = *options.intruder;
    axes.addBackgroundLayer([c](Canvas& canvas, const WorldToPixel& map) {
      const double r = c.radius_cm * map.pixelsPerUnitX();
      canvas.disk(map({c.x_cm, c.y_cm}), r, Color::rgb8(200, 200, 200), colors::kBlack,
                  std::clamp(0.05 * r, 1.0, 2.0));
    });
  }
  const Color color = options.arrow_color;
  const std::string unit = options.unit;
  axes.addLayer(
      [f, g, scale_s, reference, cell_cm, color, unit](Canvas& canvas, const WorldToPixel& map) {
        const double ppcm = map.pixelsPerUnitX();
        const double cell_px = cell_cm * ppcm;
        ArrowStyle style{color, std::clamp(0.07 * cell_px, 0.8, 2.2), 0.3 * cell_px,
                         0.26 * cell_px};
        for (std::size_t iy = 0; iy < g.ny; ++iy) {
          for (std::size_t ix = 0; ix < g.nx; ++ix) {
            const std::size_t i = iy * g.nx + ix;
            if (!f->masked.empty() && f->masked[i] != 0) continue;
            const double cx = 0.5 * (f->x_edges[ix] + f->x_edges[ix + 1]);
            const double cy = 0.5 * (f->y_edges[iy] + f->y_edges[iy + 1]);
            const double hx = 0.5 * f->vx[i] * scale_s, hy = 0.5 * f->vy[i] * scale_s;
            canvas.arrow(map({cx - hx, cy - hy}), map({cx + hx, cy + hy}), style);
          }
        }
        if (!(reference > 0.0) || !(scale_s > 0.0)) return;
        // Reference arrow in a white box at the top right of the data rectangle.
        const double text_px = 12.0;
        char value[32];
        std::snprintf(value, sizeof value, "%g", reference);
        const std::string label = std::string(value) + " " + unit;
        const double length_px = reference * scale_s * ppcm;
        const double label_w = canvas.measureText(label, text_px).width_px;
        const double pad = 6.0;
        const Rect data = map.pixels();
        const double w = pad + length_px + pad + label_w + pad, h = 2.0 * pad + 1.4 * text_px;
        const Rect box{data.right() - 4.0 - w, data.y + 4.0, w, h};
        canvas.fillRect(box, Color{1.0f, 1.0f, 1.0f, 0.92f});
        canvas.strokeRect(box.inset(0.5, 0.5, 0.5, 0.5),
                          {Color{0.6f, 0.6f, 0.6f, 1.0f}, 1.0, Dash::none(), LineCap::Butt});
        const double yc = box.y + 0.5 * h;
        canvas.arrow({box.x + pad, yc}, {box.x + pad + length_px, yc}, style);
        canvas.text({box.x + 2.0 * pad + length_px, yc}, label,
                    {text_px, colors::kBlack, HAlign::Left, VAlign::Middle});
      },
      extent);
}

}  // namespace shakebox::render
