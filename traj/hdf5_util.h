#pragma once
// Small RAII helpers over the HDF5 C API, for the traj target and the
// analysis files' writer (analysis/h5.h).
#include <hdf5.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace shakebox::traj::h5 {

// Owns one HDF5 identifier and closes it with the right H5*close.
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  ~Handle() { reset(); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept : id_(other.id_) { other.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = other.id_;
      other.id_ = H5I_INVALID_HID;
    }
    return *this;
  }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset();
  // Gives up ownership without closing (after an explicit H5*close).
  hid_t release() {
    hid_t id = id_;
    id_ = H5I_INVALID_HID;
    return id;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

// Throws traj::Error("<file>: <what>") when id < 0.
hid_t check(hid_t id, const std::string& file, const std::string& what);
void check(herr_t status, const std::string& file, const std::string& what);

// Silences HDF5's own error printing for the lifetime of the object; our
// messages say what went wrong instead.
class QuietErrors {
 public:
  QuietErrors();
  ~QuietErrors();
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// True when every link on the path exists; with `accept_hard_link`, also
// only when it accepts each hard link's target address on the way (parent
// first).
bool exists(hid_t file, const std::string& path,
            const std::function<bool(haddr_t)>& accept_hard_link = {});

// Creation properties without modification times, so that the same run
// writes the same bytes.
Handle datasetProps();
Handle groupProps();
Handle fileProps();
Handle createGroup(hid_t parent, const char* name);

// Strings as H5MD writes them: variable length, ASCII (UTF-8 when the text
// is not ASCII), scalar or [n].
void writeStringAttribute(hid_t object, const char* name, const std::string& value);
void writeStringArrayAttribute(hid_t object, const char* name,
                               const std::vector<std::string>& values);
void writeIntArrayAttribute(hid_t object, const char* name, const std::vector<int>& values);
void writeIntAttribute(hid_t object, const char* name, int value);
// One string; "" when absent, not a string, or not exactly one value.
std::string readStringAttribute(hid_t object, const char* name);
// An HDF5 enumeration over the 32-bit integer `base`: names[k] is value k.
// HDF5 converts it to integers on reading, not from them on writing: write
// with the enumeration itself as the memory type.
Handle enumType(hid_t base, const std::vector<std::string>& names);

// All strings of a string attribute (fixed or variable length, at most 64);
// empty when absent or not strings.
std::vector<std::string> readStringArrayAttribute(hid_t object, const char* name);

void writeScalarString(hid_t parent, const char* name, const std::string& value);
// A scalar string dataset (fixed or variable length); "" when absent, not a
// string, or not exactly one value.
std::string readScalarString(hid_t file, const std::string& object);
void writeScalarDouble(hid_t parent, const char* name, double value, const char* unit);
void writeScalarInt64(hid_t parent, const char* name, std::int64_t value);

}  // namespace shakebox::traj::h5
