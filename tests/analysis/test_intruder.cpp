#include "analysis/intruder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analysis/error.h"
#include "tests/analysis/synthetic.h"

namespace shakebox::analysis {
namespace {

constexpr double kPi = std::numbers::pi;

// Sampled every 10 ms: at rest at 5 cm for 30 s, then rising at 4.5 cm/s to
// 50 cm (t = 40 s), then at the top with `top(t)` added.
template <class Top>
IntruderResult riseSeries(double end_s, Top top) {
  IntruderResult r;
  for (int k = 0; 0.01 * k <= end_s + 1e-9; ++k) {
    const double t = static_cast<double>(k) * 0.01;
    double h = 5.0;
    if (t > 30.0) h = std::min(50.0, 5.0 + 4.5 * (t - 30.0));
    if (t >= 40.0) h += top(t);
    r.time_s.push_back(t);
    r.height_cm.push_back(h);
  }
  r.threshold_cm = 4.0;
  return r;
}

TEST(Intruder, WaitingTimeIsTheFirstSampleAboveStartPlusThreshold) {
  IntruderResult r = riseSeries(60.0, [](double) { return 0.0; });
  analyseIntruderHeight(r, IntruderOptions{});
  ASSERT_TRUE(r.rose);
  EXPECT_DOUBLE_EQ(r.start_height_cm, 5.0);
  // 5 + 4.5 (t - 30) > 9  <=>  t > 30.888...: the first sample is t = 30.89 s.
  EXPECT_NEAR(r.waiting_time_s, 30.89, 1e-9);
  ASSERT_TRUE(r.at_top);
  EXPECT_TRUE(r.has_top_phase);
  // top level = 50 (95th percentile); 90 % of the rise: 5 + 0.9 * 45 = 45.5 cm at t = 39 s.
  EXPECT_NEAR(r.arrival_time_s, 39.0, 0.011);
  EXPECT_NEAR(r.top_duration_s, 21.0, 0.011);
  // Top phase: 100 samples on the ramp from 45.5 cm (mean 47.7275) and 2001 at 50 cm;
  // one sample more or less at the arrival moves the mean by 0.002 cm.
  EXPECT_NEAR(r.top_mean_height_cm, (100 * 47.7275 + 2001 * 50.0) / 2101, 0.005);
}

TEST(Intruder, WaitingTimeIsMeasuredFromTheFirstSample) {
  IntruderResult r = riseSeries(45.0, [](double) { return 0.0; });
  for (double& t : r.time_s) t += 100.0;
  analyseIntruderHeight(r, IntruderOptions{});
  EXPECT_NEAR(r.waiting_time_s, 30.89, 1e-9);
}

TEST(Intruder, IntruderStillRisingAtTheEndIsNotAtTheTop) {
  IntruderResult r = riseSeries(39.0, [](double) { return 0.0; });  // ends mid-rise
  analyseIntruderHeight(r, IntruderOptions{});
  ASSERT_TRUE(r.rose);
  ASSERT_TRUE(r.has_top_phase);
  EXPECT_FALSE(r.at_top);
  EXPECT_NEAR(r.top_drift_cm_per_s, 4.5, 1e-6);
  EXPECT_FALSE(r.has_period);
}

TEST(Intruder, IntruderThatNeverRisesReportsNoWaitingTime) {
  IntruderResult r;
  for (int k = 0; k < 1000; ++k) {
    r.time_s.push_back(0.01 * k);
    r.height_cm.push_back(5.0 + 3.9 * std::sin(0.01 * k));  // never 4 cm above the start
  }
  r.threshold_cm = 4.0;
  analyseIntruderHeight(r, IntruderOptions{});
  EXPECT_FALSE(r.rose);
  EXPECT_FALSE(r.at_top);
  EXPECT_FALSE(r.has_period);
}

TEST(Intruder, WhaleOscillationGivesItsPeriodAmplitudeAndHighRegularity) {
  IntruderResult r = riseSeries(240.0, [](double t) { return 2.0 * std::sin(2 * kPi * t / 5.0); });
  analyseIntruderHeight(r, IntruderOptions{});
  ASSERT_TRUE(r.at_top);
  ASSERT_TRUE(r.has_period);
  EXPECT_NEAR(r.top_period_s, 5.0, 0.02);
  EXPECT_GT(r.top_regularity, 0.9);
  // (95th - 5th percentile) / 2 of 2 sin: 2 sin(0.45 π) = 1.975 cm.
  EXPECT_NEAR(r.top_amplitude_cm, 2.0 * std::sin(0.45 * kPi), 0.02);
  EXPECT_NEAR(r.top_std_height_cm, 2.0 / std::sqrt(2.0), 0.05);
  ASSERT_FALSE(r.top_autocorrelation.empty());
  EXPECT_DOUBLE_EQ(r.top_autocorrelation.front(), 1.0);
  EXPECT_EQ(r.top_autocorrelation.size(), r.top_autocorrelation_lag_s.size());
}

TEST(Intruder, IrregularOscillationHasLowerRegularityThanAPeriodicOne) {
  testing::Noise noise(7);
  // A random walk in the phase makes the oscillation irregular.
  double phase = 0.0, last_t = 40.0;
  IntruderResult irregular = riseSeries(240.0, [&](double t) {
    phase += 2 * kPi * (t - last_t) / 5.0 + 0.15 * noise.next();
    last_t = t;
    return 2.0 * std::sin(phase);
  });
  IntruderResult periodic =
      riseSeries(240.0, [](double t) { return 2.0 * std::sin(2 * kPi * t / 5.0); });
  analyseIntruderHeight(irregular, IntruderOptions{});
  analyseIntruderHeight(periodic, IntruderOptions{});
  ASSERT_TRUE(periodic.has_period);
  const double irregular_value = irregular.has_period ? irregular.top_regularity : 0.0;
  EXPECT_LT(irregular_value, periodic.top_regularity - 0.2);
}

TEST(Intruder, RejectsUnsortedTimesAndZeroThreshold) {
  IntruderResult r;
  r.time_s = {0.0, 1.0, 0.5};
  r.height_cm = {1.0, 2.0, 3.0};
  r.threshold_cm = 1.0;
  EXPECT_THROW(analyseIntruderHeight(r, IntruderOptions{}), Error);
  r.time_s = {0.0, 1.0, 2.0};
  r.threshold_cm = 0.0;
  EXPECT_THROW(analyseIntruderHeight(r, IntruderOptions{}), Error);
}

// Frames once per period at φ = 0 (box offset 0 there, box velocity 2πfA):
// the amplitude comes from the velocity, and A sin φ(t) between frames is the
// drive's offset.
TEST(Drive, OffsetBetweenPhaseLockedFramesMatchesTheDriveForConstantF) {
  const double f = 3.2, a = 2.0;
  DriveSamples d;
  for (int k = 0; k < 20; ++k) {
    const double t = k / f;
    d.time_s.push_back(t);
    d.phase_rad.push_back(2 * kPi * f * t);
    d.frequency_hz.push_back(f);
    d.box_offset_cm.push_back(a * std::sin(2 * kPi * f * t));
    d.box_velocity_cm_per_s.push_back(2 * kPi * f * a * std::cos(2 * kPi * f * t));
  }
  const DriveModel m = fitDrive(d);
  EXPECT_NEAR(m.amplitude_cm, a, 1e-12);
  EXPECT_LT(m.max_residual_cm, 1e-12);
  for (double t = 0.0; t < 19 / f; t += 0.0137) {
    double y = 0.0;
    ASSERT_TRUE(boxOffsetAt(m, t, y));
    EXPECT_NEAR(y, a * std::sin(2 * kPi * f * t), 1e-9) << t;
  }
  double y = 0.0;
  EXPECT_TRUE(boxOffsetAt(m, 19.5 / f, y));   // half a period past the last frame
  EXPECT_FALSE(boxOffsetAt(m, 21.0 / f, y));  // two periods past: refused
}

// A linear ramp f(t) = f0 + α t has φ = 2π (f0 t + α t² / 2), a quadratic:
// cubic Hermite interpolation with slopes 2πf reproduces it exactly.
TEST(Drive, OffsetDuringALinearRampIsExactBetweenFrames) {
  const double f0 = 2.5, alpha = 0.01, a = 2.0;
  auto phase = [&](double t) { return 2 * kPi * (f0 * t + 0.5 * alpha * t * t); };
  DriveSamples d;
  double t = 0.0;
  for (int k = 0; k < 50; ++k) {
    d.time_s.push_back(t);
    d.phase_rad.push_back(phase(t));
    d.frequency_hz.push_back(f0 + alpha * t);
    d.box_offset_cm.push_back(a * std::sin(phase(t)));
    d.box_velocity_cm_per_s.push_back(a * 2 * kPi * (f0 + alpha * t) * std::cos(phase(t)));
    t += 0.7 / (f0 + alpha * t);  // frames at irregular phases
  }
  const DriveModel m = fitDrive(d);
  EXPECT_NEAR(m.amplitude_cm, a, 1e-12);
  for (double u = 0.0; u < d.time_s.back(); u += 0.0093) {
    double y = 0.0;
    ASSERT_TRUE(boxOffsetAt(m, u, y));
    EXPECT_NEAR(y, a * std::sin(phase(u)), 1e-9) << u;
  }
}

}  // namespace
}  // namespace shakebox::analysis
