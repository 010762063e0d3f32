#include "render/plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "render/figure.h"
#include "tests/render/support.h"

namespace shakebox::render {
namespace {

using testing::ink;
using testing::inkStats;
using testing::render;

std::string drawError(const Axes& axes, Rect area = {0, 0, 300, 200}) {
  Canvas c(300, 200);
  try {
    drawAxes(c, area, axes);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no exception";
}

Axes fixedAxes() {
  Axes ax;
  ax.x.min = 0.0;
  ax.x.max = 10.0;
  ax.y.min = 0.0;
  ax.y.max = 1.0;
  ax.x.label = "D (cm)";
  ax.y.label = "\u03a6 (particles period^{-1})";
  return ax;
}

TEST(Axes, TickLabelsLandUnderTheirTicks) {
  Canvas c(400, 300);
  const AxesStyle style;
  const AxesLayout layout = drawAxes(c, c.bounds(), fixedAxes(), style);
  ASSERT_EQ(layout.x_ticks.values, (std::vector<double>{0, 2, 4, 6, 8, 10}));
  ASSERT_EQ(layout.y_ticks.values, (std::vector<double>{0, 0.2, 0.4, 0.6, 0.8, 1.0}));
  const Image image = render(c);
  const Rect d = layout.map.pixels();
  const int label_top = int(d.bottom() + style.tick_length_px + 1);
  // Down to just below the digits' cap height, above the axis label.
  const int label_bottom = int(d.bottom() + style.tick_length_px + style.pad_px +
                               c.font().capHeight(style.tick_px) + 1.0);
  for (const double v : layout.x_ticks.values) {
    const double x = layout.map.px(v);
    // The tick mark: just below the frame.
    const auto mark = inkStats(image, int(x) - 5, int(d.bottom()) + 1, int(x) + 5,
                               int(d.bottom() + style.tick_length_px) - 1);
    EXPECT_NEAR(mark.cx, x, 0.6) << "tick mark at " << v;
    // The label: centred under it.
    const auto label = inkStats(image, int(x) - 20, label_top, int(x) + 20, label_bottom, 0.3);
    ASSERT_GT(label.total, 5.0) << "no label under tick " << v;
    EXPECT_NEAR(0.5 * (label.x0 + label.x1 + 1), x, 1.0) << "label of tick " << v;
  }
  for (const double v : layout.y_ticks.values) {
    const double y = layout.map.py(v);
    // Right of the rotated axis label: "0.2" is about 18 px wide.
    const auto label = inkStats(image, int(d.x - style.tick_length_px - style.pad_px - 26),
                                int(y) - 12, int(d.x - style.tick_length_px) - 1, int(y) + 12, 0.3);
    ASSERT_GT(label.total, 5.0) << "no label beside tick " << v;
    EXPECT_NEAR(0.5 * (label.y0 + label.y1 + 1), y, 1.0) << "label of tick " << v;
    EXPECT_LE(label.x1, d.x - style.tick_length_px - 1) << "label of tick " << v;
  }
}

TEST(Axes, LabelsAndTitleStayInsideTheImage) {
  Canvas c(300, 220);
  Axes ax = fixedAxes();
  ax.title = "f = 2.8 Hz";
  drawAxes(c, c.bounds(), ax);
  const Image image = render(c);
  // Nothing touches the outer two pixels: margins leave room for every label.
  for (int x = 0; x < 300; ++x) {
    for (const int y : {0, 1, 218, 219}) ASSERT_LT(ink(image, x, y), 0.02) << x << "," << y;
  }
  for (int y = 0; y < 220; ++y) {
    for (const int x : {0, 1, 298, 299}) ASSERT_LT(ink(image, x, y), 0.02) << x << "," << y;
  }
}

TEST(Axes, AutoscaleWidensToNiceLimits) {
  Axes ax;
  ax.plot({0.13, 0.5, 0.87}, {-0.05, 1.0, 1.55});
  const Bounds b = axesLimits(ax);
  EXPECT_EQ(b.x0, 0.1);
  EXPECT_EQ(b.x1, 0.9);
  EXPECT_EQ(b.y0, -0.5);
  EXPECT_EQ(b.y1, 2.0);
  Axes flat;
  flat.plot({0.0, 1.0}, {3.0, 3.0});  // constant data still gets a range
  const Bounds f = axesLimits(flat);
  EXPECT_LT(f.y0, 3.0);
  EXPECT_GT(f.y1, 3.0);
}

TEST(Axes, EmptySeriesThrowsNamingIt) {
  Axes ax = fixedAxes();
  ax.plot({}, {}, "with intruder");
  const std::string e = drawError(ax);
  EXPECT_NE(e.find("series 'with intruder'"), std::string::npos) << e;
  EXPECT_NE(e.find("empty"), std::string::npos) << e;
}

TEST(Axes, NaNValueThrowsUnlessGapsAreAsked) {
  Axes ax;
  ax.x.min = 0.0;
  ax.x.max = 4.0;
  ax.y.min = 0.0;
  ax.y.max = 2.0;
  ax.frame = false;
  ax.plot({0, 1, 2, 3, 4}, {1, 1, NAN, 1, 1}, "flux");
  const std::string e = drawError(ax);
  EXPECT_NE(e.find("y[2] is nan"), std::string::npos) << e;
  EXPECT_NE(e.find("gaps_at_nan"), std::string::npos) << e;

  ax.series[0].gaps_at_nan = true;
  ax.legend = LegendPlace::None;
  Canvas c(200, 100);
  const AxesLayout layout = drawAxes(c, c.bounds(), ax);
  const Image image = render(c);
  const int y = int(layout.map.py(1.0));
  EXPECT_GT(ink(image, int(layout.map.px(0.5)), y), 0.5);
  EXPECT_LT(ink(image, int(layout.map.px(2.0)), y), 0.02);  // the gap
  EXPECT_GT(ink(image, int(layout.map.px(3.5)), y), 0.5);

  Axes inf_x = fixedAxes();
  inf_x.plot({0, INFINITY}, {0, 1});
  EXPECT_NE(drawError(inf_x).find("x[1] is inf"), std::string::npos);
}

TEST(Axes, ZeroSizeRangeThrowsNamingTheAxis) {
  Axes ax = fixedAxes();
  ax.x.min = 2.0;
  ax.x.max = 2.0;
  const std::string e = drawError(ax);
  EXPECT_NE(e.find("x axis range [2, 2] is empty"), std::string::npos) << e;
  Axes reversed = fixedAxes();
  reversed.y.min = 1.0;
  reversed.y.max = 0.0;
  EXPECT_NE(drawError(reversed).find("y axis range [1, 0]"), std::string::npos);
}

TEST(Axes, OtherBadInputThrows) {
  Axes lengths = fixedAxes();
  lengths.plot({0, 1, 2}, {0, 1});
  EXPECT_NE(drawError(lengths).find("x has 3 values but y has 2"), std::string::npos);
  Axes negative = fixedAxes();
  negative.plot({0, 1}, {0, 1}).y_err = {0.1, -0.1};
  EXPECT_NE(drawError(negative).find("y_err[1]"), std::string::npos);
  Axes nothing;
  EXPECT_NE(drawError(nothing).find("nothing to draw"), std::string::npos);
  EXPECT_NE(drawError(fixedAxes(), {0, 0, 30, 30}).find("no room"), std::string::npos);
}

TEST(Axes, SeriesGetDistinctColoursAndDashes) {
  Axes ax;
  ax.x.min = 0.0;
  ax.x.max = 1.0;
  ax.y.min = 0.0;
  ax.y.max = 3.0;
  ax.frame = false;
  ax.legend = LegendPlace::None;
  for (int i = 0; i < 2; ++i) ax.plot({0.0, 1.0}, {1.0 + i, 1.0 + i}).line_width_px = 3.0;
  Canvas c(300, 150);
  const AxesLayout layout = drawAxes(c, c.bounds(), ax);
  const Image image = render(c);
  // Series 0 solid black, series 1 dashed orange: count inked pixels along each.
  int solid = 0, dashed = 0;
  const int y0 = int(layout.map.py(1.0)), y1 = int(layout.map.py(2.0));
  for (int x = int(layout.map.px(0.05)); x < int(layout.map.px(0.95)); ++x) {
    solid += ink(image, x, y0) > 0.5 ? 1 : 0;
    dashed += ink(image, x, y1) > 0.3 ? 1 : 0;
    if (ink(image, x, y1) > 0.3) {
      EXPECT_GT(image.at(x, y1)[0], image.at(x, y1)[2]);  // orange
    }
  }
  const int span = int(layout.map.px(0.95)) - int(layout.map.px(0.05));
  EXPECT_EQ(solid, span);
  EXPECT_LT(dashed, 0.8 * span);
  EXPECT_GT(dashed, 0.4 * span);
}

TEST(Legend, AutoPlacementAvoidsTheData) {
  auto draw = [](bool named) {
    Axes ax;
    ax.x.min = 0.0;
    ax.x.max = 1.0;
    ax.y.min = 0.0;
    ax.y.max = 1.0;
    ax.plot({0.0, 1.0}, {0.0, 1.0}, named ? "diagonal" : "");  // through two corners
    Canvas c(300, 300);
    const AxesLayout layout = drawAxes(c, c.bounds(), ax);
    return std::make_pair(render(c), layout.map.pixels());
  };
  // Not a structured binding: clang 14 (the sanitized CI build) cannot capture one.
  const auto drawn = draw(true);
  const Image& with = drawn.first;
  const auto d = drawn.second;
  const Image without = draw(false).first;
  auto cornerInk = [&](const Image& image, bool left) {
    const int x0 = left ? int(d.x) + 3 : int(d.right()) - 80;
    return inkStats(image, x0, int(d.y) + 3, x0 + 77, int(d.y) + 30).total;
  };
  EXPECT_GT(cornerInk(with, true) - cornerInk(without, true), 20.0);    // legend at the top left
  EXPECT_NEAR(cornerInk(with, false), cornerInk(without, false), 0.5);  // not over the data
}

TEST(Figure, LettersInReadingOrder) {
  EXPECT_EQ(Figure::letter(0), "(a)");
  EXPECT_EQ(Figure::letter(5), "(f)");
  EXPECT_EQ(Figure::letter(25), "(z)");
  EXPECT_EQ(Figure::letter(26), "(aa)");
  EXPECT_THROW(Figure(0, 2), std::invalid_argument);
  Figure f(3, 2);
  EXPECT_THROW(f.panel(3, 0), std::out_of_range);
}

TEST(Figure, PanelsInAColumnShareFrameEdgesAndRowsShareHeights) {
  Figure f(3, 2);
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 2; ++col) {
      Axes& ax = f.panel(r, col);
      ax.x.min = 0.0;
      ax.x.max = 60.0;
      ax.y.min = 0.0;
      ax.y.max = r == 1 ? 125000.0 : 1.0;  // wider tick labels in one row
      ax.y.label = col == 0 ? "y (cm)" : "";
      ax.title = "panel";
    }
  }
  Canvas c(600, 700);
  const std::vector<AxesLayout> layouts = f.draw(c);
  ASSERT_EQ(layouts.size(), 6u);
  for (int col = 0; col < 2; ++col) {
    for (int r = 1; r < 3; ++r) {
      EXPECT_EQ(layouts[std::size_t(r * 2 + col)].map.pixels().x,
                layouts[std::size_t(col)].map.pixels().x);
      EXPECT_EQ(layouts[std::size_t(r * 2 + col)].map.pixels().w,
                layouts[std::size_t(col)].map.pixels().w);
    }
  }
  for (int r = 0; r < 3; ++r) {
    EXPECT_EQ(layouts[std::size_t(r * 2)].map.pixels().y,
              layouts[std::size_t(r * 2 + 1)].map.pixels().y);
    EXPECT_EQ(layouts[std::size_t(r * 2)].map.pixels().h,
              layouts[std::size_t(r * 2 + 1)].map.pixels().h);
  }
}

}  // namespace
}  // namespace shakebox::render
