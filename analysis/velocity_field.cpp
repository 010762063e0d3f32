#include "analysis/velocity_field.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "analysis/error.h"

namespace shakebox::analysis {

std::vector<double> gridEdges(double extent_cm, double cell_cm) {
  if (!(cell_cm > 0.0) || !std::isfinite(cell_cm)) {
    throw Error("cell size must be > 0 cm, got " + std::to_string(cell_cm));
  }
  if (!(extent_cm > 0.0) || !std::isfinite(extent_cm)) {
    throw Error("grid extent must be > 0 cm, got " + std::to_string(extent_cm));
  }
  // A relative tolerance so that W = 60, c = 2 gives exactly 30 cells.
  const auto cells = static_cast<std::size_t>(std::max(1.0, std::ceil(extent_cm / cell_cm - 1e-9)));
  std::vector<double> edges(cells + 1);
  for (std::size_t k = 0; k <= cells; ++k) {
    edges[k] = std::min(static_cast<double>(k) * cell_cm, extent_cm);
  }
  edges[cells] = extent_cm;
  return edges;
}

namespace {

// Cell index along one axis, or -1 outside [edges.front(), edges.back()].
long binOf(double v, const std::vector<double>& edges, double cell_cm) {
  if (!(v >= edges.front()) || !(v <= edges.back())) return -1;
  const auto last = static_cast<long>(edges.size()) - 2;
  return std::min(static_cast<long>(std::floor(v / cell_cm)), last);
}

}  // namespace

VelocityField velocityField(const StrobeSeries& series, const Window& window,
                            const FieldOptions& options) {
  validate(series);
  if (options.min_count < 1) {
    throw Error("--min-count must be >= 1, got " + std::to_string(options.min_count));
  }
  if (window.first_period + window.periods > series.periods()) {
    throw Error("velocity field: window beyond the strobe series");
  }
  VelocityField f;
  f.cell_cm = options.cell_cm;
  f.min_count = options.min_count;
  f.include_intruder = options.include_intruder;
  f.x_edges_cm = gridEdges(series.box_width_cm, options.cell_cm);
  f.y_edges_cm = gridEdges(options.height_cm, options.cell_cm);
  const std::size_t nx = f.nx(), ny = f.ny(), cells = nx * ny;
  std::vector<double> sum_vx(cells, 0.0), sum_vy(cells, 0.0), sum_speed(cells, 0.0);
  f.count.assign(cells, 0);

  for (std::size_t p = window.first_period; p < window.first_period + window.periods; ++p) {
    const double dt = series.time_s[p + 1] - series.time_s[p];
    const auto& r0 = series.position_cm[p];
    const auto& r1 = series.position_cm[p + 1];
    for (std::size_t n = 0; n < series.particles(); ++n) {
      if (!countsAsGrain(series.species[n], options.include_intruder)) continue;
      const double vx = displacementX(series, p, n) / dt;
      const double vy = (r1[2 * n + 1] - r0[2 * n + 1]) / dt;
      const double mx = meanX(series, p, n);
      const double my = 0.5 * (r0[2 * n + 1] + r1[2 * n + 1]);
      const long i = binOf(mx, f.x_edges_cm, f.cell_cm);
      const long j = binOf(my, f.y_edges_cm, f.cell_cm);
      if (i < 0 || j < 0) {
        ++f.samples_outside;
        continue;
      }
      const std::size_t c = f.index(static_cast<std::size_t>(i), static_cast<std::size_t>(j));
      sum_vx[c] += vx;
      sum_vy[c] += vy;
      sum_speed[c] += std::hypot(vx, vy);
      ++f.count[c];
    }
  }

  f.vx_cm_per_s.assign(cells, 0.0);
  f.vy_cm_per_s.assign(cells, 0.0);
  f.speed_cm_per_s.assign(cells, 0.0);
  f.mean_abs_speed_cm_per_s.assign(cells, 0.0);
  f.mask.assign(cells, 1);
  for (std::size_t c = 0; c < cells; ++c) {
    if (f.count[c] < options.min_count) continue;  // masked: values stay 0
    const auto n = static_cast<double>(f.count[c]);
    f.vx_cm_per_s[c] = sum_vx[c] / n;
    f.vy_cm_per_s[c] = sum_vy[c] / n;
    f.speed_cm_per_s[c] = std::hypot(f.vx_cm_per_s[c], f.vy_cm_per_s[c]);
    f.mean_abs_speed_cm_per_s[c] = sum_speed[c] / n;
    f.mask[c] = 0;
  }

  // Vorticity by central differences over the neighbours' centres.
  f.vorticity_per_s.assign(cells, 0.0);
  f.vorticity_mask.assign(cells, 1);
  auto centre = [](const std::vector<double>& e, std::size_t k) { return 0.5 * (e[k] + e[k + 1]); };
  for (std::size_t j = 1; j + 1 < ny; ++j) {
    for (std::size_t i = 1; i + 1 < nx; ++i) {
      const std::size_t w = f.index(i - 1, j), e = f.index(i + 1, j);
      const std::size_t s = f.index(i, j - 1), n = f.index(i, j + 1);
      if (f.mask[w] || f.mask[e] || f.mask[s] || f.mask[n]) continue;
      const double dx = centre(f.x_edges_cm, i + 1) - centre(f.x_edges_cm, i - 1);
      const double dy = centre(f.y_edges_cm, j + 1) - centre(f.y_edges_cm, j - 1);
      const std::size_t c = f.index(i, j);
      f.vorticity_per_s[c] =
          (f.vy_cm_per_s[e] - f.vy_cm_per_s[w]) / dx - (f.vx_cm_per_s[n] - f.vx_cm_per_s[s]) / dy;
      f.vorticity_mask[c] = 0;
    }
  }
  return f;
}

CellValue cellAt(const VelocityField& field, double x_cm, double y_cm) {
  CellValue out;
  if (field.nx() == 0 || field.ny() == 0) return out;
  const long i = binOf(x_cm, field.x_edges_cm, field.cell_cm);
  const long j = binOf(y_cm, field.y_edges_cm, field.cell_cm);
  if (i < 0 || j < 0) return out;
  out.inside = true;
  out.i = static_cast<std::size_t>(i);
  out.j = static_cast<std::size_t>(j);
  const std::size_t c = field.index(out.i, out.j);
  out.vx_cm_per_s = field.vx_cm_per_s[c];
  out.vy_cm_per_s = field.vy_cm_per_s[c];
  out.count = field.count[c];
  out.masked = field.mask[c] != 0;
  return out;
}

}  // namespace shakebox::analysis
