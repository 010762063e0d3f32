// A whole run as one object whose parts follow its account (README, "Running
// a simulation"): prepare the particles or resume from a checkpoint, settle
// them with the box at rest, shake with the frame and track schedules and
// the checkpoints, and summarise.
#include "core/run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "core/checkpoint.h"
#include "core/frame_contacts.h"
#include "core/packing.h"
#include "core/run_files.h"
#include "core/run_output.h"
#include "core/schedule.h"
#include "core/step_pacer.h"
#include "files/error.h"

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

double RunSummary::relativeBalanceError() const {
  return wall_work_erg != 0.0 ? std::fabs(balance_error_erg) / std::fabs(wall_work_erg) : NAN;
}

namespace {

// Checkpoints (when their wall-clock interval has passed) fall on multiples
// of this many steps: the shaking advances in stretches that end on them.
constexpr std::int64_t kCheckpointEvery = 256;

// The first differences between two configs' TOML, key by key.
std::string configDifferences(const std::string& saved, const std::string& asked) {
  std::istringstream sa(saved), sb(asked);
  std::string la, lb, section, differences;
  int shown = 0;
  while (std::getline(sa, la) && std::getline(sb, lb)) {
    if (!la.empty() && la.front() == '[') section = la.substr(1, la.find(']') - 1) + ".";
    if (la != lb && shown++ < 3)
      differences += "\n  checkpoint: " + section + la + "\n  config:     " + section + lb;
  }
  return differences;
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
  if (a != b)
    throw ConfigError(
        path + ": the checkpoint belongs to a run with another config (only " +
        "run.duration_s and output.checkpoint_interval_s may change):" + configDifferences(a, b));
  const double reached_s =
      static_cast<double>(checkpoint.simulation.step) * c.run.dt_s * (1.0 - 1e-12);
  if (c.run.duration_s < reached_s)
    throw ConfigError(path + ": the run already reached t = " +
                      std::to_string(static_cast<double>(checkpoint.simulation.step) * c.run.dt_s) +
                      " s, beyond run.duration_s = " + std::to_string(c.run.duration_s));
}

class Run {
 public:
  explicit Run(const RunRequest& request)
      : request_(request), c_(request.config), files_(request), wall_start_(Clock::now()) {}

  RunSummary execute() {
    files_.claim();
    findCheckpoint();
    if (!prepareParticles() || alreadyComplete()) return summary_;
    startEngine();
    if (resume_ ? !resumeTrajectory() : !startTrajectory()) return summary_;
    try {
      settleUnlessResumed();
      shake();
    } catch (const RunFailure& failure) {
      noteFailure(failure);
    } catch (const traj::WriteError& e) {  // a full disk
      const std::size_t frames = trajectory_->framesWritten();
      trajectory_.reset();
      throw traj::WriteError(std::string(e.what()) + "; " + files_.trajectory() +
                             " holds its first " + std::to_string(frames) + " frames");
    }
    summarise();
    return summary_;
  }

 private:
  using Clock = std::chrono::steady_clock;

  bool driven() const { return c_.box.amplitude_cm > 0.0; }
  bool stopRequested() const {
    return request_.stop != nullptr && request_.stop->load(std::memory_order_relaxed);
  }
  // What the frame schedule counts: the drive's phase, or time at rest.
  double frameClock(double t) const { return driven() ? sim_->drive().phase_rad(t) : t; }
  files::InputOptions inputOptions() const {
    return {request_.stop, request_.allow_special_inputs};
  }
  void interrupted(const char* stage) {
    summary_.interrupted = true;
    summary_.stage = stage;
    summary_.trajectory_path = files_.trajectory();
  }

  // ---- prepare or resume ----------------------------------------------

  // --resume: the checkpoint of this output, when there is one.
  void findCheckpoint() {
    // Left by a run killed while it saved a checkpoint: never complete.
    removeIfPresent(files_.checkpoint() + ".tmp");
    if (!request_.resume) return;
    if (!std::filesystem::exists(files_.checkpoint())) {
      summary_.resume_note =
          "no checkpoint " + files_.checkpoint() + "; started from the beginning";
      return;
    }
    try {
      resume_ = std::make_unique<Checkpoint>(loadCheckpoint(files_.checkpoint()));
    } catch (const traj::Error& e) {
      throw ConfigError(std::string(e.what()) + " (delete it to start from the beginning)");
    }
    checkResumable(*resume_, c_, files_.checkpoint());
    files_.resumeInto(resume_->trajectory_name, resume_->loop.complete);
  }

  // The checkpoint's particles, the last frame of --from, or a new packing;
  // false when the stop flag came while they were read.
  bool prepareParticles() {
    summary_.stage = "reading";
    try {
      system_ = resume_ ? resume_->system
                : request_.from_path.empty()
                    ? buildSystem(c_, inputOptions())
                    : systemFromTrajectory(request_.from_path, c_, inputOptions());
    } catch (const files::Interrupted& e) {
      interrupted("reading");
      summary_.interruption = e.what();
      return false;
    }
    if (!resume_) checkTimeStep(system_, c_);
    intruder_ = system_.intruder();
    summary_.particles = system_.size();
    summary_.walls = system_.walls();
    summary_.intruder = intruder_ >= 0;
    summary_.grains = system_.dynamic - (summary_.intruder ? 1 : 0);
    shake_steps_ = static_cast<std::int64_t>(std::llround(c_.run.duration_s / c_.run.dt_s));
    noteFineIntervals();
    return true;
  }

  // Intervals below a step give a sample every step (core/schedule.h).
  void noteFineIntervals() {
    const auto note = [&](const char* key, double interval) {
      if (interval < c_.run.dt_s)
        summary_.notes.push_back(std::string(key) + " = " + std::to_string(interval) +
                                 " s is shorter than run.dt_s = " + std::to_string(c_.run.dt_s) +
                                 " s: one every step");
    };
    note("output.track_interval_s", c_.output.track_interval_s);
    if (!driven()) note("output.frame_interval_s", c_.output.frame_interval_s);
  }

  // --resume of a run that reached run.duration_s: nothing to do but, where
  // a kill came between the end and the rename, to put it under its name.
  bool alreadyComplete() {
    if (!resume_ || !resume_->loop.complete || resume_->simulation.step < shake_steps_)
      return false;
    summary_.already_complete = true;
    summary_.stage = "complete";
    summary_.resumed_at_step = resume_->simulation.step;
    summary_.shake_steps = resume_->simulation.step;
    summary_.frames = static_cast<std::size_t>(resume_->loop.frames_written);
    summary_.max_overlap_ratio = resume_->loop.max_overlap_ratio;
    // A kill may have come between the end and the rename or the sidecar.
    const bool replacing = files_.replacing();
    publish();
    if (replacing) {
      Checkpoint renamed = *resume_;
      renamed.trajectory_name = files_.trajectoryName();
      shakebox::saveCheckpoint(files_.checkpoint(), renamed);
    }
    summary_.trajectory_path = files_.trajectory();
    return true;
  }

  void startEngine() {
    checkDiskSpace(c_, system_.size(), files_.output());
    sim_ = std::make_unique<Simulation>(system_, simulationOptions(c_, request_.threads));
    // With output.contacts: the pairs of the last force evaluation, valid
    // while no step has been taken since (a frame writes them beside the
    // forces of that evaluation). First the constructor's.
    if (c_.output.contacts) {
      record_ = &pending_;
      sim_->touchingPairs(ContactsAt::Current, pending_);
      pending_valid_ = true;
    }
    sim_->restartClock(DriveSpec{});  // no drive while settling
    setup_ = writerSetup(c_, system_);
  }

  // The engine where the checkpoint left it, and the trajectory rebuilt
  // from the frames and samples the checkpoint counted; false when stopped
  // meanwhile (the trajectory and the checkpoint are left as they were).
  bool resumeTrajectory() {
    // Before the trajectory is touched: a checkpoint that does not fit stops here.
    try {
      sim_->restore(resume_->simulation);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(files_.checkpoint() + ": " + e.what() + " (cannot resume from it)");
    }
    loop_ = resume_->loop;
    loop_.complete = false;
    pending_ = resume_->contacts;
    pending_valid_ = record_ != nullptr && resume_->have_contacts;
    summary_.stage = "resuming";
    // Built aside and renamed over the old file: a kill meanwhile loses nothing.
    const std::string rebuilt = files_.rebuilt();
    try {
      trajectory_ = std::make_unique<RunTrajectory>(rebuilt, setup_);
      trajectory_->copyPrefix(files_.trajectory(), static_cast<std::size_t>(loop_.frames_written),
                              static_cast<std::size_t>(loop_.track_written), loop_.last_frame_crc,
                              request_.stop);
      trajectory_->flush();
    } catch (const files::Interrupted&) {
      trajectory_.reset();
      removeIfPresent(rebuilt);
      interrupted("resuming");
      return false;
    } catch (const traj::Error& e) {
      trajectory_.reset();
      removeIfPresent(rebuilt);
      throw ConfigError(std::string(e.what()) + " (cannot resume from " + files_.checkpoint() +
                        ")");
    } catch (...) {
      trajectory_.reset();
      removeIfPresent(rebuilt);
      throw;
    }
    trajectory_->flush();
    if (std::rename(rebuilt.c_str(), files_.trajectory().c_str()) != 0)
      throw ConfigError(files_.trajectory() + ": cannot replace it with " + rebuilt);
    setup_.sidecar = !files_.replacing();  // see startTrajectory()
    trajectory_->renamedTo(files_.trajectory());
    summary_.resumed_at_step = sim_->stepCount();
    summary_.max_overlap_ratio = loop_.max_overlap_ratio;
    return true;
  }

  bool startTrajectory() {
    files_.startFresh();
    // Under the output's name, the writer keeps the sidecar up to date (a
    // killed run's opens in ParaView); beside an older output, publish()
    // writes it once the file takes the output's name.
    setup_.sidecar = !files_.replacing();
    // Opened before settling so that an unwritable path fails at once.
    trajectory_ = std::make_unique<RunTrajectory>(files_.trajectory(), setup_);
    return true;
  }

  // ---- settle -----------------------------------------------------------

  // A new packing settles with the box at rest (one from --from is settled
  // already); then the clock starts again, at φ = 0, for the shaking.
  void settleUnlessResumed() {
    if (!resume_) {
      if (request_.from_path.empty() && c_.run.settle_s > 0.0) {
        summary_.stage = "settling";
        const SettleResult settled =
            settle(*sim_, c_.run, request_.progress, request_.stop, record_);
        loop_.settle_steps = settled.steps;
        loop_.settle_s = settled.time_s;
        loop_.settled = settled.settled;
        loop_.settle_ke_per_grain_erg = settled.ke_per_grain_erg;
        loop_.total_steps = settled.steps;
        if (settled.interrupted) interrupted("settling");
      } else {
        loop_.settled = !request_.from_path.empty();
      }
      sim_->restartClock(driveSpec(c_));
      loop_.energy_at_start_erg = totalEnergy_erg(sim_->energies());
    }
    summary_.settle_steps = loop_.settle_steps;
    summary_.settle_s = loop_.settle_s;
    summary_.settled = loop_.settled;
    summary_.settle_ke_per_grain_erg = loop_.settle_ke_per_grain_erg;
  }

  // ---- shake ------------------------------------------------------------

  void shake() {
    if (summary_.interrupted) return;
    summary_.stage = "shaking";
    // Targets in time closer than a step fall at every step.
    frames_ = driven() ? Schedule(2.0 * M_PI / c_.output.frames_per_period, 0.0, loop_.frames_next)
                       : Schedule(c_.output.frame_interval_s, c_.run.dt_s, loop_.frames_next);
    track_ = Schedule(c_.output.track_interval_s, c_.run.dt_s, loop_.track_next);
    last_checkpoint_ = Clock::now();
    bool first_look = true;
    for (;;) {
      // Checkpoints fall between steps, before the step's frame: a resumed
      // run takes the loop up at exactly this point.
      if (checkpoints() && (checkpointDue(first_look) || stopRequested())) saveCheckpoint(false);
      first_look = false;
      if (stopRequested()) {
        interrupted("shaking");
        break;
      }
      writeDueSamples();
      if (sim_->stepCount() >= shake_steps_) {
        if (checkpoints()) saveCheckpoint(true);
        summary_.stage = "complete";
        break;
      }
      advance(pacer_.limit(stepsToNextLook()));
    }
    summary_.shake_steps = sim_->stepCount();
  }

  bool checkpoints() const { return c_.output.checkpoint_interval_s > 0.0; }

  // At the start of shaking, then every output.checkpoint_interval_s of
  // wall time, on a multiple of kCheckpointEvery steps.
  bool checkpointDue(bool first_look) const {
    if (first_look && !resume_) return true;
    return sim_->stepCount() % kCheckpointEvery == 0 &&
           std::chrono::duration<double>(Clock::now() - last_checkpoint_).count() >=
               c_.output.checkpoint_interval_s;
  }

  void saveCheckpoint(bool complete) {
    trajectory_->flush();
    loop_.frames_next = frames_.next();
    loop_.track_next = track_.next();
    loop_.frames_written = static_cast<std::int64_t>(trajectory_->framesWritten());
    loop_.track_written = static_cast<std::int64_t>(trajectory_->trackSamplesWritten());
    loop_.max_overlap_ratio = summary_.max_overlap_ratio;
    loop_.last_frame_crc = trajectory_->lastFrameCrc();
    loop_.complete = complete;
    const bool contacts = record_ != nullptr && pending_valid_;
    const Checkpoint checkpoint{toToml(c_),      files_.trajectoryName(),
                                kEngineRevision, system_,
                                sim_->state(),   loop_,
                                contacts,        contacts ? pending_ : std::vector<PairContact>{}};
    shakebox::saveCheckpoint(files_.checkpoint(), checkpoint);
    ++summary_.checkpoints;
    last_checkpoint_ = Clock::now();
  }

  // The frame and the track sample due at this step, if any.
  void writeDueSamples() {
    const double t = sim_->time_s();
    if (frames_.due(frameClock(t))) {
      sim_->checkState();
      if (record_ != nullptr && !pending_valid_)
        throw ConfigError(
            request_.output_path + ": the contacts of the frame at step " +
            std::to_string(sim_->stepCount()) + " are not known" +
            (resume_ ? " (the checkpoint holds none: run again without --resume)" : ""));
      trajectory_->writeFrame(*sim_, record_);
      // A fast drive with few steps per frame could owe several frames at
      // once; skip to the next future target instead of writing duplicates.
      frames_.passed(frameClock(t));
    }
    if (track_.due(t)) {
      trajectory_->writeTrack(*sim_, intruder_, loop_.energy_at_start_erg);
      track_.passed(t);
    }
  }

  // Steps up to the next one whose state the loop looks at: a frame or
  // track sample due, a possible checkpoint, a progress report, the end.
  std::int64_t stepsToNextLook() const {
    const std::int64_t now = sim_->stepCount();
    std::int64_t ahead =
        std::min<std::int64_t>({shake_steps_ - now, kCheckpointEvery - now % kCheckpointEvery,
                                kRunProgressEvery - now % kRunProgressEvery});
    for (std::int64_t k = 1; k < ahead; ++k) {
      const double t_k = static_cast<double>(now + k) * c_.run.dt_s;
      if (frames_.due(frameClock(t_k)) || track_.due(t_k)) return k;
    }
    return ahead;
  }

  void advance(std::int64_t steps) {
    // The contacts of a frame's force evaluation are taken just before the
    // step that makes it.
    const double t_end = static_cast<double>(sim_->stepCount() + steps) * c_.run.dt_s;
    const bool frame_at_end = record_ != nullptr && frames_.due(frameClock(t_end));
    const double overlap = advanceRecordingContacts(*sim_, steps, frame_at_end ? record_ : nullptr);
    pending_valid_ = frame_at_end;
    pacer_.took(steps);
    loop_.total_steps += steps;
    summary_.max_overlap_ratio = std::max(summary_.max_overlap_ratio, overlap);
    if (request_.progress && sim_->stepCount() % kRunProgressEvery == 0)
      request_.progress({"shaking", sim_->time_s(), c_.run.duration_s, loop_.total_steps,
                         trajectory_->framesWritten()});
  }

  // ---- summarise --------------------------------------------------------

  // A run gone bad while settling has not shaken: its steps were settling's.
  void noteFailure(const RunFailure& failure) {
    summary_.failure = failure.what();
    if (summary_.stage == "settling") {
      summary_.settle_steps = sim_->stepCount();
      summary_.settle_s = static_cast<double>(summary_.settle_steps) * c_.run.dt_s;
      summary_.settle_ke_per_grain_erg = sim_->meanKineticEnergyPerDynamic_erg();
      summary_.shake_steps = 0;
    } else {
      summary_.shake_steps = sim_->stepCount();
    }
  }

  void summarise() {
    const Energies end = sim_->energies();
    const EnergyAudit& audit = sim_->audit();
    summary_.energy_change_erg = totalEnergy_erg(end) - loop_.energy_at_start_erg;
    summary_.wall_work_erg = audit.wall_work_erg;
    summary_.dissipated_erg = audit.dissipated_erg();
    summary_.balance_error_erg = balanceError_erg(*sim_, end, loop_.energy_at_start_erg);
    summary_.frames = trajectory_->framesWritten();
    summary_.neighbor_builds = sim_->neighbors().builds();
    trajectory_->close();
    // An older output gives way only to a complete run; one that stopped
    // or failed stays beside it.
    const bool complete = summary_.stage == "complete" && summary_.failure.empty();
    if (!files_.replacing() || complete) {
      publish();
      if (complete && checkpoints()) saveCheckpoint(true);  // naming the output now
    }
    summary_.trajectory_path = files_.trajectory();
    summary_.wall_seconds = std::chrono::duration<double>(Clock::now() - wall_start_).count();
  }

  // The trajectory under the output's name, and its ParaView sidecar.
  void publish() {
    summary_.replaced = files_.replacing();
    files_.publish();
    traj::writeXdmfSidecarOf(files_.output());
  }

  const RunRequest& request_;
  const Config& c_;
  RunFiles files_;
  const Clock::time_point wall_start_;
  std::unique_ptr<Checkpoint> resume_;
  System system_;
  long intruder_ = -1;
  std::int64_t shake_steps_ = 0;
  std::unique_ptr<Simulation> sim_;
  traj::WriterSetup setup_;
  std::unique_ptr<RunTrajectory> trajectory_;
  RunLoopState loop_;
  Schedule frames_, track_;
  // output.contacts: the pairs of the last force evaluation, and whether no
  // step has been taken since.
  std::vector<PairContact> pending_;
  bool pending_valid_ = false;
  std::vector<PairContact>* record_ = nullptr;
  StepPacer pacer_;
  Clock::time_point last_checkpoint_;
  RunSummary summary_;
};

}  // namespace

RunSummary runSimulation(const RunRequest& request) {
  return Run(request).execute();
}

}  // namespace shakebox
