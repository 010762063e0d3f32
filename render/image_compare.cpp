#include "render/image_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "render/png_io.h"

namespace shakebox::render {

ImageDifference compareImages(const Image& actual, const Image& expected) {
  ImageDifference d;
  d.same_size =
      !actual.empty() && actual.width() == expected.width() && actual.height() == expected.height();
  if (!d.same_size) {
    d.rms = 255.0;
    d.max_channel = 255;
    return d;
  }
  d.diff = Image(expected.width(), expected.height());
  const auto& a = actual.bytes();
  const auto& e = expected.bytes();
  auto& out = d.diff.bytes();
  double sum_squares = 0.0;
  for (std::size_t p = 0; p < a.size(); p += 4) {
    int pixel_max = 0;
    for (std::size_t c = 0; c < 4; ++c) {
      const int delta = std::abs(int{a[p + c]} - int{e[p + c]});
      pixel_max = std::max(pixel_max, delta);
      sum_squares += double(delta) * double(delta);
    }
    d.max_channel = std::max(d.max_channel, pixel_max);
    if (pixel_max > 0) ++d.differing_pixels;
    const int grey = (int{e[p]} + int{e[p + 1]} + int{e[p + 2]}) / 3;
    const int light = 191 + grey / 4;  // the expected image, faded
    const int red = std::min(255, pixel_max * 4);
    out[p] = static_cast<std::uint8_t>(pixel_max > 0 ? 255 : light);
    out[p + 1] = static_cast<std::uint8_t>(pixel_max > 0 ? 255 - red : light);
    out[p + 2] = static_cast<std::uint8_t>(pixel_max > 0 ? 255 - red : light);
    out[p + 3] = 255;
  }
  d.rms = std::sqrt(sum_squares / double(a.size()));
  return d;
}

bool withinTolerance(const ImageDifference& difference, const Tolerance& tolerance) {
  return difference.same_size && difference.rms <= tolerance.max_rms &&
         difference.max_channel <= tolerance.max_channel;
}

GoldenCheck checkAgainstGolden(const Image& actual, const std::string& golden_path,
                               const std::string& failure_dir, const Tolerance& tolerance,
                               bool update) {
  namespace fs = std::filesystem;
  GoldenCheck check;
  if (update) {
    fs::create_directories(fs::path(golden_path).parent_path());
    writePng(golden_path, actual, {{"Title", "golden image"}, {"Software", softwareString()}});
    check.passed = true;
    check.message = "updated golden " + golden_path;
    return check;
  }
  std::ostringstream msg;
  if (!fs::exists(golden_path)) {
    msg << "golden " << golden_path << " does not exist";
  } else {
    const Image expected = readPng(golden_path).image;
    const ImageDifference d = compareImages(actual, expected);
    if (!d.same_size) {
      msg << "size " << actual.width() << "x" << actual.height() << " differs from golden "
          << expected.width() << "x" << expected.height();
    } else {
      check.passed = withinTolerance(d, tolerance);
      msg << "rms " << d.rms << " (tolerance " << tolerance.max_rms << "), max channel "
          << d.max_channel << " (tolerance " << tolerance.max_channel << "), " << d.differing_pixels
          << " pixels differ";
      if (!check.passed) {
        fs::create_directories(failure_dir);
        const std::string stem = fs::path(golden_path).stem().string();
        const std::string diff_path = (fs::path(failure_dir) / (stem + ".diff.png")).string();
        writePng(diff_path, d.diff, {{"Title", "difference to " + golden_path}});
        msg << "; diff image " << diff_path;
      }
    }
  }
  if (!check.passed) {
    fs::create_directories(failure_dir);
    const std::string stem = fs::path(golden_path).stem().string();
    const std::string actual_path = (fs::path(failure_dir) / (stem + ".actual.png")).string();
    writePng(actual_path, actual, {{"Title", "actual image for " + golden_path}});
    msg << "; actual image " << actual_path;
  }
  check.message = msg.str();
  return check;
}

}  // namespace shakebox::render
