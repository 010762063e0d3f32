#pragma once
#include <stdexcept>

namespace shakebox::lammps {

// Bad input (a file that is not what it should be, a config LAMMPS cannot
// express); the message names the file or key and is ready to print.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace shakebox::lammps
