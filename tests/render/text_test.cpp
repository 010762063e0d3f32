#include "render/text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "render/canvas.h"
#include "tests/render/support.h"

namespace shakebox::render {
namespace {

using testing::inkStats;
using testing::render;

TEST(Text, IsDejaVuSansFromFreeType) {
  const auto font = Font::dejaVuSans();
  EXPECT_EQ(font->familyName(), "DejaVu Sans");
  EXPECT_NE(font->path().find("DejaVuSans.ttf"), std::string::npos);
}

TEST(Text, WidthScalesExactlyWithSize) {
  const auto font = Font::dejaVuSans();
  const double w12 = font->layout("x (cm) 0.25", 12.0).advance_px;
  const double w24 = font->layout("x (cm) 0.25", 24.0).advance_px;
  EXPECT_GT(w12, 40.0);
  EXPECT_DOUBLE_EQ(w24, 2.0 * w12);
}

TEST(Text, SuperscriptSitsHigherAndSmaller) {
  const TextLayout l = Font::dejaVuSans()->layout("s^{-1}", 20.0);
  ASSERT_EQ(l.glyphs.size(), 3u);
  EXPECT_EQ(l.glyphs[0].y, 0.0);
  EXPECT_LT(l.glyphs[1].y, -5.0);
  EXPECT_DOUBLE_EQ(l.glyphs[1].size_px, 14.0);
  const TextLayout sub = Font::dejaVuSans()->layout("j_{c}", 20.0);
  EXPECT_GT(sub.glyphs[1].y, 2.0);
  // A lone underscore or caret is just a character.
  EXPECT_EQ(Font::dejaVuSans()->layout("a_b^c", 20.0).glyphs.size(), 5u);
}

TEST(Text, InkStaysInsideTheReturnedBounds) {
  Canvas c(300, 80);
  const Rect bounds = c.text({20, 50}, "Hxg (cm) \u03a6 j_{centre}", {20.0});
  const testing::InkStats s = inkStats(render(c));
  ASSERT_GT(s.total, 100.0);  // real glyphs were drawn
  EXPECT_GE(s.x0, bounds.x - 1.0);
  EXPECT_LE(s.x1 + 1, bounds.right() + 1.0);
  EXPECT_GE(s.y0, bounds.y - 1.0);
  EXPECT_LE(s.y1 + 1, bounds.bottom() + 1.0);
  EXPECT_GT(s.x1 - s.x0, 0.9 * bounds.w);
}

TEST(Text, CentreAndMiddleAlignmentPutTheInkAroundTheAnchor) {
  Canvas c(200, 100);
  c.text({100, 50}, "HHHH", {24.0, colors::kBlack, HAlign::Center, VAlign::Middle});
  const testing::InkStats s = inkStats(render(c), 0.5);
  EXPECT_NEAR(0.5 * (s.x0 + s.x1 + 1), 100.0, 1.5);
  EXPECT_NEAR(0.5 * (s.y0 + s.y1 + 1), 50.0, 1.0);
}

TEST(Text, TopAlignmentPutsCapitalsJustBelowTheAnchor) {
  Canvas c(200, 100);
  c.text({20, 30}, "HEH", {24.0, colors::kBlack, HAlign::Left, VAlign::Top});
  const testing::InkStats s = inkStats(render(c), 0.5);
  EXPECT_NEAR(s.y0, 30.0, 1.0);
  EXPECT_NEAR(s.y1 + 1, 30.0 + Font::dejaVuSans()->capHeight(24.0), 1.0);
}

TEST(Text, QuarterTurnReadsBottomToTop) {
  Canvas c(60, 200);
  // Left-aligned at the anchor: the line runs upward from it.
  c.text({30, 180}, "HHHHHHHH", {16.0, colors::kBlack, HAlign::Left, VAlign::Middle, 90.0});
  const testing::InkStats s = inkStats(render(c), 0.5);
  EXPECT_GT(s.y1 - s.y0, 4 * (s.x1 - s.x0));
  EXPECT_NEAR(s.y1 + 1, 180.0, 2.5);
  EXPECT_LT(s.y0, 120);
  EXPECT_NEAR(0.5 * (s.x0 + s.x1 + 1), 30.0, 1.0);
}

TEST(Text, MissingFontGivesAClearError) {
  EXPECT_THROW(Font("/nonexistent/DejaVuSans.ttf"), std::runtime_error);
  const char* saved = std::getenv("SHAKEBOX_FONT");
  const std::string keep = saved != nullptr ? saved : "";
  setenv("SHAKEBOX_FONT", "/nonexistent/font.ttf", 1);
  try {
    Font::findDejaVuSans();
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/font.ttf"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("SHAKEBOX_FONT"), std::string::npos) << e.what();
  }
  if (saved != nullptr) {
    setenv("SHAKEBOX_FONT", keep.c_str(), 1);
  } else {
    unsetenv("SHAKEBOX_FONT");
  }
}

TEST(Text, InvalidUtf8BecomesReplacementCharacters) {
  EXPECT_EQ(decodeUtf8("a\xff"
                       "b"),
            U"a\uFFFDb");
  EXPECT_EQ(decodeUtf8("\xce\xa6"), U"\u03a6");
  EXPECT_EQ(decodeUtf8("\xe2\x88\x92"), U"\u2212");
  EXPECT_EQ(decodeUtf8("\xe2\x88"), U"\uFFFD\uFFFD");
}

TEST(Text, NonPositiveSizeIsRejected) {
  EXPECT_THROW(Font::dejaVuSans()->layout("x", 0.0), std::invalid_argument);
  EXPECT_THROW(Font::dejaVuSans()->layout("x", NAN), std::invalid_argument);
}

}  // namespace
}  // namespace shakebox::render
