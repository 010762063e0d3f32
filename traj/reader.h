#pragma once
// Reads an H5MD trajectory written by shakebox, or any H5MD file with the same
// groups (traj/layout.h). Frames are read on demand; time-independent data
// are read once at open.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "traj/contacts.h"
#include "traj/error.h"
#include "traj/layout.h"

namespace shakebox::traj {

// A time series of `width` values per sample, row-major.
struct Series {
  std::vector<std::int64_t> step;
  std::vector<double> time_s;
  std::vector<double> value;  // [samples][width]
  std::size_t width = 1;
  std::string unit;
  std::size_t size() const { return step.size(); }
};

// How the file was found. A file its writer never closed (a killed run) or
// one cut short (a power cut, an interrupted copy) is still read, up to its
// last complete frame: a sample counts only when all of its bytes lie inside
// the file and its steps increase.
struct FileState {
  bool closed_by_writer = true;
  bool cut_short = false;            // shorter than its superblock records
  std::uint64_t file_bytes = 0;      // on disk
  std::uint64_t recorded_bytes = 0;  // as its superblock records; 0 = unknown
  std::size_t frames_recorded = 0;   // frames the datasets' sizes claim
};

// "cut short: <on disk> of <recorded> bytes" ("?" when the record is unknown).
std::string cutShortText(const FileState& state);

// A frame of a per-particle dataset whose Fletcher32 checksum fails.
struct DamagedFrame {
  std::size_t frame = 0;
  std::string dataset;  // e.g. /particles/all/velocity/value
};
// "<path>: frame K of <dataset> fails its checksum: ..."
std::string damagedFrameText(const std::string& path, const DamagedFrame& damaged);

class Reader {
 public:
  // Throws traj::Error when the file cannot be opened as HDF5 or lacks the
  // /particles/all group with position, radius and species.
  explicit Reader(const std::string& path);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  Reader(Reader&&) noexcept;
  Reader& operator=(Reader&&) noexcept;

  const std::string& path() const;
  std::size_t particleCount() const;
  // Complete frames: the shortest of the per-frame groups present, so that a
  // file cut short mid-frame reads back up to its last complete frame.
  std::size_t frameCount() const;
  const std::vector<std::int64_t>& frameStep() const;
  const std::vector<double>& frameTime_s() const;

  const std::vector<double>& radius_cm() const;
  const std::vector<double>& mass_g() const;  // empty when the file has no mass
  const std::vector<std::int32_t>& species() const;
  const std::vector<std::int64_t>& id() const;
  double boxWidth_cm() const;    // from /particles/all/box/edges; NaN when absent
  double wallHeight_cm() const;  // idem
  // x periodic with period boxWidth_cm() (box boundary[0] = "periodic"):
  // frame positions are wrapped into [0, W), the intruder track is not.
  bool periodicX() const;

  // True when an object (group or dataset) exists at the absolute path.
  bool has(const std::string& object_path) const;

  // Per-frame particle data, lab frame. `out` is resized: N*2 for vectors, N
  // for scalars. Throws traj::Error naming the dataset when it is absent,
  // when frame >= frameCount(), or when the frame fails its checksum
  // (damagedFrameText): a damaged frame is never read as data.
  void position_cm(std::size_t frame, std::vector<double>& out) const;
  void velocity_cm_per_s(std::size_t frame, std::vector<double>& out) const;
  void angle_rad(std::size_t frame, std::vector<double>& out) const;
  void omega_rad_per_s(std::size_t frame, std::vector<double>& out) const;
  void force_dyn(std::size_t frame, std::vector<double>& out) const;
  // The touching pairs of a frame (/connectivity/contacts). Throws
  // traj::Error naming the group when the file has none, or when frame >=
  // frameCount().
  bool hasContacts() const;
  void contacts(std::size_t frame, Contacts& out) const;

  // A whole observable group (e.g. path::kBoxOffset). Throws traj::Error
  // naming the dataset when it is absent.
  Series observable(const std::string& group_path) const;

  const FileState& fileState() const;
  // Reads every complete frame of every per-particle dataset and lists those
  // whose checksum fails (files written before checksums: none can fail).
  std::vector<DamagedFrame> damagedFrames() const;

  // /parameters content; empty string / 0 when absent (foreign files).
  std::string configToml() const;
  std::uint64_t seed() const;
  std::string buildFlags() const;
  int framesPerPeriod() const;     // 0 when absent or when frames are not phase-locked
  double dt_s() const;             // NaN when absent
  double frameInterval_s() const;  // /parameters/frame_interval_s; NaN when absent
  // /h5md/author name and "/h5md/creator name version"; "" when absent.
  std::string author() const;
  std::string creator() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace shakebox::traj
