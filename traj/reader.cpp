#include "traj/reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <unordered_map>

#include "files/error.h"
#include "files/input.h"
#include "traj/cut_file_driver.h"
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

// How many of the first `claimed` samples (rows of the first dimension) of
// `set` have every byte inside the file's first `file_bytes` and a chunk
// index that can be read. A file cut short reads zeros past its end (or
// fails a metadata checksum there); neither may pass for data.
std::size_t samplesInsideFile(hid_t set, std::size_t claimed, hsize_t file_bytes) {
  if (claimed == 0) return 0;
  std::vector<hsize_t> dims = dimsOf(set);
  if (dims.empty()) dims.push_back(1);  // a scalar: one sample
  Handle type(H5Dget_type(set));
  Handle dcpl(H5Dget_create_plist(set));
  if (!type.valid() || !dcpl.valid()) return 0;
  const hsize_t value_bytes = H5Tget_size(type.get());
  const int rank = static_cast<int>(dims.size());
  switch (H5Pget_layout(dcpl.get())) {
    case H5D_COMPACT:
      return claimed;  // inside the object header, which HDF5 read and checked
    case H5D_CONTIGUOUS: {
      hsize_t row_bytes = value_bytes;
      for (int k = 1; k < rank; ++k) row_bytes *= dims[k];
      const haddr_t offset = H5Dget_offset(set);
      if (offset == HADDR_UNDEF || offset >= file_bytes || row_bytes == 0) return 0;
      return static_cast<std::size_t>(
          std::min<hsize_t>(claimed, (file_bytes - offset) / row_bytes));
    }
    case H5D_CHUNKED: {
      std::vector<hsize_t> chunk(rank);
      if (H5Pget_chunk(dcpl.get(), rank, chunk.data()) != rank || chunk[0] == 0) return 0;
      // Unfiltered chunks holding whole rows are checked row by row; others
      // (compressed, or rows split across chunks) chunk by chunk.
      bool whole_rows = H5Pget_nfilters(dcpl.get()) == 0;
      hsize_t chunk_row_bytes = value_bytes;
      for (int k = 1; k < rank; ++k) {
        whole_rows = whole_rows && chunk[k] >= dims[k];
        chunk_row_bytes *= chunk[k];
      }
      for (hsize_t first = 0; first < claimed; first += chunk[0]) {
        std::vector<hsize_t> offset(rank, 0);
        offset[0] = first;
        for (;;) {
          unsigned filter_mask = 0;
          haddr_t address = HADDR_UNDEF;
          hsize_t size = 0;
          if (H5Dget_chunk_info_by_coord(set, offset.data(), &filter_mask, &address, &size) < 0 ||
              address == HADDR_UNDEF || address >= file_bytes)
            return static_cast<std::size_t>(first);
          if (whole_rows) {
            const hsize_t rows = chunk_row_bytes ? (file_bytes - address) / chunk_row_bytes : 0;
            if (rows < chunk[0])
              return static_cast<std::size_t>(std::min<hsize_t>(claimed, first + rows));
          } else if (size > file_bytes - address) {
            return static_cast<std::size_t>(first);
          }
          int k = rank - 1;
          for (; k >= 1; --k) {
            offset[k] += chunk[k];
            if (offset[k] < dims[k]) break;
            offset[k] = 0;
          }
          if (k < 1) break;
        }
      }
      return claimed;
    }
    default:
      return 0;
  }
}

// Thrown by a read of a checksummed dataset whose checksum fails.
class ChecksumError : public Error {
 public:
  using Error::Error;
};

bool checksummed(hid_t set) {
  Handle dcpl(H5Dget_create_plist(set));
  return dcpl.valid() && H5Pget_nfilters(dcpl.get()) > 0;
}

// The leading samples whose steps increase: a sample that was never written
// reads as step 0 (the cut-away tail, or a chunk allocated ahead of its data).
std::size_t increasingSteps(const std::vector<std::int64_t>& step) {
  std::size_t n = step.empty() ? 0 : 1;
  while (n < step.size() && step[n] > step[n - 1]) ++n;
  return n;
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
  bool periodic_x = false;
  FileState state;
  // Of /connectivity/contacts: where each complete frame's rows start (one
  // more entry than frames); empty without contacts.
  std::vector<std::size_t> contact_first;
  // Set when the writer never closed the file or the file is shorter than
  // recorded: then a sample counts only when its bytes lie inside the file.
  bool verify = false;
  hsize_t file_bytes = 0;
  SuperblockFacts superblock;

  // Whether each object header met so far lies inside the file (verify mode;
  // frames are read one by one, each through the same headers).
  mutable std::unordered_map<haddr_t, bool> header_inside;

  bool headerInside(haddr_t address) const {
    const auto known = header_inside.find(address);
    if (known != header_inside.end()) return known->second;
    const bool inside = objectHeaderInside(path, superblock, address, file_bytes);
    header_inside.emplace(address, inside);
    return inside;
  }

  // h5::exists, and in a file that may be cut short, only when every header
  // on the way lies inside the file (see objectHeaderInside).
  bool exists(const std::string& object) const {
    if (!verify) return h5::exists(file.get(), object);
    if (!headerInside(superblock.root_header)) return false;
    return h5::exists(file.get(), object, [this](haddr_t a) { return headerInside(a); });
  }

  // Samples of `set` that can be trusted, of the `claimed` leading ones.
  std::size_t trusted(hid_t set, std::size_t claimed) const {
    return verify ? samplesInsideFile(set, claimed, file_bytes) : claimed;
  }
  std::size_t trusted(const std::string& object, std::size_t claimed) const {
    if (!verify) return claimed;
    Handle set = open(object);
    return samplesInsideFile(set.get(), claimed, file_bytes);
  }

  // Reads the particle table and counts the complete frames.
  void load();
  // Of the first `complete` frames, those whose contacts are all there;
  // fills contact_first.
  std::size_t loadContacts(std::size_t complete);

  Handle open(const std::string& object) const {
    if (!exists(object)) throw Error(path + ": missing dataset " + object);
    Handle set(H5Dopen2(file.get(), object.c_str(), H5P_DEFAULT));
    if (!set.valid()) throw Error(path + ": cannot open dataset " + object);
    return set;
  }

  template <typename T>
  std::vector<T> readAll(const std::string& object, hid_t mem_type) const {
    Handle set = open(object);
    const auto dims = dimsOf(set.get());
    const std::size_t total = valueCount(dims, path, object);
    const std::size_t rows = dims.empty() ? 1 : dims[0];
    if (trusted(set.get(), rows) < rows)
      throw Error(path + ": the file is cut short inside dataset " + object);
    std::vector<T> out(total);
    if (total > 0 && H5Dread(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
      throw Error(path + ": cannot read dataset " + object + " (file damaged?)");
    return out;
  }

  // Reads samples [first, first + count) of a time series' dataset:
  // [count][rest...].
  std::vector<double> readLeading(const std::string& object, std::size_t first, std::size_t count,
                                  std::size_t per_sample) const {
    return readSamples<double>(object, first, count, per_sample, H5T_NATIVE_DOUBLE);
  }

  template <typename T>
  std::vector<T> readSamples(const std::string& object, std::size_t first, std::size_t count,
                             std::size_t per_sample, hid_t mem_type) const {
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
    std::vector<T> out(count * per_sample);
    if (count > 0 && H5Dread(set.get(), mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT,
                             out.data()) < 0) {
      if (checksummed(set.get()))
        throw ChecksumError(path + ": dataset " + object + " fails its checksum (the file is " +
                            "damaged there)");
      throw Error(path + ": cannot read dataset " + object + " (file damaged?)");
    }
    return out;
  }

  std::size_t samples(const std::string& group) const { return rows(group + "/step"); }

  std::size_t rows(const std::string& object) const {
    Handle set = open(object);
    const auto dims = dimsOf(set.get());
    return dims.empty() ? 0 : dims[0];
  }

  // A one-value dataset of /parameters that can be read (and, in a file cut
  // short, lies inside it).
  bool readableScalar(const std::string& object) const {
    if (!exists(object) || !holdsOneValue(file.get(), object)) return false;
    return !verify || trusted(object, 1) == 1;
  }

  void perFrame(const char* group, std::size_t frame, std::size_t per_particle,
                std::vector<double>& out) const {
    if (frame >= frames)
      throw Error(path + ": frame " + std::to_string(frame) + " is out of range (the file has " +
                  std::to_string(frames) + " frames)");
    try {
      out = readLeading(std::string(group) + "/value", frame, 1, particles * per_particle);
    } catch (const ChecksumError&) {
      throw Error(damagedFrameText(path, {frame, std::string(group) + "/value"}));
    }
  }
};

Reader::Reader(const std::string& path) : impl_(new Impl) {
  Impl& r = *impl_;
  r.path = path;
  h5::QuietErrors quiet;
  try {
    files::requireRegularFile(path, "trajectory");
  } catch (const files::Error& e) {
    throw Error(e.what());
  }
  {
    std::ifstream probe(path);
    if (!probe) throw Error(path + ": cannot open the file (does it exist, is it readable?)");
  }
  if (!looksLikeHdf5(path)) throw Error(path + ": not an HDF5 file");
  r.file = Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  bool cut_driver = false;
  if (!r.file.valid()) {
    // A writer killed in SWMR mode leaves its "open for writing" flag set; a
    // SWMR reader may still open the file and sees every flushed frame. A
    // damaged file would keep it in HDF5's metadata retry loop (100 tries,
    // growing sleeps); the file is not being written, so two tries will do.
    Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
    H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
    H5Pset_metadata_read_attempts(fapl.get(), 2);
    r.file = Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl.get()));
    if (r.file.valid()) r.state.closed_by_writer = false;
  }
  if (!r.file.valid()) {
    // Shorter than its superblock says (HDF5 refuses those): read what is there.
    Handle fapl(cutFileAccessProps());
    r.file = Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()));
    cut_driver = r.file.valid();
  }
  if (!r.file.valid()) throw Error(path + ": cannot open as HDF5 (truncated or damaged file?)");
  {
    std::error_code error;
    r.file_bytes = std::filesystem::file_size(path, error);
    hsize_t recorded = 0;
    if (H5Fget_filesize(r.file.get(), &recorded) < 0) recorded = 0;
    r.state.file_bytes = r.file_bytes;
    // 0: the superblock's record of the length could not be parsed.
    r.state.recorded_bytes = recorded < cutFileUnknownLength() ? recorded : 0;
    r.state.cut_short = cut_driver || recorded > r.file_bytes;
    r.verify = r.state.cut_short || !r.state.closed_by_writer;
    if (r.verify) r.superblock = readSuperblockFacts(path);
  }
  // What is missing from a file cut short was most likely cut away: say so.
  try {
    r.load();
  } catch (const Error& e) {
    if (!r.state.cut_short) throw;
    throw Error(std::string(e.what()) + " (the file is " + cutShortText(r.state) + ")");
  }
}

void Reader::Impl::load() {
  Impl& r = *this;
  if (!r.exists(path::kParticles))
    throw Error(path + ": not an H5MD particle trajectory: missing group " +
                std::string(path::kParticles));
  for (const char* required : {path::kRadius, path::kSpecies})
    if (!r.exists(required)) throw Error(path + ": missing dataset " + std::string(required));
  if (!r.exists(std::string(path::kPosition) + "/value"))
    throw Error(path + ": missing dataset " + std::string(path::kPosition) + "/value");

  r.radius = r.readAll<double>(path::kRadius, H5T_NATIVE_DOUBLE);
  r.particles = r.radius.size();
  r.species = r.readAll<std::int32_t>(path::kSpecies, H5T_NATIVE_INT32);
  if (r.species.size() != r.particles)
    throw Error(path + ": " + path::kSpecies + " has " + std::to_string(r.species.size()) +
                " entries but " + path::kRadius + " has " + std::to_string(r.particles));
  if (r.exists(path::kMass)) r.mass = r.readAll<double>(path::kMass, H5T_NATIVE_DOUBLE);
  if (r.exists(path::kId)) {
    r.id = r.readAll<std::int64_t>(path::kId, H5T_NATIVE_INT64);
  } else {
    r.id.resize(r.particles);
    for (std::size_t i = 0; i < r.particles; ++i) r.id[i] = static_cast<std::int64_t>(i);
  }
  const std::string edges = std::string(path::kBox) + "/edges";
  if (r.exists(edges)) {
    const auto e = r.readAll<double>(edges, H5T_NATIVE_DOUBLE);
    if (e.size() >= 1) r.width = e[0];
    if (e.size() >= 2) r.height = e[1];
  }
  if (r.exists(path::kBox)) {
    Handle box(H5Gopen2(r.file.get(), path::kBox, H5P_DEFAULT));
    const auto boundary = h5::readStringArrayAttribute(box.get(), "boundary");
    r.periodic_x = !boundary.empty() && boundary[0] == "periodic";
  }

  // Frames count as complete only when every per-frame group holds them
  // (and, in a file its writer did not close or one cut short, when their
  // bytes lie inside the file).
  std::size_t complete = r.samples(path::kPosition);
  {
    Handle value = r.open(std::string(path::kPosition) + "/value");
    const auto dims = dimsOf(value.get());
    if (dims.size() != 3 || dims[1] != r.particles || dims[2] != 2)
      throw Error(path + ": " + path::kPosition + "/value must be [frames][" +
                  std::to_string(r.particles) + "][2]");
    complete = std::min<std::size_t>(complete, dims[0]);
  }
  std::vector<std::string> per_frame{std::string(path::kPosition) + "/value"};
  for (const char* group :
       {path::kVelocity, path::kAngle, path::kOmega, path::kForce, path::kBoxOffset,
        path::kBoxVelocity, path::kDrivePhase, path::kDriveFrequency}) {
    if (!r.exists(std::string(group) + "/step")) continue;
    complete = std::min(complete, r.samples(group));
    Handle value = r.open(std::string(group) + "/value");
    const auto dims = dimsOf(value.get());
    if (dims.empty())
      throw Error(path + ": dataset " + group + "/value is a scalar, expected one sample a frame");
    complete = std::min<std::size_t>(complete, dims[0]);
    per_frame.push_back(std::string(group) + "/value");
    per_frame.push_back(std::string(group) + "/step");
  }
  r.state.frames_recorded = complete;
  const std::string step = std::string(path::kPosition) + "/step";
  const std::string time = std::string(path::kPosition) + "/time";
  const bool has_time = r.exists(time);
  if (has_time) complete = std::min(complete, r.rows(time));
  if (r.verify) {
    per_frame.push_back(step);
    if (has_time) per_frame.push_back(time);
    for (const std::string& object : per_frame) complete = r.trusted(object, complete);
  }
  r.frame_step = r.readSamples<std::int64_t>(step, 0, complete, 1, H5T_NATIVE_INT64);
  if (r.verify) complete = increasingSteps(r.frame_step);
  if (r.exists(std::string(path::kContactCount) + "/step")) complete = r.loadContacts(complete);
  r.frame_step.resize(complete);
  r.frames = complete;
  if (has_time) {
    r.frame_time = r.readSamples<double>(time, 0, complete, 1, H5T_NATIVE_DOUBLE);
  } else {
    r.frame_time.assign(complete, std::numeric_limits<double>::quiet_NaN());
  }
}

std::size_t Reader::Impl::loadContacts(std::size_t complete) {
  const std::string group = path::kContacts;
  const std::string count_group = path::kContactCount;
  complete = std::min({complete, samples(count_group), rows(count_group + "/value")});
  if (verify)
    for (const char* object : {"/step", "/value"})
      complete = trusted(count_group + object, complete);
  const auto counts =
      readSamples<std::int64_t>(count_group + "/value", 0, complete, 1, H5T_NATIVE_INT64);
  const auto steps =
      readSamples<std::int64_t>(count_group + "/step", 0, complete, 1, H5T_NATIVE_INT64);
  // Rows that every flat dataset holds (and, in a file cut short, whose
  // bytes are inside it).
  std::size_t rows_there = std::numeric_limits<std::size_t>::max();
  for (const auto& [name, columns] : {std::pair<const char*, std::size_t>{"pair", 2},
                                      {"normal_force", 1},
                                      {"shear_force", 1},
                                      {"branch", 2},
                                      {"overlap", 1}}) {
    const std::string object = group + "/" + name;
    Handle set = open(object);
    const auto dims = dimsOf(set.get());
    if (dims.empty() || (columns == 1 ? dims.size() != 1 : dims.size() != 2 || dims[1] != columns))
      throw Error(path + ": dataset " + object + " must be [contacts]" +
                  (columns == 1 ? "" : "[" + std::to_string(columns) + "]"));
    rows_there = std::min<std::size_t>(rows_there, trusted(set.get(), dims[0]));
  }
  contact_first.assign(1, 0);
  std::size_t f = 0;
  for (; f < complete; ++f) {
    // A frame's contacts belong to the frame of the same step.
    if (counts[f] < 0 || steps[f] != frame_step[f] ||
        contact_first[f] + static_cast<std::size_t>(counts[f]) > rows_there)
      break;
    contact_first.push_back(contact_first[f] + static_cast<std::size_t>(counts[f]));
  }
  return f;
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
bool Reader::periodicX() const {
  return impl_->periodic_x;
}

bool Reader::has(const std::string& object_path) const {
  h5::QuietErrors quiet;
  return impl_->exists(object_path);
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

bool Reader::hasContacts() const {
  return !impl_->contact_first.empty();
}

void Reader::contacts(std::size_t frame, Contacts& out) const {
  h5::QuietErrors quiet;
  const Impl& r = *impl_;
  if (!hasContacts())
    throw Error(r.path + ": no " + path::kContacts + " (run with output.contacts = true)");
  if (frame >= r.frames)
    throw Error(r.path + ": frame " + std::to_string(frame) + " is out of range (the file has " +
                std::to_string(r.frames) + " frames)");
  const std::size_t first = r.contact_first[frame];
  const std::size_t count = r.contact_first[frame + 1] - first;
  const std::string group = path::kContacts;
  out.pair = r.readSamples<std::int64_t>(group + "/pair", first, count, 2, H5T_NATIVE_INT64);
  out.normal_dyn = r.readLeading(group + "/normal_force", first, count, 1);
  out.shear_dyn = r.readLeading(group + "/shear_force", first, count, 1);
  out.branch_cm = r.readLeading(group + "/branch", first, count, 2);
  out.overlap_cm = r.readLeading(group + "/overlap", first, count, 1);
  for (std::int64_t id : out.pair)
    if (id < 0 || static_cast<std::size_t>(id) >= r.particles)
      throw Error(r.path + ": " + group + "/pair names particle " + std::to_string(id) + " of " +
                  std::to_string(r.particles) + " (file damaged?)");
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
  const bool has_step = r.exists(group_path + "/step");
  const bool has_time = r.exists(group_path + "/time");
  if (has_step) n = std::min(n, r.samples(group_path));
  if (has_time) n = std::min(n, r.rows(group_path + "/time"));
  if (r.verify) {
    n = r.trusted(value.get(), n);
    if (has_step) n = r.trusted(group_path + "/step", n);
    if (has_time) n = r.trusted(group_path + "/time", n);
  }
  series.width = width;
  series.unit = unitOf(value.get());
  if (has_step) {
    series.step = r.readSamples<std::int64_t>(group_path + "/step", 0, n, 1, H5T_NATIVE_INT64);
    if (r.verify) n = increasingSteps(series.step);
    series.step.resize(n);
  } else {
    series.step.assign(n, 0);
  }
  series.value = r.readLeading(value_path, 0, n, width);
  if (has_time) {
    series.time_s = r.readSamples<double>(group_path + "/time", 0, n, 1, H5T_NATIVE_DOUBLE);
  } else {
    series.time_s.assign(n, std::numeric_limits<double>::quiet_NaN());
  }
  return series;
}

namespace {

template <typename T>
T readScalar(hid_t file, const std::string& object, hid_t type, T fallback) {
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
  if (!impl_->readableScalar(object)) return {};
  return h5::readScalarString(impl_->file.get(), object);
}
std::uint64_t Reader::seed() const {
  h5::QuietErrors quiet;
  const std::string object = std::string(path::kParameters) + "/seed";
  // One value only: H5Dread of a larger dataset into one would overrun it.
  if (!impl_->readableScalar(object)) return 0;
  return static_cast<std::uint64_t>(
      readScalar<std::int64_t>(impl_->file.get(), object, H5T_NATIVE_INT64, 0));
}
std::string Reader::buildFlags() const {
  h5::QuietErrors quiet;
  const std::string object = std::string(path::kParameters) + "/build_flags";
  if (!impl_->readableScalar(object)) return {};
  return h5::readScalarString(impl_->file.get(), object);
}
int Reader::framesPerPeriod() const {
  h5::QuietErrors quiet;
  const std::string object = std::string(path::kParameters) + "/frames_per_period";
  if (!impl_->readableScalar(object)) return 0;
  return static_cast<int>(readScalar<std::int64_t>(impl_->file.get(), object, H5T_NATIVE_INT64, 0));
}
double Reader::dt_s() const {
  h5::QuietErrors quiet;
  const std::string object = std::string(path::kParameters) + "/dt_s";
  const double absent = std::numeric_limits<double>::quiet_NaN();
  if (!impl_->readableScalar(object)) return absent;
  return readScalar<double>(impl_->file.get(), object, H5T_NATIVE_DOUBLE, absent);
}

double Reader::frameInterval_s() const {
  h5::QuietErrors quiet;
  const std::string object = std::string(path::kParameters) + "/frame_interval_s";
  const double absent = std::numeric_limits<double>::quiet_NaN();
  if (!impl_->readableScalar(object)) return absent;
  return readScalar<double>(impl_->file.get(), object, H5T_NATIVE_DOUBLE, absent);
}

std::string Reader::author() const {
  h5::QuietErrors quiet;
  if (!impl_->exists("/h5md/author")) return {};
  Handle group(H5Gopen2(impl_->file.get(), "/h5md/author", H5P_DEFAULT));
  return group.valid() ? h5::readStringAttribute(group.get(), "name") : std::string();
}

std::string Reader::creator() const {
  h5::QuietErrors quiet;
  if (!impl_->exists("/h5md/creator")) return {};
  Handle group(H5Gopen2(impl_->file.get(), "/h5md/creator", H5P_DEFAULT));
  if (!group.valid()) return {};
  const std::string name = h5::readStringAttribute(group.get(), "name");
  const std::string version = h5::readStringAttribute(group.get(), "version");
  return version.empty() ? name : name + " " + version;
}

std::vector<DamagedFrame> Reader::damagedFrames() const {
  h5::QuietErrors quiet;
  const Impl& r = *impl_;
  std::vector<DamagedFrame> damaged;
  for (const char* group :
       {path::kPosition, path::kVelocity, path::kAngle, path::kOmega, path::kForce}) {
    const std::string object = std::string(group) + "/value";
    if (!r.exists(object)) continue;
    Handle set = r.open(object);
    std::vector<hsize_t> dims = dimsOf(set.get());
    if (dims.empty() || dims[0] < r.frames) continue;
    std::vector<hsize_t> start(dims.size(), 0), size = dims;
    size[0] = 1;
    const std::size_t per_frame = valueCount(size, r.path, object);
    std::vector<double> buffer(per_frame);
    Handle mem_space(H5Screate_simple(static_cast<int>(size.size()), size.data(), nullptr));
    for (std::size_t f = 0; f < r.frames; ++f) {
      start[0] = f;
      Handle file_space(H5Dget_space(set.get()));
      H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, size.data(),
                          nullptr);
      if (H5Dread(set.get(), H5T_NATIVE_DOUBLE, mem_space.get(), file_space.get(), H5P_DEFAULT,
                  buffer.data()) < 0)
        damaged.push_back({f, object});
    }
  }
  std::sort(damaged.begin(), damaged.end(), [](const DamagedFrame& a, const DamagedFrame& b) {
    return a.frame != b.frame ? a.frame < b.frame : a.dataset < b.dataset;
  });
  return damaged;
}

std::string damagedFrameText(const std::string& path, const DamagedFrame& d) {
  return path + ": frame " + std::to_string(d.frame) + " of " + d.dataset +
         " fails its checksum: the file is damaged there, and the frame is not read";
}

std::string cutShortText(const FileState& state) {
  return "cut short: " + std::to_string(state.file_bytes) + " of " +
         (state.recorded_bytes ? std::to_string(state.recorded_bytes) : std::string("?")) +
         " bytes";
}

const FileState& Reader::fileState() const {
  return impl_->state;
}

}  // namespace shakebox::traj
