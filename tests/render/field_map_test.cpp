// Colour maps of coarse-grained fields, principal-stress crosses and force
// networks: what is drawn where, measured on the rendered pixels.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/force_network.h"
#include "render/scalar_field.h"
#include "tests/render/support.h"

namespace shakebox::render {
namespace {

using testing::ink;
using testing::inkStats;
using testing::render;

template <class F>
std::string invalidArgument(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no exception";
}

// A 4 × 3 grid of 2 cm cells, values 0 … 11 by cell index.
struct Grid {
  std::vector<double> x{1.0, 3.0, 5.0, 7.0}, y{1.0, 3.0, 5.0};
  std::vector<double> values;
  std::vector<std::uint8_t> masked;
  Grid() {
    for (int k = 0; k < 12; ++k) values.push_back(k);
  }
  ScalarFieldData data() const { return {x, y, 2.0, values, masked}; }
};

TEST(ScalarField, EachCellHasItsValuesColour) {
  Grid g;
  g.masked.assign(12, 0);
  g.masked[5] = 1;
  Canvas c(500, 400);
  Axes axes;
  ScalarFieldOptions o;
  o.label = "value (1)";
  addScalarField(axes, g.data(), o);
  const AxesLayout layout = drawAxes(c, c.bounds(), axes);
  const Image image = render(c);
  ASSERT_TRUE(axes.colorbar.has_value());
  EXPECT_EQ(axes.colorbar->scale.lo, 0.0);
  EXPECT_EQ(axes.colorbar->scale.hi, 11.0);
  for (int k = 0; k < 12; ++k) {
    const Point p = layout.map({g.x[k % 4], g.y[k / 4]});
    const std::uint8_t* px = image.at(int(p.x), int(p.y));
    const Color want = k == 5 ? Color::rgb8(236, 236, 236) : Colormap::viridis()(k / 11.0);
    EXPECT_NEAR(px[0], want.r * 255.0, 2.0) << "cell " << k;
    EXPECT_NEAR(px[1], want.g * 255.0, 2.0) << "cell " << k;
    EXPECT_NEAR(px[2], want.b * 255.0, 2.0) << "cell " << k;
  }
}

TEST(ScalarField, CellsUnderTheIntruderStayOutOfTheColourRange) {
  // The intruder over cell 11 (the largest value): the range ends at 10.
  Grid g;
  ScalarFieldOptions o;
  o.intruder = CircleCm{7.0, 5.0, 0.5};
  Axes axes;
  addScalarField(axes, g.data(), o);
  EXPECT_EQ(axes.colorbar->scale.lo, 0.0);
  EXPECT_EQ(axes.colorbar->scale.hi, 10.0);
}

TEST(ScalarField, CrossArmsLieAlongThePrincipalAxesWithLengthsByStress) {
  // One 10 cm cell, a compression of 4 along x and 1 along y: the cross's
  // arms are horizontal and vertical, 0.9 of half the spacing for σ₁ (the
  // scale) and a quarter of that for σ₂, black on the map's bright end.
  const std::vector<double> x{0.0}, y{0.0}, value{1.0}, stress{4.0, 1.0}, angle{0.0};
  ScalarFieldOptions o;
  o.vmin = 0.0;
  o.vmax = 1.0;  // value 1: viridis' yellow
  o.crosses = PrincipalCrosses{stress, angle, 1, 4.0};
  Canvas c(400, 400);
  Axes axes;
  axes.frame = false;
  addScalarField(axes, {x, y, 10.0, value, {}}, o);
  const AxesLayout layout = drawAxes(c, c.bounds(), axes);
  const Image image = render(c);
  const Point centre = layout.map({0.0, 0.0});
  const double long_px = 0.9 * 5.0 * layout.map.pixelsPerUnitX(), short_px = 0.25 * long_px;
  auto dark = [&](double dx, double dy) {
    const std::uint8_t* px =
        image.at(int(std::lround(centre.x + dx)), int(std::lround(centre.y + dy)));
    // Viridis' yellow is (253, 231, 37); a 1.3 px black line over it
    // darkens the pixels it covers by at least half.
    return px[0] < 130 && px[1] < 120;
  };
  EXPECT_TRUE(dark(0.8 * long_px, 0.0));
  EXPECT_TRUE(dark(-0.8 * long_px, 0.0));
  EXPECT_FALSE(dark(1.1 * long_px, 0.0));
  EXPECT_TRUE(dark(0.0, 0.8 * short_px));
  EXPECT_TRUE(dark(0.0, -0.8 * short_px));
  EXPECT_FALSE(dark(0.0, 1.5 * short_px));
  EXPECT_FALSE(dark(0.5 * long_px, 0.5 * long_px));
}

TEST(ScalarField, BadInputIsNamed) {
  Grid g;
  g.values.pop_back();
  EXPECT_NE(invalidArgument([&] {
              Axes a;
              addScalarField(a, g.data(), {});
            }).find("values has 11 values, expected 12"),
            std::string::npos);
  Grid nan;
  nan.values[3] = NAN;
  EXPECT_NE(invalidArgument([&] {
              Axes a;
              addScalarField(a, nan.data(), {});
            }).find("(ix 3, iy 0) is not finite"),
            std::string::npos);
  Grid all;
  all.masked.assign(12, 1);
  EXPECT_NE(invalidArgument([&] {
              Axes a;
              addScalarField(a, all.data(), {});
            }).find("every cell is masked"),
            std::string::npos);
  Grid uneven;
  uneven.x[2] = 5.5;
  EXPECT_NE(invalidArgument([&] {
              Axes a;
              addScalarField(a, uneven.data(), {});
            }).find("x_cm[2]"),
            std::string::npos);
  Grid g2;
  ScalarFieldOptions empty_range;
  empty_range.vmin = 3.0;
  empty_range.vmax = 3.0;
  EXPECT_NE(invalidArgument([&] {
              Axes a;
              addScalarField(a, g2.data(), empty_range);
            }).find("colour range [3, 3] is empty"),
            std::string::npos);
}

TEST(ForceNetwork, LineWidthIsProportionalToTheNormalForce) {
  // Two horizontal contacts, 1 and 4 dyn: the ink across each line, a
  // column through its middle, is its width; the stronger one 4 times as wide.
  const std::vector<double> x1{1.0, 1.0}, y1{2.0, 6.0}, x2{9.0, 9.0}, y2{2.0, 6.0};
  const std::vector<double> force{1.0, 4.0};
  Canvas c(400, 400);
  Axes axes;
  axes.frame = false;
  axes.x.min = 0.0;
  axes.x.max = 10.0;
  axes.y.min = 0.0;
  axes.y.max = 8.0;
  ForceNetworkOptions o;
  o.max_width_px = 12.0;
  o.key = false;
  o.color = colors::kBlack;
  addForceNetwork(axes, {x1, y1, x2, y2, force}, o);
  const AxesLayout layout = drawAxes(c, c.bounds(), axes);
  const Image image = render(c);
  auto widthAt = [&](double y_cm) {
    const Point p = layout.map({5.0, y_cm});
    double sum = 0.0;
    for (int dy = -20; dy <= 20; ++dy) sum += ink(image, int(p.x), int(p.y) + dy);
    return sum;
  };
  EXPECT_NEAR(widthAt(6.0), 12.0, 0.6);
  EXPECT_NEAR(widthAt(2.0), 3.0, 0.6);
}

TEST(ForceNetwork, BadInputIsNamed) {
  const std::vector<double> one{1.0}, two{1.0, 2.0}, nan{NAN};
  EXPECT_NE(invalidArgument([&] {
              Axes a;
              addForceNetwork(a, {one, one, one, two, one});
            }).find("y2_cm has 2 values but normal_dyn has 1"),
            std::string::npos);
  EXPECT_NE(invalidArgument([&] {
              Axes a;
              addForceNetwork(a, {one, one, one, one, nan});
            }).find("contact 0"),
            std::string::npos);
}

}  // namespace
}  // namespace shakebox::render
