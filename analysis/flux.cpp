#include "analysis/flux.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "analysis/error.h"
#include "analysis/stats.h"
#include "traj/layout.h"

namespace shakebox::analysis {

namespace {

double halfWidthOrDefault(double half_width_cm, double box_width_cm) {
  if (half_width_cm == 0.0) return box_width_cm / 4.0;
  if (!(half_width_cm > 0.0) || !(half_width_cm < box_width_cm / 2.0)) {
    throw Error("central band half width must be in (0, W/2) = (0, " +
                std::to_string(box_width_cm / 2.0) + ") cm, got " + std::to_string(half_width_cm));
  }
  return half_width_cm;
}

bool inCentre(double x_mean, double box_width_cm, double half_width_cm) {
  return std::abs(x_mean - 0.5 * box_width_cm) < half_width_cm;
}

}  // namespace

bool FlowBands::rises(double x_cm) const {
  if (rising.empty()) return false;
  const double w = column_cm * static_cast<double>(rising.size());
  const double x = x_cm - w * std::floor(x_cm / w);
  const auto c = std::min(static_cast<std::size_t>(x / column_cm), rising.size() - 1);
  return rising[c] != 0;
}

std::string fluxBandsDescription(const FluxProfile& flux) {
  std::ostringstream out;
  out.precision(3);
  if (flux.bands_by_flow)
    out << "bands by flow: rising columns (centre) and sinking ones (walls), "
        << flux.flow_column_cm << " cm wide";
  else
    out << "central band |x - W/2| < " << flux.centre_half_width_cm << " cm";
  return out.str();
}

FlowBands flowBands(const StrobeSeries& series, const Window& window, double column_cm,
                    bool include_intruder) {
  validate(series);
  if (!(column_cm > 0.0))
    throw Error("flow band column width must be > 0 cm, got " + std::to_string(column_cm));
  if (window.first_period + window.periods > series.periods())
    throw Error("flow bands: window outside the strobe series");
  const double w = series.box_width_cm;
  const auto columns = static_cast<std::size_t>(std::max(1.0, std::round(w / column_cm)));
  FlowBands bands;
  bands.column_cm = w / static_cast<double>(columns);
  std::vector<double> sum(columns, 0.0);
  bands.samples.assign(columns, 0);
  for (std::size_t p = window.first_period; p < window.first_period + window.periods; ++p)
    for (std::size_t n = 0; n < series.particles(); ++n) {
      if (!countsAsGrain(series.species[n], include_intruder)) continue;
      const double x = meanX(series, p, n);
      if (!(x >= 0.0) || !(x <= w)) continue;
      const auto c = std::min(static_cast<std::size_t>(x / bands.column_cm), columns - 1);
      sum[c] += series.y(p + 1, n) - series.y(p, n);
      ++bands.samples[c];
    }
  bands.rising.assign(columns, 0);
  bands.mean_dy_cm.assign(columns, 0.0);
  for (std::size_t c = 0; c < columns; ++c) {
    if (bands.samples[c] == 0) continue;
    bands.mean_dy_cm[c] = sum[c] / static_cast<double>(bands.samples[c]);
    bands.rising[c] = bands.mean_dy_cm[c] > 0.0;
  }
  return bands;
}

double frameSurfaceHeight(const StrobeSeries& series, std::size_t strobe,
                          const SurfaceOptions& options) {
  if (!(options.column_cm > 0.0)) {
    throw Error("surface column width must be > 0 cm, got " + std::to_string(options.column_cm));
  }
  const double w = series.box_width_cm;
  const auto columns =
      static_cast<std::size_t>(std::max(1.0, std::ceil(w / options.column_cm - 1e-9)));
  std::vector<double> top(columns, -std::numeric_limits<double>::infinity());
  for (std::size_t n = 0; n < series.particles(); ++n) {
    if (series.species[n] != static_cast<std::int32_t>(traj::Species::Grain)) continue;
    const double x = series.x(strobe, n);
    if (!(x >= 0.0) || !(x <= w)) continue;
    const auto c = std::min(static_cast<std::size_t>(x / options.column_cm), columns - 1);
    top[c] = std::max(top[c], series.y(strobe, n) + series.radius_cm[n]);
  }
  double sum = 0.0;
  std::size_t filled = 0;
  for (double t : top) {
    if (std::isfinite(t)) {
      sum += t;
      ++filled;
    }
  }
  return filled == 0 ? 0.0 : sum / static_cast<double>(filled);
}

SurfaceHeight surfaceHeight(const StrobeSeries& series, const Window& window,
                            const SurfaceOptions& options) {
  validate(series);
  SurfaceHeight out;
  out.column_cm = options.column_cm;
  std::vector<double> per_frame;
  for (std::size_t s = window.first_period; s <= window.first_period + window.periods; ++s) {
    per_frame.push_back(frameSurfaceHeight(series, s, options));
  }
  out.mean_cm = mean(per_frame);
  out.std_cm = sampleStd(per_frame);
  out.definition =
      "mean over the window's strobe frames of the mean, over " +
      std::to_string(options.column_cm) +
      " cm wide columns, of the top (y + R) of the highest grain whose centre is in the column";
  return out;
}

std::vector<double> heightLines(double surface_cm, std::size_t lines) {
  if (lines == 0) throw Error("the number of height lines must be >= 1");
  if (!(surface_cm > 0.0)) {
    throw Error("surface height must be > 0 cm for the height lines, got " +
                std::to_string(surface_cm));
  }
  std::vector<double> d(lines);
  for (std::size_t k = 0; k < lines; ++k) {
    d[k] = (static_cast<double>(k) + 0.5) * surface_cm / static_cast<double>(lines);
  }
  return d;
}

FluxProfile fluxProfile(const StrobeSeries& series, const Window& window,
                        const FluxOptions& options, const SurfaceHeight& surface) {
  validate(series);
  if (window.first_period + window.periods > series.periods() || window.periods == 0) {
    throw Error("flux: window outside the strobe series");
  }
  FluxProfile out;
  out.box_width_cm = series.box_width_cm;
  const bool by_flow = series.periodic_x;
  FlowBands bands;
  if (by_flow) {
    bands = flowBands(series, window, options.flow_column_cm, options.include_intruder);
    out.bands_by_flow = true;
    out.flow_column_cm = bands.column_cm;
  } else {
    out.centre_half_width_cm =
        halfWidthOrDefault(options.centre_half_width_cm, series.box_width_cm);
  }
  out.surface = surface;
  out.include_intruder = options.include_intruder;
  out.periods = window.periods;
  out.height_cm = heightLines(surface.mean_cm, options.lines);
  const std::size_t lines = options.lines;
  out.j_centre_count.assign(lines, 0);
  out.j_walls_count.assign(lines, 0);
  // phi_by_period[k][p]: Φ of line k in period p (particles).
  std::vector<std::vector<double>> phi_by_period(lines, std::vector<double>(window.periods, 0.0));

  for (std::size_t q = 0; q < window.periods; ++q) {
    const std::size_t p = window.first_period + q;
    for (std::size_t n = 0; n < series.particles(); ++n) {
      if (!countsAsGrain(series.species[n], options.include_intruder)) continue;
      const double y0 = series.y(p, n), y1 = series.y(p + 1, n);
      if (y0 == y1) continue;
      const double x_mean = meanX(series, p, n);
      const bool centre = by_flow ? bands.rises(x_mean)
                                  : inCentre(x_mean, series.box_width_cm, out.centre_half_width_cm);
      for (std::size_t k = 0; k < lines; ++k) {
        const int c = crossing(y0, y1, out.height_cm[k]);
        if (c == 0) continue;
        if (centre) {
          out.j_centre_count[k] += c;
          phi_by_period[k][q] += c;
        } else {
          out.j_walls_count[k] += c;
          phi_by_period[k][q] -= c;
        }
      }
    }
  }

  const auto periods = static_cast<double>(window.periods);
  out.j_centre_particles_per_period.resize(lines);
  out.j_walls_particles_per_period.resize(lines);
  out.phi_particles_per_period.resize(lines);
  out.phi_stderr_particles_per_period.assign(lines, 0.0);
  out.has_stderr = true;
  for (std::size_t k = 0; k < lines; ++k) {
    out.j_centre_particles_per_period[k] = static_cast<double>(out.j_centre_count[k]) / periods;
    out.j_walls_particles_per_period[k] = static_cast<double>(out.j_walls_count[k]) / periods;
    out.phi_particles_per_period[k] =
        static_cast<double>(out.j_centre_count[k] - out.j_walls_count[k]) / periods;
    const BlockEstimate b = blockEstimate(phi_by_period[k], options.blocks);
    out.blocks = b.blocks;
    out.has_stderr = out.has_stderr && b.ok;
    if (b.ok) out.phi_stderr_particles_per_period[k] = b.standard_error;
  }
  return out;
}

std::vector<double> planeFluxPerPeriod(const StrobeSeries& series, double plane_cm,
                                       double centre_half_width_cm, bool include_intruder) {
  validate(series);
  const bool by_flow = series.periodic_x;
  const double half = by_flow ? 0.0 : halfWidthOrDefault(centre_half_width_cm, series.box_width_cm);
  FlowBands bands;
  if (by_flow) {
    Window all;
    all.periods = series.periods();
    bands = flowBands(series, all, FluxOptions{}.flow_column_cm, include_intruder);
  }
  std::vector<double> flux(series.periods(), 0.0);
  for (std::size_t p = 0; p < series.periods(); ++p) {
    for (std::size_t n = 0; n < series.particles(); ++n) {
      if (!countsAsGrain(series.species[n], include_intruder)) continue;
      const int c = crossing(series.y(p, n), series.y(p + 1, n), plane_cm);
      if (c == 0) continue;
      const double x_mean = meanX(series, p, n);
      const bool centre =
          by_flow ? bands.rises(x_mean) : inCentre(x_mean, series.box_width_cm, half);
      flux[p] += centre ? c : -c;
    }
  }
  return flux;
}

FluxPeak fluxPeak(const FluxProfile& flux) {
  FluxPeak p;
  p.surface_cm = flux.surface.mean_cm;
  const auto& phi = flux.phi_particles_per_period;
  if (phi.empty()) return p;
  const std::size_t k =
      static_cast<std::size_t>(std::max_element(phi.begin(), phi.end()) - phi.begin());
  p.phi = phi[k];
  p.stderr_phi = flux.has_stderr ? flux.phi_stderr_particles_per_period[k] : 0.0;
  p.height_cm = flux.height_cm[k];
  std::size_t j = k;
  while (j > 0 && phi[j - 1] >= 0.5 * p.phi) --j;
  p.half_depth_cm = flux.height_cm[j];
  return p;
}

}  // namespace shakebox::analysis
