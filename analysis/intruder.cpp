#include "analysis/intruder.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <string>

#include "analysis/error.h"
#include "analysis/stats.h"

namespace shakebox::analysis {

DriveModel fitDrive(DriveSamples samples) {
  const std::size_t n = samples.time_s.size();
  if (n == 0) throw Error("drive: no frames");
  if (samples.phase_rad.size() != n || samples.frequency_hz.size() != n ||
      samples.box_offset_cm.size() != n || samples.box_velocity_cm_per_s.size() != n) {
    throw Error("drive: time, phase, frequency, box offset and box velocity differ in length");
  }
  DriveModel model;
  double sum = 0.0;
  std::size_t used = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double omega = 2.0 * std::numbers::pi * samples.frequency_hz[k];
    if (!(omega > 0.0)) continue;
    sum += samples.box_offset_cm[k] * std::sin(samples.phase_rad[k]) +
           samples.box_velocity_cm_per_s[k] / omega * std::cos(samples.phase_rad[k]);
    ++used;
  }
  model.amplitude_cm = used == 0 ? 0.0 : sum / static_cast<double>(used);
  for (std::size_t k = 0; k < n; ++k) {
    const double omega = 2.0 * std::numbers::pi * samples.frequency_hz[k];
    const double phi = samples.phase_rad[k];
    model.max_residual_cm =
        std::max(model.max_residual_cm,
                 std::abs(samples.box_offset_cm[k] - model.amplitude_cm * std::sin(phi)));
    if (omega > 0.0) {
      model.max_residual_cm = std::max(
          model.max_residual_cm,
          std::abs(samples.box_velocity_cm_per_s[k] / omega - model.amplitude_cm * std::cos(phi)));
    }
  }
  model.samples = std::move(samples);
  return model;
}

bool drivePhaseAt(const DriveModel& drive, double time_s, double& phase_rad) {
  const auto& t = drive.samples.time_s;
  const auto& phi = drive.samples.phase_rad;
  const auto& f = drive.samples.frequency_hz;
  const double two_pi = 2.0 * std::numbers::pi;
  const std::size_t n = t.size();
  if (n == 0) return false;
  const double reach_first = n > 1 ? t[1] - t[0] : 1.0;
  const double reach_last = n > 1 ? t[n - 1] - t[n - 2] : 1.0;
  if (time_s <= t[0]) {
    if (t[0] - time_s > reach_first) return false;
    phase_rad = phi[0] + two_pi * f[0] * (time_s - t[0]);
    return true;
  }
  if (time_s >= t[n - 1]) {
    if (time_s - t[n - 1] > reach_last) return false;
    phase_rad = phi[n - 1] + two_pi * f[n - 1] * (time_s - t[n - 1]);
    return true;
  }
  const auto it = std::upper_bound(t.begin(), t.end(), time_s);
  const auto k = static_cast<std::size_t>(it - t.begin()) - 1;
  const double h = t[k + 1] - t[k];
  const double s = (time_s - t[k]) / h;
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
  const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  phase_rad =
      h00 * phi[k] + h10 * h * two_pi * f[k] + h01 * phi[k + 1] + h11 * h * two_pi * f[k + 1];
  return true;
}

bool boxOffsetAt(const DriveModel& drive, double time_s, double& offset_cm) {
  double phi = 0.0;
  if (!drivePhaseAt(drive, time_s, phi)) return false;
  offset_cm = drive.amplitude_cm * std::sin(phi);
  return true;
}

void analyseIntruderHeight(IntruderResult& r, const IntruderOptions& options) {
  const std::size_t n = r.time_s.size();
  if (n == 0 || r.height_cm.size() != n) {
    throw Error("intruder height: " + std::to_string(n) + " times and " +
                std::to_string(r.height_cm.size()) + " heights");
  }
  for (std::size_t i = 1; i < n; ++i) {
    if (!(r.time_s[i] > r.time_s[i - 1])) {
      throw Error("intruder height: time does not increase at sample " + std::to_string(i));
    }
  }
  if (!(r.threshold_cm > 0.0)) {
    throw Error("intruder rise threshold must be > 0 cm, got " + std::to_string(r.threshold_cm));
  }
  if (!(options.top_fraction > 0.0 && options.top_fraction <= 1.0)) {
    throw Error("intruder top fraction must be in (0, 1], got " +
                std::to_string(options.top_fraction));
  }
  r.top_fraction = options.top_fraction;
  r.start_height_cm = r.height_cm[0];
  r.rose = false;
  r.at_top = false;
  r.has_period = false;
  r.top_autocorrelation.clear();
  r.top_autocorrelation_lag_s.clear();
  std::size_t rise = n;
  for (std::size_t i = 0; i < n; ++i) {
    if (r.height_cm[i] > r.start_height_cm + r.threshold_cm) {
      rise = i;
      break;
    }
  }
  if (rise == n) return;
  r.rose = true;
  r.waiting_time_s = r.time_s[rise] - r.time_s[0];

  const double top_level = percentile(r.height_cm, 0.95);
  const double target = r.start_height_cm + options.top_fraction * (top_level - r.start_height_cm);
  std::size_t arrival = n;
  for (std::size_t i = rise; i < n; ++i) {
    if (r.height_cm[i] >= target) {
      arrival = i;
      break;
    }
  }
  if (arrival == n) return;
  r.has_top_phase = true;
  r.arrival_time_s = r.time_s[arrival];
  r.top_duration_s = r.time_s[n - 1] - r.time_s[arrival];
  const std::vector<double> top(r.height_cm.begin() + static_cast<long>(arrival),
                                r.height_cm.end());
  r.top_mean_height_cm = mean(top);
  r.top_std_height_cm = sampleStd(top);
  r.top_amplitude_cm = 0.5 * (percentile(top, 0.95) - percentile(top, 0.05));
  // Least-squares slope of height against time over the top phase.
  const std::span<const double> top_t(r.time_s.data() + arrival, n - arrival);
  const double t_mean = mean(top_t);
  double stt = 0.0, sth = 0.0;
  for (std::size_t k = 0; k < top.size(); ++k) {
    stt += (top_t[k] - t_mean) * (top_t[k] - t_mean);
    sth += (top_t[k] - t_mean) * (top[k] - r.top_mean_height_cm);
  }
  r.top_drift_cm_per_s = stt > 0.0 ? sth / stt : 0.0;
  r.at_top = std::abs(r.top_drift_cm_per_s) * r.top_duration_s <= 2.0 * r.top_std_height_cm;
  if (!r.at_top) return;

  // Autocorrelation on the (uniformly sampled) top phase: lag step = the mean
  // sample interval there.
  if (top.size() < 4) return;
  const double step = r.top_duration_s / static_cast<double>(top.size() - 1);
  const std::vector<double> ac = autocorrelation(top, top.size() / 2);
  if (ac.empty()) return;
  r.top_autocorrelation = ac;
  r.top_autocorrelation_lag_s.resize(ac.size());
  for (std::size_t k = 0; k < ac.size(); ++k) {
    r.top_autocorrelation_lag_s[k] = static_cast<double>(k) * step;
  }
  std::size_t zero = 0;
  while (zero < ac.size() && ac[zero] > 0.0) ++zero;
  std::size_t best = 0;
  for (std::size_t k = std::max<std::size_t>(zero, 1); k + 1 < ac.size(); ++k) {
    const bool local_max = ac[k] >= ac[k - 1] && ac[k] >= ac[k + 1];
    if (local_max && (best == 0 || ac[k] > ac[best])) best = k;
  }
  if (best == 0 || !(ac[best] > 0.0)) return;
  r.has_period = true;
  r.top_period_s = static_cast<double>(best) * step;
  r.top_regularity = ac[best];
}

}  // namespace shakebox::analysis
