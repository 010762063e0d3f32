#pragma once
// Writes small synthetic trajectories with traj::Writer: particles follow a
// prescribed box-frame motion, the box moves as y_box = A sin(2π f t), and
// the file holds exactly what the engine writes (lab-frame positions, box
// offset, phase, frequency at every frame; optional forces and intruder track).
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "traj/writer.h"

namespace shakebox::analysis::testing {

struct SyntheticRun {
  double width_cm = 20.0;
  double frequency_hz = 2.5;
  double amplitude_cm = 2.0;
  int frames_per_period = 4;
  int periods = 12;
  std::vector<double> radius_cm;
  std::vector<std::int32_t> species;
  // Box-frame position of particle i at time t (y above the floor line).
  std::function<std::array<double, 2>(std::size_t, double)> position;
  // Total contact force on particle i at time t; empty = no force dataset.
  std::function<std::array<double, 2>(std::size_t, double)> force;
  bool track = false;  // write the intruder track every 10 ms
  std::size_t intruder = 0;
};

inline void writeSyntheticRun(const std::string& path, const SyntheticRun& run) {
  const std::size_t n = run.species.size();
  const double pi = std::numbers::pi;
  std::vector<double> mass(n, 1.0);
  traj::WriterSetup setup;
  setup.radius_cm = run.radius_cm;
  setup.mass_g = mass;
  setup.species = run.species;
  setup.box_width_cm = run.width_cm;
  setup.wall_height_cm = 60.0;
  setup.forces = static_cast<bool>(run.force);
  setup.intruder_track = run.track;
  setup.config_toml = "[box]\namplitude_cm = 2.0\n";
  setup.seed = 42;
  setup.frames_per_period = run.frames_per_period;
  setup.dt_s = 5e-5;
  traj::Writer writer(path, setup);
  auto offset = [&](double t) {
    return run.amplitude_cm * std::sin(2 * pi * run.frequency_hz * t);
  };
  auto box_v = [&](double t) {
    return 2 * pi * run.frequency_hz * run.amplitude_cm * std::cos(2 * pi * run.frequency_hz * t);
  };
  auto lab = [&](std::size_t i, double t) {
    auto p = run.position(i, t);
    p[1] += offset(t);
    return p;
  };
  const double period = 1.0 / run.frequency_hz;
  const int frames = run.frames_per_period * run.periods + 1;
  std::vector<double> pos(2 * n), vel(2 * n), angle(n, 0.0), omega(n, 0.0), force(2 * n, 0.0);
  for (int k = 0; k < frames; ++k) {
    const double t = k * period / run.frames_per_period;
    for (std::size_t i = 0; i < n; ++i) {
      const auto p = lab(i, t);
      const auto q = lab(i, t + 1e-6);
      pos[2 * i] = p[0];
      pos[2 * i + 1] = p[1];
      vel[2 * i] = (q[0] - p[0]) / 1e-6;
      vel[2 * i + 1] = (q[1] - p[1]) / 1e-6;
      if (run.force) {
        const auto f = run.force(i, t);
        force[2 * i] = f[0];
        force[2 * i + 1] = f[1];
      }
    }
    traj::Frame frame;
    frame.step = static_cast<std::int64_t>(std::llround(t / setup.dt_s));
    frame.time_s = t;
    frame.position_cm = pos;
    frame.velocity_cm_per_s = vel;
    frame.angle_rad = angle;
    frame.omega_rad_per_s = omega;
    if (run.force) frame.force_dyn = force;
    frame.box_offset_cm = offset(t);
    frame.box_velocity_cm_per_s = box_v(t);
    frame.drive_phase_rad = 2 * pi * run.frequency_hz * t;
    frame.drive_frequency_hz = run.frequency_hz;
    writer.appendFrame(frame);
  }
  if (run.track) {
    const double end = run.periods * period;
    for (int k = 0; 0.01 * k <= end + 1e-9; ++k) {
      const double t = 0.01 * k;
      const auto p = lab(run.intruder, t);
      traj::TrackSample s;
      s.step = static_cast<std::int64_t>(std::llround(t / setup.dt_s));
      s.time_s = t;
      s.intruder_position_cm[0] = p[0];
      s.intruder_position_cm[1] = p[1];
      writer.appendTrack(s);
    }
  }
  writer.close();
}

}  // namespace shakebox::analysis::testing
