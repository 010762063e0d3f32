#include "tests/render/support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>

namespace shakebox::render::testing {

Renderer& sharedRenderer() {
  static Renderer renderer;
  return renderer;
}

Image render(const Canvas& canvas) {
  return sharedRenderer().render(canvas);
}

double ink(const Image& image, int x, int y) {
  const std::uint8_t* p = image.at(x, y);
  return 1.0 - (double(p[0]) + double(p[1]) + double(p[2])) / (3.0 * 255.0);
}

InkStats inkStats(const Image& image, double threshold) {
  return inkStats(image, 0, 0, image.width() - 1, image.height() - 1, threshold);
}

InkStats inkStats(const Image& image, int x0, int y0, int x1, int y1, double threshold) {
  InkStats s;
  s.x0 = x1 + 1;
  s.y0 = y1 + 1;
  for (int y = std::max(0, y0); y <= std::min(y1, image.height() - 1); ++y) {
    for (int x = std::max(0, x0); x <= std::min(x1, image.width() - 1); ++x) {
      const double v = ink(image, x, y);
      s.total += v;
      s.cx += v * (x + 0.5);
      s.cy += v * (y + 0.5);
      if (v > threshold) {
        s.x0 = std::min(s.x0, x);
        s.y0 = std::min(s.y0, y);
        s.x1 = std::max(s.x1, x);
        s.y1 = std::max(s.y1, y);
      }
    }
  }
  if (s.total > 0.0) {
    s.cx /= s.total;
    s.cy /= s.total;
  }
  return s;
}

std::string outputDir() {
  return std::string(SHAKEBOX_TEST_OUTPUT_DIR) + "/render";
}

void expectMatchesGolden(const Image& image, const std::string& name) {
  const char* update = std::getenv("SHAKEBOX_UPDATE_GOLDEN");
  const bool updating = update != nullptr && std::string(update) == "1";
  const std::string golden =
      std::string(SHAKEBOX_SOURCE_DIR) + "/tests/render/golden/" + name + ".png";
  const GoldenCheck check =
      checkAgainstGolden(image, golden, outputDir(), kGoldenTolerance, updating);
  EXPECT_TRUE(check.passed) << name << ": " << check.message
                            << "\n  (if the change is intended: SHAKEBOX_UPDATE_GOLDEN=1 "
                               "render_tests --gtest_filter='Golden.*', see render/README.md)";
}

}  // namespace shakebox::render::testing
