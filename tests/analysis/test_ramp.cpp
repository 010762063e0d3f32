#include "analysis/ramp.h"

#include <gtest/gtest.h>

#include <cmath>

#include "analysis/error.h"
#include "tests/analysis/synthetic.h"

namespace shakebox::analysis {
namespace {

using testing::kGrain;
using testing::Noise;

// A noisy flux series over f in [2.5, 3.1] with a step of `step` particles at
// f_c (the flux is 0 ± 1 below and step ± 1 above).
struct Branch {
  std::vector<double> f, flux;
};
Branch noisyStep(double f_c, double step, bool rising, std::uint64_t seed) {
  Noise noise(seed);
  Branch b;
  for (int k = 0; k <= 600; ++k) {
    const double f = rising ? 2.5 + 0.001 * k : 3.1 - 0.001 * k;
    b.f.push_back(f);
    b.flux.push_back((f > f_c ? step : 0.0) + noise.next());
  }
  return b;
}

TEST(Ramp, ThresholdEstimatorFindsANoisyStepAtItsFrequency) {
  for (bool rising : {true, false}) {
    const Branch b = noisyStep(2.85, 8.0, rising, rising ? 1 : 2);
    const RampTransition t = findTransition(b.f, b.flux, RampOptions{});
    ASSERT_TRUE(t.found) << rising;
    // Within the running-mean window of M = 10 periods (0.01 Hz) above the step.
    EXPECT_GE(t.frequency_hz, 2.85);
    EXPECT_LE(t.frequency_hz, 2.85 + 0.0105);
    ASSERT_TRUE(t.step_fit_found);
    EXPECT_NEAR(t.step_fit_hz, 2.85, 0.0025);
    EXPECT_NEAR(t.low_std_particles, 1.0 / std::sqrt(3.0), 0.1);  // uniform noise on [-1, 1)
    EXPECT_EQ(t.periods, 601u);
  }
}

TEST(Ramp, NoStepMeansNoTransition) {
  Noise noise(3);
  std::vector<double> f, flux;
  for (int k = 0; k <= 600; ++k) {
    f.push_back(2.5 + 0.001 * k);
    flux.push_back(noise.next());
  }
  RampOptions options;
  options.threshold_sigmas = 5.0;
  EXPECT_FALSE(findTransition(f, flux, options).found);
}

TEST(Ramp, TooFewPeriodsGiveNoTransitionRatherThanAGuess) {
  const std::vector<double> f = {2.5, 2.6, 2.7}, flux = {0.0, 5.0, 5.0};
  const RampTransition t = findTransition(f, flux, RampOptions{});
  EXPECT_FALSE(t.found);
  EXPECT_FALSE(t.step_fit_found);
}

// A strobe series whose drive frequency rises 2.5 -> 3.1 Hz in 120 periods and
// falls back in 120. In every period with f above the branch's onset (2.85 Hz
// rising, 2.80 Hz falling) one fresh central grain rises through the plane at
// 10 cm and one fresh wall grain sinks through it: a flux of +2; elsewhere 0.
TEST(Ramp, FindsTheStepOfBothBranchesAndTheirHysteresis) {
  const std::size_t half = 120, strobes = 2 * half + 1;
  std::vector<double> f(strobes);
  for (std::size_t s = 0; s < strobes; ++s) {
    const double u = s <= half ? static_cast<double>(s) : static_cast<double>(2 * half - s);
    f[s] = 2.5 + 0.6 * u / static_cast<double>(half);
  }
  std::vector<std::size_t> convective;
  for (std::size_t p = 0; p + 1 < strobes; ++p) {
    const double fp = 0.5 * (f[p] + f[p + 1]);
    const double onset = p < half ? 2.85 : 2.80;
    if (fp > onset) convective.push_back(p);
  }
  std::vector<std::int32_t> species(2 * convective.size(), kGrain);
  StrobeSeries s = testing::emptySeries(40.0, strobes, species, 0.35);
  s.frequency_hz = f;
  for (std::size_t c = 0; c < convective.size(); ++c) {
    for (std::size_t q = 0; q < strobes; ++q) {
      const bool after = q > convective[c];
      testing::place(s, q, 2 * c, 20.0, after ? 11.0 : 9.0);     // centre, up
      testing::place(s, q, 2 * c + 1, 2.0, after ? 9.0 : 11.0);  // wall, down
    }
  }
  RampOptions options;
  options.plane_cm = 10.0;
  options.running_mean_periods = 5;
  ASSERT_TRUE(hasFrequencyRamp(s));
  const RampResult r = rampAnalysis(s, options);
  ASSERT_EQ(r.flux_particles.size(), strobes - 1);
  for (std::size_t p = 0; p + 1 < strobes; ++p) {
    EXPECT_EQ(r.branch[p], p < half ? 1 : -1) << p;
    const bool conv = std::find(convective.begin(), convective.end(), p) != convective.end();
    EXPECT_EQ(r.flux_particles[p], conv ? 2.0 : 0.0) << p;
  }
  // The lowest f of a convective period on each branch.
  double up = 10.0, down = 10.0;
  for (std::size_t p : convective) {
    double& target = p < half ? up : down;
    target = std::min(target, r.frequency_hz[p]);
  }
  ASSERT_TRUE(r.rising.found);
  ASSERT_TRUE(r.falling.found);
  EXPECT_NEAR(r.rising.frequency_hz, up, 1e-12);
  EXPECT_NEAR(r.falling.frequency_hz, down, 1e-12);
  EXPECT_GT(r.rising.frequency_hz, 2.85);
  EXPECT_LT(r.rising.frequency_hz, 2.86);
  EXPECT_GT(r.falling.frequency_hz, 2.80);
  EXPECT_LT(r.falling.frequency_hz, 2.81);
  ASSERT_TRUE(r.has_hysteresis);
  EXPECT_NEAR(r.hysteresis_hz, up - down, 1e-12);
  EXPECT_NEAR(r.rising.step_fit_hz, 2.85, 0.005);
  EXPECT_NEAR(r.falling.step_fit_hz, 2.80, 0.005);
}

TEST(Ramp, ConstantFrequencyIsNotARamp) {
  StrobeSeries s = testing::emptySeries(40.0, 5, {kGrain});
  s.frequency_hz.assign(5, 2.8);
  EXPECT_FALSE(hasFrequencyRamp(s));
  s.frequency_hz.clear();
  EXPECT_FALSE(hasFrequencyRamp(s));
  RampOptions options;
  options.plane_cm = 10.0;
  EXPECT_THROW(rampAnalysis(s, options), Error);
}

}  // namespace
}  // namespace shakebox::analysis
