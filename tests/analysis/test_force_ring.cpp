#include "analysis/force_ring.h"

#include <gtest/gtest.h>

#include <cmath>

#include "analysis/error.h"
#include "tests/analysis/synthetic.h"

namespace shakebox::analysis {
namespace {

using testing::kGrain;
using testing::kIntruder;
using testing::kWall;

// Centre (10, 10). In the ring: grain A at distance 5 below (|F| = 5), grain
// B at 6 above (|F| = 2), grain C at 7 level with the centre (counts as upper,
// |F| = 10), grain D exactly on the inner edge 4.5 (below, |F| = 1) and E on
// the outer edge 8 (above, |F| = 4). Outside: F at 4 (inner hole), G at 9;
// the intruder and a wall particle in the ring never count.
struct Frame {
  std::vector<double> position, velocity, force;
  std::vector<std::int32_t> species;
  void add(std::int32_t s, double x, double y, double fx, double fy, double vx, double vy) {
    species.push_back(s);
    position.insert(position.end(), {x, y});
    force.insert(force.end(), {fx, fy});
    velocity.insert(velocity.end(), {vx, vy});
  }
};

Frame handFrame() {
  Frame f;
  f.add(kGrain, 10.0, 5.0, 3.0, 4.0, 0.0, 3.0);      // A lower, 5
  f.add(kGrain, 10.0, 16.0, 0.0, 2.0, 1.0, 0.0);     // B upper, 2
  f.add(kGrain, 17.0, 10.0, 6.0, 8.0, 3.0, 0.0);     // C upper, 10
  f.add(kGrain, 10.0, 5.5, 1.0, 0.0, 0.0, 3.0);      // D lower, 1, on the inner edge
  f.add(kGrain, 10.0, 18.0, 0.0, -4.0, 2.0, 0.0);    // E upper, 4, on the outer edge
  f.add(kGrain, 10.0, 14.0, 100.0, 0.0, 50.0, 0.0);  // inside 4.5
  f.add(kGrain, 1.0, 10.0, 100.0, 0.0, 50.0, 0.0);   // beyond 8
  f.add(kIntruder, 10.0, 10.0, 100.0, 0.0, 50.0, 0.0);
  f.add(kWall, 16.0, 10.0, 100.0, 0.0, 50.0, 0.0);
  return f;
}

TEST(ForceRing, SyntheticFrameGivesHandValueAndLowerUpperSplit) {
  const Frame f = handFrame();
  const RingSample s =
      ringSample(1.5, f.position, f.velocity, f.force, f.species, 10.0, 10.0, RingOptions{});
  EXPECT_EQ(s.whole.grains, 5u);
  EXPECT_EQ(s.lower.grains, 2u);
  EXPECT_EQ(s.upper.grains, 3u);
  EXPECT_DOUBLE_EQ(s.whole.mean_force_dyn, (5.0 + 2.0 + 10.0 + 1.0 + 4.0) / 5.0);
  EXPECT_DOUBLE_EQ(s.lower.mean_force_dyn, 3.0);
  EXPECT_DOUBLE_EQ(s.upper.mean_force_dyn, 16.0 / 3.0);
  // Lower: both grains move at (0, 3): no spread. Upper: vx = 1, 3, 2, mean 2:
  // <|v - v̄|²> = (1 + 1 + 0) / 3.
  EXPECT_NEAR(s.lower.temperature_cm2_per_s2, 0.0, 1e-12);
  EXPECT_NEAR(s.upper.temperature_cm2_per_s2, 2.0 / 3.0, 1e-12);
  // Whole: v = (0,3), (1,0), (3,0), (0,3), (2,0); mean (1.2, 1.2).
  double t = 0.0;
  for (auto [vx, vy] : {std::pair{0.0, 3.0}, {1.0, 0.0}, {3.0, 0.0}, {0.0, 3.0}, {2.0, 0.0}}) {
    t += (vx - 1.2) * (vx - 1.2) + (vy - 1.2) * (vy - 1.2);
  }
  EXPECT_NEAR(s.whole.temperature_cm2_per_s2, t / 5.0, 1e-12);
}

TEST(ForceRing, TimeAverageWeighsFramesEquallyWithBlockErrors) {
  std::vector<RingSample> samples;
  for (int k = 0; k < 10; ++k) {
    RingSample s;
    s.time_s = k;
    s.whole = {3, k < 5 ? 10.0 : 20.0, 4.0};
    s.lower = {1, 6.0, 0.0};
    s.upper = {0, 0.0, 0.0};  // empty: frames without grains there are left out
    samples.push_back(s);
  }
  RingOptions options;
  options.blocks = 2;
  const ForceRingResult r = summariseRing(samples, options);
  EXPECT_DOUBLE_EQ(r.whole.mean_force_dyn, 15.0);
  // Two blocks, means 10 and 20: stderr = sqrt(50 / 2) = 5.
  EXPECT_NEAR(r.whole.mean_force_stderr_dyn, 5.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.whole.mean_grains, 3.0);
  EXPECT_DOUBLE_EQ(r.lower.mean_force_dyn, 6.0);
  EXPECT_EQ(r.upper.frames, 0u);
  EXPECT_EQ(r.time_s.size(), 10u);
  EXPECT_DOUBLE_EQ(r.mean_force_dyn[7], 20.0);
}

TEST(ForceRing, PairedExcessIsRightOnAConstructedPair) {
  // With the intruder: whole 11.5, lower 12.5, upper 10.5 dyn; without: 10 dyn everywhere.
  auto run = [](double whole, double lower, double upper, double spread) {
    std::vector<RingSample> samples;
    for (int k = 0; k < 10; ++k) {
      const double d = (k % 2 == 0 ? -spread : spread) * (k < 5 ? 1.0 : 3.0);
      RingSample s;
      s.whole = {20, whole + d, 100.0};
      s.lower = {10, lower + d, 100.0};
      s.upper = {10, upper + d, 100.0};
      samples.push_back(s);
    }
    return samples;
  };
  RingOptions options;
  options.blocks = 5;
  ForceRingResult with = summariseRing(run(11.5, 12.5, 10.5, 0.0), options);
  addPair(with, run(10.0, 10.0, 10.0, 0.0), "pair.h5");
  ASSERT_TRUE(with.has_pair);
  EXPECT_NEAR(with.excess_whole.force_percent, 15.0, 1e-12);
  EXPECT_NEAR(with.excess_lower.force_percent, 25.0, 1e-12);
  EXPECT_NEAR(with.excess_upper.force_percent, 5.0, 1e-12);
  EXPECT_NEAR(with.excess_whole.force_stderr_percent, 0.0, 1e-12);
  EXPECT_NEAR(with.excess_whole.temperature_percent, 0.0, 1e-12);

  // With scatter the error propagates: σ = 100 (w/o) sqrt((σw/w)² + (σo/o)²).
  ForceRingResult noisy = summariseRing(run(11.5, 12.5, 10.5, 0.5), RingOptions{});
  addPair(noisy, run(10.0, 10.0, 10.0, 0.2), "pair.h5");
  const RingValues& w = noisy.whole;
  const RingValues& o = noisy.pair_whole;
  ASSERT_GT(w.mean_force_stderr_dyn, 0.0);
  ASSERT_GT(o.mean_force_stderr_dyn, 0.0);
  const double ratio = w.mean_force_dyn / o.mean_force_dyn;
  EXPECT_NEAR(noisy.excess_whole.force_percent, 100.0 * (ratio - 1.0), 1e-12);
  EXPECT_NEAR(noisy.excess_whole.force_stderr_percent,
              100.0 * ratio *
                  std::hypot(w.mean_force_stderr_dyn / w.mean_force_dyn,
                             o.mean_force_stderr_dyn / o.mean_force_dyn),
              1e-12);
}

TEST(ForceRing, ZeroReferenceGivesNoExcessRatherThanDivisionByZero) {
  RingValues with, without;
  with.mean_force_dyn = 5.0;
  const RingExcess e = relativeExcess(with, without);
  EXPECT_EQ(e.force_percent, 0.0);
  EXPECT_TRUE(std::isfinite(e.force_stderr_percent));
}

TEST(ForceRing, RejectsMismatchedArraysAndEmptyRing) {
  const Frame f = handFrame();
  std::vector<double> short_force(4, 0.0);
  EXPECT_THROW(
      ringSample(0.0, f.position, f.velocity, short_force, f.species, 10, 10, RingOptions{}),
      Error);
  RingOptions bad;
  bad.inner_cm = 8.0;
  bad.outer_cm = 4.5;
  EXPECT_THROW(ringSample(0.0, f.position, f.velocity, f.force, f.species, 10, 10, bad), Error);
}

}  // namespace
}  // namespace shakebox::analysis
