// core/schedule.h: the first step at or after each target, without ever
// counting through targets one by one (issue 43, case 1).
#include <gtest/gtest.h>

#include <stdexcept>

#include "core/schedule.h"

namespace shakebox {
namespace {

TEST(Schedule, FallsOnTheFirstStepAtOrAfterEachTarget) {
  Schedule s(0.25, 0.1, 0);
  std::vector<int> steps;
  for (int k = 0; k <= 10; ++k) {
    const double t = 0.1 * k;
    if (s.due(t)) {
      steps.push_back(k);
      s.passed(t);
    }
  }
  EXPECT_EQ(steps, (std::vector<int>{0, 3, 5, 8, 10}));
}

TEST(Schedule, AnIntervalBelowTheStepFallsOnEveryStepAndStaysSmall) {
  Schedule s(1e-21, 5e-5, 0);
  int events = 0;
  for (int k = 0; k < 1000; ++k) {
    const double t = 5e-5 * k;
    ASSERT_TRUE(s.due(t)) << k;
    s.passed(t);
    ++events;
  }
  EXPECT_EQ(events, 1000);
  EXPECT_LE(s.next(), 1001);
  // Late in a long run too: 1e7 s.
  Schedule late(1e-21, 5e-5, 0);
  late.passed(1e7);
  EXPECT_GT(late.next(), 0);
  EXPECT_FALSE(late.due(1e7));
}

TEST(Schedule, AnIndexPastWhatItCanHoldIsAnErrorNotAHang) {
  Schedule s(1e-21, 0.0, 0);
  EXPECT_THROW(s.passed(1e7), std::overflow_error);
}

}  // namespace
}  // namespace shakebox
