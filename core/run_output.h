#pragma once
// The trajectory side of a run (core/run.cpp): what the trajectory file is
// told at creation, the frames and track samples taken from the engine, the
// prefix a resumed run copies from the file it continues, and the disk space
// a run will need.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/simulation.h"
#include "core/system.h"
#include "traj/contacts.h"
#include "traj/reader.h"
#include "traj/writer.h"

namespace shakebox {

// Kinetic + potential energy (erg).
double totalEnergy_erg(const Energies& energies);
// The energy audit's balance error: ΔE − (work − dissipated) since shaking began.
double balanceError_erg(const Simulation& sim, const Energies& now, double energy_at_start_erg);

traj::WriterSetup writerSetup(const Config& config, const System& system);

// The trajectory file of a run, fed from the engine. `setup` must outlive it.
class RunTrajectory {
 public:
  RunTrajectory(const std::string& path, const traj::WriterSetup& setup);

  // The particles' state now (lab frame), the box and the drive; with
  // `contacts` (output.contacts), the pairs behind the frame's forces.
  void writeFrame(const Simulation& sim, const std::vector<PairContact>* contacts);
  // The intruder (when there is one), the energies and the audit.
  void writeTrack(const Simulation& sim, long intruder, double energy_at_start_erg);
  // The first frames and track samples of the trajectory at `from`, as
  // they are (a resumed run's prefix); the last of those frames must have
  // positions of CRC `last_frame_crc`. Throws ConfigError when it holds
  // fewer or others, traj::Error when it cannot be read, files::Interrupted
  // when `stop` turns true.
  void copyPrefix(const std::string& from, std::size_t frames, std::size_t samples,
                  std::int64_t last_frame_crc, const std::atomic<bool>* stop);

  // CRC-32 of the last frame's positions; 0 before the first.
  std::int64_t lastFrameCrc() const { return last_frame_crc_; }
  const std::vector<double>& frameTimes() const { return frame_times_; }
  std::size_t framesWritten() const { return writer_.framesWritten(); }
  std::size_t trackSamplesWritten() const { return writer_.trackSamplesWritten(); }
  void flush() { writer_.flush(); }
  // The file was renamed to `path`: the sidecar follows it.
  void renamedTo(const std::string& path) { writer_.renamedTo(path); }
  void close() { writer_.close(); }

 private:
  void append(const traj::Frame& frame);

  const traj::WriterSetup& setup_;
  traj::Writer writer_;
  std::vector<double> buffers_[5];
  traj::Contacts rows_;
  std::vector<double> frame_times_;
  std::int64_t last_frame_crc_ = 0;
};

// Refuses (ConfigError) a run whose trajectory cannot fit on the disk that
// holds `output_path`: it would die hours in with a full disk.
void checkDiskSpace(const Config& config, std::size_t particles, const std::string& output_path);

}  // namespace shakebox
