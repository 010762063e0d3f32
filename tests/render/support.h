#pragma once
// Helpers shared by the render tests: one renderer per process, ink
// measurements on rendered images, and the golden-image check.
#include <string>

#include "render/canvas.h"
#include "render/image.h"
#include "render/image_compare.h"
#include "render/renderer.h"

namespace shakebox::render::testing {

// One OSMesa context and compiled shader for the whole test binary.
Renderer& sharedRenderer();
Image render(const Canvas& canvas);

// "Ink" of a pixel drawn on white: 1 − (mean of R, G, B) / 255, in [0, 1].
double ink(const Image& image, int x, int y);

struct InkStats {
  double total = 0.0;  // summed ink: the covered area in pixels for black on white
  double cx = 0.0;     // ink-weighted centroid
  double cy = 0.0;
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // bounding box of pixels with ink > threshold
};
// Over the pixels of `region` (default: the whole image).
InkStats inkStats(const Image& image, double threshold = 0.02);
InkStats inkStats(const Image& image, int x0, int y0, int x1, int y1, double threshold = 0.02);

// Where failure images go: SHAKEBOX_TEST_OUTPUT_DIR/render.
std::string outputDir();

// Golden tolerance: render::kDefaultTolerance (image_compare.h says why).
inline constexpr Tolerance kGoldenTolerance = kDefaultTolerance;

// Compares with tests/render/golden/<name>.png; with SHAKEBOX_UPDATE_GOLDEN=1
// in the environment, rewrites the golden instead. Records a test failure
// with the numbers and where the actual and diff images were written.
void expectMatchesGolden(const Image& image, const std::string& name);

}  // namespace shakebox::render::testing
