#pragma once
// Frames in the box frame: the one place that turns a trajectory's lab-frame
// positions into positions relative to the box (y above the floor line).
//
// The policy for the box offset: it is /observables/box_offset, sampled at
// every frame, matched to the frames by index and checked by time. A file
// without it, with fewer samples than frames, or with samples at other times
// is refused with an error naming the file and the dataset; a missing offset
// is never read as 0 (a box caught mid-shake would be off by up to its
// amplitude without a word).
#include <cstddef>
#include <string>
#include <vector>

#include "traj/error.h"
#include "traj/reader.h"

namespace shakebox::traj {

// The dataset that a frame's box-frame data needs is absent from the file.
class MissingData : public Error {
 public:
  using Error::Error;
};
// The dataset is there but does not match the frames (too few samples,
// samples at other times, several values per sample).
class FrameMismatch : public Error {
 public:
  using Error::Error;
};

// A one-value observable (e.g. path::kBoxOffset) at each complete frame.
// Throws MissingData naming the dataset when it is absent, FrameMismatch
// when it has several values per sample, fewer samples than frames, or
// samples at other times than the frames (and traj::Error where the file
// cannot be read).
std::vector<double> observableAtFrames(const Reader& reader, const std::string& group_path);

// The box offset at each complete frame (observableAtFrames of
// path::kBoxOffset).
std::vector<double> boxOffsets(const Reader& reader);

// One frame's positions in the box frame.
struct BoxFrame {
  std::vector<double> x_cm, y_cm;  // per particle, in file order
  double box_offset_cm = 0.0;      // subtracted from the lab-frame y
  double time_s = 0.0;
};

// Frame `frame` (< reader.frameCount()) in the box frame. Throws as
// boxOffsets, and traj::Error when the frame does not exist.
BoxFrame boxFrame(const Reader& reader, std::size_t frame);

}  // namespace shakebox::traj
