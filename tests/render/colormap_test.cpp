#include "render/colormap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace shakebox::render {
namespace {

// CIE L* (D65) of an sRGB colour: the lightness a perceptually uniform map
// must change steadily.
double lightness(const Color& c) {
  auto linear = [](double v) {
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
  };
  const double y = 0.2126 * linear(c.r) + 0.7152 * linear(c.g) + 0.0722 * linear(c.b);
  return y > 216.0 / 24389.0 ? 116.0 * std::cbrt(y) - 16.0 : y * 24389.0 / 27.0;
}

TEST(Viridis, EndsAreTheTableEnds) {
  const Colormap& v = Colormap::viridis();
  EXPECT_FLOAT_EQ(v(0.0).r, 0.267004f);
  EXPECT_FLOAT_EQ(v(0.0).g, 0.004874f);
  EXPECT_FLOAT_EQ(v(0.0).b, 0.329415f);
  EXPECT_FLOAT_EQ(v(1.0).r, 0.993248f);
  EXPECT_FLOAT_EQ(v(1.0).g, 0.906157f);
  EXPECT_FLOAT_EQ(v(1.0).b, 0.143936f);
  // 0.5 falls halfway between entries 127 and 128: linear interpolation.
  EXPECT_NEAR(v(0.5).g, 0.5 * (0.563265 + 0.566949), 1e-6);
  EXPECT_NEAR(v(0.5).r, 0.5 * (0.128729 + 0.127568), 1e-6);
}

TEST(Viridis, LightnessRisesSteadily) {
  const Colormap& v = Colormap::viridis();
  double previous = lightness(v(0.0));
  EXPECT_NEAR(previous, 16.0, 2.0);  // dark blue
  for (int i = 1; i <= 255; ++i) {
    const double l = lightness(v(i / 255.0));
    // Monotonic, and about as fast everywhere (79 units of L* over 255 steps).
    EXPECT_GT(l - previous, 0.15) << "step " << i;
    EXPECT_LT(l - previous, 0.5) << "step " << i;
    previous = l;
  }
  EXPECT_NEAR(previous, 92.0, 2.0);  // light yellow
}

TEST(Viridis, ClampsOutsideAndShowsNaNAsGrey) {
  const Colormap& v = Colormap::viridis();
  EXPECT_FLOAT_EQ(v(-3.0).r, v(0.0).r);
  EXPECT_FLOAT_EQ(v(7.0).g, v(1.0).g);
  EXPECT_FLOAT_EQ(v(NAN).r, 0.5f);
  EXPECT_FLOAT_EQ(v(NAN).g, 0.5f);
}

TEST(ColorScale, MapsTheRangeOntoTheMap) {
  const ColorScale s{&Colormap::viridis(), 0.85, 1.15};
  EXPECT_FLOAT_EQ(s(0.85).b, Colormap::viridis()(0.0).b);
  EXPECT_FLOAT_EQ(s(1.15).r, Colormap::viridis()(1.0).r);
  EXPECT_FLOAT_EQ(s(1.0).g, Colormap::viridis()(0.5).g);
}

TEST(Colormap, UnknownNameThrowsListingKnownOnes) {
  try {
    Colormap::byName("jet");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'jet'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("viridis"), std::string::npos);
  }
  EXPECT_EQ(&Colormap::byName("viridis"), &Colormap::viridis());
}

TEST(Color, HexParsesAndRejectsGarbage) {
  const Color c = Color::hex("#ff8000");
  EXPECT_FLOAT_EQ(c.r, 1.0f);
  EXPECT_FLOAT_EQ(c.g, 128.0f / 255.0f);
  EXPECT_FLOAT_EQ(c.b, 0.0f);
  EXPECT_FLOAT_EQ(c.a, 1.0f);
  EXPECT_FLOAT_EQ(Color::hex("#00000080").a, 128.0f / 255.0f);
  EXPECT_THROW(Color::hex("ff8000"), std::invalid_argument);
  EXPECT_THROW(Color::hex("#ff80zz"), std::invalid_argument);
  EXPECT_THROW(Color::hex("#fff"), std::invalid_argument);
}

TEST(Color, SeriesColoursAreDistinct) {
  for (std::size_t i = 0; i < 7; ++i) {
    for (std::size_t j = i + 1; j < 7; ++j) {
      const Color a = seriesColor(i), b = seriesColor(j);
      const double d = std::fabs(a.r - b.r) + std::fabs(a.g - b.g) + std::fabs(a.b - b.b);
      EXPECT_GT(d, 0.3) << i << " vs " << j;
    }
  }
}

}  // namespace
}  // namespace shakebox::render
