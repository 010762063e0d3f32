#pragma once
#include <stdexcept>

namespace shakebox::files {

// A path that must not be used as asked: an output that is one of the
// inputs, a file another shakebox process is writing, an input that is not
// a regular file or is too large. The message names the paths; commands
// exit with 2 (bad input).
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The stop flag (SIGINT/SIGTERM) was seen while an input was being read.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace shakebox::files
