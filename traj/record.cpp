#include "traj/record.h"

#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "files/write_failure.h"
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

// Every entry carries the CRC-32 (zlib) of its name and its bytes, and the
// file the CRC-32 of every entry's name and CRC: a bit flipped on disk, an
// entry edited, added or removed is refused by name instead of being
// resumed from.
constexpr const char* kChecksum = "crc32";
constexpr const char* kRecordChecksum = "entries_crc32";

uLong crcUpdate(uLong c, const void* bytes, std::size_t size) {
  const auto* p = static_cast<const Bytef*>(bytes);
  for (std::size_t done = 0; done < size;) {
    const auto n = static_cast<uInt>(std::min<std::size_t>(size - done, 1u << 30));
    c = crc32(c, p + done, n);
    done += n;
  }
  return c;
}

std::uint32_t crc(const std::string& name, const void* bytes, std::size_t size) {
  const uLong c = crcUpdate(crc32(0L, Z_NULL, 0), name.data(), name.size());
  return static_cast<std::uint32_t>(crcUpdate(c, bytes, size));
}

template <typename T>
std::uint32_t crcOf(const std::string& name, const std::vector<T>& values) {
  return crc(name, values.data(), values.size() * sizeof(T));
}
std::uint32_t crcOf(const std::string& name, const std::string& text) {
  return crc(name, text.data(), text.size());
}

// The whole record's checksum: its entries' names and checksums in name order.
std::uint32_t recordCrc(const std::map<std::string, std::uint32_t>& entries) {
  std::string list;
  for (const auto& [name, c] : entries) list += name + ":" + std::to_string(c) + "\n";
  return crc("", list.data(), list.size());
}

void writeChecksum(hid_t object, const char* attribute, std::uint32_t value,
                   const std::string& path) {
  Handle space(H5Screate(H5S_SCALAR));
  Handle attr(
      H5Acreate2(object, attribute, H5T_NATIVE_UINT32, space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.valid() || H5Awrite(attr.get(), H5T_NATIVE_UINT32, &value) < 0)
    throwFailedWrite(path, std::string("cannot write the checksum ") + attribute);
}

bool readChecksum(hid_t object, const char* attribute, std::uint32_t& value) {
  if (H5Aexists(object, attribute) <= 0) return false;
  Handle attr(H5Aopen(object, attribute, H5P_DEFAULT));
  Handle space(H5Aget_space(attr.get()));
  if (!space.valid() || H5Sget_simple_extent_npoints(space.get()) != 1) return false;
  return H5Aread(attr.get(), H5T_NATIVE_UINT32, &value) >= 0;
}

template <typename T>
void writeArray(hid_t file, const std::string& name, hid_t type, const std::vector<T>& values,
                const std::string& path) {
  const hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr));
  Handle set(h5::check(H5Dcreate2(file, name.c_str(), type, space.get(), H5P_DEFAULT,
                                  h5::datasetProps().get(), H5P_DEFAULT),
                       path, "cannot create entry " + name));
  if (n > 0 && H5Dwrite(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    throwFailedWrite(path, "cannot write entry " + name);
  writeChecksum(set.get(), kChecksum, crcOf(name, values), path);
}

struct Loader {
  Record* record;
  std::string error;
  std::map<std::string, std::uint32_t> checksums;
};

// The entry's stored checksum against its bytes as read.
template <typename T>
bool checked(Loader& loader, hid_t set, const char* name, const T& values) {
  std::uint32_t stored = 0;
  if (!readChecksum(set, kChecksum, stored)) {
    loader.error = std::string("entry ") + name + " has no checksum (edited, or written by " +
                   "another version?)";
    return false;
  }
  if (stored != crcOf(name, values)) {
    loader.error = std::string("entry ") + name + " fails its checksum (damaged or edited)";
    return false;
  }
  loader.checksums[name] = stored;
  return true;
}

herr_t loadEntry(hid_t group, const char* name, const H5L_info_t*, void* data) {
  auto& loader = *static_cast<Loader*>(data);
  Handle set(H5Dopen2(group, name, H5P_DEFAULT));
  if (!set.valid()) return 0;  // a group or something else: not ours, ignored
  Handle type(H5Dget_type(set.get()));
  Handle space(H5Dget_space(set.get()));
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls == H5T_STRING) {
    std::string text = h5::readScalarString(group, name);
    if (!checked(loader, set.get(), name, text)) return -1;
    loader.record->put(name, std::move(text));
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
    if (!checked(loader, set.get(), name, v)) return -1;
    loader.record->put(name, std::move(v));
  } else if (cls == H5T_INTEGER) {
    std::vector<std::int64_t> v(n);
    if (n > 0 &&
        H5Dread(set.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) {
      loader.error = std::string("cannot read entry ") + name;
      return -1;
    }
    if (!checked(loader, set.get(), name, v)) return -1;
    loader.record->put(name, std::move(v));
  }
  return 0;
}

}  // namespace

std::uint32_t checksum(const void* bytes, std::size_t size) {
  return static_cast<std::uint32_t>(crcUpdate(crc32(0L, Z_NULL, 0), bytes, size));
}

void saveRecord(const std::string& path, const Record& record) {
  const std::string temporary = path + ".tmp";
  {
    h5::QuietErrors quiet;
    Handle file(H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, h5::fileProps().get(), H5P_DEFAULT));
    if (!file.valid()) {
      if (files::diskFull(temporary)) throwFailedWrite(temporary, "cannot create it");
      throw Error(temporary + ": cannot create (is the folder writable?)");
    }
    for (const auto& [name, v] : record.doubles_)
      writeArray(file.get(), name, H5T_NATIVE_DOUBLE, v, temporary);
    for (const auto& [name, v] : record.ints_)
      writeArray(file.get(), name, H5T_NATIVE_INT64, v, temporary);
    std::map<std::string, std::uint32_t> checksums;
    for (const auto& [name, v] : record.doubles_) checksums[name] = crcOf(name, v);
    for (const auto& [name, v] : record.ints_) checksums[name] = crcOf(name, v);
    for (const auto& [name, text] : record.texts_) {
      h5::writeScalarString(file.get(), name.c_str(), text);
      Handle set(H5Dopen2(file.get(), name.c_str(), H5P_DEFAULT));
      writeChecksum(set.get(), kChecksum, crcOf(name, text), temporary);
      checksums[name] = crcOf(name, text);
    }
    writeChecksum(file.get(), kRecordChecksum, recordCrc(checksums), temporary);
    if (H5Fclose(file.release()) < 0) throwFailedWrite(temporary, "cannot close it");
  }
  syncFile(temporary);
  if (std::rename(temporary.c_str(), path.c_str()) != 0)
    throw Error(path + ": cannot rename " + temporary + " onto it");
  // The rename itself is durable once the folder is synced.
  syncFolderOf(path);
}

Record loadRecord(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
  if (!std::filesystem::is_regular_file(path)) throw Error(path + ": not a regular file");
  h5::QuietErrors quiet;
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file.valid()) throw Error(path + ": not an HDF5 file, or damaged");
  Record record;
  record.source = path;
  Loader loader{&record, "", {}};
  if (H5Literate(file.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, loadEntry, &loader) < 0)
    throw Error(path + ": " + (loader.error.empty() ? "cannot list the entries" : loader.error));
  std::uint32_t stored = 0;
  if (!readChecksum(file.get(), kRecordChecksum, stored))
    throw Error(path + ": has no checksum of its entries (edited, or written by another version?)");
  if (stored != recordCrc(loader.checksums))
    throw Error(path + ": its list of entries fails its checksum (an entry was added or removed)");
  return record;
}

}  // namespace shakebox::traj
