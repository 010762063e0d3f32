#include "traj/contact_series.h"

#include "traj/error.h"
#include "traj/layout.h"
#include "traj/sync_to_disk.h"

namespace shakebox::traj {

using h5::Handle;

namespace {
// Rows per chunk: a frame of the paper box holds some 2000 contacts.
constexpr hsize_t kRowsPerChunk = 4096;
constexpr hsize_t kFramesPerChunk = 512;
}  // namespace

ContactSeries::ContactSeries(hid_t file, const std::string& file_path) : file_path_(file_path) {
  h5::createGroup(file, path::kConnectivity);
  group_ = h5::createGroup(file, path::kContacts);
  h5::writeStringAttribute(group_.get(), "particles_group", path::kParticles);
  h5::writeStringAttribute(group_.get(), "layout",
                           "rows of frame f: [sum of count/value[0..f), + count/value[f])");
  count_group_ = h5::createGroup(group_.get(), "count");
  auto series = [&](const char* name, hid_t type, const char* unit) {
    hsize_t dims = 0, max_dims = H5S_UNLIMITED, chunk = kFramesPerChunk;
    Handle space(H5Screate_simple(1, &dims, &max_dims));
    Handle dcpl = h5::datasetProps();
    H5Pset_chunk(dcpl.get(), 1, &chunk);
    Handle set(h5::check(H5Dcreate2(count_group_.get(), name, type, space.get(), H5P_DEFAULT,
                                    dcpl.get(), H5P_DEFAULT),
                         file_path_, std::string("cannot create dataset contacts/count/") + name));
    if (unit != nullptr) h5::writeStringAttribute(set.get(), "unit", unit);
    return set;
  };
  step_ = series("step", H5T_NATIVE_INT64, nullptr);
  time_ = series("time", H5T_NATIVE_DOUBLE, "s");
  count_ = series("value", H5T_NATIVE_INT64, "1");
  pair_ = create("pair", H5T_NATIVE_INT64, 2, kRowsPerChunk, nullptr);
  normal_ = create("normal_force", H5T_NATIVE_DOUBLE, 1, kRowsPerChunk, "dyn");
  shear_ = create("shear_force", H5T_NATIVE_DOUBLE, 1, kRowsPerChunk, "dyn");
  branch_ = create("branch", H5T_NATIVE_DOUBLE, 2, kRowsPerChunk, "cm");
  overlap_ = create("overlap", H5T_NATIVE_DOUBLE, 1, kRowsPerChunk, "cm");
  const std::pair<const Handle*, const char*> descriptions[] = {
      {&step_, "integration step of each frame"},
      {&time_, "simulated time of each frame"},
      {&count_, "touching pairs in each frame"},
      {&pair_, "particle ids of each pair, first < second"},
      {&normal_, "normal force F_N of each pair"},
      {&shear_, "shear force F_S of each pair"},
      {&branch_, "r_first - r_second, lab frame"},
      {&overlap_, "overlap R_first + R_second - |branch|"}};
  for (const auto& [set, text] : descriptions)
    h5::writeStringAttribute(set->get(), "description", text);
  h5::writeStringArrayAttribute(pair_.get(), "columns", {"first", "second"});
  h5::writeStringArrayAttribute(branch_.get(), "columns", {"x", "y"});
}

Handle ContactSeries::create(const char* name, hid_t type, hsize_t width, hsize_t chunk_rows,
                             const char* unit) {
  std::vector<hsize_t> dims{0}, max_dims{H5S_UNLIMITED}, chunk{chunk_rows};
  if (width > 1) {
    dims.push_back(width);
    max_dims.push_back(width);
    chunk.push_back(width);
  }
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max_dims.data()));
  Handle dcpl = h5::datasetProps();
  H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
  Handle set(h5::check(
      H5Dcreate2(group_.get(), name, type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
      file_path_, std::string("cannot create dataset contacts/") + name));
  if (unit != nullptr) h5::writeStringAttribute(set.get(), "unit", unit);
  return set;
}

void ContactSeries::extendAndWrite(const Handle& set, hid_t type, hsize_t first, hsize_t rows,
                                   hsize_t width, const void* data) {
  std::vector<hsize_t> dims{first + rows}, start{first}, count{rows};
  if (width > 1) {
    dims.push_back(width);
    start.push_back(0);
    count.push_back(width);
  }
  if (H5Dset_extent(set.get(), dims.data()) < 0)
    throwFailedWrite(file_path_, "cannot extend a dataset of a frame's contacts");
  if (rows == 0) return;
  Handle file_space(H5Dget_space(set.get()));
  H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                      nullptr);
  Handle mem_space(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr));
  if (H5Dwrite(set.get(), type, mem_space.get(), file_space.get(), H5P_DEFAULT, data) < 0)
    throwFailedWrite(file_path_, "cannot write a frame's contacts");
}

void ContactSeries::append(std::int64_t step, double time_s, const ContactRows& rows) {
  const std::size_t m = rows.size();
  if (rows.pair.size() != 2 * m || rows.shear_dyn.size() != m || rows.branch_cm.size() != 2 * m ||
      rows.overlap_cm.size() != m)
    throw Error(file_path_ + ": a frame's contact arrays differ in length");
  const auto n = static_cast<hsize_t>(m);
  extendAndWrite(pair_, H5T_NATIVE_INT64, rows_, n, 2, rows.pair.data());
  extendAndWrite(normal_, H5T_NATIVE_DOUBLE, rows_, n, 1, rows.normal_dyn.data());
  extendAndWrite(shear_, H5T_NATIVE_DOUBLE, rows_, n, 1, rows.shear_dyn.data());
  extendAndWrite(branch_, H5T_NATIVE_DOUBLE, rows_, n, 2, rows.branch_cm.data());
  extendAndWrite(overlap_, H5T_NATIVE_DOUBLE, rows_, n, 1, rows.overlap_cm.data());
  rows_ += n;
  // The count, the time, and the step last: a reader counts frames by it.
  const auto count = static_cast<std::int64_t>(m);
  extendAndWrite(count_, H5T_NATIVE_INT64, frames_, 1, 1, &count);
  extendAndWrite(time_, H5T_NATIVE_DOUBLE, frames_, 1, 1, &time_s);
  extendAndWrite(step_, H5T_NATIVE_INT64, frames_, 1, 1, &step);
  ++frames_;
}

}  // namespace shakebox::traj
