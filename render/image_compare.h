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

// The tolerance of our own goldens (tests/render, tests/figures) and the
// default of `shakebox compare` (8-bit levels of decoded pixels). The same
// renderer draws the same bytes on every run, so a difference comes from
// another Mesa/LLVM/FreeType build: shader rounding on another SIMD width
// moves coverage by a level or two; another rasteriser or FreeType version
// flips single edge samples (16 levels at 4x supersampling) along glyph and
// disk edges. Such changes stay far below an RMS of 1 level over the image
// and below 128 in any channel (measured: Mesa's softpipe against llvmpipe
// differs by RMS 0.04-0.05 and at most 12 levels). A real regression -- a
// missing tick label, a disk or frame moved by one pixel, a wrong colour --
// gives an RMS of several levels or a channel off by more than half the range.
inline constexpr Tolerance kDefaultTolerance{1.0, 128};

// Same size, RMS and largest channel difference within the tolerance.
bool withinTolerance(const ImageDifference& difference, const Tolerance& tolerance);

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
