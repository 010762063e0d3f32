#include "traj/record.h"

#include <cstdio>
#include <filesystem>

#include "traj/hdf5_util.h"
#include "traj/sync_to_disk.h"

namespace shakebox::traj {

using h5::Handle;

void Record::put(const std::string& name, std::vector<double> values) {
  doubles_[name] = std::move(values);
}
void Record::put(const std::string& name, std::vector<std::int64_t> values) {
  ints_[name] = std::move(values);
}
void Record::put(const std::string& name, std::string text) {
  texts_[name] = std::move(text);
}

bool Record::has(const std::string& name) const {
  return doubles_.count(name) + ints_.count(name) + texts_.count(name) > 0;
}

namespace {
template <typename Map>
const typename Map::mapped_type& lookup(const Map& map, const std::string& name,
                                        const std::string& source, const char* kind) {
  auto it = map.find(name);
  if (it == map.end())
    throw Error(source + ": no " + kind + " entry '" + name + "' (written by another version?)");
  return it->second;
}
}  // namespace

const std::vector<double>& Record::doubles(const std::string& name) const {
  return lookup(doubles_, name, source, "floating-point");
}
const std::vector<std::int64_t>& Record::ints(const std::string& name) const {
  return lookup(ints_, name, source, "integer");
}
const std::string& Record::text(const std::string& name) const {
  return lookup(texts_, name, source, "text");
}
double Record::scalar(const std::string& name) const {
  const auto& v = doubles(name);
  if (v.size() != 1) throw Error(source + ": entry '" + name + "' is not a single value");
  return v[0];
}
std::int64_t Record::integer(const std::string& name) const {
  const auto& v = ints(name);
  if (v.size() != 1) throw Error(source + ": entry '" + name + "' is not a single value");
  return v[0];
}

namespace {

template <typename T>
void writeArray(hid_t file, const std::string& name, hid_t type, const std::vector<T>& values,
                const std::string& path) {
  const hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr));
  Handle set(h5::check(H5Dcreate2(file, name.c_str(), type, space.get(), H5P_DEFAULT,
                                  h5::datasetProps().get(), H5P_DEFAULT),
                       path, "cannot create entry " + name));
  if (n > 0)
    h5::check(H5Dwrite(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), path,
              "cannot write entry " + name + " (disk full?)");
}

struct Loader {
  Record* record;
  std::string error;
};

herr_t loadEntry(hid_t group, const char* name, const H5L_info_t*, void* data) {
  auto& loader = *static_cast<Loader*>(data);
  Handle set(H5Dopen2(group, name, H5P_DEFAULT));
  if (!set.valid()) return 0;  // a group or something else: not ours, ignored
  Handle type(H5Dget_type(set.get()));
  Handle space(H5Dget_space(set.get()));
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls == H5T_STRING) {
    loader.record->put(name, h5::readScalarString(group, name));
    return 0;
  }
  if (H5Sget_simple_extent_ndims(space.get()) != 1) {
    loader.error = std::string("entry ") + name + " is not one-dimensional";
    return -1;
  }
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space.get(), &n, nullptr);
  if (n > (hsize_t{1} << 32)) {
    loader.error = std::string("entry ") + name + " is implausibly large";
    return -1;
  }
  if (cls == H5T_FLOAT) {
    std::vector<double> v(n);
    if (n > 0 &&
        H5Dread(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) {
      loader.error = std::string("cannot read entry ") + name;
      return -1;
    }
    loader.record->put(name, std::move(v));
  } else if (cls == H5T_INTEGER) {
    std::vector<std::int64_t> v(n);
    if (n > 0 &&
        H5Dread(set.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) {
      loader.error = std::string("cannot read entry ") + name;
      return -1;
    }
    loader.record->put(name, std::move(v));
  }
  return 0;
}

}  // namespace

void saveRecord(const std::string& path, const Record& record) {
  const std::string temporary = path + ".tmp";
  {
    h5::QuietErrors quiet;
    Handle file(H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, h5::fileProps().get(), H5P_DEFAULT));
    if (!file.valid()) throw Error(temporary + ": cannot create (is the folder writable?)");
    for (const auto& [name, v] : record.doubles_)
      writeArray(file.get(), name, H5T_NATIVE_DOUBLE, v, temporary);
    for (const auto& [name, v] : record.ints_)
      writeArray(file.get(), name, H5T_NATIVE_INT64, v, temporary);
    for (const auto& [name, text] : record.texts_)
      h5::writeScalarString(file.get(), name.c_str(), text);
    if (H5Fclose(file.release()) < 0) throw Error(temporary + ": cannot close (disk full?)");
  }
  syncFile(temporary);
  if (std::rename(temporary.c_str(), path.c_str()) != 0)
    throw Error(path + ": cannot rename " + temporary + " onto it");
  // The rename itself is durable once the folder is synced.
  syncFolderOf(path);
}

Record loadRecord(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
  h5::QuietErrors quiet;
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file.valid()) throw Error(path + ": not an HDF5 file, or damaged");
  Record record;
  record.source = path;
  Loader loader{&record, ""};
  if (H5Literate(file.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, loadEntry, &loader) < 0)
    throw Error(path + ": " + (loader.error.empty() ? "cannot list the entries" : loader.error));
  return record;
}

}  // namespace shakebox::traj
