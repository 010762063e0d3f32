#include "core/drive.h"

#include <cmath>

namespace shakebox {

Drive::Drive(const DriveSpec& spec) : spec_(spec) {}

double Drive::frequency_hz(double t) const {
  const DriveSpec& s = spec_;
  if (s.ramp_s <= 0.0) return s.frequency_hz;
  const double rate = (s.ramp_to_hz - s.frequency_hz) / s.ramp_s;
  if (t <= s.ramp_s) return s.frequency_hz + rate * t;
  if (!s.ramp_back) return s.ramp_to_hz;
  if (t <= 2.0 * s.ramp_s) return s.ramp_to_hz - rate * (t - s.ramp_s);
  return s.frequency_hz;
}

double Drive::frequencyRate_hz_per_s(double t) const {
  const DriveSpec& s = spec_;
  if (s.ramp_s <= 0.0) return 0.0;
  const double rate = (s.ramp_to_hz - s.frequency_hz) / s.ramp_s;
  if (t <= s.ramp_s) return rate;
  if (s.ramp_back && t <= 2.0 * s.ramp_s) return -rate;
  return 0.0;
}

double Drive::phase_rad(double t) const {
  const DriveSpec& s = spec_;
  constexpr double kTwoPi = 2.0 * M_PI;
  if (s.ramp_s <= 0.0) return kTwoPi * s.frequency_hz * t;
  const double rate = (s.ramp_to_hz - s.frequency_hz) / s.ramp_s;
  const double t1 = t < s.ramp_s ? t : s.ramp_s;
  double cycles = s.frequency_hz * t1 + 0.5 * rate * t1 * t1;
  if (t <= s.ramp_s) return kTwoPi * cycles;
  double rest = t - s.ramp_s;
  if (s.ramp_back) {
    const double t2 = rest < s.ramp_s ? rest : s.ramp_s;
    cycles += s.ramp_to_hz * t2 - 0.5 * rate * t2 * t2;
    rest -= t2;
    return kTwoPi * (cycles + s.frequency_hz * rest);
  }
  return kTwoPi * (cycles + s.ramp_to_hz * rest);
}

double Drive::offset_cm(double t) const {
  if (!active()) return 0.0;
  return spec_.amplitude_cm * std::sin(phase_rad(t));
}

double Drive::velocity_cm_per_s(double t) const {
  if (!active()) return 0.0;
  return spec_.amplitude_cm * std::cos(phase_rad(t)) * 2.0 * M_PI * frequency_hz(t);
}

double Drive::acceleration_cm_per_s2(double t) const {
  if (!active()) return 0.0;
  const double phi = phase_rad(t);
  const double w = 2.0 * M_PI * frequency_hz(t);
  return spec_.amplitude_cm *
         (-std::sin(phi) * w * w + std::cos(phi) * 2.0 * M_PI * frequencyRate_hz_per_s(t));
}

}  // namespace shakebox
