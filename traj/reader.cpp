#include "traj/reader.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "traj/hdf5_util.h"

namespace shakebox::traj {

namespace {

using h5::Handle;

bool looksLikeHdf5(const std::string& path) {
  // HDF5's signature sits at byte 0 of a plain file; say "not HDF5" plainly
  // instead of relaying the library's error stack.
  std::ifstream in(path, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  static const char kSig[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  return in.gcount() == 8 && std::equal(sig, sig + 8, kSig);
}

std::vector<hsize_t> dimsOf(hid_t set) {
  Handle space(H5Dget_space(set));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(rank > 0 ? rank : 0);
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

std::string dimsText(const std::vector<hsize_t>& dims) {
  std::string s = "[";
  for (std::size_t k = 0; k < dims.size(); ++k)
    s += (k ? "][" : "") + std::to_string(static_cast<unsigned long long>(dims[k]));
  return s + "]";
}

// Most values one read may hold: far more than any shakebox run writes in one
// dataset (10^7 grains, or 10^8 frames of a scalar), few enough that a damaged
// or foreign file with absurd dimensions is refused instead of exhausting
// memory (or overflowing the count).
constexpr std::size_t kMaxValues = std::size_t(1) << 28;

// The number of values in `dims`, refusing absurd sizes.
std::size_t valueCount(const std::vector<hsize_t>& dims, const std::string& path,
                       const std::string& object) {
  std::size_t total = 1;
  for (hsize_t d : dims) {
    if (d != 0 && total > kMaxValues / d)
      throw Error(path + ": dataset " + object + " is " + dimsText(dims) +
                  ": too large to be a shakebox trajectory (at most " + std::to_string(kMaxValues) +
                  " values; file damaged?)");
    total *= static_cast<std::size_t>(d);
  }
  return total;
}

// True when the dataset holds exactly one value (a scalar, or [1]): the
// string and scalar readers read exactly one.
bool holdsOneValue(hid_t file, const std::string& object) {
  if (!h5::exists(file, object)) return false;
  Handle set(H5Dopen2(file, object.c_str(), H5P_DEFAULT));
  if (!set.valid()) return false;
  Handle space(H5Dget_space(set.get()));
  return space.valid() && H5Sget_simple_extent_npoints(space.get()) == 1;
}

// The "unit" attribute when it is one string, else "".
std::string unitOf(hid_t object) {
  if (H5Aexists(object, "unit") <= 0) return {};
  Handle attr(H5Aopen(object, "unit", H5P_DEFAULT));
  if (!attr.valid()) return {};
  Handle space(H5Aget_space(attr.get()));
  if (!space.valid() || H5Sget_simple_extent_npoints(space.get()) != 1) return {};
  return h5::readStringAttribute(object, "unit");
}

}  // namespace

struct Reader::Impl {
  std::string path;
  Handle file;
  std::size_t particles = 0;
  std::size_t frames = 0;
  std::vector<std::int64_t> frame_step;
  std::vector<double> frame_time;
  std::vector<double> radius, mass;
  std::vector<std::int32_t> species;
  std::vector<std::int64_t> id;
  double width = std::numeric_limits<double>::quiet_NaN();
  double height = std::numeric_limits<double>::quiet_NaN();

  Handle open(const std::string& object) const {
    if (!h5::exists(file.get(), object)) throw Error(path + ": missing dataset " + object);
    Handle set(H5Dopen2(file.get(), object.c_str(), H5P_DEFAULT));
    if (!set.valid()) throw Error(path + ": cannot open dataset " + object);
    return set;
  }

  template <typename T>
  std::vector<T> readAll(const std::string& object, hid_t mem_type) const {
    Handle set = open(object);
    const std::size_t total = valueCount(dimsOf(set.get()), path, object);
    std::vector<T> out(total);
    if (total > 0 && H5Dread(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
      throw Error(path + ": cannot read dataset " + object + " (file damaged?)");
    return out;
  }

  // Reads `count` leading samples of a time series' value: [count][rest...].
  std::vector<double> readLeading(const std::string& object, std::size_t first, std::size_t count,
                                  std::size_t per_sample) const {
    Handle set = open(object);
    std::vector<hsize_t> dims = dimsOf(set.get());
    if (dims.empty() || dims[0] < first + count)
      throw Error(path + ": dataset " + object + " is shorter than expected");
    const std::size_t rest =
        valueCount(std::vector<hsize_t>(dims.begin() + 1, dims.end()), path, object);
    if (rest != per_sample)
      throw Error(path + ": dataset " + object + " has " + std::to_string(rest) +
                  " values per sample, expected " + std::to_string(per_sample));
    std::vector<hsize_t> start(dims.size(), 0), size = dims;
    start[0] = first;
    size[0] = count;
    valueCount(size, path, object);
    Handle file_space(H5Dget_space(set.get()));
    H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, size.data(),
                        nullptr);
    Handle mem_space(H5Screate_simple(static_cast<int>(size.size()), size.data(), nullptr));
    std::vector<double> out(count * per_sample);
    if (count > 0 && H5Dread(set.get(), H5T_NATIVE_DOUBLE, mem_space.get(), file_space.get(),
                             H5P_DEFAULT, out.data()) < 0)
      throw Error(path + ": cannot read dataset " + object + " (file damaged?)");
    return out;
  }

  std::size_t samples(const std::string& group) const {
    Handle set = open(group + "/step");
    const auto dims = dimsOf(set.get());
    return dims.empty() ? 0 : dims[0];
  }

  void perFrame(const char* group, std::size_t frame, std::size_t per_particle,
                std::vector<double>& out) const {
    if (frame >= frames)
      throw Error(path + ": frame " + std::to_string(frame) + " is out of range (the file has " +
                  std::to_string(frames) + " frames)");
    out = readLeading(std::string(group) + "/value", frame, 1, particles * per_particle);
  }
};

Reader::Reader(const std::string& path) : impl_(new Impl) {
  Impl& r = *impl_;
  r.path = path;
  h5::QuietErrors quiet;
  {
    std::ifstream probe(path);
    if (!probe) throw Error(path + ": cannot open the file (does it exist, is it readable?)");
  }
  if (!looksLikeHdf5(path)) throw Error(path + ": not an HDF5 file");
  r.file = Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!r.file.valid()) {
    // A writer killed in SWMR mode leaves its "open for writing" flag set; a
    // SWMR reader may still open the file and sees every flushed frame.
    Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
    H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
    r.file = Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl.get()));
  }
  if (!r.file.valid()) throw Error(path + ": cannot open as HDF5 (truncated or damaged file?)");
  if (!h5::exists(r.file.get(), path::kParticles))
    throw Error(path + ": not an H5MD particle trajectory: missing group " +
                std::string(path::kParticles));
  for (const char* required : {path::kRadius, path::kSpecies})
    if (!h5::exists(r.file.get(), required))
      throw Error(path + ": missing dataset " + std::string(required));
  if (!h5::exists(r.file.get(), std::string(path::kPosition) + "/value"))
    throw Error(path + ": missing dataset " + std::string(path::kPosition) + "/value");

  r.radius = r.readAll<double>(path::kRadius, H5T_NATIVE_DOUBLE);
  r.particles = r.radius.size();
  r.species = r.readAll<std::int32_t>(path::kSpecies, H5T_NATIVE_INT32);
  if (r.species.size() != r.particles)
    throw Error(path + ": " + path::kSpecies + " has " + std::to_string(r.species.size()) +
                " entries but " + path::kRadius + " has " + std::to_string(r.particles));
  if (h5::exists(r.file.get(), path::kMass))
    r.mass = r.readAll<double>(path::kMass, H5T_NATIVE_DOUBLE);
  if (h5::exists(r.file.get(), path::kId)) {
    r.id = r.readAll<std::int64_t>(path::kId, H5T_NATIVE_INT64);
  } else {
    r.id.resize(r.particles);
    for (std::size_t i = 0; i < r.particles; ++i) r.id[i] = static_cast<std::int64_t>(i);
  }
  const std::string edges = std::string(path::kBox) + "/edges";
  if (h5::exists(r.file.get(), edges)) {
    const auto e = r.readAll<double>(edges, H5T_NATIVE_DOUBLE);
    if (e.size() >= 1) r.width = e[0];
    if (e.size() >= 2) r.height = e[1];
  }

  // Frames count as complete only when every per-frame group holds them.
  std::size_t frames = r.samples(path::kPosition);
  {
    Handle value = r.open(std::string(path::kPosition) + "/value");
    const auto dims = dimsOf(value.get());
    if (dims.size() != 3 || dims[1] != r.particles || dims[2] != 2)
      throw Error(path + ": " + path::kPosition + "/value must be [frames][" +
                  std::to_string(r.particles) + "][2]");
    frames = std::min<std::size_t>(frames, dims[0]);
  }
  for (const char* group :
       {path::kVelocity, path::kAngle, path::kOmega, path::kForce, path::kBoxOffset,
        path::kBoxVelocity, path::kDrivePhase, path::kDriveFrequency}) {
    if (!h5::exists(r.file.get(), std::string(group) + "/step")) continue;
    frames = std::min(frames, r.samples(group));
    Handle value = r.open(std::string(group) + "/value");
    const auto dims = dimsOf(value.get());
    if (dims.empty())
      throw Error(path + ": dataset " + group + "/value is a scalar, expected one sample a frame");
    frames = std::min<std::size_t>(frames, dims[0]);
  }
  r.frames = frames;
  auto steps = r.readAll<std::int64_t>(std::string(path::kPosition) + "/step", H5T_NATIVE_INT64);
  steps.resize(frames);
  r.frame_step = std::move(steps);
  const std::string time = std::string(path::kPosition) + "/time";
  if (h5::exists(r.file.get(), time)) {
    auto times = r.readAll<double>(time, H5T_NATIVE_DOUBLE);
    times.resize(frames);
    r.frame_time = std::move(times);
  } else {
    r.frame_time.assign(frames, std::numeric_limits<double>::quiet_NaN());
  }
}

Reader::~Reader() = default;
Reader::Reader(Reader&&) noexcept = default;
Reader& Reader::operator=(Reader&&) noexcept = default;

const std::string& Reader::path() const {
  return impl_->path;
}
std::size_t Reader::particleCount() const {
  return impl_->particles;
}
std::size_t Reader::frameCount() const {
  return impl_->frames;
}
const std::vector<std::int64_t>& Reader::frameStep() const {
  return impl_->frame_step;
}
const std::vector<double>& Reader::frameTime_s() const {
  return impl_->frame_time;
}
const std::vector<double>& Reader::radius_cm() const {
  return impl_->radius;
}
const std::vector<double>& Reader::mass_g() const {
  return impl_->mass;
}
const std::vector<std::int32_t>& Reader::species() const {
  return impl_->species;
}
const std::vector<std::int64_t>& Reader::id() const {
  return impl_->id;
}
double Reader::boxWidth_cm() const {
  return impl_->width;
}
double Reader::wallHeight_cm() const {
  return impl_->height;
}

bool Reader::has(const std::string& object_path) const {
  h5::QuietErrors quiet;
  return h5::exists(impl_->file.get(), object_path);
}

void Reader::position_cm(std::size_t frame, std::vector<double>& out) const {
  h5::QuietErrors quiet;
  impl_->perFrame(path::kPosition, frame, 2, out);
}
void Reader::velocity_cm_per_s(std::size_t frame, std::vector<double>& out) const {
  h5::QuietErrors quiet;
  impl_->perFrame(path::kVelocity, frame, 2, out);
}
void Reader::angle_rad(std::size_t frame, std::vector<double>& out) const {
  h5::QuietErrors quiet;
  impl_->perFrame(path::kAngle, frame, 1, out);
}
void Reader::omega_rad_per_s(std::size_t frame, std::vector<double>& out) const {
  h5::QuietErrors quiet;
  impl_->perFrame(path::kOmega, frame, 1, out);
}
void Reader::force_dyn(std::size_t frame, std::vector<double>& out) const {
  h5::QuietErrors quiet;
  impl_->perFrame(path::kForce, frame, 2, out);
}

Series Reader::observable(const std::string& group_path) const {
  h5::QuietErrors quiet;
  const Impl& r = *impl_;
  Series series;
  const std::string value_path = group_path + "/value";
  Handle value = r.open(value_path);
  const auto dims = dimsOf(value.get());
  std::size_t n = dims.empty() ? 1 : dims[0];
  const std::size_t width =
      dims.size() < 2
          ? 1
          : valueCount(std::vector<hsize_t>(dims.begin() + 1, dims.end()), r.path, value_path);
  const bool has_step = h5::exists(r.file.get(), group_path + "/step");
  if (has_step) n = std::min(n, r.samples(group_path));
  series.width = width;
  series.unit = unitOf(value.get());
  series.value = r.readLeading(value_path, 0, n, width);
  if (has_step) {
    series.step = r.readAll<std::int64_t>(group_path + "/step", H5T_NATIVE_INT64);
    series.step.resize(n);
  } else {
    series.step.assign(n, 0);
  }
  if (h5::exists(r.file.get(), group_path + "/time")) {
    series.time_s = r.readAll<double>(group_path + "/time", H5T_NATIVE_DOUBLE);
    series.time_s.resize(n);
  } else {
    series.time_s.assign(n, std::numeric_limits<double>::quiet_NaN());
  }
  return series;
}

namespace {

template <typename T>
T readScalar(hid_t file, const std::string& object, hid_t type, T fallback) {
  // One value only: H5Dread of a larger dataset into `value` would overrun it.
  if (!holdsOneValue(file, object)) return fallback;
  Handle set(H5Dopen2(file, object.c_str(), H5P_DEFAULT));
  T value = fallback;
  if (H5Dread(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value) < 0) return fallback;
  return value;
}

}  // namespace

std::string Reader::configToml() const {
  h5::QuietErrors quiet;
  // h5::readScalarString reads exactly one string.
  const std::string object = std::string(path::kParameters) + "/config";
  if (!holdsOneValue(impl_->file.get(), object)) return {};
  return h5::readScalarString(impl_->file.get(), object);
}
std::uint64_t Reader::seed() const {
  h5::QuietErrors quiet;
  return static_cast<std::uint64_t>(readScalar<std::int64_t>(
      impl_->file.get(), std::string(path::kParameters) + "/seed", H5T_NATIVE_INT64, 0));
}
std::string Reader::buildFlags() const {
  h5::QuietErrors quiet;
  const std::string object = std::string(path::kParameters) + "/build_flags";
  if (!holdsOneValue(impl_->file.get(), object)) return {};
  return h5::readScalarString(impl_->file.get(), object);
}
int Reader::framesPerPeriod() const {
  h5::QuietErrors quiet;
  return static_cast<int>(readScalar<std::int64_t>(
      impl_->file.get(), std::string(path::kParameters) + "/frames_per_period", H5T_NATIVE_INT64,
      0));
}
double Reader::dt_s() const {
  h5::QuietErrors quiet;
  return readScalar<double>(impl_->file.get(), std::string(path::kParameters) + "/dt_s",
                            H5T_NATIVE_DOUBLE, std::numeric_limits<double>::quiet_NaN());
}

}  // namespace shakebox::traj
