#include "analysis/stats.h"

#include <gtest/gtest.h>

#include <cmath>

#include "analysis/error.h"
#include "analysis/strobe.h"
#include "tests/analysis/synthetic.h"

namespace shakebox::analysis {
namespace {

TEST(Stats, BlockStandardErrorMatchesHandValue) {
  // Blocks of 2: means 1, 2, 3, 4 -> mean 2.5, var 5/3, stderr sqrt(5/3/4).
  const std::vector<double> x = {0, 2, 1, 3, 2, 4, 3, 5};
  const BlockEstimate b = blockEstimate(x, 4);
  ASSERT_TRUE(b.ok);
  EXPECT_EQ(b.blocks, 4u);
  EXPECT_DOUBLE_EQ(b.mean, 2.5);
  EXPECT_NEAR(b.standard_error, std::sqrt(5.0 / 3.0 / 4.0), 1e-12);
}

TEST(Stats, OneBlockHasNoError) {
  const std::vector<double> x = {1.0};
  const BlockEstimate b = blockEstimate(x, 5);
  EXPECT_FALSE(b.ok);
  EXPECT_EQ(b.blocks, 1u);
  EXPECT_EQ(b.standard_error, 0.0);
}

TEST(Stats, PercentileInterpolatesLinearly) {
  EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2}, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(percentile({}, 0.5), 0.0);
}

TEST(Stats, AutocorrelationOfAnAlternatingSeries) {
  const std::vector<double> x = {1, -1, 1, -1, 1, -1};
  const auto r = autocorrelation(x, 2);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_DOUBLE_EQ(r[0], 1.0);
  EXPECT_DOUBLE_EQ(r[1], -5.0 / 6.0);
  EXPECT_DOUBLE_EQ(r[2], 4.0 / 6.0);
  EXPECT_TRUE(autocorrelation(std::vector<double>{2, 2, 2}, 1).empty());
}

TEST(Window, ShortTrajectoryUsesWhatIsThereAndSaysSo) {
  StrobeSeries s = testing::emptySeries(10.0, 31, {testing::kGrain});  // 30 periods
  std::vector<std::string> warnings;
  const Window full = chooseWindow(s, 5, 20, warnings);
  EXPECT_FALSE(full.shortened);
  EXPECT_TRUE(warnings.empty());
  EXPECT_DOUBLE_EQ(full.begin_s, 2.5);
  EXPECT_DOUBLE_EQ(full.end_s, 12.5);

  const Window tail = chooseWindow(s, 20, 50, warnings);
  EXPECT_TRUE(tail.shortened);
  EXPECT_EQ(tail.first_period, 20u);
  EXPECT_EQ(tail.periods, 10u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("50"), std::string::npos);

  const Window all = chooseWindow(s, 40, 50, warnings);
  EXPECT_EQ(all.first_period, 0u);
  EXPECT_EQ(all.periods, 30u);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[1].find("NOT skipped"), std::string::npos);
}

TEST(Window, NoPeriodIsMissingInput) {
  StrobeSeries s = testing::emptySeries(10.0, 1, {testing::kGrain});
  std::vector<std::string> warnings;
  EXPECT_THROW(chooseWindow(s, 0, 50, warnings), MissingInput);
}

TEST(Window, StrobeFramesStartAtTheOffsetEveryKFrames) {
  EXPECT_EQ(strobeFrameIndices(10, 4, 1), (std::vector<std::size_t>{1, 5, 9}));
  EXPECT_EQ(strobeFrameIndices(3, 1, 0), (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_THROW(strobeFrameIndices(10, 4, 4), Error);
}

}  // namespace
}  // namespace shakebox::analysis
