#pragma once
// The complete state of a run between two steps, saved next to its
// trajectory (`<output>.checkpoint`) so that `shakebox run --resume` goes on
// exactly where it stopped: the particles, every Gear value, the clock and
// drive, the pair list, the energy audit and the run loop's bookkeeping.
// The engine draws no random numbers after the packing is built, so there is
// no generator state to keep.
#include <cstdint>
#include <string>

#include "core/simulation.h"
#include "core/system.h"

namespace shakebox {

// Where the run loop stood; see runSimulation.
struct RunLoopState {
  std::int64_t frames_next = 0, track_next = 0;  // indices of the next frame / track targets
  std::int64_t frames_written = 0, track_written = 0;
  std::int64_t total_steps = 0;  // settling and shaking
  std::int64_t settle_steps = 0;
  double settle_s = 0.0;
  bool settled = false;
  double settle_ke_per_grain_erg = 0.0;
  double max_overlap_ratio = 0.0;
  double energy_at_start_erg = 0.0;  // kinetic + potential when shaking began
  bool complete = false;             // the run reached run.duration_s
  // CRC-32 of the positions of the last frame written (0: none yet): the
  // trajectory a resumed run continues must be the one it counted.
  std::int64_t last_frame_crc = 0;
};

struct Checkpoint {
  std::string config_toml;  // the resolved config of the run (toToml)
  // The file the run writes its frames to, in the output's folder: the
  // output itself, or `<output>.partial` while it replaces an older file.
  std::string trajectory_name;
  std::int64_t engine_revision = 0;
  System system;
  SimulationState simulation;
  RunLoopState loop;
  // With output.contacts: the pairs of the last force evaluation, which a
  // frame due right after the checkpoint records (the state they were
  // evaluated at is gone by then).
  bool have_contacts = false;
  std::vector<PairContact> contacts;
};

std::string checkpointPath(const std::string& trajectory_path);
// Written to a temporary file, synced and renamed: never half-written.
// Throws traj::Error naming the path.
void saveCheckpoint(const std::string& path, const Checkpoint& checkpoint);
// Throws traj::Error when the file is missing, damaged (an entry fails its
// checksum: a bit flipped, a value edited), or not a checkpoint.
Checkpoint loadCheckpoint(const std::string& path);

}  // namespace shakebox
