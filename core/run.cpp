#include "core/run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "core/checkpoint.h"
#include "core/drive.h"
#include "core/frame_contacts.h"
#include "core/packing.h"
#include "traj/copy.h"
#include "traj/reader.h"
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

// Progress reports fall on multiples of this many steps, checkpoints (when
// their wall-clock interval has passed) on multiples of the other: the loops
// advance in stretches that end on them.
constexpr std::int64_t kProgressEvery = 1000;
constexpr std::int64_t kCheckpointEvery = 256;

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
  // After an event at `value`: the first target still ahead. Computed, not
  // counted up, so that a tiny interval cannot stall the run.
  void passed(double value) {
    const double estimate = std::floor((value + 1e-12) / (interval * (1.0 - 1e-12)));
    if (std::isfinite(estimate) && estimate - 1.0 > static_cast<double>(next + 1))
      next = static_cast<std::int64_t>(estimate) - 1;
    else
      ++next;
    while (due(value)) ++next;
  }
};

// `contacts`: the pairs behind the frame's forces (output.contacts), or null.
void writeFrame(traj::Writer& writer, const Simulation& sim, bool forces,
                const std::vector<PairContact>* contacts, std::vector<double> (&buffers)[5],
                traj::Contacts& rows) {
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
  if (contacts != nullptr) {
    trajectoryRows(*contacts, rows);
    f.contacts = rows.rows();
  }
  const double t = sim.time_s();
  f.box_offset_cm = sim.drive().offset_cm(t);
  f.box_velocity_cm_per_s = sim.drive().velocity_cm_per_s(t);
  f.drive_phase_rad = sim.drive().phase_rad(t);
  f.drive_frequency_hz = sim.drive().active() ? sim.drive().frequency_hz(t) : 0.0;
  writer.appendFrame(f);
}

double totalEnergy_erg(const Energies& e) {
  return e.kinetic_translational_erg + e.kinetic_rotational_erg + e.potential_gravitational_erg +
         e.potential_elastic_erg;
}

double balanceError_erg(const Simulation& sim, const Energies& now, double energy_at_start_erg) {
  const EnergyAudit& a = sim.audit();
  return (totalEnergy_erg(now) - energy_at_start_erg) - (a.wall_work_erg - a.dissipated_erg());
}

void writeTrack(traj::Writer& writer, const Simulation& sim, long intruder,
                double energy_at_start_erg, std::vector<double>& pos, std::vector<double>& vel) {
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
  const EnergyAudit& a = sim.audit();
  s.wall_work_erg = a.wall_work_erg;
  s.dissipated_normal_erg = a.dissipated_normal_erg;
  s.dissipated_shear_erg = a.dissipated_shear_erg;
  s.balance_error_erg = balanceError_erg(sim, e, energy_at_start_erg);
  writer.appendTrack(s);
}

}  // namespace

SettleResult settle(Simulation& sim, const RunConfig& run,
                    const std::function<void(const RunProgress&)>& progress,
                    const std::atomic<bool>* stop, std::vector<PairContact>* contacts) {
  SettleResult result;
  const auto settle_steps = static_cast<std::int64_t>(std::llround(run.settle_s / run.dt_s));
  const std::int64_t check_every = std::max<std::int64_t>(1, std::llround(0.05 / run.dt_s));
  const std::int64_t first = sim.stepCount();
  bool dragged = true;
  sim.setDrag(kSettleDrag_per_s);
  while (sim.stepCount() - first < settle_steps) {
    if (stop != nullptr && stop->load(std::memory_order_relaxed)) {
      result.interrupted = true;
      break;
    }
    // Nothing looks at the state between the checks and progress reports.
    const std::int64_t done_before = sim.stepCount() - first;
    const std::int64_t until_check = check_every - done_before % check_every;
    const std::int64_t until_report = kProgressEvery - done_before % kProgressEvery;
    advanceRecordingContacts(sim, std::min({until_check, until_report, settle_steps - done_before}),
                             contacts);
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
    if (progress && done % kProgressEvery == 0)
      progress({"settling", static_cast<double>(done) * run.dt_s, run.settle_s, done, 0});
  }
  sim.setDrag(0.0);
  result.steps = sim.stepCount() - first;
  result.time_s = static_cast<double>(result.steps) * run.dt_s;
  if (!result.settled) result.ke_per_grain_erg = sim.meanKineticEnergyPerDynamic_erg();
  sim.checkState();
  return result;
}

double RunSummary::relativeBalanceError() const {
  return wall_work_erg != 0.0 ? std::fabs(balance_error_erg) / std::fabs(wall_work_erg) : NAN;
}

namespace {

traj::WriterSetup writerSetup(const Config& c, const System& system) {
  traj::WriterSetup setup;
  setup.radius_cm = system.radius_cm;
  setup.mass_g = system.mass_g;
  setup.species = system.species;
  setup.box_width_cm = system.container.present ? c.box.width_cm : 0.0;
  setup.wall_height_cm = system.container.wall_height_cm;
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
  return setup;
}

// A checkpoint continues only the run it was taken from: the same config,
// except the keys that do not change what has been computed.
void checkResumable(const Checkpoint& checkpoint, const Config& c, const std::string& path) {
  if (checkpoint.engine_revision != kEngineRevision)
    throw ConfigError(path + ": written by engine revision " +
                      std::to_string(checkpoint.engine_revision) + ", this build is revision " +
                      std::to_string(kEngineRevision) +
                      ": it would not continue the same way; run again without --resume");
  Config saved = parseConfig(checkpoint.config_toml, path);
  saved.output.checkpoint_interval_s = c.output.checkpoint_interval_s;
  saved.run.duration_s = c.run.duration_s;
  saved.source_path = c.source_path;
  const std::string a = toToml(saved), b = toToml(c);
  if (a != b) {
    std::istringstream sa(a), sb(b);
    std::string la, lb, section, differences;
    int shown = 0;
    while (std::getline(sa, la) && std::getline(sb, lb)) {
      if (!la.empty() && la.front() == '[') section = la.substr(1, la.find(']') - 1) + ".";
      if (la != lb && shown++ < 3)
        differences += "\n  checkpoint: " + section + la + "\n  config:     " + section + lb;
    }
    throw ConfigError(path + ": the checkpoint belongs to a run with another config (only " +
                      "run.duration_s and output.checkpoint_interval_s may change):" + differences);
  }
  const double reached_s =
      static_cast<double>(checkpoint.simulation.step) * c.run.dt_s * (1.0 - 1e-12);
  if (c.run.duration_s < reached_s)
    throw ConfigError(path + ": the run already reached t = " +
                      std::to_string(static_cast<double>(checkpoint.simulation.step) * c.run.dt_s) +
                      " s, beyond run.duration_s = " + std::to_string(c.run.duration_s));
}

// The resumed trajectory starts as a copy of the first frames and track
// samples the checkpoint counted; later ones are recomputed.
void copyPrefix(const std::string& from, traj::Writer& to, const traj::WriterSetup& setup,
                std::size_t frames, std::size_t samples) {
  const traj::Reader in(from);
  if (in.particleCount() != setup.radius_cm.size())
    throw ConfigError(from + ": holds " + std::to_string(in.particleCount()) +
                      " particles, its checkpoint " + std::to_string(setup.radius_cm.size()));
  if (in.frameCount() < frames)
    throw ConfigError(from + ": holds " + std::to_string(in.frameCount()) +
                      " complete frames, its checkpoint counted " + std::to_string(frames) +
                      (in.fileState().cut_short
                           ? " (the file is cut short; frames the checkpoint counted were synced "
                             "to disk, so it was cut after the run; start again without --resume)"
                           : " (was the trajectory replaced?)"));
  traj::copyFrames(in, to, setup, frames, samples);
}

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

// Refuses a run whose trajectory cannot fit on the disk that holds it: it
// would die hours in with a full disk.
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

// For files that may or may not be there (leftovers of an earlier run).
void removeIfPresent(const std::string& path) {
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
}

bool stopRequested(const RunRequest& r) {
  return r.stop != nullptr && r.stop->load(std::memory_order_relaxed);
}

}  // namespace

double estimatedTrajectoryBytes(const Config& config, std::size_t particles) {
  return trajectoryBytes(config, particles);
}

RunSummary runSimulation(const RunRequest& request) {
  const Config& c = request.config;
  const auto wall_start = std::chrono::steady_clock::now();
  const std::string checkpoint_path = checkpointPath(request.output_path);

  std::unique_ptr<Checkpoint> resume;
  RunSummary summary;
  // Left by a run killed while it saved a checkpoint: never complete.
  removeIfPresent(checkpoint_path + ".tmp");
  if (request.resume) {
    if (std::filesystem::exists(checkpoint_path)) {
      try {
        resume = std::make_unique<Checkpoint>(loadCheckpoint(checkpoint_path));
      } catch (const traj::Error& e) {
        throw ConfigError(std::string(e.what()) + " (delete it to start from the beginning)");
      }
      checkResumable(*resume, c, checkpoint_path);
    } else {
      summary.resume_note = "no checkpoint " + checkpoint_path + "; started from the beginning";
    }
  }

  System system = resume                      ? resume->system
                  : request.from_path.empty() ? buildSystem(c)
                                              : systemFromTrajectory(request.from_path, c);
  if (!resume) checkTimeStep(system, c);
  summary.particles = system.size();
  summary.walls = system.walls();
  summary.intruder = system.intruder() >= 0;
  summary.grains = system.dynamic - (summary.intruder ? 1 : 0);

  const auto shake_steps = static_cast<std::int64_t>(std::llround(c.run.duration_s / c.run.dt_s));
  if (resume && resume->loop.complete && resume->simulation.step >= shake_steps) {
    summary.already_complete = true;
    summary.resumed_at_step = resume->simulation.step;
    summary.shake_steps = resume->simulation.step;
    summary.frames = static_cast<std::size_t>(resume->loop.frames_written);
    summary.max_overlap_ratio = resume->loop.max_overlap_ratio;
    return summary;
  }

  checkDiskSpace(c, system.size(), request.output_path);
  Simulation sim(system, simulationOptions(c, request.threads));
  // With output.contacts: the pairs of the last force evaluation, valid
  // while no step has been taken since (a frame writes them beside the
  // forces of that evaluation). First the constructor's.
  std::vector<PairContact> pending;
  bool pending_valid = false;
  std::vector<PairContact>* record = c.output.contacts ? &pending : nullptr;
  if (record != nullptr) {
    sim.touchingPairs(ContactsAt::Current, pending);
    pending_valid = true;
  }
  sim.restartClock(DriveSpec{});  // no drive while settling
  const long intruder = system.intruder();
  const traj::WriterSetup setup = writerSetup(c, system);

  RunLoopState loop;
  std::unique_ptr<traj::Writer> writer;
  if (resume) {
    // Before the trajectory is touched: a checkpoint that does not fit stops here.
    try {
      sim.restore(resume->simulation);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(checkpoint_path + ": " + e.what() + " (cannot resume from it)");
    }
    loop = resume->loop;
    loop.complete = false;
    pending = resume->contacts;
    pending_valid = record != nullptr && resume->have_contacts;
    // Built aside and renamed over the old file: a kill meanwhile loses nothing.
    const std::string rebuilt = request.output_path + ".resume.tmp";
    writer = std::make_unique<traj::Writer>(rebuilt, setup);
    try {
      copyPrefix(request.output_path, *writer, setup, static_cast<std::size_t>(loop.frames_written),
                 static_cast<std::size_t>(loop.track_written));
    } catch (const traj::Error& e) {
      writer.reset();
      removeIfPresent(rebuilt);
      throw ConfigError(std::string(e.what()) + " (cannot resume from " + checkpoint_path + ")");
    } catch (...) {
      writer.reset();
      removeIfPresent(rebuilt);
      throw;
    }
    writer->flush();
    if (std::rename(rebuilt.c_str(), request.output_path.c_str()) != 0)
      throw ConfigError(request.output_path + ": cannot replace it with " + rebuilt);
    writer->renamedTo(request.output_path);
    summary.resumed_at_step = sim.stepCount();
  } else {
    // A checkpoint left by an earlier run of this output would not match
    // the new trajectory.
    removeIfPresent(checkpoint_path);
    // Opened before settling so that an unwritable path fails at once.
    writer = std::make_unique<traj::Writer>(request.output_path, setup);
  }

  const bool driven = c.box.amplitude_cm > 0.0;
  const double checkpoint_interval_s = c.output.checkpoint_interval_s;
  auto last_checkpoint = std::chrono::steady_clock::now();
  Schedule frames{driven ? 2.0 * M_PI / c.output.frames_per_period : c.output.frame_interval_s,
                  loop.frames_next};
  Schedule track{c.output.track_interval_s, loop.track_next};
  auto saveState = [&](bool complete) {
    writer->flush();
    loop.frames_next = frames.next;
    loop.track_next = track.next;
    loop.frames_written = static_cast<std::int64_t>(writer->framesWritten());
    loop.track_written = static_cast<std::int64_t>(writer->trackSamplesWritten());
    loop.max_overlap_ratio = summary.max_overlap_ratio;
    loop.complete = complete;
    Checkpoint checkpoint{
        toToml(c),
        kEngineRevision,
        system,
        sim.state(),
        loop,
        record != nullptr && pending_valid,
        record != nullptr && pending_valid ? pending : std::vector<PairContact>{}};
    saveCheckpoint(checkpoint_path, checkpoint);
    ++summary.checkpoints;
    last_checkpoint = std::chrono::steady_clock::now();
  };

  try {
    if (!resume) {
      if (request.from_path.empty() && c.run.settle_s > 0.0) {
        const SettleResult settled = settle(sim, c.run, request.progress, request.stop, record);
        loop.settle_steps = settled.steps;
        loop.settle_s = settled.time_s;
        loop.settled = settled.settled;
        loop.settle_ke_per_grain_erg = settled.ke_per_grain_erg;
        loop.total_steps = settled.steps;
        summary.interrupted = settled.interrupted;
      } else {
        loop.settled = !request.from_path.empty();
      }
      // Shaking, t from 0 with φ(0) = 0.
      sim.restartClock(driveSpec(c));
      loop.energy_at_start_erg = totalEnergy_erg(sim.energies());
    } else {
      summary.max_overlap_ratio = loop.max_overlap_ratio;
    }
    summary.settle_steps = loop.settle_steps;
    summary.settle_s = loop.settle_s;
    summary.settled = loop.settled;
    summary.settle_ke_per_grain_erg = loop.settle_ke_per_grain_erg;

    std::vector<double> buffers[5];
    traj::Contacts rows;
    bool first_iteration = true;
    while (!summary.interrupted) {
      // Checkpoints fall between steps, before the step's frame: a resumed
      // run takes the loop up at exactly this point.
      if (checkpoint_interval_s > 0.0) {
        const bool due =
            (first_iteration && !resume) ||
            (sim.stepCount() % kCheckpointEvery == 0 &&
             std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint)
                     .count() >= checkpoint_interval_s);
        if (due || stopRequested(request)) saveState(false);
      }
      first_iteration = false;
      if (stopRequested(request)) {
        summary.interrupted = true;
        break;
      }
      const double t = sim.time_s();
      if (frames.due(driven ? sim.drive().phase_rad(t) : t)) {
        sim.checkState();
        if (record != nullptr && !pending_valid)
          throw ConfigError(
              request.output_path + ": the contacts of the frame at step " +
              std::to_string(sim.stepCount()) + " are not known" +
              (resume ? " (the checkpoint holds none: run again without --resume)" : ""));
        writeFrame(*writer, sim, c.output.forces, record, buffers, rows);
        // A fast drive with few steps per frame could owe several frames at
        // once; skip to the next future target instead of writing duplicates.
        frames.passed(driven ? sim.drive().phase_rad(t) : t);
      }
      if (track.due(t)) {
        writeTrack(*writer, sim, intruder, loop.energy_at_start_erg, buffers[0], buffers[1]);
        track.passed(t);
      }
      if (sim.stepCount() >= shake_steps) {
        if (checkpoint_interval_s > 0.0) saveState(true);
        break;
      }
      // Steps up to the next one whose state the loop looks at: a frame or
      // track sample due, a possible checkpoint, a progress report, the end.
      const std::int64_t now = sim.stepCount();
      std::int64_t ahead =
          std::min<std::int64_t>({shake_steps - now, kCheckpointEvery - now % kCheckpointEvery,
                                  kProgressEvery - now % kProgressEvery});
      for (std::int64_t k = 1; k < ahead; ++k) {
        const double t_k = static_cast<double>(now + k) * c.run.dt_s;
        if (frames.due(driven ? sim.drive().phase_rad(t_k) : t_k) || track.due(t_k)) {
          ahead = k;
          break;
        }
      }
      // The contacts of a frame's force evaluation are taken just before
      // the step that makes it.
      const double t_end = static_cast<double>(now + ahead) * c.run.dt_s;
      const bool frame_at_end =
          record != nullptr && frames.due(driven ? sim.drive().phase_rad(t_end) : t_end);
      const double overlap = advanceRecordingContacts(sim, ahead, frame_at_end ? record : nullptr);
      pending_valid = frame_at_end;
      loop.total_steps += ahead;
      summary.max_overlap_ratio = std::max(summary.max_overlap_ratio, overlap);
      if (request.progress && sim.stepCount() % kProgressEvery == 0)
        request.progress(
            {"shaking", sim.time_s(), c.run.duration_s, loop.total_steps, writer->framesWritten()});
    }
    summary.shake_steps = sim.stepCount();
  } catch (const RunFailure& failure) {
    summary.failure = failure.what();
    summary.shake_steps = sim.stepCount();
  }
  const Energies end = sim.energies();
  const EnergyAudit& audit = sim.audit();
  summary.energy_change_erg = totalEnergy_erg(end) - loop.energy_at_start_erg;
  summary.wall_work_erg = audit.wall_work_erg;
  summary.dissipated_erg = audit.dissipated_erg();
  summary.balance_error_erg = balanceError_erg(sim, end, loop.energy_at_start_erg);
  summary.frames = writer->framesWritten();
  summary.neighbor_builds = sim.neighbors().builds();
  writer->close();
  summary.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return summary;
}

}  // namespace shakebox
