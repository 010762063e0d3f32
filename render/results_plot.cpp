#include "render/results_plot.h"

#include <cstdio>

namespace shakebox::render {

namespace {

// Widths of a series scaled, its markers too.
Series& scaled(Series& s, double scale) {
  s.line_width_px *= scale;
  s.marker_size_px *= scale;
  return s;
}

Stroke guide(Color color, double scale, Dash dash) {
  return {color, scale, dash, LineCap::Butt};
}

}  // namespace

Series& addFlux(Axes& ax, const analysis::FluxProfile& flux, const std::string& label) {
  Series& phi = ax.plot(flux.height_cm, flux.phi_particles_per_period, label);
  if (flux.has_stderr) phi.y_err = flux.phi_stderr_particles_per_period;
  return phi;
}

void addFluxTerms(Axes& ax, const analysis::FluxProfile& flux, double scale) {
  Series& centre =
      scaled(ax.plot(flux.height_cm, flux.j_centre_particles_per_period, "j_{centre}"), scale);
  centre.color = Color::rgb8(0, 114, 178);
  centre.dash = Dash::dashed(centre.line_width_px);
  Series& walls =
      scaled(ax.plot(flux.height_cm, flux.j_walls_particles_per_period, "j_{walls}"), scale);
  walls.color = Color::rgb8(230, 159, 0);
  walls.dash = Dash::dotted(walls.line_width_px);
  ax.ref_lines.push_back(
      {false, flux.surface.mean_cm, guide(colors::kGrey, scale, Dash::dashed(scale))});
}

Series& addHeight(Axes& ax, const analysis::IntruderResult& intruder, const std::string& label) {
  return ax.plot(intruder.time_s, intruder.height_cm, label);
}

void addRiseMarks(Axes& ax, const analysis::IntruderResult& intruder, double scale) {
  ax.ref_lines.push_back({true, intruder.start_height_cm + intruder.threshold_cm,
                          guide(colors::kGrey, scale, Dash::dashed(scale))});
  if (intruder.rose)
    ax.ref_lines.push_back({false, intruder.time_s.front() + intruder.waiting_time_s,
                            guide(Color::rgb8(213, 94, 0), scale, Dash::dotted(2 * scale))});
}

std::string fixed(double v, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

}  // namespace shakebox::render
