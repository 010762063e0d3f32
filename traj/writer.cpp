#include "traj/writer.h"

#include <pwd.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "files/write_failure.h"
#include "shakebox/version.h"
#include "traj/contact_series.h"
#include "traj/hdf5_util.h"
#include "traj/sync_to_disk.h"

namespace shakebox::traj {

namespace {

using h5::Handle;

void checkWrite(herr_t status, const std::string& path, const std::string& what) {
  if (status < 0) throwFailedWrite(path, what);
}

// One H5MD time-dependent group: step, time and value grow by one sample per
// append. `shape` is the shape of one sample's value (empty = scalar). A
// per-particle value (`per_particle`) is chunked one sample a chunk and each
// chunk carries HDF5's Fletcher32 checksum, so that a damaged frame is
// refused when read, alone.
class TimeSeries {
 public:
  TimeSeries() = default;
  TimeSeries(hid_t file, const std::string& file_path, const char* group_path,
             std::vector<hsize_t> shape, const char* unit, bool per_particle = false)
      : shape_(std::move(shape)), file_path_(file_path), group_path_(group_path) {
    group_ = h5::createGroup(file, group_path);
    step_ = create("step", H5T_NATIVE_INT64, {}, 512, false);
    time_ = create("time", H5T_NATIVE_DOUBLE, {}, 512, false);
    h5::writeStringAttribute(time_.get(), "unit", "s");
    // Big per-particle samples are chunked one sample a chunk; small ones in runs.
    hsize_t per_sample = 1;
    for (hsize_t d : shape_) per_sample *= d;
    value_ = create("value", H5T_NATIVE_DOUBLE, shape_, per_particle || per_sample > 64 ? 1 : 512,
                    per_particle);
    if (unit != nullptr) h5::writeStringAttribute(value_.get(), "unit", unit);
    per_sample_ = per_sample;
  }

  void append(std::int64_t step, double time_s, const double* values) {
    // The value first and the step last: a reader counts samples by `step`,
    // so a sample cut short by a kill is not counted.
    extendAndWrite(value_, H5T_NATIVE_DOUBLE, shape_, values);
    extendAndWrite(time_, H5T_NATIVE_DOUBLE, {}, &time_s);
    extendAndWrite(step_, H5T_NATIVE_INT64, {}, &step);
    ++count_;
  }

  std::size_t perSample() const { return per_sample_; }

  // What the value is, in one line, and the names of its columns when one
  // sample holds several quantities (H5MD leaves both to the writer).
  void describe(const std::string& description, const std::vector<std::string>& columns = {}) {
    h5::writeStringAttribute(value_.get(), "description", description);
    if (!columns.empty()) h5::writeStringArrayAttribute(value_.get(), "columns", columns);
    h5::writeStringAttribute(step_.get(), "description", "integration step of each sample");
    h5::writeStringAttribute(time_.get(), "description", "simulated time of each sample");
  }

 private:
  Handle create(const char* name, hid_t type, const std::vector<hsize_t>& sample_shape,
                hsize_t chunk_samples, bool checksummed) {
    std::vector<hsize_t> dims{0}, max_dims{H5S_UNLIMITED}, chunk{chunk_samples};
    for (hsize_t d : sample_shape) {
      dims.push_back(d);
      max_dims.push_back(d);
      chunk.push_back(d);
    }
    Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max_dims.data()));
    Handle dcpl = h5::datasetProps();
    H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
    if (checksummed) H5Pset_fletcher32(dcpl.get());
    return Handle(h5::check(
        H5Dcreate2(group_.get(), name, type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
        file_path_, std::string("cannot create dataset ") + name));
  }

  void extendAndWrite(const Handle& set, hid_t type, const std::vector<hsize_t>& sample_shape,
                      const void* data) {
    std::vector<hsize_t> dims{count_ + 1}, start{count_}, count{1};
    for (hsize_t d : sample_shape) {
      dims.push_back(d);
      start.push_back(0);
      count.push_back(d);
    }
    checkWrite(H5Dset_extent(set.get(), dims.data()), file_path_, "cannot extend a dataset");
    Handle file_space(H5Dget_space(set.get()));
    H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                        nullptr);
    Handle mem_space(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr));
    checkWrite(H5Dwrite(set.get(), type, mem_space.get(), file_space.get(), H5P_DEFAULT, data),
               file_path_, "cannot write sample " + std::to_string(count_) + " of " + group_path_);
  }

  Handle group_, step_, time_, value_;
  std::vector<hsize_t> shape_;
  std::string file_path_, group_path_;
  hsize_t count_ = 0;
  std::size_t per_sample_ = 1;
};

// The POSIX descriptor under an HDF5 file of the default (sec2) driver.
int descriptorOf(hid_t file, const std::string& path) {
  void* handle = nullptr;
  if (H5Fget_vfd_handle(file, H5P_DEFAULT, &handle) < 0 || handle == nullptr)
    throw Error(path + ": cannot reach the file descriptor to sync it");
  return *static_cast<int*>(handle);
}

template <typename T>
void writeArray(hid_t parent, const char* name, hid_t type, std::span<const T> values,
                const char* unit, const char* description, const std::string& file_path) {
  hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr));
  Handle set(h5::check(H5Dcreate2(parent, name, type, space.get(), H5P_DEFAULT,
                                  h5::datasetProps().get(), H5P_DEFAULT),
                       file_path, std::string("cannot create dataset ") + name));
  if (n > 0) H5Dwrite(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  if (unit != nullptr) h5::writeStringAttribute(set.get(), "unit", unit);
  h5::writeStringAttribute(set.get(), "description", description);
}

// H5MD's author when the setup names none: the user's login name.
std::string loginName() {
  if (const passwd* entry = ::getpwuid(::geteuid()); entry != nullptr && entry->pw_name != nullptr)
    return entry->pw_name;
  for (const char* variable : {"LOGNAME", "USER"})
    if (const char* name = std::getenv(variable); name != nullptr && name[0] != '\0') return name;
  return "unknown";
}

// /h5md: the H5MD version, author, creator and the units module (every
// unit string is one of its "SI" system's: cm, g, s, dyn, erg, rad, Hz).
void writeH5mdGroup(hid_t file, const std::string& author) {
  Handle h5md = h5::createGroup(file, "/h5md");
  h5::writeIntArrayAttribute(h5md.get(), "version", {1, 1});
  Handle author_group = h5::createGroup(h5md.get(), "author");
  h5::writeStringAttribute(author_group.get(), "name", author);
  Handle creator = h5::createGroup(h5md.get(), "creator");
  h5::writeStringAttribute(creator.get(), "name", "shakebox");
  h5::writeStringAttribute(creator.get(), "version",
                           std::string(kVersion) + " (" + kGitVersion + ")");
  Handle modules = h5::createGroup(h5md.get(), "modules");
  Handle units = h5::createGroup(modules.get(), "units");
  h5::writeIntArrayAttribute(units.get(), "version", {1, 0});
  h5::writeStringAttribute(units.get(), "system", "SI");
}

// /particles/all/species as H5MD's Enumeration, so that the file names the
// species (traj::Species's values).
void writeSpecies(hid_t particles, std::span<const std::int32_t> species,
                  const std::string& file_path) {
  Handle type = h5::enumType(H5T_NATIVE_INT32, {"grain", "intruder", "wall"});
  writeArray<std::int32_t>(particles, "species", type.get(), species, nullptr,
                           "species of each particle", file_path);
}

}  // namespace

struct Writer::Impl {
  std::string path;
  WriterSetup setup;
  std::size_t particles = 0;
  Handle file;
  TimeSeries position, velocity, angle, omega, force;
  TimeSeries box_offset, box_velocity, drive_phase, drive_frequency;
  TimeSeries intruder_position, intruder_velocity, kinetic, potential, audit;
  ContactSeries contacts;
  std::vector<double> frame_times, frame_box_offset, frame_box_velocity;
  std::size_t frames = 0, track_samples = 0;
  bool closed = false;

  void writeSidecar() const {
    if (!setup.sidecar) return;
    XdmfFrames f;
    f.particles = particles;
    f.time_s = frame_times;
    f.box_offset_cm = frame_box_offset;
    f.box_velocity_cm_per_s = frame_box_velocity;
    f.forces = setup.forces;
    writeXdmfSidecar(path, f);
  }
};

Writer::Writer(const std::string& path, const WriterSetup& setup) : impl_(new Impl) {
  Impl& w = *impl_;
  w.path = path;
  w.setup = setup;
  w.particles = setup.radius_cm.size();
  if (setup.mass_g.size() != w.particles || setup.species.size() != w.particles)
    throw Error(path + ": radius, mass and species must have one entry per particle");

  h5::QuietErrors quiet;
  // SWMR needs the latest file format; it keeps the file readable whatever
  // moment the writer dies at.
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
  // The root group's times too: the same run must give the same bytes.
  w.file = Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, h5::fileProps().get(), fapl.get()));
  if (!w.file.valid()) {
    if (files::diskFull(path)) throwFailedWrite(path, "cannot create the trajectory file");
    throw Error(path + ": cannot create the trajectory file (is the folder writable?)");
  }
  syncFolderOf(path);
  const hid_t f = w.file.get();

  writeH5mdGroup(f, setup.author.empty() ? loginName() : setup.author);
  // Parents first, explicitly: intermediate groups made on the fly would
  // carry creation times.
  h5::createGroup(f, "/particles");
  h5::createGroup(f, path::kParticles);
  h5::createGroup(f, path::kObservables);
  const std::vector<hsize_t> vec{w.particles, 2}, scal{w.particles};
  w.position = TimeSeries(f, path, path::kPosition, vec, "cm", true);
  {
    Handle particles(H5Gopen2(f, path::kParticles, H5P_DEFAULT));
    Handle box = h5::createGroup(particles.get(), "box");
    h5::writeIntAttribute(box.get(), "dimension", 2);
    h5::writeStringArrayAttribute(box.get(), "boundary",
                                  {setup.periodic_x ? "periodic" : "none", "none"});
    const std::array<double, 2> edges{setup.box_width_cm, setup.wall_height_cm};
    writeArray<double>(box.get(), "edges", H5T_NATIVE_DOUBLE, edges, "cm",
                       "inner width of the box and height of its walls", path);
    writeArray<double>(particles.get(), "radius", H5T_NATIVE_DOUBLE, setup.radius_cm, "cm",
                       "radius of each particle", path);
    writeArray<double>(particles.get(), "mass", H5T_NATIVE_DOUBLE, setup.mass_g, "g",
                       "mass of each particle", path);
    writeSpecies(particles.get(), setup.species, path);
    std::vector<std::int64_t> ids(w.particles);
    for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<std::int64_t>(i);
    writeArray<std::int64_t>(particles.get(), "id", H5T_NATIVE_INT64, ids, nullptr,
                             "stable particle id (the row index)", path);
  }
  w.velocity = TimeSeries(f, path, path::kVelocity, vec, "cm s-1", true);
  w.angle = TimeSeries(f, path, path::kAngle, scal, "rad", true);
  w.omega = TimeSeries(f, path, path::kOmega, scal, "rad s-1", true);
  if (setup.forces) w.force = TimeSeries(f, path, path::kForce, vec, "dyn", true);
  w.box_offset = TimeSeries(f, path, path::kBoxOffset, {}, "cm");
  w.box_velocity = TimeSeries(f, path, path::kBoxVelocity, {}, "cm s-1");
  w.drive_phase = TimeSeries(f, path, path::kDrivePhase, {}, "rad");
  w.drive_frequency = TimeSeries(f, path, path::kDriveFrequency, {}, "Hz");
  if (setup.intruder_track) {
    w.intruder_position = TimeSeries(f, path, path::kIntruderPosition, {2}, "cm");
    w.intruder_velocity = TimeSeries(f, path, path::kIntruderVelocity, {2}, "cm s-1");
  }
  w.kinetic = TimeSeries(f, path, path::kKineticEnergy, {2}, "erg");
  w.potential = TimeSeries(f, path, path::kPotentialEnergy, {2}, "erg");
  w.audit = TimeSeries(f, path, path::kEnergyAudit, {4}, "erg");
  w.position.describe("particle centres, lab frame", {"x", "y"});
  w.velocity.describe("particle velocities, lab frame", {"x", "y"});
  w.angle.describe("rotation angle of each particle, counter-clockwise");
  w.omega.describe("angular velocity of each particle, counter-clockwise");
  if (setup.forces) w.force.describe("total contact force on each particle", {"x", "y"});
  w.box_offset.describe("vertical offset of the box from its rest position, at each frame");
  w.box_velocity.describe("vertical velocity of the box, at each frame");
  w.drive_phase.describe("drive phase (unwrapped), at each frame");
  w.drive_frequency.describe("drive frequency, at each frame");
  if (setup.intruder_track) {
    w.intruder_position.describe("intruder centre, lab frame", {"x", "y"});
    w.intruder_velocity.describe("intruder velocity, lab frame", {"x", "y"});
  }
  w.kinetic.describe("kinetic energy", {"translational", "rotational"});
  w.potential.describe("potential energy", {"gravitational", "elastic"});
  w.audit.describe(
      "energy audit since shaking began; balance_error = change of energy - (wall_work - "
      "dissipated)",
      {"wall_work", "dissipated_normal", "dissipated_shear", "balance_error"});
  if (setup.contacts) w.contacts = ContactSeries(f, path);
  {
    Handle params = h5::createGroup(f, path::kParameters);
    h5::writeScalarString(params.get(), "config", setup.config_toml);
    h5::writeScalarInt64(params.get(), "seed", static_cast<std::int64_t>(setup.seed));
    h5::writeScalarString(params.get(), "build_flags", kBuildFlags);
    h5::writeScalarInt64(params.get(), "frames_per_period", setup.frames_per_period);
    h5::writeScalarDouble(params.get(), "frame_interval_s", setup.frame_interval_s, "s");
    h5::writeScalarDouble(params.get(), "dt_s", setup.dt_s, "s");
    const std::pair<const char*, const char*> descriptions[] = {
        {"config", "the run's resolved config, TOML"},
        {"seed", "the run's random seed"},
        {"build_flags", "how the shakebox that wrote this file was built"},
        {"frames_per_period", "phase-locked frames per drive period (0: not phase-locked)"},
        {"frame_interval_s", "time between frames when not phase-locked (0: phase-locked)"},
        {"dt_s", "integration time step"}};
    for (const auto& [name, text] : descriptions) {
      Handle set(H5Dopen2(params.get(), name, H5P_DEFAULT));
      h5::writeStringAttribute(set.get(), "description", text);
    }
  }
  h5::check(H5Fstart_swmr_write(f), path, "cannot switch the file to SWMR mode");
  w.writeSidecar();
}

Writer::~Writer() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; close() reports errors when called directly.
  }
}

void Writer::appendFrame(const Frame& frame) {
  h5::QuietErrors quiet;
  Impl& w = *impl_;
  if (w.closed) throw Error(w.path + ": appendFrame after close");
  const std::size_t n = w.particles;
  if (frame.position_cm.size() != 2 * n || frame.velocity_cm_per_s.size() != 2 * n ||
      frame.angle_rad.size() != n || frame.omega_rad_per_s.size() != n ||
      (w.setup.forces && frame.force_dyn.size() != 2 * n))
    throw Error(w.path + ": frame arrays do not match the particle count");
  const auto s = frame.step;
  const double t = frame.time_s;
  w.position.append(s, t, frame.position_cm.data());
  w.velocity.append(s, t, frame.velocity_cm_per_s.data());
  w.angle.append(s, t, frame.angle_rad.data());
  w.omega.append(s, t, frame.omega_rad_per_s.data());
  if (w.setup.forces) w.force.append(s, t, frame.force_dyn.data());
  w.box_offset.append(s, t, &frame.box_offset_cm);
  w.box_velocity.append(s, t, &frame.box_velocity_cm_per_s);
  w.drive_phase.append(s, t, &frame.drive_phase_rad);
  w.drive_frequency.append(s, t, &frame.drive_frequency_hz);
  if (w.setup.contacts) w.contacts.append(s, t, frame.contacts);
  checkWrite(H5Fflush(w.file.get(), H5F_SCOPE_GLOBAL), w.path,
             "cannot flush frame " + std::to_string(w.frames));
  w.frame_times.push_back(t);
  w.frame_box_offset.push_back(frame.box_offset_cm);
  w.frame_box_velocity.push_back(frame.box_velocity_cm_per_s);
  ++w.frames;
}

void Writer::appendTrack(const TrackSample& sample) {
  h5::QuietErrors quiet;
  Impl& w = *impl_;
  if (w.closed) throw Error(w.path + ": appendTrack after close");
  if (w.setup.intruder_track) {
    w.intruder_position.append(sample.step, sample.time_s, sample.intruder_position_cm);
    w.intruder_velocity.append(sample.step, sample.time_s, sample.intruder_velocity_cm_per_s);
  }
  const double kinetic[2] = {sample.kinetic_translational_erg, sample.kinetic_rotational_erg};
  const double potential[2] = {sample.potential_gravitational_erg, sample.potential_elastic_erg};
  w.kinetic.append(sample.step, sample.time_s, kinetic);
  w.potential.append(sample.step, sample.time_s, potential);
  const double audit[4] = {sample.wall_work_erg, sample.dissipated_normal_erg,
                           sample.dissipated_shear_erg, sample.balance_error_erg};
  w.audit.append(sample.step, sample.time_s, audit);
  ++w.track_samples;
}

std::size_t Writer::framesWritten() const {
  return impl_->frames;
}

std::size_t Writer::trackSamplesWritten() const {
  return impl_->track_samples;
}

void Writer::flush() {
  h5::QuietErrors quiet;
  Impl& w = *impl_;
  if (w.closed) return;
  checkWrite(H5Fflush(w.file.get(), H5F_SCOPE_GLOBAL), w.path, "cannot flush the trajectory");
  // H5Fflush only hands the bytes to the kernel; a power cut keeps what
  // was synced. A checkpoint must never count frames the disk lacks.
  syncDescriptor(descriptorOf(w.file.get(), w.path), w.path);
  w.writeSidecar();
}

void Writer::renamedTo(const std::string& path) {
  Impl& w = *impl_;
  std::error_code ignored;
  std::filesystem::remove(sidecarPath(w.path), ignored);
  w.path = path;
  if (!w.closed) w.writeSidecar();
}

void Writer::close() {
  h5::QuietErrors quiet;
  Impl& w = *impl_;
  if (w.closed) return;
  w.closed = true;
  H5Fflush(w.file.get(), H5F_SCOPE_GLOBAL);
  // Kept past H5Fclose to sync what closing writes; the path may have been
  // renamed meanwhile (a resumed run's rebuilt file).
  int fd = -1;
  try {
    fd = ::dup(descriptorOf(w.file.get(), w.path));
  } catch (const Error&) {
    // Closed all the same; reported as not synced below.
  }
  w.position = {};
  w.velocity = {};
  w.angle = {};
  w.omega = {};
  w.force = {};
  w.box_offset = {};
  w.box_velocity = {};
  w.drive_phase = {};
  w.drive_frequency = {};
  w.intruder_position = {};
  w.intruder_velocity = {};
  w.kinetic = {};
  w.potential = {};
  w.audit = {};
  w.contacts = {};
  const herr_t status = H5Fclose(w.file.release());
  // A finished run is on disk when it says so: a power cut after this
  // cannot leave a cut-short file behind.
  const bool synced = fd >= 0 && ::fsync(fd) == 0;
  if (fd >= 0) ::close(fd);
  if (status < 0) throwFailedWrite(w.path, "cannot close the trajectory file");
  if (!synced) throwFailedWrite(w.path, "cannot sync the trajectory to disk");
  w.writeSidecar();
}

}  // namespace shakebox::traj
