#include "analysis/rise_speed.h"

#include <gtest/gtest.h>

#include <cmath>

#include "analysis/intruder.h"

namespace shakebox::analysis {
namespace {

// Sampled every 10 ms: at rest at 5 cm until `wait_s`, then climbing at
// `speed` cm/s (with a wobble of 0.5 cm and period 1 s) up to 50 cm, then at
// the top until `end_s`.
IntruderResult track(double wait_s, double speed, double end_s) {
  IntruderResult r;
  for (int k = 0; 0.01 * k <= end_s + 1e-9; ++k) {
    const double t = 0.01 * k;
    double h = 5.0;
    if (t > wait_s) h = std::min(50.0, 5.0 + speed * (t - wait_s));
    if (h > 5.0 && h < 50.0) h += 0.5 * std::sin(2.0 * M_PI * t);
    r.time_s.push_back(t);
    r.height_cm.push_back(h);
  }
  r.threshold_cm = 4.0;
  analyseIntruderHeight(r, IntruderOptions{});
  return r;
}

TEST(RiseSpeed, IsTheSlopeOfTheClimbFromLeavingTheBottomToTheTop) {
  for (double speed : {0.5, 2.0, 4.5}) {
    // At the top for twice the climb: its top phase (from 90 % of the way up)
    // shows no drift, the analysis's sign that it stopped rising there.
    const double climb_s = 45.0 / speed;
    const IntruderResult r = track(30.0, speed, 30.0 + 3.0 * climb_s);
    ASSERT_TRUE(r.at_top) << speed;
    const RiseSpeed s = riseSpeed(r);
    ASSERT_TRUE(s.measured) << speed << ": " << s.why_not;
    // The wobble (0.5 cm over a climb of ~35 cm) moves the fitted slope by
    // less than 2 %; the waiting before and the rest at the top do not enter.
    EXPECT_NEAR(s.speed_cm_per_s, speed, 0.02 * speed) << speed;
    EXPECT_NEAR(s.from_s, r.waiting_time_s, 1e-12);
    EXPECT_DOUBLE_EQ(s.to_s, r.arrival_time_s);
    EXPECT_GT(s.samples, 100u);
  }
}

TEST(RiseSpeed, DoesNotDependOnTheWaitingTime) {
  const RiseSpeed early = riseSpeed(track(5.0, 2.0, 100.0));
  const RiseSpeed late = riseSpeed(track(50.0, 2.0, 140.0));
  ASSERT_TRUE(early.measured && late.measured);
  EXPECT_NEAR(early.speed_cm_per_s, late.speed_cm_per_s, 0.02);
}

TEST(RiseSpeed, ARunThatDidNotRiseGivesNoSpeed) {
  const RiseSpeed s = riseSpeed(track(200.0, 2.0, 90.0));
  EXPECT_FALSE(s.measured);
  EXPECT_NE(s.why_not.find("did not leave the bottom"), std::string::npos) << s.why_not;
}

TEST(RiseSpeed, ARunStillClimbingAtItsEndGivesNoSpeed) {
  // Leaves the bottom at 30 s and climbs at 1 cm/s; the run ends at 55 s,
  // 30 cm up: its highest point is not the surface.
  const IntruderResult r = track(30.0, 1.0, 55.0);
  ASSERT_TRUE(r.rose);
  const RiseSpeed s = riseSpeed(r);
  EXPECT_FALSE(s.measured);
  EXPECT_NE(s.why_not.find("did not reach the top"), std::string::npos) << s.why_not;
}

TEST(RiseSpeed, NoTrackGivesNoSpeed) {
  EXPECT_FALSE(riseSpeed(IntruderResult{}).measured);
}

}  // namespace
}  // namespace shakebox::analysis
