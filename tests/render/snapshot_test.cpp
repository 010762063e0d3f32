#include "render/snapshot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "render/field.h"
#include "render/schematic.h"
#include "tests/render/fixtures.h"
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

void expectColor(const Image& image, Point p, Color c, const char* what) {
  const std::uint8_t* px = image.at(int(p.x), int(p.y));
  EXPECT_NEAR(px[0], c.r * 255.0, 2.0) << what;
  EXPECT_NEAR(px[1], c.g * 255.0, 2.0) << what;
  EXPECT_NEAR(px[2], c.b * 255.0, 2.0) << what;
}

std::size_t firstOf(const testing::PackingFixture& p, std::int32_t species) {
  return std::size_t(std::find(p.species.begin(), p.species.end(), species) - p.species.begin());
}

TEST(Snapshot, WallsIntruderAndGrainsAreDistinguishable) {
  const testing::PackingFixture p = testing::makePacking();
  for (const SnapshotColor mode : {SnapshotColor::Species, SnapshotColor::Size}) {
    Canvas c(420, 320);
    SnapshotOptions o;
    o.color = mode;
    const AxesLayout layout = drawSnapshot(c, c.bounds(), p.data(), o);
    const Image image = render(c);
    const std::size_t wall = firstOf(p, kSpeciesWall), grain = firstOf(p, kSpeciesGrain);
    const std::size_t intruder = firstOf(p, kSpeciesIntruder);
    expectColor(image, layout.map({p.x_cm[intruder], p.y_cm[intruder]}), Color::rgb8(213, 94, 0),
                "intruder");
    expectColor(image, layout.map({p.x_cm[wall], p.y_cm[wall]}), Color::rgb8(105, 105, 105),
                "wall");
    const Color grain_color = mode == SnapshotColor::Species
                                  ? Color::rgb8(154, 184, 214)
                                  : Colormap::viridis()((p.radius_cm[grain] - 0.85) / 0.3);
    // Size mode: the range is the grains' own (close to [0.85, 1.15]); allow for that.
    const std::uint8_t* g =
        image.at(int(layout.map.px(p.x_cm[grain])), int(layout.map.py(p.y_cm[grain])));
    EXPECT_NEAR(g[1], grain_color.g * 255.0, mode == SnapshotColor::Species ? 2.0 : 12.0);
  }
}

TEST(Snapshot, SpeedColoursRunFromDarkToYellow) {
  const testing::PackingFixture p = testing::makePacking();
  Canvas c(460, 320);
  SnapshotOptions o;
  o.color = SnapshotColor::Speed;
  const AxesLayout layout = drawSnapshot(c, c.bounds(), p.data(), o);
  const Image image = render(c);
  std::size_t fastest = 0, slowest = 0;
  for (std::size_t i = 0; i < p.species.size(); ++i) {
    if (p.species[i] != kSpeciesGrain) continue;
    if (p.species[fastest] != kSpeciesGrain || p.speed_cm_per_s[i] > p.speed_cm_per_s[fastest])
      fastest = i;
    if (p.species[slowest] != kSpeciesGrain || p.speed_cm_per_s[i] < p.speed_cm_per_s[slowest])
      slowest = i;
  }
  const double max = p.speed_cm_per_s[fastest];
  expectColor(image, layout.map({p.x_cm[fastest], p.y_cm[fastest]}), Colormap::viridis()(1.0),
              "fastest");
  expectColor(image, layout.map({p.x_cm[slowest], p.y_cm[slowest]}),
              Colormap::viridis()(p.speed_cm_per_s[slowest] / max), "slowest");
  // The colour bar sits right of the data with its own frame.
  const Rect d = layout.map.pixels();
  EXPECT_GT(
      inkStats(image, int(d.right()) + 14, int(d.y), int(d.right()) + 28, int(d.bottom())).total,
      100.0);
}

TEST(Snapshot, AspectIsPreservedAndDisksAreRound) {
  const testing::PackingFixture p = testing::makePacking();
  Canvas c(300, 500);  // a tall image for a wide box: the data rectangle shrinks, not the cm
  const AxesLayout layout = drawSnapshot(c, c.bounds(), p.data());
  EXPECT_NEAR(layout.map.pixelsPerUnitX() / layout.map.pixelsPerUnitY(), 1.0, 0.01);
  const std::size_t intruder = firstOf(p, kSpeciesIntruder);
  const Point centre = layout.map({p.x_cm[intruder], p.y_cm[intruder]});
  const double r = 4.0 * layout.map.pixelsPerUnitX();
  const Image image = render(c);
  // The intruder's black rim: at distance r along x and along y, both inked.
  EXPECT_GT(ink(image, int(centre.x + r - 0.7), int(centre.y)), 0.6);
  EXPECT_GT(ink(image, int(centre.x), int(centre.y - r + 0.7)), 0.6);
}

TEST(Snapshot, BadInputNamesTheArray) {
  testing::PackingFixture p = testing::makePacking();
  Axes ax;
  SnapshotData d = p.data();
  d.y_cm = d.y_cm.subspan(1);
  EXPECT_NE(invalidArgument([&] { addSnapshot(ax, d); }).find("y_cm has"), std::string::npos);
  p.x_cm[7] = NAN;
  EXPECT_NE(invalidArgument([&] { addSnapshot(ax, p.data()); }).find("particle 7"),
            std::string::npos);
  p = testing::makePacking();
  p.radius_cm[3] = 0.0;
  EXPECT_NE(invalidArgument([&] { addSnapshot(ax, p.data()); }).find("radius_cm[3]"),
            std::string::npos);
  p = testing::makePacking();
  p.species[4] = 7;
  EXPECT_NE(invalidArgument([&] { addSnapshot(ax, p.data()); }).find("species[4] is 7"),
            std::string::npos);
  p = testing::makePacking();
  SnapshotOptions speed;
  speed.color = SnapshotColor::Speed;
  SnapshotData no_speed = p.data();
  no_speed.speed_cm_per_s = {};
  EXPECT_NE(invalidArgument([&] { addSnapshot(ax, no_speed, speed); }).find("speed_cm_per_s"),
            std::string::npos);
  EXPECT_NE(invalidArgument([&] { addSnapshot(ax, SnapshotData{}); }).find("no particles"),
            std::string::npos);
}

VectorFieldData oneRow(const std::vector<double>& edges, const std::vector<double>& vx,
                       const std::vector<double>& vy, const std::vector<std::uint8_t>& mask) {
  static const std::vector<double> y_edges{0.0, 10.0};
  return {edges, y_edges, vx, vy, mask};
}

TEST(Field, ArrowsPointAlongTheVelocity) {
  const std::vector<double> edges{0.0, 10.0};
  for (int degrees = 15; degrees < 360; degrees += 45) {
    const double t = degrees * M_PI / 180.0;
    const std::vector<double> vx{3.0 * std::cos(t)}, vy{3.0 * std::sin(t)};
    Axes ax;
    ax.frame = false;
    FieldOptions o;
    o.reference_arrow = false;
    addVectorField(ax, oneRow(edges, vx, vy, {}), o);
    Canvas c(200, 200);
    const AxesLayout layout = drawAxes(c, c.bounds(), ax);
    const testing::InkStats s = inkStats(render(c));
    ASSERT_GT(s.total, 20.0);
    // The head holds more ink than the shaft: the centroid moves off the
    // cell centre toward the tip. World y is up, pixel y down.
    const Point centre = layout.map({5.0, 5.0});
    const double angle = std::atan2(-(s.cy - centre.y), s.cx - centre.x);
    const double error = std::remainder(angle - t, 2.0 * M_PI);
    EXPECT_NEAR(error, 0.0, 0.05) << degrees << " degrees";
  }
}

TEST(Field, ArrowLengthIsProportionalToSpeed) {
  const std::vector<double> edges{0.0, 10.0, 20.0, 30.0};
  const std::vector<double> vx{1.0, 2.0, 0.5}, vy{0.0, 0.0, 0.0};
  Axes ax;
  ax.frame = false;
  FieldOptions o;
  o.reference_arrow = false;
  o.arrow_scale_s = 4.0;  // 4 cm of arrow per cm/s
  addVectorField(ax, oneRow(edges, vx, vy, {}), o);
  Canvas c(310, 110);
  const AxesLayout layout = drawAxes(c, c.bounds(), ax);
  const Image image = render(c);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto s = inkStats(image, int(layout.map.px(10.0 * double(i))) + 1, 0,
                            int(layout.map.px(10.0 * double(i + 1))) - 1, 109, 0.3);
    const double expected = vx[i] * 4.0 * layout.map.pixelsPerUnitX();
    EXPECT_NEAR(s.x1 + 1 - s.x0, expected, 1.5) << "cell " << i;
  }
}

TEST(Field, MaskedCellsStayEmpty) {
  const std::vector<double> edges{0.0, 10.0, 20.0, 30.0};
  const std::vector<double> vx{2.0, NAN, 2.0}, vy{1.0, NAN, 1.0};
  Axes ax;
  ax.frame = false;
  FieldOptions o;
  o.reference_arrow = false;
  addVectorField(ax, oneRow(edges, vx, vy, {0, 1, 0}), o);
  Canvas c(310, 110);
  const AxesLayout layout = drawAxes(c, c.bounds(), ax);
  const Image image = render(c);
  const auto masked =
      inkStats(image, int(layout.map.px(10.0)) + 1, 0, int(layout.map.px(20.0)) - 1, 109);
  const auto open =
      inkStats(image, int(layout.map.px(0.0)) + 1, 0, int(layout.map.px(10.0)) - 1, 109);
  EXPECT_LT(masked.total, 0.01);
  EXPECT_GT(open.total, 30.0);
}

TEST(Field, ReferenceArrowIsDrawnWithItsValue) {
  const testing::FieldFixture f = testing::makeField();
  Axes ax;
  FieldOptions o;
  o.reference_cm_per_s = 2.0;
  addVectorField(ax, f.data(), o);
  Canvas c(400, 340);
  const AxesLayout layout = drawAxes(c, c.bounds(), ax);
  const Image image = render(c);
  const Rect d = layout.map.pixels();
  // The key's box at the top right: frame, arrow and "2 cm s⁻¹".
  EXPECT_GT(
      inkStats(image, int(d.right()) - 110, int(d.y) + 4, int(d.right()) - 5, int(d.y) + 30).total,
      60.0);
  EXPECT_GT(autoArrowScale(f.data()), 0.0);
}

TEST(Field, BadInputNamesTheArray) {
  const std::vector<double> edges{0.0, 10.0, 20.0};
  Axes ax;
  const std::vector<double> one{1.0};
  EXPECT_NE(invalidArgument([&] {
              addVectorField(ax, oneRow(edges, one, one, {}));
            }).find("vx_cm_per_s has 1 values, expected nx*ny = 2*1 = 2"),
            std::string::npos);
  const std::vector<double> bad_edges{0.0, 10.0, 5.0};
  const std::vector<double> two{1.0, 1.0};
  EXPECT_NE(invalidArgument([&] {
              addVectorField(ax, oneRow(bad_edges, two, two, {}));
            }).find("x_edges_cm[2]"),
            std::string::npos);
  const std::vector<double> nan_vx{1.0, NAN};
  EXPECT_NE(invalidArgument([&] {
              addVectorField(ax, oneRow(edges, nan_vx, two, {}));
            }).find("cell (ix 1, iy 0)"),
            std::string::npos);
  FieldOptions zero_scale;
  zero_scale.arrow_scale_s = 0.0;
  EXPECT_NE(invalidArgument([&] {
              addVectorField(ax, oneRow(edges, two, two, {}), zero_scale);
            }).find("arrow scale"),
            std::string::npos);
}

TEST(Schematic, DrawsBandsArrowsAndLabels) {
  Axes ax;
  addFluxSchematic(ax);
  Canvas c(360, 400);
  const AxesLayout layout = drawAxes(c, c.bounds(), ax);
  const Image image = render(c);
  const double W = 60.0, H = 55.0;
  // Central band tinted blue, wall bands orange (sampled away from lines and arrows).
  const std::uint8_t* centre =
      image.at(int(layout.map.px(0.5 * W - 8.0)), int(layout.map.py(0.1 * H)));
  const std::uint8_t* wall = image.at(int(layout.map.px(0.06 * W)), int(layout.map.py(0.1 * H)));
  EXPECT_GT(centre[2], centre[0]);
  EXPECT_GT(wall[0], wall[2]);
  // The j_centre arrow points up: its dark blue runs from the tail to the tip,
  // and it is wider just below the tip (the head) than along the shaft.
  const double x = layout.map.px(0.5 * W), D = 0.5 * H, len = 0.22 * H;
  auto darkBlue = [&](int px, int y) {
    const std::uint8_t* p = image.at(px, y);
    return p[0] < 100 && p[2] > p[0] + 50;
  };
  auto rowWidth = [&](double y) {
    int n = 0;
    for (int px = int(x) - 12; px <= int(x) + 12; ++px) n += darkBlue(px, int(y)) ? 1 : 0;
    return n;
  };
  const double tip = layout.map.py(D + 0.5 * len), tail = layout.map.py(D - 0.5 * len);
  const double head_length = std::max(10.0, 3.0 * layout.map.pixelsPerUnitX());
  const int shaft = rowWidth(0.5 * (tip + head_length + tail));
  EXPECT_GE(shaft, 3);
  EXPECT_GE(rowWidth(tip + 0.75 * head_length), shaft + 3);
  EXPECT_EQ(rowWidth(tip - 2.0), 0);
  EXPECT_EQ(rowWidth(tail + 2.0), 0);
  EXPECT_GE(rowWidth(tail - 1.0), shaft - 1);
}

TEST(Schematic, BadSpecThrowsNamingTheField) {
  Axes ax;
  SchematicSpec s;
  s.central_half_width = 0.6;
  EXPECT_NE(invalidArgument([&] { addFluxSchematic(ax, s); }).find("central_half_width"),
            std::string::npos);
  s = {};
  s.box_width_cm = -1.0;
  EXPECT_NE(invalidArgument([&] { addFluxSchematic(ax, s); }).find("box_width_cm"),
            std::string::npos);
}

}  // namespace
}  // namespace shakebox::render
