#include "render/ticks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "tests/render/fixtures.h"

namespace shakebox::render {
namespace {

using V = std::vector<double>;

TEST(NiceTicks, UnitRangeStepsByFifths) {
  // 0.1 would give 11 ticks (> 7), so 0.2 it is.
  EXPECT_EQ(niceTicks(0.0, 1.0).values, (V{0.0, 0.2, 0.4, 0.6, 0.8, 1.0}));
}

TEST(NiceTicks, DecimalTicksEqualTheirLiterals) {
  // 3 × 0.05 computed naively is 0.15000000000000002; the ticks must be the literals.
  EXPECT_EQ(niceTicks(0.0, 0.3).values, (V{0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3}));
  EXPECT_EQ(niceTicks(2.55, 3.05).values, (V{2.6, 2.7, 2.8, 2.9, 3.0}));
}

TEST(NiceTicks, RangeAcrossZero) {
  EXPECT_EQ(niceTicks(-2.5, 7.5).values, (V{-2.0, 0.0, 2.0, 4.0, 6.0}));
  EXPECT_EQ(niceTicks(-0.6, 0.4).values, (V{-0.6, -0.4, -0.2, 0.0, 0.2, 0.4}));
}

TEST(NiceTicks, HeightOfAPacking) {
  const TickSet t = niceTicks(0.0, 55.0);
  EXPECT_EQ(t.values, (V{0.0, 10.0, 20.0, 30.0, 40.0, 50.0}));
  EXPECT_EQ(t.mantissa, 1);
  EXPECT_EQ(t.exponent, 1);
}

TEST(NiceTicks, StepIsTheSmallestOneTwoFiveThatFits) {
  testing::Lcg rng(7);
  for (int trial = 0; trial < 500; ++trial) {
    const double lo = (rng.uniform() - 0.5) * std::pow(10.0, 6.0 * rng.uniform() - 3.0);
    const double hi = lo + std::pow(10.0, 8.0 * rng.uniform() - 4.0);
    const int max_ticks = 3 + int(rng.uniform() * 8.0);
    const TickSet t = niceTicks(lo, hi, max_ticks);
    ASSERT_LE(int(t.values.size()), max_ticks) << lo << " " << hi;
    ASSERT_GE(t.values.size(), 1u) << lo << " " << hi;
    ASSERT_TRUE(t.mantissa == 1 || t.mantissa == 2 || t.mantissa == 5);
    for (const double v : t.values) {
      ASSERT_GE(v, lo - 1e-9 * (hi - lo));
      ASSERT_LE(v, hi + 1e-9 * (hi - lo));
    }
    // The next smaller 1-2-5 step would give too many ticks.
    const int m = t.mantissa == 1 ? 5 : t.mantissa == 2 ? 1 : 2;
    const int e = t.mantissa == 1 ? t.exponent - 1 : t.exponent;
    const double smaller = m * std::pow(10.0, e);
    const double count = std::floor(hi / smaller + 1e-9) - std::ceil(lo / smaller - 1e-9) + 1;
    ASSERT_GT(count, max_ticks) << lo << " " << hi << " step " << t.step();
  }
}

TEST(NiceTicks, EmptyOrNonFiniteRangeThrowsNamingIt) {
  try {
    niceTicks(2.0, 2.0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("[2, 2]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(niceTicks(3.0, 1.0), std::invalid_argument);
  EXPECT_THROW(niceTicks(0.0, NAN), std::invalid_argument);
  EXPECT_THROW(niceTicks(-INFINITY, 1.0), std::invalid_argument);
  EXPECT_THROW(niceTicks(0.0, 1.0, 1), std::invalid_argument);
}

TEST(NiceRange, WidensOutwardToTicks) {
  EXPECT_EQ(niceRange(0.13, 0.87), std::make_pair(0.1, 0.9));
  EXPECT_EQ(niceRange(0.0, 55.0), std::make_pair(0.0, 60.0));
  EXPECT_EQ(niceRange(-0.05, 1.55), std::make_pair(-0.5, 2.0));
  const auto [lo, hi] = niceRange(3.0, 3.0);  // zero width: widened around the value
  EXPECT_LT(lo, 3.0);
  EXPECT_GT(hi, 3.0);
}

TEST(FormatTick, DecimalsFollowTheStep) {
  const TickSet tenths = niceTicks(0.0, 0.6);
  EXPECT_EQ(formatTick(0.2, tenths), "0.2");
  EXPECT_EQ(formatTick(0.0, tenths), "0.0");
  const TickSet twentieths = niceTicks(0.0, 0.3);
  EXPECT_EQ(formatTick(0.1, twentieths), "0.10");
  EXPECT_EQ(formatTick(10.0, niceTicks(0.0, 55.0)), "10");
}

TEST(FormatTick, NegativeNumbersUseTheMinusSignAndZeroHasNone) {
  const TickSet t = niceTicks(-1.0, 1.0);
  EXPECT_EQ(formatTick(-0.5, t), "\u22120.5");
  EXPECT_EQ(formatTick(-0.0, t), "0.0");
  EXPECT_EQ(formatTick(-1e-17, t), "0.0");
}

TEST(FormatTick, LargeValuesAreScaled) {
  const TickSet t = niceTicks(0.0, 3e6);
  EXPECT_EQ(t.scale_exponent, 6);
  EXPECT_EQ(formatTick(2e6, t), "2.0");
}

TEST(NiceFloor, LargestOneTwoFiveNotAbove) {
  EXPECT_EQ(niceFloor(0.37), 0.2);
  EXPECT_EQ(niceFloor(7.0), 5.0);
  EXPECT_EQ(niceFloor(1.0), 1.0);
  EXPECT_EQ(niceFloor(10.0), 10.0);
  EXPECT_EQ(niceFloor(0.999), 0.5);
  EXPECT_EQ(niceFloor(2.5e-3), 0.002);
  EXPECT_THROW(niceFloor(0.0), std::invalid_argument);
  EXPECT_THROW(niceFloor(NAN), std::invalid_argument);
}

}  // namespace
}  // namespace shakebox::render
