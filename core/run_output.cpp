#include "core/run_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/drive.h"
#include "core/frame_contacts.h"
#include "core/run.h"
#include "files/error.h"
#include "traj/copy.h"
#include "traj/reader.h"
#include "traj/record.h"

namespace shakebox {

double totalEnergy_erg(const Energies& e) {
  return e.kinetic_translational_erg + e.kinetic_rotational_erg + e.potential_gravitational_erg +
         e.potential_elastic_erg;
}

double balanceError_erg(const Simulation& sim, const Energies& now, double energy_at_start_erg) {
  const EnergyAudit& a = sim.audit();
  return (totalEnergy_erg(now) - energy_at_start_erg) - (a.wall_work_erg - a.dissipated_erg());
}

traj::WriterSetup writerSetup(const Config& c, const System& system) {
  traj::WriterSetup setup;
  setup.radius_cm = system.radius_cm;
  setup.mass_g = system.mass_g;
  setup.species = system.species;
  setup.box_width_cm = system.container.present ? c.box.width_cm : 0.0;
  setup.wall_height_cm = system.container.wall_height_cm;
  setup.periodic_x = system.container.present && system.container.periodic;
  setup.forces = c.output.forces;
  setup.contacts = c.output.contacts;
  setup.intruder_track = system.intruder() >= 0;
  setup.config_toml = toToml(c);
  setup.seed = c.run.seed;
  const bool driven = c.box.amplitude_cm > 0.0;
  setup.frames_per_period = driven ? c.output.frames_per_period : 0;
  setup.frame_interval_s = driven ? 0.0 : c.output.frame_interval_s;
  setup.dt_s = c.run.dt_s;
  setup.author = c.output.author;
  // Written by the run once the trajectory has its final name.
  setup.sidecar = false;
  return setup;
}

RunTrajectory::RunTrajectory(const std::string& path, const traj::WriterSetup& setup)
    : setup_(setup), writer_(path, setup) {}

void RunTrajectory::writeFrame(const Simulation& sim, const std::vector<PairContact>* contacts) {
  sim.positions(buffers_[0]);
  sim.velocities(buffers_[1]);
  sim.angles(buffers_[2]);
  sim.spins(buffers_[3]);
  if (setup_.forces) sim.contactForces(buffers_[4]);
  traj::Frame f;
  f.step = sim.stepCount();
  f.time_s = sim.time_s();
  f.position_cm = buffers_[0];
  f.velocity_cm_per_s = buffers_[1];
  f.angle_rad = buffers_[2];
  f.omega_rad_per_s = buffers_[3];
  if (setup_.forces) f.force_dyn = buffers_[4];
  if (contacts != nullptr) {
    trajectoryRows(*contacts, rows_);
    f.contacts = rows_.rows();
  }
  const double t = sim.time_s();
  f.box_offset_cm = sim.drive().offset_cm(t);
  f.box_velocity_cm_per_s = sim.drive().velocity_cm_per_s(t);
  f.drive_phase_rad = sim.drive().phase_rad(t);
  f.drive_frequency_hz = sim.drive().active() ? sim.drive().frequency_hz(t) : 0.0;
  append(f);
}

void RunTrajectory::append(const traj::Frame& frame) {
  writer_.appendFrame(frame);
  frame_times_.push_back(frame.time_s);
  last_frame_crc_ =
      traj::checksum(frame.position_cm.data(), frame.position_cm.size() * sizeof(double));
}

void RunTrajectory::writeTrack(const Simulation& sim, long intruder, double energy_at_start_erg) {
  traj::TrackSample s;
  s.step = sim.stepCount();
  s.time_s = sim.time_s();
  if (intruder >= 0) {
    std::vector<double>& pos = buffers_[0];
    std::vector<double>& vel = buffers_[1];
    sim.unwrappedPositions(pos);  // the track unwrapped
    sim.velocities(vel);
    const auto p = static_cast<std::size_t>(intruder);
    s.intruder_position_cm[0] = pos[2 * p];
    s.intruder_position_cm[1] = pos[2 * p + 1];
    s.intruder_velocity_cm_per_s[0] = vel[2 * p];
    s.intruder_velocity_cm_per_s[1] = vel[2 * p + 1];
  }
  const Energies e = sim.energies();
  s.kinetic_translational_erg = e.kinetic_translational_erg;
  s.kinetic_rotational_erg = e.kinetic_rotational_erg;
  s.potential_gravitational_erg = e.potential_gravitational_erg;
  s.potential_elastic_erg = e.potential_elastic_erg;
  const EnergyAudit& a = sim.audit();
  s.wall_work_erg = a.wall_work_erg;
  s.dissipated_normal_erg = a.dissipated_normal_erg;
  s.dissipated_shear_erg = a.dissipated_shear_erg;
  s.balance_error_erg = balanceError_erg(sim, e, energy_at_start_erg);
  writer_.appendTrack(s);
}

void RunTrajectory::copyPrefix(const std::string& from, std::size_t frames, std::size_t samples,
                               std::int64_t last_frame_crc, const std::atomic<bool>* stop) {
  const traj::Reader in(from);
  if (in.particleCount() != setup_.radius_cm.size())
    throw ConfigError(from + ": holds " + std::to_string(in.particleCount()) +
                      " particles, its checkpoint " + std::to_string(setup_.radius_cm.size()));
  if (in.frameCount() < frames)
    throw ConfigError(from + ": holds " + std::to_string(in.frameCount()) +
                      " complete frames, its checkpoint counted " + std::to_string(frames) +
                      (in.fileState().cut_short
                           ? " (the file is cut short; frames the checkpoint counted were synced "
                             "to disk, so it was cut after the run; start again without --resume)"
                           : " (was the trajectory replaced?)"));
  traj::copyFrames(in, writer_, setup_, frames, samples, stop);
  const std::vector<double>& times = in.frameTime_s();
  frame_times_.insert(frame_times_.end(), times.begin(),
                      times.begin() + static_cast<std::ptrdiff_t>(frames));
  if (frames == 0) return;
  in.position_cm(frames - 1, buffers_[0]);
  last_frame_crc_ = traj::checksum(buffers_[0].data(), buffers_[0].size() * sizeof(double));
  if (last_frame_crc_ != last_frame_crc)
    throw ConfigError(from + ": frame " + std::to_string(frames - 1) +
                      " is not the one its checkpoint saw written (was the trajectory replaced?)");
}

namespace {

// What the whole run will write: frames (position, velocity, angle, omega,
// forces) and track samples (intruder, energies, audit; step and time with
// each sample of each group). HDF5's own bookkeeping is left out.
double trajectoryBytes(const Config& c, std::size_t particles) {
  const bool driven = c.box.amplitude_cm > 0.0;
  // At most one frame and one sample a step.
  const double steps = std::floor(c.run.duration_s / c.run.dt_s);
  const double frames =
      1.0 + std::min(steps, std::floor(driven ? Drive(driveSpec(c)).phase_rad(c.run.duration_s) /
                                                    (2.0 * M_PI / c.output.frames_per_period)
                                              : c.run.duration_s / c.output.frame_interval_s));
  // Per frame: 6 (8 with forces) doubles a particle, 4 scalars of the box
  // and the drive, step and time in each of 9 groups.
  // With contacts, at most 3 touching pairs a particle (the hexagonal
  // packing's 6 neighbours each, shared), 56 bytes each (2 ids, F_N, F_S, branch,
  // overlap), and a count with its step and time.
  const double per_frame =
      8.0 * static_cast<double>(particles) * (c.output.forces ? 8.0 : 6.0) + 8.0 * 4 + 16.0 * 9 +
      (c.output.contacts ? 3.0 * 56.0 * static_cast<double>(particles) + 24.0 : 0.0);
  // Per sample: 12 doubles in 5 groups, each with its step and time.
  const double samples =
      1.0 + std::min(steps, std::floor(c.run.duration_s / c.output.track_interval_s));
  const double per_sample = 8.0 * 12 + 16.0 * 5;
  return frames * per_frame + samples * per_sample;
}

}  // namespace

double estimatedTrajectoryBytes(const Config& config, std::size_t particles) {
  return trajectoryBytes(config, particles);
}

void checkDiskSpace(const Config& c, std::size_t particles, const std::string& output_path) {
  std::error_code error;
  std::filesystem::path folder = std::filesystem::absolute(output_path, error).parent_path();
  const std::filesystem::space_info space = std::filesystem::space(folder, error);
  if (error) return;  // not knowable here; the writer reports a full disk
  const double needed = trajectoryBytes(c, particles);
  if (needed <= static_cast<double>(space.available)) return;
  char text[256];
  std::snprintf(text, sizeof text,
                ": this run would write about %.3g GiB of frames and samples, and the disk "
                "holding it has %.3g GiB free (lower run.duration_s or "
                "output.frames_per_period, or set output.forces and output.contacts = false)",
                needed / 1073741824.0, static_cast<double>(space.available) / 1073741824.0);
  throw ConfigError(output_path + text);
}

}  // namespace shakebox
