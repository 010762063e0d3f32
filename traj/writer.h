#pragma once
// Writes the H5MD trajectory (traj/layout.h). Each frame is flushed to the
// kernel as it is appended and the file is in SWMR mode while open, so a
// killed writer leaves a file whose complete frames read back; flush() and
// close() also sync it to disk, and a file cut short by a power cut reads
// back up to its last complete frame (traj::Reader).
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "traj/contacts.h"
#include "traj/error.h"
#include "traj/layout.h"

namespace shakebox::traj {

struct WriterSetup {
  // Time-independent particle data, one entry per particle in id order.
  std::span<const double> radius_cm;
  std::span<const double> mass_g;
  std::span<const std::int32_t> species;
  double box_width_cm = 0.0;
  double wall_height_cm = 0.0;
  bool periodic_x = false;      // box boundary ["periodic", "none"]: x wraps with period W
  bool forces = false;          // create /particles/all/force
  bool contacts = false;        // create /connectivity/contacts
  bool intruder_track = false;  // create /observables/intruder_*
  std::string config_toml;      // the resolved config
  std::uint64_t seed = 0;
  int frames_per_period = 0;  // 0 = fixed interval frames
  double frame_interval_s = 0.0;
  double dt_s = 0.0;
  std::string author;  // /h5md/author/name; "" = the login name of the user running it
  // false: the writer writes no XDMF sidecar; its caller does, once the file
  // has its final name (a run replacing an older output).
  bool sidecar = true;
};

struct Frame {
  std::int64_t step = 0;
  double time_s = 0.0;
  std::span<const double> position_cm;        // [N][2]
  std::span<const double> velocity_cm_per_s;  // [N][2]
  std::span<const double> angle_rad;          // [N]
  std::span<const double> omega_rad_per_s;    // [N]
  std::span<const double> force_dyn;          // [N][2], only with setup.forces
  ContactRows contacts;                       // only with setup.contacts
  double box_offset_cm = 0.0;
  double box_velocity_cm_per_s = 0.0;
  double drive_phase_rad = 0.0;
  double drive_frequency_hz = 0.0;
};

struct TrackSample {
  std::int64_t step = 0;
  double time_s = 0.0;
  double intruder_position_cm[2] = {0.0, 0.0};  // only with setup.intruder_track
  double intruder_velocity_cm_per_s[2] = {0.0, 0.0};
  double kinetic_translational_erg = 0.0;
  double kinetic_rotational_erg = 0.0;
  double potential_gravitational_erg = 0.0;
  double potential_elastic_erg = 0.0;
  // Cumulative since shaking began (path::kEnergyAudit).
  double wall_work_erg = 0.0;
  double dissipated_normal_erg = 0.0;
  double dissipated_shear_erg = 0.0;
  double balance_error_erg = 0.0;
};

class Writer {
 public:
  // Creates (truncates) the file. Throws traj::Error naming the path when it
  // cannot be written.
  Writer(const std::string& path, const WriterSetup& setup);
  ~Writer();  // closes; never throws
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  void appendFrame(const Frame& frame);
  void appendTrack(const TrackSample& sample);
  std::size_t framesWritten() const;
  std::size_t trackSamplesWritten() const;
  // Makes everything appended so far durable: flushed and synced to disk
  // (frames are flushed to the kernel as they are appended, track samples
  // only with the next frame or here; neither is synced until this call).
  void flush();
  // The file was renamed to `path` (a resumed run's rebuilt file): the
  // sidecar follows it, the one of the old name is removed.
  void renamedTo(const std::string& path);
  // Flushes, closes and syncs the file and writes the XDMF sidecar again
  // (unless setup.sidecar is false). A write that fails throws traj::Error
  // in one line, a full disk named as such.
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// `<trajectory without its extension>.xmf`.
std::string sidecarPath(const std::string& h5_path);

// What the XDMF sidecar describes: one entry of time_s per frame, and of
// the box's offset and velocity when given (ParaView's field data).
struct XdmfFrames {
  std::size_t particles = 0;
  std::span<const double> time_s, box_offset_cm, box_velocity_cm_per_s;
  bool forces = false;  // /particles/all/force is written
};

// Writes the sidecar (sidecarPath) that ParaView opens: per frame the
// position, velocity, omega, angle, force when written, radius, species and
// the box's offset and velocity; written aside and renamed, so never
// half-written. The writer writes it when the file is created, at each
// flush() and at close(), so that it never describes another run's frames.
void writeXdmfSidecar(const std::string& h5_path, const XdmfFrames& frames);
// The same with frame times only.
void writeXdmfSidecar(const std::string& h5_path, std::size_t particles, std::size_t frames,
                      std::span<const double> frame_times_s);
// The sidecar of a finished file, from what traj::Reader reads in it.
void writeXdmfSidecarOf(const std::string& h5_path);

}  // namespace shakebox::traj
