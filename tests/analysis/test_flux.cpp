#include "analysis/flux.h"

#include <gtest/gtest.h>

#include <cmath>

#include "analysis/error.h"
#include "tests/analysis/synthetic.h"

namespace shakebox::analysis {
namespace {

using testing::emptySeries;
using testing::kGrain;
using testing::kIntruder;
using testing::kWall;
using testing::place;
using testing::wholeWindow;

SurfaceHeight givenSurface(double h) {
  SurfaceHeight s;
  s.mean_cm = h;
  s.given = true;
  return s;
}

// Surface 80 cm: the 80 lines lie at D = 0.5, 1.5, ..., 79.5 cm.
FluxProfile oneGrain(double x, double y0, double y1, std::size_t periods = 1) {
  StrobeSeries s = emptySeries(40.0, periods + 1, {kGrain});
  place(s, 0, 0, x, y0);
  for (std::size_t p = 1; p <= periods; ++p) place(s, p, 0, x, y1);
  return fluxProfile(s, wholeWindow(s), FluxOptions{}, givenSurface(80.0));
}

TEST(Flux, HeightLinesAreEvenlySpacedBetweenFloorAndSurface) {
  const auto d = heightLines(40.0, 80);
  ASSERT_EQ(d.size(), 80u);
  EXPECT_DOUBLE_EQ(d.front(), 0.25);
  EXPECT_DOUBLE_EQ(d.back(), 39.75);
  for (std::size_t k = 1; k < d.size(); ++k) EXPECT_NEAR(d[k] - d[k - 1], 0.5, 1e-12);
  EXPECT_THROW(heightLines(0.0, 80), Error);
}

TEST(Flux, CrossingCountsUpPlusOneDownMinusOneWithHalfOpenLines) {
  EXPECT_EQ(crossing(0.9, 1.1, 1.0), 1);
  EXPECT_EQ(crossing(1.1, 0.9, 1.0), -1);
  EXPECT_EQ(crossing(0.9, 1.0, 1.0), 1);   // ending on the line is a crossing
  EXPECT_EQ(crossing(1.0, 0.9, 1.0), -1);  // and leaving it downwards undoes it
  EXPECT_EQ(crossing(1.0, 1.1, 1.0), 0);
  EXPECT_EQ(crossing(1.2, 1.3, 1.0), 0);
}

TEST(Flux, GrainCrossingCentreLinesCountsPlusOne) {
  // From 10.2 to 13.7 cm at x = W/2: lines 10.5, 11.5, 12.5, 13.5 (k = 10..13).
  const FluxProfile f = oneGrain(20.0, 10.2, 13.7);
  ASSERT_EQ(f.height_cm.size(), 80u);
  for (std::size_t k = 0; k < 80; ++k) {
    const double expected = (k >= 10 && k <= 13) ? 1.0 : 0.0;
    EXPECT_EQ(f.phi_particles_per_period[k], expected) << "line " << k;
    EXPECT_EQ(f.j_centre_count[k], static_cast<std::int64_t>(expected));
    EXPECT_EQ(f.j_walls_count[k], 0);
  }
}

TEST(Flux, GrainCrossingWallLinesCountsMinusOne) {
  for (double x : {2.0, 38.0}) {
    const FluxProfile f = oneGrain(x, 10.2, 13.7);
    for (std::size_t k = 0; k < 80; ++k) {
      const double expected = (k >= 10 && k <= 13) ? -1.0 : 0.0;
      EXPECT_EQ(f.phi_particles_per_period[k], expected) << "x " << x << " line " << k;
      EXPECT_EQ(f.j_walls_count[k], (k >= 10 && k <= 13) ? 1 : 0);
    }
  }
}

TEST(Flux, GrainSinkingInCentreCountsMinusOne) {
  const FluxProfile f = oneGrain(20.0, 13.7, 10.2);
  EXPECT_EQ(f.phi_particles_per_period[11], -1.0);
  EXPECT_EQ(f.j_centre_count[11], -1);
  EXPECT_EQ(f.phi_particles_per_period[14], 0.0);
}

TEST(Flux, BandIsDecidedByTheMeanXOverThePeriod) {
  // W = 40: the central band is |x - 20| < 10. Starting at x = 9 (wall band)
  // and ending at x = 13, the mean x = 11 is central.
  StrobeSeries s = emptySeries(40.0, 2, {kGrain});
  place(s, 0, 0, 9.0, 10.2);
  place(s, 1, 0, 13.0, 10.8);
  const FluxProfile f = fluxProfile(s, wholeWindow(s), FluxOptions{}, givenSurface(80.0));
  EXPECT_EQ(f.j_centre_count[10], 1);
  EXPECT_EQ(f.j_walls_count[10], 0);
  EXPECT_DOUBLE_EQ(f.centre_half_width_cm, 10.0);
}

// Rolls rising in the middle and sinking at the walls: in each of 4 periods
// 6 central grains rise from 10.1 to 15.1 cm and 4 wall grains sink from 15.1
// to 10.1 cm (fresh grains each period; the others stand still). Surface
// 40 cm: lines at 0.25 + 0.5 k; those in (10.1, 15.1] are k = 20..29. Per
// period j_centre = +6, j_walls = -4 there: Φ = +10, the same in every block.
// The opposite rolls give Φ = -10.
TEST(Flux, PrescribedPairOfRollsGivesHandComputedPhi) {
  const std::size_t periods = 4;
  for (int sign : {+1, -1}) {
    std::vector<std::int32_t> species(10 * periods, kGrain);
    species.push_back(kWall);  // never counted
    StrobeSeries s = emptySeries(40.0, periods + 1, species);
    for (std::size_t q = 0; q < periods; ++q) {
      for (std::size_t n = 0; n < 10; ++n) {
        const bool centre = n < 6;
        const bool rises = centre == (sign > 0);
        const double x = centre ? 16.0 + static_cast<double>(n) : (n < 8 ? 2.0 : 38.0);
        for (std::size_t p = 0; p <= periods; ++p) {
          const bool moved = p > q;
          place(s, p, 10 * q + n, x, moved == rises ? 15.1 : 10.1);
        }
      }
    }
    for (std::size_t p = 0; p <= periods; ++p) place(s, p, 10 * periods, 20.0, p % 2 ? 40.0 : 0.0);
    const FluxProfile f = fluxProfile(s, wholeWindow(s), FluxOptions{}, givenSurface(40.0));
    EXPECT_TRUE(f.has_stderr);
    EXPECT_EQ(f.blocks, 4u);
    for (std::size_t k = 0; k < 80; ++k) {
      const bool crossed = k >= 20 && k <= 29;
      EXPECT_EQ(f.phi_particles_per_period[k], crossed ? 10.0 * sign : 0.0)
          << "sign " << sign << " line " << k;
      EXPECT_EQ(f.j_centre_count[k], crossed ? 6 * 4 * sign : 0);
      EXPECT_EQ(f.j_walls_count[k], crossed ? -4 * 4 * sign : 0);
      EXPECT_EQ(f.j_centre_particles_per_period[k], crossed ? 6.0 * sign : 0.0);
      EXPECT_EQ(f.phi_stderr_particles_per_period[k], 0.0);
    }
  }
}

// Φ per period 1, 2, 3, 4, 5 on one line: mean 3, and with 5 blocks the
// standard error is sqrt(var / 5) = sqrt(2.5 / 5).
TEST(Flux, StandardErrorComesFromBlocksOfPeriods) {
  std::vector<std::int32_t> species(15, kGrain);
  StrobeSeries s = emptySeries(40.0, 6, species);
  std::size_t next = 0;
  for (std::size_t n = 0; n < 15; ++n) {
    for (std::size_t p = 0; p < 6; ++p) place(s, p, n, 20.0, 5.0);
  }
  for (std::size_t p = 0; p < 5; ++p) {
    for (std::size_t c = 0; c <= p; ++c, ++next) {  // p + 1 grains cross 10.5 in period p
      for (std::size_t q = 0; q < 6; ++q) place(s, q, next, 20.0, q <= p ? 10.2 : 10.8);
    }
  }
  ASSERT_EQ(next, 15u);
  const FluxProfile f = fluxProfile(s, wholeWindow(s), FluxOptions{}, givenSurface(80.0));
  EXPECT_EQ(f.blocks, 5u);
  EXPECT_TRUE(f.has_stderr);
  EXPECT_DOUBLE_EQ(f.phi_particles_per_period[10], 3.0);
  EXPECT_NEAR(f.phi_stderr_particles_per_period[10], std::sqrt(0.5), 1e-12);
  EXPECT_EQ(f.phi_stderr_particles_per_period[20], 0.0);
}

TEST(Flux, WindowSelectsThePeriodsCounted) {
  StrobeSeries s = emptySeries(40.0, 4, {kGrain});
  place(s, 0, 0, 20.0, 10.2);
  place(s, 1, 0, 20.0, 10.8);  // period 0: +1 on line 10.5
  place(s, 2, 0, 20.0, 10.8);  // period 1: nothing
  place(s, 3, 0, 20.0, 10.2);  // period 2: -1
  Window w = wholeWindow(s);
  w.first_period = 1;
  w.periods = 2;
  const FluxProfile f = fluxProfile(s, w, FluxOptions{}, givenSurface(80.0));
  EXPECT_EQ(f.periods, 2u);
  EXPECT_DOUBLE_EQ(f.phi_particles_per_period[10], -0.5);
}

TEST(Flux, IntruderCountsOnlyWhenAsked) {
  StrobeSeries s = emptySeries(40.0, 2, {kIntruder});
  place(s, 0, 0, 20.0, 10.2);
  place(s, 1, 0, 20.0, 10.8);
  FluxOptions options;
  EXPECT_EQ(fluxProfile(s, wholeWindow(s), options, givenSurface(80.0)).j_centre_count[10], 0);
  options.include_intruder = true;
  EXPECT_EQ(fluxProfile(s, wholeWindow(s), options, givenSurface(80.0)).j_centre_count[10], 1);
}

// W = 6 cm, 2 cm columns. Frame 0: column tops 1+5 = 6, 1+3 = 4 (the lower
// grain at y = 1 is not the top), 0.5+7 = 7.5: surface 35/6. Frame 1: all
// grains 1 cm lower: 29/6.
TEST(Flux, SurfaceHeightIsTheMeanTopOfTheHighestGrainPerColumn) {
  StrobeSeries s = emptySeries(6.0, 2, {kGrain, kGrain, kGrain, kGrain, kWall});
  s.radius_cm = {1.0, 1.0, 1.0, 0.5, 1.0};
  for (std::size_t p = 0; p < 2; ++p) {
    const double d = static_cast<double>(p);
    place(s, p, 0, 1.0, 5.0 - d);
    place(s, p, 1, 3.0, 3.0 - d);
    place(s, p, 2, 3.5, 1.0 - d);
    place(s, p, 3, 5.0, 7.0 - d);
    place(s, p, 4, 5.0, 30.0);  // walls never count
  }
  EXPECT_NEAR(frameSurfaceHeight(s, 0, SurfaceOptions{}), 35.0 / 6.0, 1e-12);
  const SurfaceHeight h = surfaceHeight(s, wholeWindow(s), SurfaceOptions{});
  EXPECT_NEAR(h.mean_cm, 32.0 / 6.0, 1e-12);
  EXPECT_NEAR(h.std_cm, std::sqrt(0.5), 1e-12);
  EXPECT_FALSE(h.definition.empty());
}

TEST(Flux, PlaneFluxPerPeriodUsesTheConvectiveSign) {
  StrobeSeries s = emptySeries(40.0, 3, {kGrain, kGrain});
  // Period 0: centre grain up through 10 (+1), wall grain down through 10 (+1).
  // Period 1: the centre grain back down (-1), the wall grain stays.
  place(s, 0, 0, 20.0, 9.0);
  place(s, 1, 0, 20.0, 11.0);
  place(s, 2, 0, 20.0, 9.0);
  place(s, 0, 1, 1.0, 11.0);
  place(s, 1, 1, 1.0, 9.0);
  place(s, 2, 1, 1.0, 9.0);
  const auto flux = planeFluxPerPeriod(s, 10.0, 0.0, false);
  ASSERT_EQ(flux.size(), 2u);
  EXPECT_EQ(flux[0], 2.0);
  EXPECT_EQ(flux[1], -1.0);
}

}  // namespace
}  // namespace shakebox::analysis
