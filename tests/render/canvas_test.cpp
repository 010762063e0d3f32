#include "render/canvas.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "tests/render/support.h"

namespace shakebox::render {
namespace {

using testing::ink;
using testing::inkStats;
using testing::render;

CanvasOptions withSupersample(int k) {
  CanvasOptions o;
  o.supersample = k;
  return o;
}

TEST(Disk, CoversPiRSquaredPixels) {
  // Black on white: the summed ink is the covered area. The coverage of each
  // rim pixel is exact to about 1/(2k) of a sample, and 8-bit rounding adds
  // at most 1/510 per pixel; over a rim of 2πr pixels that stays below 0.5 %
  // of πr² for r >= 3 px, plus half a pixel.
  for (const int k : {1, 2, 4}) {
    for (const double r : {3.3, 10.0, 20.5}) {
      Canvas c(64, 64, withSupersample(k));
      c.fillDisk({31.37, 32.81}, r, colors::kBlack);
      const testing::InkStats s = inkStats(render(c));
      const double area = M_PI * r * r;
      EXPECT_NEAR(s.total, area, 0.005 * area + 0.5) << "r " << r << " supersample " << k;
      EXPECT_NEAR(s.cx, 31.37, 0.02) << "r " << r << " supersample " << k;
      EXPECT_NEAR(s.cy, 32.81, 0.02) << "r " << r << " supersample " << k;
    }
  }
}

TEST(Disk, EdgeRingTakesItsWidthInsideTheRadius) {
  Canvas c(64, 64);
  c.disk({32, 32}, 20.0, colors::kWhite, colors::kBlack, 3.0);
  const double ring = M_PI * (20.0 * 20.0 - 17.0 * 17.0);
  EXPECT_NEAR(inkStats(render(c)).total, ring, 0.01 * ring);
}

TEST(Line, CoversLengthTimesWidth) {
  Canvas c(120, 60);
  const Stroke s{colors::kBlack, 4.0, Dash::none(), LineCap::Butt};
  c.line({10.0, 20.25}, {110.0, 40.25}, s);  // length √(100² + 20²)
  EXPECT_NEAR(inkStats(render(c)).total, std::hypot(100.0, 20.0) * 4.0, 2.0);
}

TEST(Line, RoundCapsAddAHalfDiskAtEachEnd) {
  Canvas c(120, 40);
  c.line({20.0, 20.0}, {100.0, 20.0}, {colors::kBlack, 6.0, Dash::none(), LineCap::Round});
  EXPECT_NEAR(inkStats(render(c)).total, 80.0 * 6.0 + M_PI * 9.0, 2.0);
}

TEST(Line, DashPatternRepeatsWithItsPeriod) {
  Canvas c(200, 20);
  c.line({10.0, 10.0}, {190.0, 10.0},
         {colors::kBlack, 4.0, Dash{{10.0, 5.0, 0.0, 0.0}}, LineCap::Butt});
  const Image image = render(c);
  for (int period = 0; period < 11; ++period) {
    const int start = 10 + 15 * period;
    for (int x = start + 1; x < start + 9; ++x) EXPECT_GT(ink(image, x, 10), 0.95) << x;
    for (int x = start + 11; x < start + 14 && x < 190; ++x)
      EXPECT_LT(ink(image, x, 10), 0.05) << x;
  }
}

TEST(Arrow, PointsWhereItsVectorPoints) {
  for (int degrees = 0; degrees < 360; degrees += 30) {
    const double t = degrees * M_PI / 180.0;
    const Point tail{100.0, 100.0}, tip{100.0 + 70.0 * std::cos(t), 100.0 + 70.0 * std::sin(t)};
    Canvas c(200, 200);
    c.arrow(tail, tip, {colors::kBlack, 2.0, 14.0, 12.0});
    const Image image = render(c);
    const testing::InkStats s = inkStats(image);
    // The head carries more ink than the shaft: the centroid lies on the
    // tail–tip line, past its middle toward the tip.
    const double ux = std::cos(t), uy = std::sin(t);
    const double along = (s.cx - tail.x) * ux + (s.cy - tail.y) * uy;
    const double across = -(s.cx - tail.x) * uy + (s.cy - tail.y) * ux;
    EXPECT_NEAR(across, 0.0, 0.3) << degrees << " degrees";
    EXPECT_GT(along, 0.5 * 70.0) << degrees << " degrees";
    // The ink reaches the tip and no further (the pixel holding the sharp tip
    // is only partly covered: 0.1 of it counts).
    double reach = 0.0;
    for (int y = 0; y < 200; ++y) {
      for (int x = 0; x < 200; ++x) {
        if (ink(image, x, y) > 0.1)
          reach = std::max(reach, (x + 0.5 - tail.x) * ux + (y + 0.5 - tail.y) * uy);
      }
    }
    EXPECT_NEAR(reach, 70.0, 1.0) << degrees << " degrees";
  }
}

TEST(Polygon, EvenOddStarHasAHoleAndFilledArms) {
  Canvas c(100, 100);
  std::vector<Point> star;
  for (int i = 0; i < 5; ++i) {
    const double t = -M_PI / 2 + i * 4.0 * M_PI / 5.0;  // every second vertex of a pentagon
    star.push_back({50.0 + 45.0 * std::cos(t), 52.0 + 45.0 * std::sin(t)});
  }
  c.fillPolygon(star, colors::kBlack);
  const Image image = render(c);
  EXPECT_LT(ink(image, 50, 52), 0.01);  // the pentagon in the middle is covered twice
  EXPECT_GT(ink(image, 50, 15), 0.99);  // the top arm
  EXPECT_LT(ink(image, 3, 97), 0.01);
}

TEST(Canvas, ClipKeepsDrawingInside) {
  Canvas c(50, 50);
  c.pushClip({10, 10, 20, 20});
  c.fillRect({0, 0, 50, 50}, colors::kBlack);
  c.popClip();
  const Image image = render(c);
  EXPECT_NEAR(inkStats(image).total, 400.0, 0.5);
  EXPECT_GT(ink(image, 15, 15), 0.99);
  EXPECT_LT(ink(image, 35, 15), 0.01);
}

TEST(Canvas, WideCanvasAcrossTilesHasNoSeams) {
  // 1100 px at 4× are 4400 samples: three framebuffer tiles of 2048.
  Canvas c(1100, 40);
  c.line({5.0, 20.3}, {1095.0, 20.3}, {colors::kBlack, 3.0, Dash::none(), LineCap::Butt});
  c.fillDisk({512.0, 6.5}, 5.0, colors::kBlack);  // across the first tile edge (x = 512 px)
  const Image image = render(c);
  double column10 = 0.0;
  for (int y = 14; y < 28; ++y) column10 += ink(image, 10, y);
  for (int x = 10; x < 1090; ++x) {
    double column = 0.0;
    for (int y = 14; y < 28; ++y) column += ink(image, x, y);
    ASSERT_NEAR(column, column10, 0.01) << "column " << x;
  }
  EXPECT_NEAR(inkStats(image, 500, 0, 524, 12).total, M_PI * 25.0, 0.5);
}

TEST(Canvas, SameBytesOnEveryRun) {
  auto draw = [] {
    Canvas c(160, 120);
    c.fillDisk({40.3, 50.7}, 17.2, Color::hex("#0072b2"));
    c.polyline(std::vector<Point>{{5, 100}, {60, 20}, {150, 90}},
               {Color::hex("#d55e00"), 2.5, Dash::dashDot(2.5), LineCap::Round});
    c.text({80, 110}, "0.25 cm s^{-1}", {13, colors::kBlack, HAlign::Center, VAlign::Bottom});
    c.text({150, 60}, "y (cm)", {12, colors::kBlack, HAlign::Center, VAlign::Top, 90});
    return c;
  };
  const Canvas first = draw();
  const Image a = render(first);
  const Image b = render(first);
  const Image c = render(draw());
  EXPECT_EQ(a.bytes(), b.bytes());
  EXPECT_EQ(a.bytes(), c.bytes());
}

TEST(Canvas, TransparentBackgroundKeepsStraightAlpha) {
  CanvasOptions o;
  o.background = colors::kTransparent;
  Canvas c(20, 20, o);
  c.fillRect({0, 0, 10, 20}, Color{1.0f, 0.0f, 0.0f, 0.5f});
  const Image image = render(c);
  EXPECT_EQ(image.at(5, 5)[3], 128);
  EXPECT_EQ(image.at(5, 5)[0], 255);  // straight alpha: the colour itself, not premultiplied
  EXPECT_EQ(image.at(15, 5)[3], 0);
}

TEST(Canvas, BadInputThrowsNamingThePrimitive) {
  Canvas c(10, 10);
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message([&] {
              c.fillDisk({NAN, 1.0}, 2.0, colors::kBlack);
            }).find("disk"),
            std::string::npos);
  EXPECT_NE(message([&] {
              c.fillDisk({1.0, 1.0}, -2.0, colors::kBlack);
            }).find("radius"),
            std::string::npos);
  EXPECT_NE(message([&] { c.line({0, 0}, {1, INFINITY}, {}); }).find("line"), std::string::npos);
  EXPECT_NE(message([&] {
              c.fillPolygon(std::vector<Point>{{0, 0}, {1, 1}}, colors::kBlack);
            }).find("at least 3"),
            std::string::npos);
  EXPECT_NE(message([] { Canvas(0, 10); }).find("0x10"), std::string::npos);
  EXPECT_NE(message([] { Canvas(10, 10, withSupersample(9)); }).find("supersample"),
            std::string::npos);
  EXPECT_THROW(c.popClip(), std::logic_error);
  EXPECT_TRUE(c.drawList().vertices.empty());  // nothing half-recorded
}

TEST(Renderer, RunsOnTheOffscreenSoftwareContext) {
  Renderer& r = testing::sharedRenderer();
  EXPECT_EQ(r.context().backend(), "OSMesa");
  EXPECT_FALSE(r.glRenderer().empty());
  // An OpenGL 3.3 or later core profile (llvmpipe gives 4.5, softpipe 3.3).
  const std::string v = r.glVersion();
  EXPECT_TRUE(v.rfind("3.3", 0) == 0 || v.rfind("4.", 0) == 0) << v;
  EXPECT_NE(v.find("Core Profile"), std::string::npos) << v;
}

}  // namespace
}  // namespace shakebox::render
