#pragma once
// Compares decoded pixels (never PNG bytes) against a reference, for golden
// image tests here and in figures/.
#include <cstddef>
#include <string>

#include "render/image.h"

namespace shakebox::render {

struct ImageDifference {
  bool same_size = false;
  double rms = 0.0;     // root mean square over all RGBA channels, in 8-bit levels
  int max_channel = 0;  // largest absolute difference of one channel, 0..255
  std::size_t differing_pixels = 0;
  Image diff;  // expected faded to light grey, differing pixels in red
};

// Sizes that differ give same_size = false, rms = max_channel = 255.
ImageDifference compareImages(const Image& actual, const Image& expected);

struct Tolerance {
  double max_rms = 0.0;
  int max_channel = 0;
};

struct GoldenCheck {
  bool passed = false;
  std::string message;  // the numbers, the tolerance and where the failure images are
};

// Decodes `golden_path` and compares. On failure writes <name>.actual.png and
// <name>.diff.png into `failure_dir` (name = the golden's file name without
// .png) and says so in the message. With `update`, (re)writes the golden from
// `actual` and passes.
GoldenCheck checkAgainstGolden(const Image& actual, const std::string& golden_path,
                               const std::string& failure_dir, const Tolerance& tolerance,
                               bool update);

}  // namespace shakebox::render
