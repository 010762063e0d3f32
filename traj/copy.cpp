#include "traj/copy.h"

#include <algorithm>
#include <cmath>

#include "files/error.h"
#include "traj/layout.h"

namespace shakebox::traj {

WriterSetup setupLike(const Reader& in) {
  WriterSetup s;
  s.radius_cm = in.radius_cm();
  s.mass_g = in.mass_g();
  s.species = in.species();
  const double width = in.boxWidth_cm(), height = in.wallHeight_cm();
  s.box_width_cm = std::isfinite(width) ? width : 0.0;
  s.wall_height_cm = std::isfinite(height) ? height : 0.0;
  s.periodic_x = in.periodicX();
  s.forces = in.has(std::string(path::kForce) + "/value");
  s.contacts = in.hasContacts();
  s.intruder_track = in.has(std::string(path::kIntruderPosition) + "/value");
  s.config_toml = in.configToml();
  s.author = in.author();
  s.seed = in.seed();
  s.frames_per_period = in.framesPerPeriod();
  const double interval = in.frameInterval_s(), dt = in.dt_s();
  s.frame_interval_s = std::isfinite(interval) ? interval : 0.0;
  s.dt_s = std::isfinite(dt) ? dt : 0.0;
  return s;
}

namespace {

const char* const kTrackGroups[] = {path::kKineticEnergy, path::kPotentialEnergy,
                                    path::kEnergyAudit};
const char* const kIntruderGroups[] = {path::kIntruderPosition, path::kIntruderVelocity};

}  // namespace

std::size_t trackSamples(const Reader& in) {
  std::size_t n = static_cast<std::size_t>(-1);
  bool any = false;
  for (const char* g : kTrackGroups)
    if (in.has(std::string(g) + "/value")) {
      n = std::min(n, in.observable(g).size());
      any = true;
    }
  if (in.has(std::string(path::kIntruderPosition) + "/value"))
    for (const char* g : kIntruderGroups) {
      n = std::min(n, in.observable(g).size());
      any = true;
    }
  return any ? n : 0;
}

void copyFrames(const Reader& in, Writer& out, const WriterSetup& setup, std::size_t frames,
                std::size_t samples, const std::atomic<bool>* stop) {
  if (in.frameCount() < frames)
    throw Error(in.path() + ": holds " + std::to_string(in.frameCount()) + " complete frames, " +
                std::to_string(frames) + " asked for");
  const Series offset = in.observable(path::kBoxOffset);
  const Series velocity = in.observable(path::kBoxVelocity);
  const Series phase = in.observable(path::kDrivePhase);
  const Series frequency = in.observable(path::kDriveFrequency);
  for (const Series* s : {&offset, &velocity, &phase, &frequency})
    if (s->size() < frames) throw Error(in.path() + ": frame observables are cut short");
  if (setup.contacts && frames > 0 && !in.hasContacts())
    throw Error(in.path() + ": holds no " + std::string(path::kContacts));
  std::vector<double> buffers[5];
  Contacts contacts;
  for (std::size_t f = 0; f < frames; ++f) {
    if (stop != nullptr && stop->load(std::memory_order_relaxed))
      throw files::Interrupted("interrupted while copying the frames of " + in.path());
    in.position_cm(f, buffers[0]);
    in.velocity_cm_per_s(f, buffers[1]);
    in.angle_rad(f, buffers[2]);
    in.omega_rad_per_s(f, buffers[3]);
    Frame frame;
    frame.step = in.frameStep()[f];
    frame.time_s = in.frameTime_s()[f];
    frame.position_cm = buffers[0];
    frame.velocity_cm_per_s = buffers[1];
    frame.angle_rad = buffers[2];
    frame.omega_rad_per_s = buffers[3];
    if (setup.forces) {
      in.force_dyn(f, buffers[4]);
      frame.force_dyn = buffers[4];
    }
    if (setup.contacts) {
      in.contacts(f, contacts);
      frame.contacts = contacts.rows();
    }
    frame.box_offset_cm = offset.value[f];
    frame.box_velocity_cm_per_s = velocity.value[f];
    frame.drive_phase_rad = phase.value[f];
    frame.drive_frequency_hz = frequency.value[f];
    out.appendFrame(frame);
  }
  if (samples == 0) return;
  const Series kinetic = in.observable(path::kKineticEnergy);
  const Series potential = in.observable(path::kPotentialEnergy);
  const Series audit = in.observable(path::kEnergyAudit);
  Series position, speed;
  if (setup.intruder_track) {
    position = in.observable(path::kIntruderPosition);
    speed = in.observable(path::kIntruderVelocity);
  }
  for (const Series* s : {&kinetic, &potential, &audit})
    if (s->size() < samples) throw Error(in.path() + ": track samples are cut short");
  if (kinetic.width != 2 || potential.width != 2 || audit.width != 4 ||
      (setup.intruder_track && (position.width != 2 || speed.width != 2)))
    throw Error(in.path() + ": a track group has another number of columns than shakebox writes");
  if (setup.intruder_track && (position.size() < samples || speed.size() < samples))
    throw Error(in.path() + ": the intruder track is cut short");
  for (std::size_t k = 0; k < samples; ++k) {
    TrackSample s;
    s.step = kinetic.step[k];
    s.time_s = kinetic.time_s[k];
    if (setup.intruder_track)
      for (int d = 0; d < 2; ++d) {
        s.intruder_position_cm[d] = position.value[2 * k + d];
        s.intruder_velocity_cm_per_s[d] = speed.value[2 * k + d];
      }
    s.kinetic_translational_erg = kinetic.value[2 * k];
    s.kinetic_rotational_erg = kinetic.value[2 * k + 1];
    s.potential_gravitational_erg = potential.value[2 * k];
    s.potential_elastic_erg = potential.value[2 * k + 1];
    s.wall_work_erg = audit.value[4 * k];
    s.dissipated_normal_erg = audit.value[4 * k + 1];
    s.dissipated_shear_erg = audit.value[4 * k + 2];
    s.balance_error_erg = audit.value[4 * k + 3];
    out.appendTrack(s);
  }
}

}  // namespace shakebox::traj
