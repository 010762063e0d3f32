#pragma once
#include <stdexcept>

namespace shakebox::analysis {

// Any problem in an analysis: bad options, a trajectory missing what a
// requested measurement needs, an unreadable analysis file. The message names
// the file, the dataset or the option, and the value.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace shakebox::analysis

namespace shakebox::analysis {

// The trajectory lacks what a measurement needs (a dataset, an intruder, a
// full period). `shakebox analyze` turns it into a note and skips the
// measurement, unless the user asked for that measurement explicitly.
class MissingInput : public Error {
 public:
  using Error::Error;
};

}  // namespace shakebox::analysis
