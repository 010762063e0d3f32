#include "analysis/ramp.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "analysis/error.h"
#include "analysis/flux.h"
#include "analysis/stats.h"

namespace shakebox::analysis {

bool hasFrequencyRamp(const StrobeSeries& series) {
  if (series.frequency_hz.empty()) return false;
  const auto [lo, hi] = std::minmax_element(series.frequency_hz.begin(), series.frequency_hz.end());
  return *hi - *lo > 1e-6;
}

RampTransition findTransition(std::span<const double> frequency_hz,
                              std::span<const double> flux_particles, const RampOptions& options) {
  if (frequency_hz.size() != flux_particles.size()) {
    throw Error("ramp: " + std::to_string(frequency_hz.size()) + " frequencies for " +
                std::to_string(flux_particles.size()) + " flux values");
  }
  const std::size_t m = options.running_mean_periods;
  if (m < 1) throw Error("ramp: running mean over >= 1 periods needed");
  if (!(options.reference_fraction > 0.0 && options.reference_fraction < 1.0)) {
    throw Error("ramp: reference fraction must be in (0, 1), got " +
                std::to_string(options.reference_fraction));
  }
  RampTransition out;
  const std::size_t n = frequency_hz.size();
  out.periods = n;
  if (n < std::max<std::size_t>(2 * m, 8)) return out;

  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return frequency_hz[a] < frequency_hz[b]; });
  std::vector<double> f(n), x(n);
  for (std::size_t i = 0; i < n; ++i) {
    f[i] = frequency_hz[order[i]];
    x[i] = flux_particles[order[i]];
  }

  // Threshold estimator.
  const auto ref = std::max<std::size_t>(
      2,
      static_cast<std::size_t>(std::lround(options.reference_fraction * static_cast<double>(n))));
  const std::span<const double> reference(x.data(), std::min(ref, n));
  out.low_mean_particles = mean(reference);
  out.low_std_particles = sampleStd(reference);
  out.threshold_particles = out.low_mean_particles + options.threshold_sigmas *
                                                         out.low_std_particles /
                                                         std::sqrt(static_cast<double>(m));
  const std::size_t windows = n - m + 1;
  std::vector<double> running(windows);
  double sum = std::accumulate(x.begin(), x.begin() + static_cast<long>(m), 0.0);
  for (std::size_t i = 0; i < windows; ++i) {
    if (i > 0) sum += x[i + m - 1] - x[i - 1];
    running[i] = sum / static_cast<double>(m);
  }
  for (std::size_t i = 0; i < windows; ++i) {
    bool stays = true;
    for (std::size_t j = i; j < std::min(i + m, windows); ++j) {
      if (!(running[j] > out.threshold_particles)) {
        stays = false;
        break;
      }
    }
    if (stays) {
      out.found = true;
      out.frequency_hz = f[i + m - 1];
      out.resolution_hz = 0.5 * (f[i + m - 1] - f[i]);
      break;
    }
  }

  // Step fit by prefix sums: SSE = Σx² - (ΣL)²/nL - (ΣR)²/nR.
  std::vector<double> s1(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) s1[i + 1] = s1[i] + x[i];
  double best = -1.0;
  std::size_t split = 0;
  for (std::size_t s = 2; s + 2 <= n; ++s) {
    const double left = s1[s], right = s1[n] - s1[s];
    const double nl = static_cast<double>(s), nr = static_cast<double>(n - s);
    const double explained = left * left / nl + right * right / nr;  // maximise ⇔ min SSE
    if (split == 0 || explained > best) {
      best = explained;
      split = s;
    }
  }
  if (split > 0) {
    const double left_mean = s1[split] / static_cast<double>(split);
    const double right_mean = (s1[n] - s1[split]) / static_cast<double>(n - split);
    if (right_mean > left_mean) {
      out.step_fit_found = true;
      out.step_fit_hz = 0.5 * (f[split - 1] + f[split]);
    }
  }
  return out;
}

RampResult rampAnalysis(const StrobeSeries& series, const RampOptions& options) {
  validate(series);
  if (series.frequency_hz.empty()) {
    throw Error("ramp: the trajectory has no drive frequency (/observables/drive_frequency)");
  }
  if (!(options.plane_cm > 0.0)) {
    throw Error("ramp: plane height must be > 0 cm, got " + std::to_string(options.plane_cm));
  }
  RampResult out;
  out.plane_height_cm = options.plane_cm;
  out.running_mean_periods = options.running_mean_periods;
  out.threshold_sigmas = options.threshold_sigmas;
  out.reference_fraction = options.reference_fraction;
  out.flux_particles = planeFluxPerPeriod(series, options.plane_cm, options.centre_half_width_cm,
                                          options.include_intruder);
  std::vector<double> f_up, x_up, f_down, x_down;
  for (std::size_t p = 0; p < series.periods(); ++p) {
    const double f0 = series.frequency_hz[p], f1 = series.frequency_hz[p + 1];
    out.time_s.push_back(0.5 * (series.time_s[p] + series.time_s[p + 1]));
    out.frequency_hz.push_back(0.5 * (f0 + f1));
    const double df = f1 - f0;
    const std::int8_t branch = df > options.constant_tolerance_hz    ? 1
                               : df < -options.constant_tolerance_hz ? -1
                                                                     : 0;
    out.branch.push_back(branch);
    if (branch > 0) {
      f_up.push_back(out.frequency_hz.back());
      x_up.push_back(out.flux_particles[p]);
    } else if (branch < 0) {
      f_down.push_back(out.frequency_hz.back());
      x_down.push_back(out.flux_particles[p]);
    }
  }
  out.rising = findTransition(f_up, x_up, options);
  out.falling = findTransition(f_down, x_down, options);
  out.has_hysteresis = out.rising.found && out.falling.found;
  if (out.has_hysteresis) out.hysteresis_hz = out.rising.frequency_hz - out.falling.frequency_hz;
  return out;
}

}  // namespace shakebox::analysis
