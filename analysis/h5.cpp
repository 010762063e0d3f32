#include "analysis/h5.h"

#include <numeric>

namespace shakebox::analysis::h5 {

namespace {

hid_t check(hid_t id, const std::string& file, const std::string& what) {
  if (id < 0) throw Error(file + ": " + what);
  return id;
}
void check(herr_t status, const std::string& file, const std::string& what) {
  if (status < 0) throw Error(file + ": " + what);
}

Handle stringType(std::size_t length) {
  Handle t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.get(), std::max<std::size_t>(1, length));
  H5Tset_strpad(t.get(), H5T_STR_NULLPAD);
  H5Tset_cset(t.get(), H5T_CSET_UTF8);
  return t;
}

// Reads `count` strings of the stored string type from an attribute or a dataset.
template <class ReadFn>
std::vector<std::string> readStrings(hid_t stored_type, std::size_t count, ReadFn read,
                                     const std::string& file, const std::string& what) {
  std::vector<std::string> out(count);
  if (H5Tget_class(stored_type) != H5T_STRING) throw Error(file + ": " + what + " is not a string");
  if (H5Tis_variable_str(stored_type) > 0) {
    Handle mem(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(stored_type));
    std::vector<char*> ptrs(count, nullptr);
    check(read(mem.get(), ptrs.data()), file, "cannot read " + what);
    for (std::size_t i = 0; i < count; ++i) {
      if (ptrs[i]) {
        out[i] = ptrs[i];
        H5free_memory(ptrs[i]);
      }
    }
    return out;
  }
  const std::size_t size = H5Tget_size(stored_type);
  Handle mem(H5Tcopy(H5T_C_S1));
  H5Tset_size(mem.get(), size);
  H5Tset_strpad(mem.get(), H5T_STR_NULLPAD);
  H5Tset_cset(mem.get(), H5Tget_cset(stored_type));
  std::vector<char> buffer(size * count + 1, '\0');
  if (count > 0) check(read(mem.get(), buffer.data()), file, "cannot read " + what);
  for (std::size_t i = 0; i < count; ++i) {
    std::string s(buffer.data() + i * size, size);
    s.erase(s.find_last_not_of('\0') + 1);
    if (s.find('\0') != std::string::npos) s.erase(s.find('\0'));
    out[i] = s;
  }
  return out;
}

void writeScalarAttribute(const Location& object, const std::string& name, hid_t type,
                          const void* value) {
  if (H5Aexists(object.id, name.c_str()) > 0) H5Adelete(object.id, name.c_str());
  Handle space(H5Screate(H5S_SCALAR));
  Handle attr(
      check(H5Acreate2(object.id, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
            object.file, "cannot create attribute " + object.path + "@" + name));
  check(H5Awrite(attr.get(), type, value), object.file,
        "cannot write attribute " + object.path + "@" + name);
}

Handle openAttribute(const Location& object, const std::string& name) {
  if (H5Aexists(object.id, name.c_str()) <= 0) {
    throw Error(object.file + ": attribute " + object.path + "@" + name + " is missing");
  }
  return Handle(check(H5Aopen(object.id, name.c_str(), H5P_DEFAULT), object.file,
                      "cannot open attribute " + object.path + "@" + name));
}

template <class T>
T readScalarAttribute(const Location& object, const std::string& name, hid_t type) {
  Handle attr = openAttribute(object, name);
  Handle space(H5Aget_space(attr.get()));
  if (H5Sget_simple_extent_npoints(space.get()) != 1) {
    throw Error(object.file + ": attribute " + object.path + "@" + name + " is not a scalar");
  }
  T value{};
  check(H5Aread(attr.get(), type, &value), object.file,
        "cannot read attribute " + object.path + "@" + name + " as a number");
  return value;
}

}  // namespace

Handle createFile(const std::string& path) {
  QuietErrors quiet;
  Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, traj::h5::fileProps().get(), H5P_DEFAULT));
  if (f.get() < 0)
    throw Error(path + ": cannot create the analysis file (is the folder writable?)");
  return f;
}

Handle openFileReadOnly(const std::string& path) {
  QuietErrors quiet;
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 < 0) throw Error(path + ": cannot open (no such file or not readable)");
  if (is_hdf5 == 0) throw Error(path + ": not an HDF5 file");
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (f.get() < 0) throw Error(path + ": cannot open as HDF5 (truncated or corrupt?)");
  return f;
}

Handle createGroup(const Location& parent, const std::string& name) {
  return Handle(check(
      H5Gcreate2(parent.id, name.c_str(), H5P_DEFAULT, traj::h5::groupProps().get(), H5P_DEFAULT),
      parent.file, "cannot create group " + parent.child(name)));
}

Handle openGroup(const Location& parent, const std::string& name) {
  if (!exists(parent, name))
    throw Error(parent.file + ": group " + parent.child(name) + " is missing");
  return Handle(check(H5Gopen2(parent.id, name.c_str(), H5P_DEFAULT), parent.file,
                      "cannot open group " + parent.child(name)));
}

bool exists(const Location& parent, const std::string& name) {
  QuietErrors quiet;
  return H5Lexists(parent.id, name.c_str(), H5P_DEFAULT) > 0 &&
         H5Oexists_by_name(parent.id, name.c_str(), H5P_DEFAULT) > 0;
}

void writeRaw(const Location& parent, const std::string& name, hid_t type, const void* data,
              std::size_t count, const std::vector<hsize_t>& dims, const std::string& unit) {
  const hsize_t product =
      std::accumulate(dims.begin(), dims.end(), hsize_t{1}, std::multiplies<hsize_t>());
  if (product != count) {
    throw Error(parent.file + ": " + parent.child(name) + ": shape does not match " +
                std::to_string(count) + " values");
  }
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
  Handle set(check(H5Dcreate2(parent.id, name.c_str(), type, space.get(), H5P_DEFAULT,
                              traj::h5::datasetProps().get(), H5P_DEFAULT),
                   parent.file, "cannot create dataset " + parent.child(name)));
  if (count > 0) {
    check(H5Dwrite(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), parent.file,
          "cannot write dataset " + parent.child(name));
  }
  const Location here{set.get(), parent.file, parent.child(name)};
  setAttribute(here, "unit", unit);
}

std::size_t datasetSize(const Location& parent, const std::string& name) {
  if (!exists(parent, name)) {
    throw Error(parent.file + ": dataset " + parent.child(name) + " is missing");
  }
  Handle set(check(H5Dopen2(parent.id, name.c_str(), H5P_DEFAULT), parent.file,
                   "cannot open dataset " + parent.child(name)));
  Handle space(H5Dget_space(set.get()));
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0) throw Error(parent.file + ": cannot read the shape of " + parent.child(name));
  return static_cast<std::size_t>(n);
}

void readRaw(const Location& parent, const std::string& name, hid_t type, void* out,
             std::size_t count) {
  QuietErrors quiet;
  Handle set(check(H5Dopen2(parent.id, name.c_str(), H5P_DEFAULT), parent.file,
                   "cannot open dataset " + parent.child(name)));
  Handle space(H5Dget_space(set.get()));
  if (static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.get())) != count) {
    throw Error(parent.file + ": dataset " + parent.child(name) + " changed size");
  }
  check(H5Dread(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out), parent.file,
        "cannot read dataset " + parent.child(name) + " (wrong type, truncated or corrupt?)");
}

void writeScalarString(const Location& parent, const std::string& name, const std::string& value) {
  Handle type = stringType(value.size());
  Handle space(H5Screate(H5S_SCALAR));
  Handle set(check(H5Dcreate2(parent.id, name.c_str(), type.get(), space.get(), H5P_DEFAULT,
                              traj::h5::datasetProps().get(), H5P_DEFAULT),
                   parent.file, "cannot create dataset " + parent.child(name)));
  std::vector<char> buffer(std::max<std::size_t>(1, value.size()), '\0');
  std::copy(value.begin(), value.end(), buffer.begin());
  check(H5Dwrite(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()), parent.file,
        "cannot write dataset " + parent.child(name));
}

void writeStrings(const Location& parent, const std::string& name,
                  const std::vector<std::string>& values) {
  std::size_t longest = 1;
  for (const auto& v : values) longest = std::max(longest, v.size());
  Handle type = stringType(longest);
  const hsize_t dims[1] = {values.size()};
  Handle space(H5Screate_simple(1, dims, nullptr));
  Handle set(check(H5Dcreate2(parent.id, name.c_str(), type.get(), space.get(), H5P_DEFAULT,
                              H5P_DEFAULT, H5P_DEFAULT),
                   parent.file, "cannot create dataset " + parent.child(name)));
  std::vector<char> buffer(longest * std::max<std::size_t>(1, values.size()), '\0');
  for (std::size_t i = 0; i < values.size(); ++i)
    std::copy(values[i].begin(), values[i].end(), buffer.begin() + static_cast<long>(i * longest));
  if (!values.empty())
    check(H5Dwrite(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()),
          parent.file, "cannot write dataset " + parent.child(name));
}

std::vector<std::string> readStrings(const Location& parent, const std::string& name) {
  QuietErrors quiet;
  const std::size_t count = datasetSize(parent, name);
  Handle set(check(H5Dopen2(parent.id, name.c_str(), H5P_DEFAULT), parent.file,
                   "cannot open dataset " + parent.child(name)));
  Handle type(H5Dget_type(set.get()));
  auto read = [&](hid_t mem, void* buf) {
    return H5Dread(set.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
  };
  return readStrings(type.get(), count, read, parent.file, "dataset " + parent.child(name));
}

std::string readScalarString(const Location& parent, const std::string& name) {
  QuietErrors quiet;
  if (!exists(parent, name)) {
    throw Error(parent.file + ": dataset " + parent.child(name) + " is missing");
  }
  Handle set(check(H5Dopen2(parent.id, name.c_str(), H5P_DEFAULT), parent.file,
                   "cannot open dataset " + parent.child(name)));
  Handle type(H5Dget_type(set.get()));
  auto read = [&](hid_t mem, void* buf) {
    return H5Dread(set.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
  };
  return readStrings(type.get(), 1, read, parent.file, "dataset " + parent.child(name)).front();
}

void setAttribute(const Location& object, const std::string& name, double value) {
  writeScalarAttribute(object, name, H5T_NATIVE_DOUBLE, &value);
}
void setAttribute(const Location& object, const std::string& name, std::int64_t value) {
  writeScalarAttribute(object, name, H5T_NATIVE_INT64, &value);
}
void setAttribute(const Location& object, const std::string& name, std::uint64_t value) {
  writeScalarAttribute(object, name, H5T_NATIVE_UINT64, &value);
}
void setAttribute(const Location& object, const std::string& name, const std::string& value) {
  Handle type = stringType(value.size());
  std::vector<char> buffer(std::max<std::size_t>(1, value.size()), '\0');
  std::copy(value.begin(), value.end(), buffer.begin());
  writeScalarAttribute(object, name, type.get(), buffer.data());
}

void setAttribute(const Location& object, const std::string& name,
                  const std::vector<std::string>& values) {
  if (H5Aexists(object.id, name.c_str()) > 0) H5Adelete(object.id, name.c_str());
  std::size_t longest = 1;
  for (const auto& v : values) longest = std::max(longest, v.size());
  Handle type = stringType(longest);
  const hsize_t dims[1] = {values.size()};
  Handle space(values.empty() ? H5Screate(H5S_NULL) : H5Screate_simple(1, dims, nullptr));
  Handle attr(
      check(H5Acreate2(object.id, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
            object.file, "cannot create attribute " + object.path + "@" + name));
  std::vector<char> buffer(longest * std::max<std::size_t>(1, values.size()), '\0');
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::copy(values[i].begin(), values[i].end(), buffer.begin() + static_cast<long>(i * longest));
  }
  if (!values.empty()) {
    check(H5Awrite(attr.get(), type.get(), buffer.data()), object.file,
          "cannot write attribute " + object.path + "@" + name);
  }
}

void setAttribute(const Location& object, const std::string& dataset, const std::string& name,
                  const std::string& value) {
  Handle set(check(H5Dopen2(object.id, dataset.c_str(), H5P_DEFAULT), object.file,
                   "cannot open dataset " + object.child(dataset)));
  setAttribute(Location{set.get(), object.file, object.child(dataset)}, name, value);
}

bool hasAttribute(const Location& object, const std::string& name) {
  QuietErrors quiet;
  return H5Aexists(object.id, name.c_str()) > 0;
}

double doubleAttribute(const Location& object, const std::string& name) {
  QuietErrors quiet;
  return readScalarAttribute<double>(object, name, H5T_NATIVE_DOUBLE);
}
std::int64_t intAttribute(const Location& object, const std::string& name) {
  QuietErrors quiet;
  return readScalarAttribute<std::int64_t>(object, name, H5T_NATIVE_INT64);
}
std::uint64_t uint64Attribute(const Location& object, const std::string& name) {
  QuietErrors quiet;
  return readScalarAttribute<std::uint64_t>(object, name, H5T_NATIVE_UINT64);
}

std::string stringAttribute(const Location& object, const std::string& name) {
  QuietErrors quiet;
  Handle attr = openAttribute(object, name);
  Handle type(H5Aget_type(attr.get()));
  auto read = [&](hid_t mem, void* buf) { return H5Aread(attr.get(), mem, buf); };
  return readStrings(type.get(), 1, read, object.file, "attribute " + object.path + "@" + name)
      .front();
}

std::vector<std::string> stringArrayAttribute(const Location& object, const std::string& name) {
  QuietErrors quiet;
  Handle attr = openAttribute(object, name);
  Handle type(H5Aget_type(attr.get()));
  Handle space(H5Aget_space(attr.get()));
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0) throw Error(object.file + ": cannot read attribute " + object.path + "@" + name);
  auto read = [&](hid_t mem, void* buf) { return H5Aread(attr.get(), mem, buf); };
  return readStrings(type.get(), static_cast<std::size_t>(n), read, object.file,
                     "attribute " + object.path + "@" + name);
}

}  // namespace shakebox::analysis::h5
