#include "render/snapshot.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace shakebox::render {

namespace {

const Color kGrainColor = Color::rgb8(154, 184, 214);
const Color kIntruderColor = Color::rgb8(213, 94, 0);
const Color kWallColor = Color::rgb8(105, 105, 105);

[[noreturn]] void dataError(const std::string& what) {
  throw std::invalid_argument("snapshot: " + what);
}

void validate(const SnapshotData& d, SnapshotColor color) {
  const std::size_t n = d.x_cm.size();
  if (n == 0) dataError("no particles");
  auto sizeCheck = [&](std::size_t size, const char* name) {
    if (size != n) {
      dataError(std::string(name) + " has " + std::to_string(size) + " values but x_cm has " +
                std::to_string(n));
    }
  };
  sizeCheck(d.y_cm.size(), "y_cm");
  sizeCheck(d.radius_cm.size(), "radius_cm");
  sizeCheck(d.species.size(), "species");
  if (color == SnapshotColor::Speed) sizeCheck(d.speed_cm_per_s.size(), "speed_cm_per_s");
  if (color == SnapshotColor::Spin) sizeCheck(d.spin_rad_per_s.size(), "spin_rad_per_s");
  for (std::size_t i = 0; i < n; ++i) {
    std::ostringstream msg;
    if (!std::isfinite(d.x_cm[i]) || !std::isfinite(d.y_cm[i])) {
      msg << "particle " << i << " is at (" << d.x_cm[i] << ", " << d.y_cm[i]
          << ") cm; coordinates must be finite";
    } else if (!(d.radius_cm[i] > 0.0) || !std::isfinite(d.radius_cm[i])) {
      msg << "radius_cm[" << i << "] is " << d.radius_cm[i] << "; radii must be > 0";
    } else if (d.species[i] < kSpeciesGrain || d.species[i] > kSpeciesWall) {
      msg << "species[" << i << "] is " << d.species[i]
          << "; known: 0 (grain), 1 (intruder), 2 (wall)";
    } else if (color == SnapshotColor::Speed && !std::isfinite(d.speed_cm_per_s[i])) {
      msg << "speed_cm_per_s[" << i << "] is " << d.speed_cm_per_s[i];
    } else if (color == SnapshotColor::Spin && !std::isfinite(d.spin_rad_per_s[i])) {
      msg << "spin_rad_per_s[" << i << "] is " << d.spin_rad_per_s[i];
    }
    if (!msg.str().empty()) dataError(msg.str());
  }
}

struct Particles {
  std::vector<double> x, y, r, value;
  std::vector<std::int32_t> species;
};

}  // namespace

Bounds snapshotView(const SnapshotData& d) {
  validate(d, SnapshotColor::Species);
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y_top = -1e300;
  bool any_loose = false;
  for (std::size_t i = 0; i < d.x_cm.size(); ++i) {
    const double r = d.radius_cm[i];
    x0 = std::min(x0, d.x_cm[i] - r);
    x1 = std::max(x1, d.x_cm[i] + r);
    y0 = std::min(y0, d.y_cm[i] - r);
    if (d.species[i] != kSpeciesWall) {
      y_top = std::max(y_top, d.y_cm[i] + r);
      any_loose = true;
    }
  }
  if (!any_loose) {
    for (std::size_t i = 0; i < d.x_cm.size(); ++i)
      y_top = std::max(y_top, d.y_cm[i] + d.radius_cm[i]);
  }
  // Headroom above the highest grain: a tenth of the width, at least 2 cm.
  const double head = std::max(2.0, 0.1 * (x1 - x0));
  return {x0, x1, y0, y_top + head};
}

void addSnapshot(Axes& axes, const SnapshotData& data, const SnapshotOptions& options) {
  validate(data, options.color);
  const Bounds view = options.view_cm ? *options.view_cm : snapshotView(data);
  if (!(view.x1 > view.x0) || !(view.y1 > view.y0)) {
    std::ostringstream msg;
    msg << "snapshot: view [" << view.x0 << ", " << view.x1 << "] x [" << view.y0 << ", " << view.y1
        << "] cm is empty";
    throw std::invalid_argument(msg.str());
  }
  auto p = std::make_shared<Particles>();
  const std::size_t n = data.x_cm.size();
  p->x.assign(data.x_cm.begin(), data.x_cm.end());
  p->y.assign(data.y_cm.begin(), data.y_cm.end());
  p->r.assign(data.radius_cm.begin(), data.radius_cm.end());
  p->species.assign(data.species.begin(), data.species.end());
  if (options.color == SnapshotColor::Size) p->value = p->r;
  if (options.color == SnapshotColor::Speed) {
    p->value.assign(data.speed_cm_per_s.begin(), data.speed_cm_per_s.end());
  }
  if (options.color == SnapshotColor::Spin) {
    p->value.assign(data.spin_rad_per_s.begin(), data.spin_rad_per_s.end());
  }

  std::optional<ColorScale> scale;
  if (options.color != SnapshotColor::Species) {
    double lo = 1e300, hi = -1e300;
    for (std::size_t i = 0; i < n; ++i) {
      if (p->species[i] != kSpeciesGrain) continue;
      lo = std::min(lo, p->value[i]);
      hi = std::max(hi, p->value[i]);
    }
    if (lo > hi) lo = hi = 0.0;  // no grains
    if (options.color == SnapshotColor::Speed) lo = 0.0;
    if (options.color == SnapshotColor::Spin) {
      hi = std::max(std::fabs(lo), std::fabs(hi));
      lo = -hi;
    }
    lo = options.color_min.value_or(lo);
    hi = options.color_max.value_or(hi);
    if (!(hi > lo)) {
      const bool explicit_range = options.color_min && options.color_max;
      if (explicit_range) {
        std::ostringstream msg;
        msg << "snapshot: colour range [" << lo << ", " << hi << "] is empty";
        throw std::invalid_argument(msg.str());
      }
      const double pad = hi != 0.0 ? 0.05 * std::fabs(hi) : 1.0;  // all grains alike
      lo -= pad;
      hi += pad;
    }
    const bool spin = options.color == SnapshotColor::Spin;
    scale = ColorScale{spin ? &Colormap::coolwarm() : &Colormap::viridis(), lo, hi};
    if (options.colorbar) {
      axes.colorbar = ColorBar{*scale, options.color == SnapshotColor::Size ? "grain radius (cm)"
                                       : spin ? "grain spin (rad s^{-1}, + counter-clockwise)"
                                              : "grain speed (cm s^{-1})"};
    }
  }

  axes.equal_aspect = true;
  axes.x.min = view.x0;
  axes.x.max = view.x1;
  axes.y.min = view.y0;
  axes.y.max = view.y1;
  if (axes.x.label.empty()) axes.x.label = "x (cm)";
  if (axes.y.label.empty()) axes.y.label = "y (cm)";
  const float fade = std::clamp(options.fade, 0.0f, 1.0f);
  axes.addBackgroundLayer(
      [p, scale, fade](Canvas& canvas, const WorldToPixel& map) {
        const double ppcm = map.pixelsPerUnitX();
        const Rect visible = map.pixels();
        // Walls first, then grains, the intruder on top.
        for (const std::int32_t pass : {kSpeciesWall, kSpeciesGrain, kSpeciesIntruder}) {
          for (std::size_t i = 0; i < p->x.size(); ++i) {
            if (p->species[i] != pass) continue;
            const Point c = map({p->x[i], p->y[i]});
            const double r = p->r[i] * ppcm;
            if (c.x + r < visible.x || c.x - r > visible.right() || c.y + r < visible.y ||
                c.y - r > visible.bottom()) {
              continue;
            }
            Color fill = pass == kSpeciesWall       ? kWallColor
                         : pass == kSpeciesIntruder ? kIntruderColor
                         : scale                    ? (*scale)(p->value[i])
                                                    : kGrainColor;
            Color edge = pass == kSpeciesIntruder ? colors::kBlack : fill.darker(0.35f);
            double edge_px = std::clamp(0.08 * r, 0.5, 1.5);
            if (pass == kSpeciesIntruder) edge_px = std::clamp(0.06 * r, 1.0, 2.5);
            canvas.disk(c, r, fill.faded(fade), edge.faded(fade), std::min(edge_px, r));
          }
        }
      },
      Bounds{view.x0, view.x1, view.y0, view.y1});
}

AxesLayout drawSnapshot(Canvas& canvas, const Rect& area, const SnapshotData& data,
                        const SnapshotOptions& options, const std::string& title) {
  Axes axes;
  axes.title = title;
  addSnapshot(axes, data, options);
  return drawAxes(canvas, area, axes);
}

}  // namespace shakebox::render
