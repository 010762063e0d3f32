// Files of LAMMPS's `dump h5md` (its H5MD package, ch5md):
// /particles/<group>/{position,velocity,species}/{step,time,value}, with
// species and velocity optionally time-independent datasets; rows by atom
// id (dump h5md sorts them), no radius or mass (a data file gives those).
#include <hdf5.h>

#include <algorithm>
#include <cctype>

#include "lammps/dump.h"
#include "lammps/error.h"
#include "traj/hdf5_util.h"

namespace shakebox::lammps {

namespace {

using traj::h5::Handle;

std::vector<hsize_t> dimsOf(hid_t set) {
  Handle space(H5Dget_space(set));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(rank > 0 ? rank : 0);
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

herr_t collectName(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->push_back(name);
  return 0;
}

// One element of the group: time-dependent (step, time, value) or a
// time-independent dataset.
struct Element {
  bool present = false, time_dependent = false;
  std::string path;
  std::vector<std::int64_t> step;
  std::vector<double> time;
  std::vector<hsize_t> value_dims;
};

class H5mdDump final : public DumpReader {
 public:
  H5mdDump(const std::string& path, const std::string& group);
  bool next(Snapshot& out) override;
  bool cutShort() const override { return false; }
  const std::string& path() const override { return path_; }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw Error(path_ + ": " + what); }
  Element element(const std::string& name, bool required);
  template <typename T>
  std::vector<T> readRow(const Element& e, std::size_t row, hid_t type) const;

  std::string path_, group_;
  Handle file_;
  Element position_, velocity_, species_;
  std::vector<std::int32_t> fixed_species_;
  std::size_t atoms_ = 0, frames_ = 0, next_ = 0;
};

H5mdDump::H5mdDump(const std::string& path, const std::string& group) : path_(path) {
  traj::h5::QuietErrors quiet;
  file_ = Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file_.valid()) fail("cannot open as HDF5 (a killed LAMMPS leaves it open: h5clear -s)");
  std::vector<std::string> groups;
  {
    Handle particles(H5Gopen2(file_.get(), "/particles", H5P_DEFAULT));
    if (!particles.valid()) fail("no /particles group: not a dump h5md file");
    H5Literate(particles.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collectName, &groups);
  }
  if (group.empty()) {
    if (groups.size() != 1)
      fail("/particles holds " + std::to_string(groups.size()) +
           " groups: name the one to read (--lammps-group)");
    group_ = groups.front();
  } else {
    if (std::find(groups.begin(), groups.end(), group) == groups.end())
      fail("no group /particles/" + group);
    group_ = group;
  }
  position_ = element("position", true);
  velocity_ = element("velocity", true);
  species_ = element("species", true);
  if (!position_.time_dependent) fail("/particles/" + group_ + "/position is not a time series");
  if (position_.value_dims.size() != 3 || position_.value_dims[2] != 2)
    fail("/particles/" + group_ +
         "/position/value is not [frames][atoms][2]: shakebox reads 2d dumps only");
  atoms_ = position_.value_dims[1];
  frames_ = position_.step.size();
  for (const Element* e : {&velocity_, &species_}) {
    const std::size_t n = e->time_dependent ? e->value_dims[1] : e->value_dims[0];
    if (n != atoms_)
      fail(e->path + " holds " + std::to_string(n) + " atoms, position " + std::to_string(atoms_));
    if (e->time_dependent &&
        e->step !=
            std::vector<std::int64_t>(position_.step.begin(),
                                      position_.step.begin() + std::min(frames_, e->step.size())))
      fail(e->path +
           " is sampled at other steps than position (dump h5md ... every):"
           " shakebox needs both at every frame");
    if (e->time_dependent) frames_ = std::min(frames_, e->step.size());
  }
  if (!species_.time_dependent) {
    fixed_species_.resize(atoms_);
    Handle set(H5Dopen2(file_.get(), species_.path.c_str(), H5P_DEFAULT));
    if (H5Dread(set.get(), H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, fixed_species_.data()) <
        0)
      fail("cannot read " + species_.path);
  }
  for (std::size_t k = 1; k < frames_; ++k)
    if (position_.step[k] <= position_.step[k - 1])
      fail(position_.path + "/step does not grow at sample " + std::to_string(k));
}

Element H5mdDump::element(const std::string& name, bool required) {
  Element e;
  e.path = "/particles/" + group_ + "/" + name;
  if (!traj::h5::exists(file_.get(), e.path)) {
    if (required)
      fail("no " + e.path + " (dump h5md ... position velocity species: shakebox needs all three)");
    return e;
  }
  e.present = true;
  Handle object(H5Oopen(file_.get(), e.path.c_str(), H5P_DEFAULT));
  const bool is_group = object.valid() && H5Iget_type(object.get()) == H5I_GROUP;
  if (is_group) {
    e.time_dependent = true;
    for (const char* part : {"/value", "/step"})
      if (!traj::h5::exists(file_.get(), e.path + part)) fail("no " + e.path + part);
    Handle set(H5Dopen2(file_.get(), (e.path + "/value").c_str(), H5P_DEFAULT));
    e.value_dims = dimsOf(set.get());
    Handle step(H5Dopen2(file_.get(), (e.path + "/step").c_str(), H5P_DEFAULT));
    const auto n = dimsOf(step.get());
    if (n.size() != 1)
      fail(e.path + "/step is not one-dimensional (fixed step storage is not read)");
    e.step.resize(n[0]);
    if (n[0] > 0 &&
        H5Dread(step.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, e.step.data()) < 0)
      fail("cannot read " + e.path + "/step");
    if (traj::h5::exists(file_.get(), e.path + "/time")) {
      Handle time(H5Dopen2(file_.get(), (e.path + "/time").c_str(), H5P_DEFAULT));
      if (dimsOf(time.get()) == n) {
        e.time.resize(n[0]);
        if (n[0] > 0 && H5Dread(time.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                                e.time.data()) < 0)
          fail("cannot read " + e.path + "/time");
      }
    }
    // Samples count where both the value and its step are there.
    const std::size_t rows = e.value_dims.empty() ? 0 : e.value_dims[0];
    if (rows < e.step.size()) e.step.resize(rows);
  } else {
    Handle set(H5Dopen2(file_.get(), e.path.c_str(), H5P_DEFAULT));
    e.value_dims = dimsOf(set.get());
    if (e.value_dims.empty()) fail(e.path + " is a scalar");
  }
  return e;
}

template <typename T>
std::vector<T> H5mdDump::readRow(const Element& e, std::size_t row, hid_t type) const {
  Handle set(H5Dopen2(file_.get(), (e.path + "/value").c_str(), H5P_DEFAULT));
  std::vector<hsize_t> start(e.value_dims.size(), 0), count = e.value_dims;
  start[0] = row;
  count[0] = 1;
  std::size_t n = 1;
  for (std::size_t k = 1; k < count.size(); ++k) n *= count[k];
  std::vector<T> out(n);
  Handle space(H5Dget_space(set.get()));
  H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  Handle memory(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr));
  if (H5Dread(set.get(), type, memory.get(), space.get(), H5P_DEFAULT, out.data()) < 0)
    fail("cannot read sample " + std::to_string(row) + " of " + e.path + "/value");
  return out;
}

bool H5mdDump::next(Snapshot& out) {
  if (next_ >= frames_) return false;
  traj::h5::QuietErrors quiet;
  const std::size_t k = next_++;
  out = Snapshot{};
  out.step = position_.step[k];
  if (k < position_.time.size()) out.time_s = position_.time[k];
  out.id.resize(atoms_);
  for (std::size_t a = 0; a < atoms_; ++a) out.id[a] = static_cast<std::int64_t>(a + 1);
  out.position_cm = readRow<double>(position_, k, H5T_NATIVE_DOUBLE);
  if (velocity_.time_dependent) {
    out.velocity_cm_per_s = readRow<double>(velocity_, k, H5T_NATIVE_DOUBLE);
  } else {
    out.velocity_cm_per_s.resize(2 * atoms_);
    Handle set(H5Dopen2(file_.get(), velocity_.path.c_str(), H5P_DEFAULT));
    H5Dread(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
            out.velocity_cm_per_s.data());
  }
  if (out.velocity_cm_per_s.size() != 2 * atoms_) fail(velocity_.path + " is not [atoms][2]");
  out.type = species_.time_dependent ? readRow<std::int32_t>(species_, k, H5T_NATIVE_INT32)
                                     : fixed_species_;
  return true;
}

}  // namespace

std::unique_ptr<DumpReader> openH5mdDump(const std::string& path, const std::string& group) {
  return std::make_unique<H5mdDump>(path, group);
}

}  // namespace shakebox::lammps
