#include "traj/box_frame.h"

#include <algorithm>
#include <cmath>

#include "traj/layout.h"

namespace shakebox::traj {

namespace {

bool sameTime(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a));
}

}  // namespace

std::vector<double> observableAtFrames(const Reader& reader, const std::string& group) {
  if (!reader.has(group))
    throw MissingData(reader.path() + ": missing dataset " + group + "/value");
  const Series s = reader.observable(group);
  const std::size_t frames = reader.frameCount();
  if (s.width != 1)
    throw FrameMismatch(reader.path() + ": " + group + " has " + std::to_string(s.width) +
                        " values per sample, expected 1");
  if (s.size() < frames)
    throw FrameMismatch(reader.path() + ": " + group + " has " + std::to_string(s.size()) +
                        " samples for " + std::to_string(frames) + " frames");
  const auto& t = reader.frameTime_s();
  for (std::size_t f = 0; f < frames; ++f)
    if (!sameTime(s.time_s[f], t[f]))
      throw FrameMismatch(reader.path() + ": " + group + " sample " + std::to_string(f) +
                          " is at t = " + std::to_string(s.time_s[f]) + " s, frame " +
                          std::to_string(f) + " at " + std::to_string(t[f]) + " s");
  return {s.value.begin(), s.value.begin() + static_cast<long>(frames)};
}

std::vector<double> boxOffsets(const Reader& reader) {
  return observableAtFrames(reader, path::kBoxOffset);
}

BoxFrame boxFrame(const Reader& reader, std::size_t frame) {
  if (frame >= reader.frameCount())
    throw Error(reader.path() + ": frame " + std::to_string(frame) + " of " +
                std::to_string(reader.frameCount()) + " complete frames");
  BoxFrame f;
  f.box_offset_cm = boxOffsets(reader)[frame];
  f.time_s = reader.frameTime_s()[frame];
  std::vector<double> xy;
  reader.position_cm(frame, xy);
  const std::size_t n = reader.particleCount();
  f.x_cm.resize(n);
  f.y_cm.resize(n);
  for (std::size_t p = 0; p < n; ++p) {
    f.x_cm[p] = xy[2 * p];
    f.y_cm[p] = xy[2 * p + 1] - f.box_offset_cm;
  }
  return f;
}

}  // namespace shakebox::traj
