#pragma once
// `shakebox repair`: a trajectory killed mid-run (never closed, still
// flagged open for SWMR writing) or cut short (a power cut, an interrupted
// copy) becomes a plain, closed H5MD file holding every complete frame and
// track sample that traj::Reader reads from it, bit for bit, so that h5py,
// h5dump and ParaView open it with no flags. The input is never written.
#include <string>

#include "traj/reader.h"

namespace shakebox::traj {

struct RepairSummary {
  FileState input;  // how the input was found
  std::size_t frames = 0, track_samples = 0;
};

// Writes `out` (created or truncated; it must not be `in`) and its XDMF
// sidecar; records where it came from in /parameters/repaired_from. Throws
// traj::Error naming the file when `in` cannot be read or `out` written.
RepairSummary repairTrajectory(const std::string& in, const std::string& out);

// The same into a temporary file beside `path`, synced and renamed over
// it: at every moment `path` is either the old file or the repaired one.
RepairSummary repairInPlace(const std::string& path);

}  // namespace shakebox::traj
