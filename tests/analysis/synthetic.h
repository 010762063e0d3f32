#pragma once
// Builders of synthetic strobe series whose measurements are known by hand.
#include <cstdint>
#include <vector>

#include "analysis/strobe.h"
#include "traj/layout.h"

namespace shakebox::analysis::testing {

inline constexpr std::int32_t kGrain = static_cast<std::int32_t>(traj::Species::Grain);
inline constexpr std::int32_t kIntruder = static_cast<std::int32_t>(traj::Species::Intruder);
inline constexpr std::int32_t kWall = static_cast<std::int32_t>(traj::Species::Wall);

// A series of `strobes` frames, `period_s` apart, for particles of the given
// species (radius 1 cm), every position at the origin until the test sets it.
inline StrobeSeries emptySeries(double width_cm, std::size_t strobes,
                                const std::vector<std::int32_t>& species, double period_s = 0.5) {
  StrobeSeries s;
  s.box_width_cm = width_cm;
  s.species = species;
  s.radius_cm.assign(species.size(), 1.0);
  for (std::size_t k = 0; k < strobes; ++k) {
    s.time_s.push_back(static_cast<double>(k) * period_s);
    s.position_cm.emplace_back(2 * species.size(), 0.0);
  }
  return s;
}

inline void place(StrobeSeries& s, std::size_t strobe, std::size_t particle, double x, double y) {
  s.position_cm[strobe][2 * particle] = x;
  s.position_cm[strobe][2 * particle + 1] = y;
}

// The window covering every period of the series.
inline Window wholeWindow(const StrobeSeries& s) {
  Window w;
  w.first_period = 0;
  w.periods = s.periods();
  w.periods_available = s.periods();
  w.begin_s = s.time_s.front();
  w.end_s = s.time_s.back();
  return w;
}

// A deterministic uniform number in [-1, 1) (64-bit LCG, Knuth's MMIX constants).
class Noise {
 public:
  explicit Noise(std::uint64_t seed) : state_(seed) {}
  double next() {
    state_ = state_ * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state_ >> 11) / 4503599627370496.0 - 1.0;
  }

 private:
  std::uint64_t state_;
};

}  // namespace shakebox::analysis::testing
