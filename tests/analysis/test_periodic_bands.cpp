// Analysis of a box with periodic sides (no walls), on synthetic data: the
// flux bands are the rising and sinking columns, a grain crossing the seam
// is where it is (not half a box away), and the velocity field takes its
// displacement by the minimum image.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "analysis/flux.h"
#include "analysis/summary.h"
#include "analysis/velocity_field.h"
#include "tests/analysis/synthetic.h"

namespace shakebox::analysis {
namespace {

using testing::emptySeries;
using testing::kGrain;
using testing::place;
using testing::wholeWindow;

constexpr double kWidth = 40.0;
constexpr std::size_t kPeriods = 5;

double wrapped(double x) {
  return x - kWidth * std::floor(x / kWidth);
}

// A roll pair on a 40 cm period: grains 0-3 rise by 3.5 cm a period in the
// columns beside the seam (grain 3 across it: 39.9 and 0.3 in turn), grains
// 4-5 sink by 3.5 cm a period in the middle.
StrobeSeries rollAcrossTheSeam(bool periodic) {
  StrobeSeries s = emptySeries(kWidth, kPeriods + 1, std::vector<std::int32_t>(6, kGrain));
  s.periodic_x = periodic;
  for (std::size_t p = 0; p <= kPeriods; ++p) {
    const double up = 10.2 + 3.5 * static_cast<double>(p);
    const double down = 40.0 - 3.5 * static_cast<double>(p);
    place(s, p, 0, 38.5, up);
    place(s, p, 1, 1.5, up);
    place(s, p, 2, 2.5, up);
    place(s, p, 3, p % 2 == 0 ? 39.9 : 0.3, up);
    place(s, p, 4, 20.0, down);
    place(s, p, 5, 21.0, down);
  }
  return s;
}

SurfaceHeight given(double h) {
  SurfaceHeight s;
  s.mean_cm = h;
  s.given = true;
  return s;
}

template <typename T>
T total(const std::vector<T>& v) {
  return std::accumulate(v.begin(), v.end(), T{0});
}

TEST(PeriodicBands, ColumnsRiseWhereTheGrainsRiseAcrossTheSeam) {
  const StrobeSeries s = rollAcrossTheSeam(true);
  const FlowBands bands = flowBands(s, wholeWindow(s), 4.0, false);
  ASSERT_EQ(bands.rising.size(), 10u);
  EXPECT_DOUBLE_EQ(bands.column_cm, 4.0);
  const std::vector<std::uint8_t> expected{1, 0, 0, 0, 0, 0, 0, 0, 0, 1};
  EXPECT_EQ(bands.rising, expected);
  // Grains 1-3 in column 0 (grain 3 by the minimum image), grain 0 in 9.
  EXPECT_EQ(bands.samples[0], static_cast<std::int64_t>(3 * kPeriods));
  EXPECT_EQ(bands.samples[9], static_cast<std::int64_t>(kPeriods));
  EXPECT_EQ(bands.samples[5], static_cast<std::int64_t>(2 * kPeriods));
  EXPECT_DOUBLE_EQ(bands.mean_dy_cm[0], 3.5);
  EXPECT_DOUBLE_EQ(bands.mean_dy_cm[5], -3.5);
  EXPECT_TRUE(bands.rises(-0.5));  // wrapped: column 9
  EXPECT_FALSE(bands.rises(20.0));
}

// Each rising grain crosses 4, 3, 4, 3, 4 lines up in the five periods (18),
// each sinking one 3, 4, 3, 4, 3 down (17): all count for the roll.
TEST(PeriodicBands, FluxCountsRisingColumnsAsCentreAndSinkingOnesAsWalls) {
  const StrobeSeries s = rollAcrossTheSeam(true);
  const FluxProfile f = fluxProfile(s, wholeWindow(s), FluxOptions{}, given(80.0));
  EXPECT_TRUE(f.bands_by_flow);
  EXPECT_DOUBLE_EQ(f.flow_column_cm, 4.0);
  EXPECT_EQ(total(f.j_centre_count), 4 * 18);
  EXPECT_EQ(total(f.j_walls_count), -2 * 17);
  EXPECT_NEAR(total(f.phi_particles_per_period), (4 * 18.0 + 2 * 17.0) / kPeriods, 1e-12);
  // Read as a box with walls, the same data puts the sinking grains and the
  // one across the seam (its mean x taken as 20.1 cm) in the centre band.
  const StrobeSeries walls = rollAcrossTheSeam(false);
  const FluxProfile w = fluxProfile(walls, wholeWindow(walls), FluxOptions{}, given(80.0));
  EXPECT_FALSE(w.bands_by_flow);
  EXPECT_EQ(total(w.j_centre_count), 18 - 2 * 17);
}

// The console summary names the bands used, not a central half width that
// is not there (it printed "|x - W/2| < 0 cm").
TEST(PeriodicBands, SummarySaysTheBandsAreByFlow) {
  const StrobeSeries s = rollAcrossTheSeam(true);
  AnalysisResults r;
  r.has_flux = true;
  r.flux = fluxProfile(s, wholeWindow(s), FluxOptions{}, given(80.0));
  std::string line;
  for (const std::string& l : describe(r))
    if (l.rfind("flux:", 0) == 0) line = l;
  EXPECT_NE(line.find("bands by flow: rising columns (centre) and sinking ones (walls), 4 cm wide"),
            std::string::npos)
      << line;
  EXPECT_EQ(line.find("W/2"), std::string::npos) << line;
  const StrobeSeries walls = rollAcrossTheSeam(false);
  r.flux = fluxProfile(walls, wholeWindow(walls), FluxOptions{}, given(80.0));
  EXPECT_EQ(fluxBandsDescription(r.flux), "central band |x - W/2| < 10 cm");
}

TEST(PeriodicBands, PlaneFluxUsesTheFlowBandsOfTheWholeSeries) {
  const StrobeSeries s = rollAcrossTheSeam(true);
  // The plane at 15 cm: the four risers cross it in period 1, nobody else.
  const std::vector<double> flux = planeFluxPerPeriod(s, 15.0, 0.0, false);
  ASSERT_EQ(flux.size(), kPeriods);
  for (std::size_t p = 0; p < kPeriods; ++p) EXPECT_EQ(flux[p], p == 1 ? 4.0 : 0.0) << p;
  // And at 30 cm the sinkers, downwards in period 2 (33 -> 29.5): +2.
  const std::vector<double> high = planeFluxPerPeriod(s, 30.0, 0.0, false);
  EXPECT_EQ(high[2], 2.0);
}

TEST(PeriodicBands, VelocityFieldTakesTheMinimumImageAcrossTheSeam) {
  // One grain drifting right by 0.4 cm a period (0.8 cm/s) through x = 0.
  StrobeSeries s = emptySeries(kWidth, kPeriods + 1, {kGrain});
  s.periodic_x = true;
  for (std::size_t p = 0; p <= kPeriods; ++p)
    place(s, p, 0, wrapped(39.0 + 0.4 * static_cast<double>(p)), 5.0);
  FieldOptions o;
  o.height_cm = 20.0;
  o.min_count = 1;
  const VelocityField f = velocityField(s, wholeWindow(s), o);
  EXPECT_EQ(f.samples_outside, 0);
  std::int64_t counted = 0;
  for (std::size_t c = 0; c < f.count.size(); ++c) {
    if (f.count[c] == 0) continue;
    counted += f.count[c];
    EXPECT_NEAR(f.vx_cm_per_s[c], 0.8, 1e-12) << "cell " << c;
    const std::size_t i = c % f.nx();
    EXPECT_TRUE(i == 0 || i + 1 == f.nx()) << "cell " << c << " away from the seam";
  }
  EXPECT_EQ(counted, static_cast<std::int64_t>(kPeriods));
}

}  // namespace
}  // namespace shakebox::analysis
