#pragma once
// The vibrating box: y_box(t) = A sin φ(t) with φ̇ = 2π f(t). f is constant
// or a linear ramp (optionally back again); the phase is integrated
// analytically, so it stays continuous through the ramp (SPEC §4).
namespace shakebox {

struct DriveSpec {
  double amplitude_cm = 0.0;
  double frequency_hz = 0.0;  // f at t = 0
  double ramp_to_hz = 0.0;
  double ramp_s = 0.0;  // 0 = constant f
  bool ramp_back = false;
};

class Drive {
 public:
  explicit Drive(const DriveSpec& spec);
  bool active() const { return spec_.amplitude_cm > 0.0; }
  double frequency_hz(double t_s) const;
  double frequencyRate_hz_per_s(double t_s) const;
  double phase_rad(double t_s) const;  // unwrapped, φ(0) = 0
  double offset_cm(double t_s) const;
  double velocity_cm_per_s(double t_s) const;
  double acceleration_cm_per_s2(double t_s) const;
  const DriveSpec& spec() const { return spec_; }

 private:
  DriveSpec spec_;
};

}  // namespace shakebox
