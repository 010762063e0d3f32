#include "core/run.h"

#include <chrono>
#include <cmath>
#include <memory>

#include "core/packing.h"
#include "traj/writer.h"

namespace shakebox {

DriveSpec driveSpec(const Config& c) {
  DriveSpec d;
  d.amplitude_cm = c.box.amplitude_cm;
  d.frequency_hz = c.box.frequency_hz;
  d.ramp_to_hz = c.box.ramp_to_hz;
  d.ramp_s = c.box.ramp_s;
  d.ramp_back = c.box.ramp_back;
  return d;
}

SimulationOptions simulationOptions(const Config& c, int threads) {
  SimulationOptions o;
  o.law = ContactLaw{c.contact.stiffness_g_per_s2, c.contact.gamma_n_per_s, c.contact.gamma_s_per_s,
                     c.contact.mu, c.contact.clamp_normal};
  o.g_cm_per_s2 = c.gravity.g_cm_per_s2;
  o.dt_s = c.run.dt_s;
  o.drive = driveSpec(c);
  o.max_overlap_ratio = c.run.max_overlap_ratio;
  o.threads = threads;
  return o;
}

namespace {

// Drag rate of the preparation stage: terminal speed g/drag ≈ 50 cm/s. At
// 10/s a grain caught in a floor corner once reached an overlap of 0.5 R.
constexpr double kSettleDrag_per_s = 20.0;

// Steps at which periodic events fall: the first step at or after each
// target, targets k·interval (time) or k·2π/fpp (phase).
struct Schedule {
  double interval = 0.0;
  std::int64_t next = 0;
  bool due(double value) const {
    // A relative tolerance so that a target that falls exactly on a step is
    // not pushed to the next one by rounding.
    return value >= static_cast<double>(next) * interval * (1.0 - 1e-12) - 1e-12;
  }
};

void writeFrame(traj::Writer& writer, const Simulation& sim, bool forces,
                std::vector<double> (&buffers)[5]) {
  sim.positions(buffers[0]);
  sim.velocities(buffers[1]);
  sim.angles(buffers[2]);
  sim.spins(buffers[3]);
  if (forces) sim.contactForces(buffers[4]);
  traj::Frame f;
  f.step = sim.stepCount();
  f.time_s = sim.time_s();
  f.position_cm = buffers[0];
  f.velocity_cm_per_s = buffers[1];
  f.angle_rad = buffers[2];
  f.omega_rad_per_s = buffers[3];
  if (forces) f.force_dyn = buffers[4];
  const double t = sim.time_s();
  f.box_offset_cm = sim.drive().offset_cm(t);
  f.box_velocity_cm_per_s = sim.drive().velocity_cm_per_s(t);
  f.drive_phase_rad = sim.drive().phase_rad(t);
  f.drive_frequency_hz = sim.drive().active() ? sim.drive().frequency_hz(t) : 0.0;
  writer.appendFrame(f);
}

void writeTrack(traj::Writer& writer, const Simulation& sim, long intruder,
                std::vector<double>& pos, std::vector<double>& vel) {
  traj::TrackSample s;
  s.step = sim.stepCount();
  s.time_s = sim.time_s();
  if (intruder >= 0) {
    sim.positions(pos);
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
  writer.appendTrack(s);
}

}  // namespace

SettleResult settle(Simulation& sim, const RunConfig& run,
                    const std::function<void(const RunProgress&)>& progress) {
  SettleResult result;
  const auto settle_steps = static_cast<std::int64_t>(std::llround(run.settle_s / run.dt_s));
  const std::int64_t check_every = std::max<std::int64_t>(1, std::llround(0.05 / run.dt_s));
  const std::int64_t first = sim.stepCount();
  bool dragged = true;
  sim.setDrag(kSettleDrag_per_s);
  while (sim.stepCount() - first < settle_steps) {
    sim.step();
    const std::int64_t done = sim.stepCount() - first;
    if (done % check_every == 0) {
      result.ke_per_grain_erg = sim.meanKineticEnergyPerDynamic_erg();
      if (result.ke_per_grain_erg < run.settle_ke_per_grain_erg) {
        if (!dragged) {
          result.settled = true;
          break;
        }
        // At rest under the drag: now relax under the paper's law alone, so
        // that the saved state is its own equilibrium.
        dragged = false;
        sim.setDrag(0.0);
      }
    }
    if (progress && done % 1000 == 0)
      progress({"settling", static_cast<double>(done) * run.dt_s, run.settle_s, done, 0});
  }
  sim.setDrag(0.0);
  result.steps = sim.stepCount() - first;
  result.time_s = static_cast<double>(result.steps) * run.dt_s;
  if (!result.settled) result.ke_per_grain_erg = sim.meanKineticEnergyPerDynamic_erg();
  sim.checkState();
  return result;
}

RunSummary runSimulation(const RunRequest& request) {
  const Config& c = request.config;
  const auto wall_start = std::chrono::steady_clock::now();
  System system =
      request.from_path.empty() ? buildSystem(c) : systemFromTrajectory(request.from_path, c);
  checkTimeStep(system, c);

  RunSummary summary;
  summary.particles = system.size();
  summary.walls = system.walls();
  summary.intruder = system.intruder() >= 0;
  summary.grains = system.dynamic - (summary.intruder ? 1 : 0);

  DriveSpec rest;  // no drive while settling
  Simulation sim(system, simulationOptions(c, request.threads));
  sim.restartClock(rest);
  const long intruder = system.intruder();

  traj::WriterSetup setup;
  setup.radius_cm = system.radius_cm;
  setup.mass_g = system.mass_g;
  setup.species = system.species;
  setup.box_width_cm = system.container.present ? c.box.width_cm : 0.0;
  setup.wall_height_cm = system.container.wall_height_cm;
  setup.forces = c.output.forces;
  setup.intruder_track = intruder >= 0;
  setup.config_toml = toToml(c);
  setup.seed = c.run.seed;
  const bool driven = c.box.amplitude_cm > 0.0;
  setup.frames_per_period = driven ? c.output.frames_per_period : 0;
  setup.frame_interval_s = driven ? 0.0 : c.output.frame_interval_s;
  setup.dt_s = c.run.dt_s;
  // Opened before settling so that an unwritable path fails at once.
  auto writer = std::make_unique<traj::Writer>(request.output_path, setup);

  std::int64_t total_steps = 0;
  try {
    if (request.from_path.empty() && c.run.settle_s > 0.0) {
      const SettleResult settled = settle(sim, c.run, request.progress);
      summary.settle_steps = settled.steps;
      summary.settle_s = settled.time_s;
      summary.settled = settled.settled;
      summary.settle_ke_per_grain_erg = settled.ke_per_grain_erg;
      total_steps = settled.steps;
    } else {
      summary.settled = !request.from_path.empty();
    }

    // Shaking, t from 0 with φ(0) = 0.
    sim.restartClock(driveSpec(c));
    const auto shake_steps = static_cast<std::int64_t>(std::llround(c.run.duration_s / c.run.dt_s));
    Schedule frames{driven ? 2.0 * M_PI / c.output.frames_per_period : c.output.frame_interval_s,
                    0};
    Schedule track{c.output.track_interval_s, 0};
    std::vector<double> buffers[5];
    for (;;) {
      const double t = sim.time_s();
      if (frames.due(driven ? sim.drive().phase_rad(t) : t)) {
        sim.checkState();
        writeFrame(*writer, sim, c.output.forces, buffers);
        ++frames.next;
        // A fast drive with few steps per frame could owe several frames at
        // once; skip to the next future target instead of writing duplicates.
        while (frames.due(driven ? sim.drive().phase_rad(t) : t)) ++frames.next;
      }
      if (track.due(t)) {
        writeTrack(*writer, sim, intruder, buffers[0], buffers[1]);
        while (track.due(t)) ++track.next;
      }
      if (sim.stepCount() >= shake_steps) break;
      sim.step();
      ++total_steps;
      summary.max_overlap_ratio = std::max(summary.max_overlap_ratio, sim.maxOverlapRatio());
      if (request.progress && sim.stepCount() % 1000 == 0)
        request.progress(
            {"shaking", sim.time_s(), c.run.duration_s, total_steps, writer->framesWritten()});
    }
    summary.shake_steps = sim.stepCount();
  } catch (const RunFailure& failure) {
    summary.failure = failure.what();
  }
  summary.frames = writer->framesWritten();
  summary.neighbor_builds = sim.neighbors().builds();
  writer->close();
  summary.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return summary;
}

}  // namespace shakebox
