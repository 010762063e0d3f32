#include "render/png_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "shakebox/version.h"
#include "tests/render/fixtures.h"
#include "tests/render/support.h"

namespace shakebox::render {
namespace {

namespace fs = std::filesystem;

std::string scratch(const std::string& name) {
  fs::create_directories(testing::outputDir());
  return testing::outputDir() + "/" + name;
}

Image noise(int w, int h) {
  Image image(w, h);
  testing::Lcg rng(99);
  for (auto& b : image.bytes()) b = static_cast<std::uint8_t>(rng.uniform() * 256.0);
  return image;
}

TEST(Png, RoundTripKeepsEveryPixelAndTheText) {
  const Image image = noise(37, 23);  // odd sizes: no row padding may leak in
  const std::string path = scratch("roundtrip.png");
  writePng(path, image, {{"Title", "noise"}, {"Description", "\u03a6(D) in particles per period"}},
           150.0);
  const PngFile back = readPng(path);
  ASSERT_EQ(back.image.width(), 37);
  ASSERT_EQ(back.image.height(), 23);
  EXPECT_EQ(back.image.bytes(), image.bytes());
  ASSERT_EQ(back.text.size(), 2u);
  EXPECT_EQ(back.text[0].key, "Title");
  EXPECT_EQ(back.text[0].value, "noise");
  EXPECT_EQ(back.text[1].value, "\u03a6(D) in particles per period");  // UTF-8 via iTXt
  EXPECT_NEAR(back.dpi, 150.0, 0.02);  // pHYs holds whole pixels per metre (0.0254 dpi)
}

TEST(Png, FigureTextNamesSoftwareVersionAndRenderer) {
  const auto text = figureText("snapshot frame 3", "run.h5", "llvmpipe");
  const std::string path = scratch("metadata.png");
  writePng(path, Image(4, 4), text);
  const PngFile back = readPng(path);
  std::map<std::string, std::string> keys;
  for (const auto& t : back.text) keys[t.key] = t.value;
  EXPECT_EQ(keys["Title"], "snapshot frame 3");
  EXPECT_EQ(keys["Source"], "run.h5");
  EXPECT_EQ(keys["Renderer"], "llvmpipe");
  EXPECT_NE(keys["Software"].find(kGitVersion), std::string::npos) << keys["Software"];
}

TEST(Png, UnwritablePathThrowsNamingItAndLeavesNothing) {
  const std::string path = "/nonexistent-shakebox-dir/figure.png";
  try {
    writePng(path, Image(4, 4));
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
}

TEST(Png, PathThatIsAFolderThrowsAndLeavesNoTemporaryFile) {
  const std::string folder = scratch("a-folder.png");
  fs::create_directories(folder);
  EXPECT_THROW(writePng(folder, Image(4, 4)), std::runtime_error);
  for (const auto& entry : fs::directory_iterator(testing::outputDir())) {
    const std::string name = entry.path().filename().string();
    EXPECT_FALSE(name.starts_with("a-folder.png.tmp")) << name;
  }
}

TEST(Png, EmptyImageOrBadKeyIsRejected) {
  EXPECT_THROW(writePng(scratch("empty.png"), Image()), std::invalid_argument);
  EXPECT_FALSE(fs::exists(scratch("empty.png")));
  EXPECT_THROW(writePng(scratch("key.png"), Image(2, 2), {{"", "x"}}), std::invalid_argument);
  EXPECT_THROW(writePng(scratch("key.png"), Image(2, 2), {{std::string(80, 'k'), "x"}}),
               std::invalid_argument);
}

TEST(Png, ReadingSomethingElseThrowsNamingThePath) {
  const std::string path = scratch("not-a-png.png");
  std::ofstream(path) << "hello";
  try {
    readPng(path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("not a PNG"), std::string::npos);
  }
  EXPECT_THROW(readPng(scratch("missing.png")), std::runtime_error);
}

TEST(ImageCompare, ReportsRmsMaxAndDifferingPixels) {
  Image a(10, 10), b(10, 10);
  b.at(3, 4)[1] = 255 - 40;  // one channel of one pixel, 40 levels
  const ImageDifference d = compareImages(a, b);
  EXPECT_TRUE(d.same_size);
  EXPECT_EQ(d.max_channel, 40);
  EXPECT_EQ(d.differing_pixels, 1u);
  EXPECT_NEAR(d.rms, std::sqrt(40.0 * 40.0 / 400.0), 1e-12);
  EXPECT_FALSE(compareImages(a, Image(10, 11)).same_size);
}

TEST(ImageCompare, FailedGoldenCheckWritesActualAndDiffImages) {
  const std::string golden = scratch("cmp-golden.png");
  Image expected(8, 8), actual(8, 8, {0, 0, 0, 255});
  writePng(golden, expected);
  const std::string out = testing::outputDir() + "/cmp-failures";
  fs::remove_all(out);
  const GoldenCheck check = checkAgainstGolden(actual, golden, out, {1.0, 128}, false);
  EXPECT_FALSE(check.passed);
  EXPECT_TRUE(fs::exists(out + "/cmp-golden.actual.png")) << check.message;
  EXPECT_TRUE(fs::exists(out + "/cmp-golden.diff.png")) << check.message;
  EXPECT_TRUE(checkAgainstGolden(expected, golden, out, {0.0, 0}, false).passed);
}

}  // namespace
}  // namespace shakebox::render
