#include "analysis/velocity_field.h"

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

// One grain per cell whose mean position over the period is the cell centre,
// turned rigidly by θ about the box centre c in one period T. For a rotation
// r1 - c = R(θ)(r0 - c) the displacement over the period is exactly linear in
// the mean position m: (r1 - r0) / T = (2 tan(θ/2) / T) J (m - c), J = +90°.
TEST(VelocityField, RigidRotationGivesExpectedFieldInEveryCell) {
  const double width = 20.0, height = 16.0, cell = 2.0, theta = 0.1, period = 0.4;
  const double cx = 10.0, cy = 8.0;
  const std::size_t nx = 10, ny = 8;
  std::vector<std::int32_t> species(nx * ny, kGrain);
  StrobeSeries s = emptySeries(width, 2, species, period);
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      const double mx = (static_cast<double>(i) + 0.5) * cell - cx;
      const double my = (static_cast<double>(j) + 0.5) * cell - cy;
      // r0 - c = R(-θ/2) (m - c) / cos(θ/2): its midpoint with R(θ) r0 is m.
      const double c = std::cos(-theta / 2), sn = std::sin(-theta / 2), k = 1 / std::cos(theta / 2);
      const double x0 = k * (c * mx - sn * my), y0 = k * (sn * mx + c * my);
      const double x1 = std::cos(theta) * x0 - std::sin(theta) * y0;
      const double y1 = std::sin(theta) * x0 + std::cos(theta) * y0;
      place(s, 0, j * nx + i, cx + x0, cy + y0);
      place(s, 1, j * nx + i, cx + x1, cy + y1);
    }
  }
  FieldOptions options;
  options.cell_cm = cell;
  options.height_cm = height;
  options.min_count = 1;
  const VelocityField f = velocityField(s, wholeWindow(s), options);
  ASSERT_EQ(f.nx(), nx);
  ASSERT_EQ(f.ny(), ny);
  const double omega = 2 * std::tan(theta / 2) / period;
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      const std::size_t c = f.index(i, j);
      const double mx = (static_cast<double>(i) + 0.5) * cell - cx;
      const double my = (static_cast<double>(j) + 0.5) * cell - cy;
      EXPECT_EQ(f.count[c], 1) << i << "," << j;
      EXPECT_EQ(f.mask[c], 0);
      EXPECT_NEAR(f.vx_cm_per_s[c], -omega * my, 1e-12) << i << "," << j;
      EXPECT_NEAR(f.vy_cm_per_s[c], omega * mx, 1e-12) << i << "," << j;
      EXPECT_NEAR(f.speed_cm_per_s[c], omega * std::hypot(mx, my), 1e-12);
    }
  }
  // A rigid rotation has vorticity 2Ω in every interior cell.
  for (std::size_t j = 1; j + 1 < ny; ++j) {
    for (std::size_t i = 1; i + 1 < nx; ++i) {
      EXPECT_EQ(f.vorticity_mask[f.index(i, j)], 0);
      EXPECT_NEAR(f.vorticity_per_s[f.index(i, j)], 2 * omega, 1e-12);
    }
  }
  EXPECT_EQ(f.vorticity_mask[f.index(0, 0)], 1);  // edge cells have no central difference
}

TEST(VelocityField, UniformDriftGivesConstantField) {
  const double width = 12.0, period = 1.0 / 2.8, dx = 0.3, dy = -0.2;
  std::vector<std::int32_t> species(36, kGrain);
  StrobeSeries s = emptySeries(width, 4, species, period);
  for (std::size_t p = 0; p < 4; ++p) {
    for (std::size_t n = 0; n < 36; ++n) {
      const double x0 = 1.0 + 2.0 * static_cast<double>(n % 6);
      const double y0 = 1.5 + 2.0 * static_cast<double>(n / 6);
      place(s, p, n, x0 + dx * static_cast<double>(p), y0 + dy * static_cast<double>(p));
    }
  }
  FieldOptions options;
  options.height_cm = 12.0;
  options.min_count = 3;
  const VelocityField f = velocityField(s, wholeWindow(s), options);
  std::int64_t total = 0;
  for (std::size_t c = 0; c < f.count.size(); ++c) {
    total += f.count[c];
    if (f.mask[c]) continue;
    EXPECT_NEAR(f.vx_cm_per_s[c], dx / period, 1e-12);
    EXPECT_NEAR(f.vy_cm_per_s[c], dy / period, 1e-12);
    EXPECT_NEAR(f.mean_abs_speed_cm_per_s[c], std::hypot(dx, dy) / period, 1e-12);
  }
  EXPECT_EQ(total + f.samples_outside, 36 * 3);  // one sample per grain and period
  // Every grain stays in its cell column (x + 0.9 at most) and each cell gets 3 samples.
  EXPECT_EQ(f.count[f.index(0, 0)], 3);
  EXPECT_EQ(f.mask[f.index(0, 0)], 0);
}

TEST(VelocityField, CellsBelowMinCountAreMaskedWithZeroValuesAndNoNaN) {
  std::vector<std::int32_t> species = {kGrain, kGrain, kGrain};
  StrobeSeries s = emptySeries(8.0, 3, species);
  // Grain 0 sits in cell (0,0) for two periods (2 samples); grains 1, 2 in cell (2,1) (4 samples).
  for (std::size_t p = 0; p < 3; ++p) {
    place(s, p, 0, 1.0, 1.0 + 0.1 * static_cast<double>(p));
    place(s, p, 1, 5.0, 3.0);
    place(s, p, 2, 5.5, 3.0 - 0.1 * static_cast<double>(p));
  }
  FieldOptions options;
  options.height_cm = 6.0;
  options.min_count = 3;
  const VelocityField f = velocityField(s, wholeWindow(s), options);
  EXPECT_EQ(f.count[f.index(0, 0)], 2);
  EXPECT_EQ(f.mask[f.index(0, 0)], 1);
  EXPECT_EQ(f.vy_cm_per_s[f.index(0, 0)], 0.0);
  EXPECT_EQ(f.count[f.index(2, 1)], 4);
  EXPECT_EQ(f.mask[f.index(2, 1)], 0);
  EXPECT_NEAR(f.vy_cm_per_s[f.index(2, 1)], 0.5 * (-0.1 / 0.5), 1e-12);
  for (std::size_t c = 0; c < f.count.size(); ++c) {
    for (const auto* v : {&f.vx_cm_per_s, &f.vy_cm_per_s, &f.speed_cm_per_s,
                          &f.mean_abs_speed_cm_per_s, &f.vorticity_per_s}) {
      EXPECT_TRUE(std::isfinite((*v)[c]));
      if (f.mask[c]) {
        EXPECT_EQ((*v)[c], 0.0);
      }
    }
    if (f.count[c] == 0) {
      EXPECT_EQ(f.mask[c], 1);
    }
  }
}

TEST(VelocityField, NoGrainsGivesAllMaskedAndFinite) {
  StrobeSeries s = emptySeries(10.0, 2, {kWall, kWall});
  FieldOptions options;
  options.height_cm = 10.0;
  const VelocityField f = velocityField(s, wholeWindow(s), options);
  for (std::size_t c = 0; c < f.count.size(); ++c) {
    EXPECT_EQ(f.mask[c], 1);
    EXPECT_EQ(f.count[c], 0);
    EXPECT_EQ(f.vx_cm_per_s[c], 0.0);
  }
}

TEST(VelocityField, IntruderCountsOnlyWhenAsked) {
  StrobeSeries s = emptySeries(4.0, 2, {kGrain, kIntruder});
  place(s, 0, 0, 1.0, 1.0);
  place(s, 1, 0, 1.0, 1.0);
  place(s, 0, 1, 1.2, 1.0);
  place(s, 1, 1, 1.2, 1.5);
  FieldOptions options;
  options.height_cm = 4.0;
  options.min_count = 1;
  const VelocityField grains_only = velocityField(s, wholeWindow(s), options);
  EXPECT_EQ(grains_only.count[0], 1);
  EXPECT_EQ(grains_only.vy_cm_per_s[0], 0.0);
  options.include_intruder = true;
  const VelocityField with_intruder = velocityField(s, wholeWindow(s), options);
  EXPECT_EQ(with_intruder.count[0], 2);
  EXPECT_NEAR(with_intruder.vy_cm_per_s[0], 0.5 * 0.5 / 0.5, 1e-12);
}

TEST(VelocityField, GridEdgesCoverTheBoxWithALastPartialCell) {
  const auto exact = gridEdges(60.0, 2.0);
  ASSERT_EQ(exact.size(), 31u);
  EXPECT_EQ(exact.back(), 60.0);
  const auto partial = gridEdges(5.0, 2.0);
  ASSERT_EQ(partial.size(), 4u);
  EXPECT_EQ(partial[2], 4.0);
  EXPECT_EQ(partial[3], 5.0);
  EXPECT_THROW(gridEdges(5.0, 0.0), Error);
}

TEST(VelocityField, CellAtFindsTheCellAndItsCount) {
  StrobeSeries s = emptySeries(6.0, 2, {kGrain});
  place(s, 0, 0, 3.0, 1.0);
  place(s, 1, 0, 3.0, 1.4);
  FieldOptions options;
  options.height_cm = 4.0;
  options.min_count = 1;
  const VelocityField f = velocityField(s, wholeWindow(s), options);
  const CellValue v = cellAt(f, 3.1, 1.1);
  ASSERT_TRUE(v.inside);
  EXPECT_EQ(v.i, 1u);
  EXPECT_EQ(v.j, 0u);
  EXPECT_EQ(v.count, 1);
  EXPECT_FALSE(v.masked);
  EXPECT_NEAR(v.vy_cm_per_s, 0.4 / 0.5, 1e-12);
  EXPECT_FALSE(cellAt(f, -1.0, 1.0).inside);
  EXPECT_FALSE(cellAt(f, 1.0, 4.5).inside);
}

TEST(VelocityField, MinCountBelowOneIsRejected) {
  StrobeSeries s = emptySeries(6.0, 2, {kGrain});
  FieldOptions options;
  options.height_cm = 4.0;
  options.min_count = 0;
  EXPECT_THROW(velocityField(s, wholeWindow(s), options), Error);
}

}  // namespace
}  // namespace shakebox::analysis
