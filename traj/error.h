#pragma once
#include <stdexcept>

namespace shakebox::traj {

// Any problem with a trajectory file: the message names the file and, where
// one is missing or malformed, the dataset.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace shakebox::traj
