#include "lammps/frame_steps.h"

#include <cmath>

#include "core/drive.h"
#include "core/run.h"

namespace shakebox::lammps {

namespace {

// The same decision as core/run.cpp's Schedule: a target counts as reached
// within a relative 1e-12, and after an event the next target is the first
// one still ahead (a fast drive never owes several frames at one step).
struct Targets {
  double interval = 0.0;
  std::int64_t next = 0;
  bool due(double value) const {
    return value >= static_cast<double>(next) * interval * (1.0 - 1e-12) - 1e-12;
  }
  void passed(double value) {
    const double estimate = std::floor((value + 1e-12) / (interval * (1.0 - 1e-12)));
    if (std::isfinite(estimate) && estimate - 1.0 > static_cast<double>(next + 1))
      next = static_cast<std::int64_t>(estimate) - 1;
    else
      ++next;
    while (due(value)) ++next;
  }
};

bool driven(const Config& c) {
  return c.box.amplitude_cm > 0.0;
}

}  // namespace

std::int64_t shakeSteps(const Config& c) {
  return static_cast<std::int64_t>(std::llround(c.run.duration_s / c.run.dt_s));
}

std::vector<std::int64_t> frameSteps(const Config& c) {
  const Drive drive(driveSpec(c));
  Targets targets{driven(c) ? 2.0 * M_PI / c.output.frames_per_period : c.output.frame_interval_s,
                  0};
  std::vector<std::int64_t> steps;
  const std::int64_t last = shakeSteps(c);
  for (std::int64_t s = 0; s <= last; ++s) {
    const double t = static_cast<double>(s) * c.run.dt_s;
    const double value = driven(c) ? drive.phase_rad(t) : t;
    if (!targets.due(value)) continue;
    steps.push_back(s);
    targets.passed(value);
  }
  return steps;
}

std::vector<std::int64_t> strobeSteps(const Config& c) {
  const std::vector<std::int64_t> frames = frameSteps(c);
  if (!driven(c)) return frames;
  std::vector<std::int64_t> strobes;
  const auto every = static_cast<std::size_t>(c.output.frames_per_period);
  for (std::size_t k = 0; k < frames.size(); k += every) strobes.push_back(frames[k]);
  return strobes;
}

}  // namespace shakebox::lammps
