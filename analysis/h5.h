#pragma once
// Small helpers over the HDF5 C API, for the analysis file (results_io.cpp)
// and the files built on it (the study's summary.h5). Every failure throws
// analysis::Error naming the file and the object.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "analysis/error.h"
#include "traj/hdf5_util.h"

namespace shakebox::analysis::h5 {

// The RAII handle and error silencer of the trajectory format's HDF5 layer.
using traj::h5::Handle;
using traj::h5::QuietErrors;

// A location inside an open file, with the file's path for messages.
struct Location {
  hid_t id;
  std::string file;
  std::string path;  // of this group ("/" for the root)
  std::string child(const std::string& name) const {
    return path == "/" ? "/" + name : path + "/" + name;
  }
};

Handle createFile(const std::string& path);
Handle openFileReadOnly(const std::string& path);
Handle createGroup(const Location& parent, const std::string& name);
Handle openGroup(const Location& parent, const std::string& name);
bool exists(const Location& parent, const std::string& name);

template <class T>
hid_t nativeType() {
  if constexpr (std::is_same_v<T, double>)
    return H5T_NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<T, std::int64_t>)
    return H5T_NATIVE_INT64;
  else if constexpr (std::is_same_v<T, std::uint8_t>)
    return H5T_NATIVE_UINT8;
  else if constexpr (std::is_same_v<T, std::int8_t>)
    return H5T_NATIVE_INT8;
  else
    static_assert(sizeof(T) == 0, "unsupported HDF5 element type");
}

// Writes `data` with shape `dims` (product must equal data.size()) and a
// "unit" attribute.
void writeRaw(const Location& parent, const std::string& name, hid_t type, const void* data,
              std::size_t count, const std::vector<hsize_t>& dims, const std::string& unit);
template <class T>
void writeDataset(const Location& parent, const std::string& name, const std::vector<T>& data,
                  const std::string& unit, std::vector<hsize_t> dims = {}) {
  if (dims.empty()) dims = {static_cast<hsize_t>(data.size())};
  writeRaw(parent, name, nativeType<T>(), data.data(), data.size(), dims, unit);
}

// Reads a dataset of any integer or float storage type, converted to T.
// Throws naming the dataset when it is absent.
std::size_t datasetSize(const Location& parent, const std::string& name);
void readRaw(const Location& parent, const std::string& name, hid_t type, void* out,
             std::size_t count);
template <class T>
std::vector<T> readDataset(const Location& parent, const std::string& name) {
  std::vector<T> out(datasetSize(parent, name));
  if (!out.empty()) readRaw(parent, name, nativeType<T>(), out.data(), out.size());
  return out;
}

void writeScalarString(const Location& parent, const std::string& name, const std::string& value);
std::string readScalarString(const Location& parent, const std::string& name);
// A one-dimensional dataset of fixed-length UTF-8 strings.
void writeStrings(const Location& parent, const std::string& name,
                  const std::vector<std::string>& values);
std::vector<std::string> readStrings(const Location& parent, const std::string& name);

void setAttribute(const Location& object, const std::string& name, double value);
void setAttribute(const Location& object, const std::string& name, std::int64_t value);
void setAttribute(const Location& object, const std::string& name, const std::string& value);
void setAttribute(const Location& object, const std::string& name,
                  const std::vector<std::string>& values);
void setAttribute(const Location& object, const std::string& name, std::uint64_t value);
inline void setAttribute(const Location& o, const std::string& n, int v) {
  setAttribute(o, n, static_cast<std::int64_t>(v));
}
inline void setAttribute(const Location& o, const std::string& n, bool v) {
  setAttribute(o, n, static_cast<std::int64_t>(v ? 1 : 0));
}
inline void setAttribute(const Location& o, const std::string& n, const char* v) {
  setAttribute(o, n, std::string(v));
}
void setAttribute(const Location& object, const std::string& dataset, const std::string& name,
                  const std::string& value);  // on a child dataset

bool hasAttribute(const Location& object, const std::string& name);
double doubleAttribute(const Location& object, const std::string& name);
std::int64_t intAttribute(const Location& object, const std::string& name);
std::uint64_t uint64Attribute(const Location& object, const std::string& name);
std::string stringAttribute(const Location& object, const std::string& name);
std::vector<std::string> stringArrayAttribute(const Location& object, const std::string& name);

}  // namespace shakebox::analysis::h5
