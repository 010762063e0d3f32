#pragma once
// The writer's side of /connectivity/contacts (traj/layout.h): the rows of
// every frame appended to flat datasets, then the frame's count, time and
// step, so that a reader that counts frames by their step never counts one
// whose rows are missing. Internal to the traj target (traj/writer.cpp).
#include <cstdint>
#include <string>
#include <vector>

#include "traj/contacts.h"
#include "traj/hdf5_util.h"

namespace shakebox::traj {

class ContactSeries {
 public:
  ContactSeries() = default;
  // Creates the group and its datasets in `file`. Throws traj::Error.
  ContactSeries(hid_t file, const std::string& file_path);
  // Throws traj::Error when the rows' arrays disagree in length or a write fails.
  void append(std::int64_t step, double time_s, const ContactRows& rows);

 private:
  h5::Handle create(const char* name, hid_t type, hsize_t width, hsize_t chunk_rows,
                    const char* unit);
  void extendAndWrite(const h5::Handle& set, hid_t type, hsize_t first, hsize_t rows, hsize_t width,
                      const void* data);

  h5::Handle group_, count_group_, step_, time_, count_;
  h5::Handle pair_, normal_, shear_, branch_, overlap_;
  std::string file_path_;
  hsize_t frames_ = 0, rows_ = 0;
};

}  // namespace shakebox::traj
