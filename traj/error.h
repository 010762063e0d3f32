#pragma once
#include <stdexcept>

namespace shakebox::traj {

// Any problem with a trajectory file: the message names the file and, where
// one is missing or malformed, the dataset.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A write to a file that failed (a full disk, an I/O error): the file is
// left readable up to what was flushed before, but HDF5 may hold parts of it
// it can no longer write (see app's exitAfterFailedWrite).
class WriteError : public Error {
 public:
  using Error::Error;
};

}  // namespace shakebox::traj
