// The contact pressure around the intruder (figures/stress_ring.h) on
// hand-made fields: a ring that follows the intruder's track, its halves,
// and the report's paragraph.
#include "figures/stress_ring.h"

#include <gtest/gtest.h>

#include <cmath>

namespace shakebox::figures {
namespace {

constexpr double kBase = 100.0;  // dyn/cm everywhere in the run without intruder

// The intruder's centre at strobe frame k: it drifts right by 0.5 cm a frame.
double centreX(std::size_t k) {
  return 8.0 + 0.5 * static_cast<double>(k);
}
constexpr double kCentreY = 10.0;

// A 20 × 20 cm grid of 1 cm cells, `frames` strobe frames, isotropic contact
// stress: kBase, or `lower_ring` in the cells of the ring's lower half around
// the frame's centre (with `track`), each frame scaled by 1 + 0.01 k.
RunResult run(const std::string& recipe, std::size_t frames, bool track, double lower_ring,
              std::uint64_t seed = 1) {
  RunResult r;
  r.recipe = recipe;
  r.seed = seed;
  r.ok = true;
  analysis::ContinuumFields& f = r.results.fields;
  r.results.has_fields = true;
  f.has_contacts = true;
  f.cell_cm = 1.0;
  for (int i = 0; i < 20; ++i) {
    f.x_cm.push_back(0.5 + i);
    f.y_cm.push_back(0.5 + i);
  }
  const std::size_t cells = f.nx() * f.ny();
  for (std::size_t k = 0; k < frames; ++k) {
    f.frame.push_back(static_cast<std::int64_t>(8 * k));
    f.frame_time_s.push_back(0.4 * static_cast<double>(k));
    const double scale = 1.0 + 0.01 * static_cast<double>(k);
    for (std::size_t c = 0; c < cells; ++c) {
      const double x = f.x_cm[c % f.nx()], y = f.y_cm[c / f.nx()];
      const double d = std::hypot(x - centreX(k), y - kCentreY);
      const bool lower = track && d >= 4.5 && d <= 8.0 && y < kCentreY;
      const double p = scale * (lower ? lower_ring : kBase);
      for (double v : {p, 0.0, 0.0, p}) f.frame_contact_stress_dyn_per_cm.push_back(v);
    }
    if (track) {
      r.results.has_intruder = true;
      r.results.intruder.time_s.push_back(f.frame_time_s.back());
      r.results.intruder.x_cm.push_back(centreX(k));
      r.results.intruder.height_cm.push_back(kCentreY);
    }
  }
  return r;
}

Study study(std::size_t frames, double lower_ring) {
  Study s;
  s.runs.push_back(run("window_f2.8_r4.0", frames, true, lower_ring));
  s.runs.push_back(run("window_f2.8_none", frames, false, kBase));
  return s;
}

TEST(RingPressure, FollowsTheIntrudersTrackHalfByHalf) {
  const RingPressure r = ringPressure(study(10, 2.0 * kBase), 2.8);
  ASSERT_TRUE(r.measured) << r.why_not;
  EXPECT_EQ(r.seeds, 1u);
  EXPECT_EQ(r.frames, 10u);
  // Only a ring centred frame by frame on the track sees the doubled lower
  // half in every frame, and none of it in the upper half.
  EXPECT_NEAR(r.excess_percent[1], 100.0, 1e-9);
  EXPECT_NEAR(r.excess_percent[2], 0.0, 1e-9);
  EXPECT_GT(r.excess_percent[0], 30.0);
  EXPECT_LT(r.excess_percent[0], 70.0);
  EXPECT_NEAR(r.without_dyn_per_cm[0], 104.5, 1e-9);  // kBase × the frames' mean scale
  EXPECT_GT(r.without_err[0], 0.0);                   // the frames differ
  // Both runs change together frame by frame: paired in time, the excess
  // has no error, though each run's mean has one.
  EXPECT_GT(r.with_err[1], 0.0);
  EXPECT_NEAR(r.excess_err[1], 0.0, 1e-9);
  EXPECT_EQ(r.excess_seed_err[1], 0.0);  // one seed
}

TEST(RingPressure, SeedsAverageAndTheirSpreadBoundsTheError) {
  Study s = study(10, 2.0 * kBase);                                     // seed 1: +100 %
  s.runs.push_back(run("window_f2.8_r4.0", 10, true, 1.5 * kBase, 2));  // seed 2: +50 %
  s.runs.push_back(run("window_f2.8_none", 10, false, kBase, 2));
  const RingPressure r = ringPressure(s, 2.8);
  ASSERT_TRUE(r.measured) << r.why_not;
  EXPECT_EQ(r.seeds, 2u);
  EXPECT_NEAR(r.excess_percent[1], 75.0, 1e-9);
  EXPECT_NEAR(r.excess_seed_err[1], 25.0, 1e-9);  // sd 35.36 / sqrt(2)
  EXPECT_NEAR(r.excessError(1), 25.0, 1e-9);
}

TEST(RingPressure, OneFrameGivesNoBlocksAndIsNotMeasured) {
  const RingPressure r = ringPressure(study(1, 2.0 * kBase), 2.8);
  EXPECT_FALSE(r.measured);
  EXPECT_NE(r.why_not.find("too few strobe frames"), std::string::npos) << r.why_not;
  EXPECT_FALSE(ringPressure(study(10, kBase), 2.6).measured);  // no 2.6 Hz runs
}

TEST(RingPressure, DiscussionSaysOneRunAndSetsItAgainstThePaper) {
  const std::string md = ringPressureDiscussion(study(10, 2.0 * kBase));
  EXPECT_NE(md.find("| 2.8 | lower half |"), std::string::npos) << md;
  EXPECT_NE(md.find("one run"), std::string::npos) << md;
  EXPECT_NE(md.find("2.6 Hz: not measured"), std::string::npos) << md;
  EXPECT_NE(md.find("larger in the lower half"), std::string::npos) << md;
  // Without the 2.6 Hz runs, the three-point comparison is not made.
  EXPECT_EQ(md.find("Against the paper"), std::string::npos) << md;
}

}  // namespace
}  // namespace shakebox::figures
