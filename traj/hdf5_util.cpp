#include "traj/hdf5_util.h"

#include <algorithm>

#include "traj/error.h"

namespace shakebox::traj::h5 {

void Handle::reset() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE:
      H5Fclose(id_);
      break;
    case H5I_GROUP:
      H5Gclose(id_);
      break;
    case H5I_DATASET:
      H5Dclose(id_);
      break;
    case H5I_DATASPACE:
      H5Sclose(id_);
      break;
    case H5I_DATATYPE:
      H5Tclose(id_);
      break;
    case H5I_ATTR:
      H5Aclose(id_);
      break;
    case H5I_GENPROP_LST:
      H5Pclose(id_);
      break;
    default:
      break;
  }
  id_ = H5I_INVALID_HID;
}

hid_t check(hid_t id, const std::string& file, const std::string& what) {
  if (id < 0) throw Error(file + ": " + what);
  return id;
}

void check(herr_t status, const std::string& file, const std::string& what) {
  if (status < 0) throw Error(file + ": " + what);
}

QuietErrors::QuietErrors() {
  H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

QuietErrors::~QuietErrors() {
  H5Eset_auto2(H5E_DEFAULT, func_, data_);
}

bool exists(hid_t file, const std::string& path,
            const std::function<bool(haddr_t)>& accept_hard_link) {
  // H5Lexists must be asked one link at a time, parent first.
  std::size_t pos = 1;
  while (pos <= path.size()) {
    std::size_t next = path.find('/', pos);
    if (next == std::string::npos) next = path.size();
    const std::string prefix = path.substr(0, next);
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (accept_hard_link) {
      H5L_info_t link{};
      if (H5Lget_info(file, prefix.c_str(), &link, H5P_DEFAULT) < 0) return false;
      if (link.type == H5L_TYPE_HARD && !accept_hard_link(link.u.address)) return false;
    }
    pos = next + 1;
  }
  return true;
}

Handle datasetProps() {
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_obj_track_times(dcpl.get(), 0);
  return dcpl;
}

Handle groupProps() {
  Handle gcpl(H5Pcreate(H5P_GROUP_CREATE));
  H5Pset_obj_track_times(gcpl.get(), 0);
  return gcpl;
}

Handle fileProps() {
  Handle fcpl(H5Pcreate(H5P_FILE_CREATE));
  H5Pset_obj_track_times(fcpl.get(), 0);
  return fcpl;
}

Handle createGroup(hid_t parent, const char* name) {
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE));
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle group(H5Gcreate2(parent, name, lcpl.get(), groupProps().get(), H5P_DEFAULT));
  if (!group.valid()) throw Error(std::string("cannot create group ") + name);
  return group;
}

namespace {
Handle stringType(std::size_t length) {
  Handle type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), length == 0 ? 1 : length);
  H5Tset_strpad(type.get(), H5T_STR_NULLTERM);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  return type;
}
}  // namespace

namespace {

// H5MD's strings: variable length, ASCII where the text is (h5py reads them
// as str, not bytes), UTF-8 otherwise.
Handle variableStringType(bool ascii) {
  Handle type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), ascii ? H5T_CSET_ASCII : H5T_CSET_UTF8);
  return type;
}

bool isAscii(const std::string& text) {
  return std::all_of(text.begin(), text.end(),
                     [](char c) { return static_cast<unsigned char>(c) < 0x80; });
}

}  // namespace

void writeStringAttribute(hid_t object, const char* name, const std::string& value) {
  Handle type = variableStringType(isAscii(value));
  Handle space(H5Screate(H5S_SCALAR));
  Handle attr(H5Acreate2(object, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.valid()) throw Error(std::string("cannot create attribute ") + name);
  const char* text = value.c_str();
  H5Awrite(attr.get(), type.get(), &text);
}

void writeStringArrayAttribute(hid_t object, const char* name,
                               const std::vector<std::string>& values) {
  std::vector<const char*> texts;
  bool ascii = true;
  for (const auto& v : values) {
    texts.push_back(v.c_str());
    ascii = ascii && isAscii(v);
  }
  Handle type = variableStringType(ascii);
  hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr));
  Handle attr(H5Acreate2(object, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.valid()) throw Error(std::string("cannot create attribute ") + name);
  H5Awrite(attr.get(), type.get(), texts.data());
}

Handle enumType(hid_t base, const std::vector<std::string>& names) {
  Handle type(H5Tenum_create(base));
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::int32_t value = static_cast<std::int32_t>(i);
    H5Tenum_insert(type.get(), names[i].c_str(), &value);
  }
  return type;
}

void writeIntArrayAttribute(hid_t object, const char* name, const std::vector<int>& values) {
  hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr));
  Handle attr(H5Acreate2(object, name, H5T_NATIVE_INT, space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.valid()) throw Error(std::string("cannot create attribute ") + name);
  H5Awrite(attr.get(), H5T_NATIVE_INT, values.data());
}

void writeIntAttribute(hid_t object, const char* name, int value) {
  Handle space(H5Screate(H5S_SCALAR));
  Handle attr(H5Acreate2(object, name, H5T_NATIVE_INT, space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.valid()) throw Error(std::string("cannot create attribute ") + name);
  H5Awrite(attr.get(), H5T_NATIVE_INT, &value);
}

std::string readStringAttribute(hid_t object, const char* name) {
  QuietErrors quiet;
  if (H5Aexists(object, name) <= 0) return {};
  Handle attr(H5Aopen(object, name, H5P_DEFAULT));
  // Exactly one string: a read of an array attribute into one would overrun.
  Handle space(H5Aget_space(attr.get()));
  if (!space.valid() || H5Sget_simple_extent_npoints(space.get()) != 1) return {};
  Handle type(H5Aget_type(attr.get()));
  if (H5Tget_class(type.get()) != H5T_STRING) return {};
  Handle memtype(H5Tcopy(type.get()));
  if (H5Tis_variable_str(type.get()) > 0) {
    char* text = nullptr;
    if (H5Aread(attr.get(), memtype.get(), &text) < 0 || text == nullptr) return {};
    std::string result(text);
    H5free_memory(text);
    return result;
  }
  std::string buffer(H5Tget_size(type.get()) + 1, '\0');
  if (H5Aread(attr.get(), memtype.get(), buffer.data()) < 0) return {};
  buffer.resize(buffer.find('\0'));
  return buffer;
}

std::vector<std::string> readStringArrayAttribute(hid_t object, const char* name) {
  QuietErrors quiet;
  if (H5Aexists(object, name) <= 0) return {};
  Handle attr(H5Aopen(object, name, H5P_DEFAULT));
  Handle space(H5Aget_space(attr.get()));
  Handle type(H5Aget_type(attr.get()));
  if (!space.valid() || H5Tget_class(type.get()) != H5T_STRING) return {};
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  if (count <= 0 || count > 64) return {};
  const auto n = static_cast<std::size_t>(count);
  std::vector<std::string> values;
  if (H5Tis_variable_str(type.get()) > 0) {
    Handle memtype(H5Tcopy(H5T_C_S1));
    H5Tset_size(memtype.get(), H5T_VARIABLE);
    std::vector<char*> text(n, nullptr);
    if (H5Aread(attr.get(), memtype.get(), text.data()) < 0) return {};
    for (char* t : text) {
      values.emplace_back(t != nullptr ? t : "");
      if (t != nullptr) H5free_memory(t);
    }
    return values;
  }
  const std::size_t width = H5Tget_size(type.get());
  Handle memtype(H5Tcopy(type.get()));
  std::vector<char> buffer(width * n + 1, '\0');
  if (H5Aread(attr.get(), memtype.get(), buffer.data()) < 0) return {};
  for (std::size_t i = 0; i < n; ++i) {
    std::string v(&buffer[i * width], width);
    values.push_back(v.substr(0, v.find('\0')));
  }
  return values;
}

void writeScalarString(hid_t parent, const char* name, const std::string& value) {
  Handle type = stringType(value.size() + 1);
  Handle space(H5Screate(H5S_SCALAR));
  Handle set(H5Dcreate2(parent, name, type.get(), space.get(), H5P_DEFAULT, datasetProps().get(),
                        H5P_DEFAULT));
  if (!set.valid()) throw Error(std::string("cannot create dataset ") + name);
  H5Dwrite(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, value.c_str());
}

std::string readScalarString(hid_t file, const std::string& object) {
  QuietErrors quiet;
  if (!exists(file, object)) return {};
  Handle set(H5Dopen2(file, object.c_str(), H5P_DEFAULT));
  Handle space(H5Dget_space(set.get()));
  if (!space.valid() || H5Sget_simple_extent_npoints(space.get()) != 1) return {};
  Handle type(H5Dget_type(set.get()));
  if (H5Tget_class(type.get()) != H5T_STRING) return {};
  Handle memtype(H5Tcopy(type.get()));
  if (H5Tis_variable_str(type.get()) > 0) {
    char* text = nullptr;
    if (H5Dread(set.get(), memtype.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &text) < 0 || !text)
      return {};
    std::string result(text);
    H5free_memory(text);
    return result;
  }
  // Read in the file's own string type (character set and padding), so that
  // no conversion can fail.
  std::string buffer(H5Tget_size(type.get()) + 1, '\0');
  if (H5Dread(set.get(), memtype.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()) < 0)
    return {};
  buffer.resize(buffer.find('\0'));
  return buffer;
}

void writeScalarDouble(hid_t parent, const char* name, double value, const char* unit) {
  Handle space(H5Screate(H5S_SCALAR));
  Handle set(H5Dcreate2(parent, name, H5T_NATIVE_DOUBLE, space.get(), H5P_DEFAULT,
                        datasetProps().get(), H5P_DEFAULT));
  if (!set.valid()) throw Error(std::string("cannot create dataset ") + name);
  H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value);
  if (unit != nullptr) writeStringAttribute(set.get(), "unit", unit);
}

void writeScalarInt64(hid_t parent, const char* name, std::int64_t value) {
  Handle space(H5Screate(H5S_SCALAR));
  Handle set(H5Dcreate2(parent, name, H5T_NATIVE_INT64, space.get(), H5P_DEFAULT,
                        datasetProps().get(), H5P_DEFAULT));
  if (!set.valid()) throw Error(std::string("cannot create dataset ") + name);
  H5Dwrite(set.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value);
}

}  // namespace shakebox::traj::h5
