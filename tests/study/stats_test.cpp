// Aggregation across realisations against values worked out by hand:
// moments, the exact bootstrap of small sets, Kaplan-Meier with censoring,
// Wilson's interval and Fisher's exact test.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "study/stats.h"

namespace shakebox::study {
namespace {

TEST(Summarize, MomentsOfAHandSet) {
  // 2, 4, 4, 4, 5, 5, 7, 9: mean 40/8 = 5; squares about it 9+1+1+1+0+0+4+16 = 32;
  // sd = sqrt(32/7); sem = sd / sqrt(8).
  const std::vector<double> x = {2, 4, 4, 4, 5, 5, 7, 9};
  const Summary s = summarize(x);
  EXPECT_EQ(s.n, 8u);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_NEAR(s.sd, std::sqrt(32.0 / 7.0), 1e-14);
  EXPECT_NEAR(s.sem, std::sqrt(32.0 / 7.0) / std::sqrt(8.0), 1e-14);
  EXPECT_LE(s.ci_low, s.mean);
  EXPECT_GE(s.ci_high, s.mean);
}

TEST(Summarize, OneAndNoValueLeaveTheSpreadUndefined) {
  const Summary one = summarize(std::vector<double>{3.5});
  EXPECT_EQ(one.n, 1u);
  EXPECT_DOUBLE_EQ(one.mean, 3.5);
  EXPECT_TRUE(std::isnan(one.sd));
  EXPECT_TRUE(std::isnan(one.sem));
  EXPECT_TRUE(std::isnan(one.ci_low));
  const Summary none = summarize(std::vector<double>{});
  EXPECT_EQ(none.n, 0u);
  EXPECT_TRUE(std::isnan(none.mean));
}

TEST(Bootstrap, TwoValuesGiveTheirRangeAt95) {
  // Resample means of {a, b}: a (1/4), (a+b)/2 (1/2), b (1/4). The 2.5 %
  // quantile is a, the 97.5 % one b.
  const Interval ci = bootstrapMeanInterval(std::vector<double>{1.0, 3.0});
  EXPECT_DOUBLE_EQ(ci.low, 1.0);
  EXPECT_DOUBLE_EQ(ci.high, 3.0);
}

TEST(Bootstrap, ExactDistributionOfThreeValues) {
  // {1, 2, 6}: the 27 ordered resamples give the means (count of 27)
  //   1 (1), 4/3 (3), 5/3 (3), 2 (1), 8/3 (3), 3 (6), 10/3 (3), 13/3 (3), 14/3 (3), 6 (1);
  // cumulative 1, 4, 7, 8, 11, 17, 20, 23, 26, 27.
  const std::vector<double> x = {1.0, 2.0, 6.0};
  // 95 %: 2.5 % of 27 = 0.675 -> 1; 97.5 % = 26.325 -> 6.
  const Interval ci95 = bootstrapMeanInterval(x, 0.95);
  EXPECT_DOUBLE_EQ(ci95.low, 1.0);
  EXPECT_DOUBLE_EQ(ci95.high, 6.0);
  // 50 %: 25 % = 6.75 -> 5/3 (cumulative 7); 75 % = 20.25 -> 13/3 (cumulative 23).
  const Interval ci50 = bootstrapMeanInterval(x, 0.5);
  EXPECT_NEAR(ci50.low, 5.0 / 3.0, 1e-14);
  EXPECT_NEAR(ci50.high, 13.0 / 3.0, 1e-14);
  // 80 %: 10 % = 2.7 -> 4/3 (cumulative 4); 90 % = 24.3 -> 14/3 (cumulative 26).
  const Interval ci80 = bootstrapMeanInterval(x, 0.8);
  EXPECT_NEAR(ci80.low, 4.0 / 3.0, 1e-14);
  EXPECT_NEAR(ci80.high, 14.0 / 3.0, 1e-14);
}

TEST(Bootstrap, LargeSetsAreDeterministicAndNearTheNormalInterval) {
  // Twelve values: 20000 seeded resamples. The same values give the same
  // interval; it lies close to mean ± 1.96 sd_plugin / sqrt(n), the normal
  // approximation of the bootstrap of the mean (sd_plugin with n, not n - 1).
  std::vector<double> x;
  for (int k = 0; k < 12; ++k) x.push_back(std::sin(1.3 * k) * 4.0 + 0.25 * k);
  const Interval a = bootstrapMeanInterval(x), b = bootstrapMeanInterval(x);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  const Summary s = summarize(x);
  const double plugin = s.sd * std::sqrt(11.0 / 12.0) / std::sqrt(12.0);
  EXPECT_NEAR(a.low, s.mean - 1.96 * plugin, 0.15 * 1.96 * plugin);
  EXPECT_NEAR(a.high, s.mean + 1.96 * plugin, 0.15 * 1.96 * plugin);
}

TEST(Bootstrap, ExactAndSampledAgreeAtTheBoundary) {
  // n = 9 is enumerated, n = 10 sampled: adding a copy of the mean barely
  // moves the interval, so the two paths must agree closely.
  std::vector<double> x = {0.3, 1.9, 2.2, 2.8, 3.1, 3.3, 4.0, 4.7, 6.2};
  const Interval exact = bootstrapMeanInterval(x);
  const double mean = summarize(x).mean;
  x.push_back(mean);
  const Interval sampled = bootstrapMeanInterval(x);
  EXPECT_NEAR(sampled.low, exact.low, 0.12 * (exact.high - exact.low));
  EXPECT_NEAR(sampled.high, exact.high, 0.12 * (exact.high - exact.low));
}

// Eight runs: events at 3, 7, 7, 11, 15; censored at 5, 9, 14.
std::vector<Observation> handSet() {
  return {{3, true},  {5, false}, {7, true},   {7, true},
          {9, false}, {11, true}, {14, false}, {15, true}};
}

TEST(KaplanMeier, StepsOfAHandSet) {
  // t = 3:  at risk 8, 1 event: S = 7/8
  // t = 7:  at risk 6 (3 and 5 gone), 2 events: S = 7/8 * 4/6 = 7/12
  // t = 11: at risk 3 (9 censored gone), 1 event: S = 7/12 * 2/3 = 7/18
  // t = 15: at risk 1, 1 event: S = 0
  // Greenwood sums: 1/(8*7) = 1/56; + 2/(6*4) = 1/12; + 1/(3*2) = 1/6.
  const auto steps = kaplanMeier(handSet());
  ASSERT_EQ(steps.size(), 4u);
  EXPECT_EQ(steps[0].time, 3.0);
  EXPECT_EQ(steps[0].at_risk, 8u);
  EXPECT_NEAR(steps[0].survival, 7.0 / 8.0, 1e-15);
  EXPECT_EQ(steps[1].at_risk, 6u);
  EXPECT_EQ(steps[1].events, 2u);
  EXPECT_NEAR(steps[1].survival, 7.0 / 12.0, 1e-15);
  EXPECT_EQ(steps[2].at_risk, 3u);
  EXPECT_NEAR(steps[2].survival, 7.0 / 18.0, 1e-15);
  EXPECT_NEAR(steps[3].survival, 0.0, 1e-15);
  // The log-log band: S^exp(±z sqrt(G) / |ln S|), z = 1.959964.
  const double z = 1.959963984540054;
  auto band = [&](double S, double G, double sign) {
    return std::pow(S, std::exp(sign * z * std::sqrt(G) / std::fabs(std::log(S))));
  };
  const double g1 = 1.0 / 56.0, g2 = g1 + 1.0 / 12.0, g3 = g2 + 1.0 / 6.0;
  EXPECT_NEAR(steps[0].ci_low, band(7.0 / 8.0, g1, +1), 1e-12);
  EXPECT_NEAR(steps[0].ci_high, band(7.0 / 8.0, g1, -1), 1e-12);
  EXPECT_NEAR(steps[1].ci_low, band(7.0 / 12.0, g2, +1), 1e-12);
  EXPECT_NEAR(steps[2].ci_high, band(7.0 / 18.0, g3, -1), 1e-12);
  // Numbers worked out separately: 0.38700, 0.98139; 0.18019, 0.84407; 0.06300, 0.72422.
  EXPECT_NEAR(steps[0].ci_low, 0.38700, 1e-5);
  EXPECT_NEAR(steps[0].ci_high, 0.98139, 1e-5);
  EXPECT_NEAR(steps[1].ci_low, 0.18019, 1e-5);
  EXPECT_NEAR(steps[1].ci_high, 0.84407, 1e-5);
  EXPECT_NEAR(steps[2].ci_low, 0.06300, 1e-5);
  EXPECT_NEAR(steps[2].ci_high, 0.72422, 1e-5);
}

TEST(KaplanMeier, MedianAndItsIntervalOfAHandSet) {
  // Median: the first S <= 1/2 is 7/18 at t = 11. Interval: the lower band
  // is 0.387 <= 1/2 already at t = 3; the upper band first falls to 1/2 or
  // below at t = 15 (0 there; 0.724 at t = 11).
  const SurvivalSummary s = summarizeSurvival(handSet());
  EXPECT_EQ(s.n, 8u);
  EXPECT_EQ(s.events, 5u);
  EXPECT_EQ(s.censored, 3u);
  EXPECT_DOUBLE_EQ(s.event_fraction, 5.0 / 8.0);
  EXPECT_TRUE(s.reached);
  EXPECT_EQ(s.median, 11.0);
  EXPECT_EQ(s.ci_low, 3.0);
  EXPECT_EQ(s.ci_high, 15.0);
}

TEST(KaplanMeier, CensoringIsNotAveraged) {
  // Two rose at 10 and 20 s, two did not rise in 30 s. Averaging the run
  // lengths in would give 22.5 s; Kaplan-Meier: S = 3/4 at 10, 1/2 at 20,
  // so the median is 20 s; half rose.
  const std::vector<Observation> obs = {{10, true}, {20, true}, {30, false}, {30, false}};
  const SurvivalSummary s = summarizeSurvival(obs);
  EXPECT_TRUE(s.reached);
  EXPECT_EQ(s.median, 20.0);
  EXPECT_DOUBLE_EQ(s.event_fraction, 0.5);
  // The upper band at 20 s stays above 1/2 (S = 1/2 with n = 4): the
  // interval's upper end lies beyond every run.
  EXPECT_TRUE(std::isinf(s.ci_high));
}

TEST(KaplanMeier, AllCensoredHasNoMedian) {
  const std::vector<Observation> obs = {{15, false}, {15, false}, {15, false}};
  const SurvivalSummary s = summarizeSurvival(obs);
  EXPECT_FALSE(s.reached);
  EXPECT_TRUE(std::isnan(s.median));
  EXPECT_TRUE(std::isinf(s.ci_low));
  EXPECT_TRUE(std::isinf(s.ci_high));
  EXPECT_EQ(s.event_fraction, 0.0);
}

TEST(KaplanMeier, NoCensoringGivesTheSampleMedianStep) {
  // Events at 1, 2, 3, 4, 5: S = 4/5, 3/5, 2/5, ...: the median is 3.
  std::vector<Observation> obs;
  for (int t = 1; t <= 5; ++t) obs.push_back({double(t), true});
  const SurvivalSummary s = summarizeSurvival(obs);
  EXPECT_EQ(s.median, 3.0);
  EXPECT_EQ(s.event_fraction, 1.0);
}

TEST(KaplanMeier, ACensoredRunAtAnEventTimeIsStillAtRisk) {
  // Event and censoring both at 4: at risk 3 there, S = 2/3; then the event
  // at 6 has one at risk: S = 0.
  const std::vector<Observation> obs = {{4, true}, {4, false}, {6, true}};
  const auto steps = kaplanMeier(obs);
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[0].at_risk, 3u);
  EXPECT_NEAR(steps[0].survival, 2.0 / 3.0, 1e-15);
  EXPECT_EQ(steps[1].at_risk, 1u);
  EXPECT_EQ(steps[1].survival, 0.0);
}

TEST(Wilson, IntervalOfAHandFraction) {
  // 3 of 10, z = 1.959964: centre (0.3 + z²/20) / (1 + z²/10) = 0.35768,
  // half width z sqrt(0.021 + z²/400) / (1 + z²/10) = 0.25002.
  const Interval w = wilsonInterval(3, 10);
  EXPECT_NEAR(w.low, 0.10779, 1e-5);
  EXPECT_NEAR(w.high, 0.60322, 1e-5);
  const Interval none = wilsonInterval(0, 8);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, 0.32441, 1e-5);
  // The bounds at none and all are 0 and 1 exactly, whatever n.
  for (std::size_t n = 1; n <= 40; ++n) {
    EXPECT_EQ(wilsonInterval(0, n).low, 0.0) << n;
    EXPECT_EQ(wilsonInterval(n, n).high, 1.0) << n;
  }
  EXPECT_NEAR(wilsonInterval(0, 5).high, 0.43449, 1e-5);
}

TEST(Fisher, OneSidedProbabilityOfAHandTable) {
  // a: 1 of 8 rose, b: 6 of 8 rose. Seven events among 16, 8 drawn for a:
  // P(X <= 1) = [C(7,0) C(9,8) + C(7,1) C(9,7)] / C(16,8)
  //           = (9 + 7*36) / 12870 = 261 / 12870.
  EXPECT_NEAR(fisherFewerEvents(1, 8, 6, 8), 261.0 / 12870.0, 1e-13);
  // No difference: P(X <= 4) of 8 events among 16, half each, is above 1/2.
  EXPECT_GT(fisherFewerEvents(4, 8, 4, 8), 0.5);
}

TEST(NormalQuantile, TwoSidedLevels) {
  EXPECT_NEAR(normalQuantileTwoSided(0.95), 1.959963984540054, 1e-12);
  EXPECT_NEAR(normalQuantileTwoSided(0.6826894921370859), 1.0, 1e-10);
  EXPECT_THROW(normalQuantileTwoSided(1.0), std::invalid_argument);
}

}  // namespace
}  // namespace shakebox::study
