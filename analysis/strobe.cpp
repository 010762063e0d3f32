#include "analysis/strobe.h"

#include <cmath>
#include <string>

#include "analysis/error.h"
#include "traj/layout.h"

namespace shakebox::analysis {

double displacementX(const StrobeSeries& series, std::size_t p, std::size_t i) {
  const double dx = series.x(p + 1, i) - series.x(p, i);
  if (!series.periodic_x) return dx;
  const double w = series.box_width_cm;
  return dx - w * std::nearbyint(dx / w);
}

double meanX(const StrobeSeries& series, std::size_t p, std::size_t i) {
  if (!series.periodic_x) return 0.5 * (series.x(p, i) + series.x(p + 1, i));
  const double w = series.box_width_cm;
  const double x = series.x(p, i) + 0.5 * displacementX(series, p, i);
  return x - w * std::floor(x / w);
}

void validate(const StrobeSeries& series) {
  const std::size_t n = series.particles();
  if (series.radius_cm.size() != n) {
    throw Error("strobe series: " + std::to_string(series.radius_cm.size()) + " radii for " +
                std::to_string(n) + " particles");
  }
  if (series.position_cm.size() != series.strobes()) {
    throw Error("strobe series: " + std::to_string(series.position_cm.size()) +
                " position frames for " + std::to_string(series.strobes()) + " times");
  }
  for (std::size_t s = 0; s < series.strobes(); ++s) {
    if (series.position_cm[s].size() != 2 * n) {
      throw Error("strobe series: frame " + std::to_string(s) + " has " +
                  std::to_string(series.position_cm[s].size()) + " coordinates, expected " +
                  std::to_string(2 * n));
    }
  }
  if (!series.frequency_hz.empty() && series.frequency_hz.size() != series.strobes()) {
    throw Error("strobe series: " + std::to_string(series.frequency_hz.size()) +
                " frequencies for " + std::to_string(series.strobes()) + " strobe frames");
  }
  for (std::size_t s = 1; s < series.strobes(); ++s) {
    if (!(series.time_s[s] > series.time_s[s - 1])) {
      throw Error("strobe series: time does not increase at strobe frame " + std::to_string(s) +
                  " (" + std::to_string(series.time_s[s - 1]) + " s then " +
                  std::to_string(series.time_s[s]) + " s)");
    }
  }
  if (!(series.box_width_cm > 0.0)) {
    throw Error("strobe series: box width must be > 0 cm, got " +
                std::to_string(series.box_width_cm));
  }
}

bool countsAsGrain(std::int32_t species, bool include_intruder) {
  if (species == static_cast<std::int32_t>(traj::Species::Grain)) return true;
  return include_intruder && species == static_cast<std::int32_t>(traj::Species::Intruder);
}

std::vector<std::size_t> strobeFrameIndices(std::size_t frame_count, int frames_per_period,
                                            std::size_t offset) {
  if (frames_per_period < 1) {
    throw Error("frames per period must be >= 1, got " + std::to_string(frames_per_period));
  }
  const auto k = static_cast<std::size_t>(frames_per_period);
  if (offset >= k) {
    throw Error("strobe offset " + std::to_string(offset) + " must be below frames per period (" +
                std::to_string(k) + ")");
  }
  std::vector<std::size_t> out;
  for (std::size_t f = offset; f < frame_count; f += k) out.push_back(f);
  return out;
}

Window chooseWindow(const StrobeSeries& series, std::size_t first, std::size_t count,
                    std::vector<std::string>& warnings) {
  Window w;
  w.frames_per_period = series.frames_per_period;
  w.strobe_offset = series.strobe_offset;
  w.requested_first_period = first;
  w.requested_periods = count;
  w.periods_available = series.periods();
  if (w.periods_available == 0) {
    throw MissingInput("the trajectory has " + std::to_string(series.strobes()) +
                       " strobe frame(s): at least 2 (one period) are needed");
  }
  if (count == 0) throw Error("--periods must be >= 1");
  w.first_period = first;
  w.periods = count;
  if (first + count > w.periods_available) {
    w.shortened = true;
    if (first < w.periods_available) {
      w.periods = w.periods_available - first;
      warnings.push_back("window shortened: asked for " + std::to_string(count) +
                         " periods from period " + std::to_string(first) + ", the trajectory has " +
                         std::to_string(w.periods_available) + " periods; using " +
                         std::to_string(w.periods) + " periods from period " +
                         std::to_string(first));
    } else {
      w.first_period = 0;
      w.periods = w.periods_available;
      warnings.push_back("window shortened: asked for " + std::to_string(count) +
                         " periods from period " + std::to_string(first) + ", the trajectory has " +
                         std::to_string(w.periods_available) +
                         " periods; the transient is NOT skipped: using all " +
                         std::to_string(w.periods) + " periods from period 0");
    }
  }
  w.begin_s = series.time_s[w.first_period];
  w.end_s = series.time_s[w.first_period + w.periods];
  w.mean_period_s = (w.end_s - w.begin_s) / static_cast<double>(w.periods);
  if (!series.frequency_hz.empty()) {
    double sum = 0.0;
    for (std::size_t s = w.first_period; s <= w.first_period + w.periods; ++s) {
      sum += series.frequency_hz[s];
    }
    w.mean_frequency_hz = sum / static_cast<double>(w.periods + 1);
  }
  return w;
}

}  // namespace shakebox::analysis
