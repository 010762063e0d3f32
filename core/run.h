#pragma once
// A whole run: build (or load) the particles, settle them with the box at
// rest, shake, and write the trajectory. Frames are phase-locked to the
// drive: frames_per_period per period, the first at φ = 0 (SPEC §5).
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/simulation.h"

namespace shakebox {

// Bumped whenever a change makes the engine write different trajectories
// for the same config: cached figure runs keyed on it are then redone.
inline constexpr int kEngineRevision = 6;

// Progress reports fall on multiples of this many steps (each stage's own).
inline constexpr std::int64_t kRunProgressEvery = 1000;

struct RunProgress {
  const char* stage;   // "settling" or "shaking"
  double time_s;       // simulated time within the stage
  double total_s;      // the stage's length (settling may end earlier)
  std::int64_t steps;  // steps in this run so far, both stages
  std::size_t frames;
};

struct RunRequest {
  Config config;
  // The trajectory. An output that is one of the inputs (config, initial.csv,
  // --from: by identity, not spelling), or that another shakebox process is
  // writing, is refused before anything is written. A file already there is
  // replaced only when the run is complete: until then the frames go to
  // `<output_path>.partial`.
  std::string output_path;
  std::string from_path;  // start from the last frame of this trajectory; skips settling
  int threads = 1;
  // Continue from `<output_path>.checkpoint` when there is one (the config
  // must be the run's, except run.duration_s, which may grow, and
  // output.checkpoint_interval_s); otherwise start from the beginning.
  bool resume = false;
  // Checked while inputs are read, and between stretches of steps of at
  // most about a quarter second: when it turns true the run saves a
  // checkpoint (while shaking), closes the trajectory and returns with
  // `interrupted` set (nothing written when it was reading its inputs).
  const std::atomic<bool>* stop = nullptr;
  // Also read a FIFO or character device as initial.csv (see files/input.h).
  bool allow_special_inputs = false;
  // Called about every 1000 steps; keep it cheap.
  std::function<void(const RunProgress&)> progress;
};

struct RunSummary {
  std::size_t particles = 0, grains = 0, walls = 0;
  bool intruder = false;
  std::int64_t settle_steps = 0, shake_steps = 0;
  double settle_s = 0.0;  // settling time actually used
  bool settled = false;   // reached the rest threshold
  double settle_ke_per_grain_erg = 0.0;
  std::size_t frames = 0;
  std::size_t neighbor_builds = 0;
  double max_overlap_ratio = 0.0;  // largest ξ / min(R_i, R_j) while shaking
  double wall_seconds = 0.0;
  // Energy audit over the shaking (erg): the change of kinetic + potential
  // energy against the walls' work less the dissipation; balance_error =
  // ΔE − (work − dissipated).
  double energy_change_erg = 0.0, wall_work_erg = 0.0, dissipated_erg = 0.0;
  double balance_error_erg = 0.0;
  double relativeBalanceError() const;  // |balance_error| / |wall work| (NaN without work)
  std::int64_t resumed_at_step = -1;    // shaking step the run resumed from; -1: not resumed
  bool already_complete = false;        // --resume found the run finished: nothing done
  std::string resume_note;              // why --resume started from the beginning
  std::size_t checkpoints = 0;          // checkpoints saved by this invocation
  bool interrupted = false;             // stopped by RunRequest::stop
  std::string stage;                    // where it ended: "reading", "settling", "shaking", ...
  std::string interruption;             // with stage "reading": what was being read
  std::string failure;                  // empty on success; the RunFailure message otherwise
  // Where the frames are: output_path, or `<output_path>.partial` when an
  // older output was kept because the run did not complete.
  std::string trajectory_path;
  bool replaced = false;           // an older output_path was replaced by this run
  std::vector<std::string> notes;  // worth saying, not wrong (e.g. a sample every step)
};

// Throws ConfigError for bad input and files::Error for a path that cannot
// be used (an output that is an input, another process's output), both
// before anything is written. A RunFailure during the run is caught: the
// trajectory is closed (readable up to its last frame) and the summary
// carries the message.
RunSummary runSimulation(const RunRequest& request);

struct SettleResult {
  std::int64_t steps = 0;
  double time_s = 0.0;
  bool settled = false;  // reached run.settle_ke_per_grain_erg before run.settle_s
  double ke_per_grain_erg = 0.0;
  bool interrupted = false;
};
// Settles `sim` with the box at rest (SPEC §4): first under a preparation
// drag so that grains dropped from the lattice land without runaway overlaps,
// then under the paper's law alone until the mean kinetic energy per dynamic
// particle is below run.settle_ke_per_grain_erg, or run.settle_s has passed.
// `progress` (may be empty) is called every 1000 steps. Throws RunFailure.
// `stop` (may be null) ends it early, with interrupted set. `contacts` (may
// be null) gets the pairs of the last step's force evaluation.
SettleResult settle(Simulation& sim, const RunConfig& run,
                    const std::function<void(const RunProgress&)>& progress,
                    const std::atomic<bool>* stop = nullptr,
                    std::vector<PairContact>* contacts = nullptr);

// Bytes of frames and track samples the run of `config` writes for
// `particles` particles (HDF5's own bookkeeping left out): what the disk check
// before a run compares with the free space, for planners that check a whole
// set of runs at once.
double estimatedTrajectoryBytes(const Config& config, std::size_t particles);

SimulationOptions simulationOptions(const Config& config, int threads);
DriveSpec driveSpec(const Config& config);

}  // namespace shakebox
