#include "render/geometry.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace shakebox::render {

namespace {

void requireRange(const char* what, double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) {
    std::ostringstream msg;
    msg << "WorldToPixel: " << what << " range [" << lo << ", " << hi
        << "] is empty or not finite; it needs finite ends with lo < hi";
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

WorldToPixel::WorldToPixel(double x0, double x1, double y0, double y1, const Rect& pixels)
    : x0_(x0), x1_(x1), y0_(y0), y1_(y1), pixels_(pixels) {
  requireRange("x", x0, x1);
  requireRange("y", y0, y1);
  requireRange("pixel width", 0.0, pixels.w);
  requireRange("pixel height", 0.0, pixels.h);
  sx_ = pixels.w / (x1 - x0);
  sy_ = pixels.h / (y1 - y0);
}

WorldToPixel WorldToPixel::equalAspect(double x0, double x1, double y0, double y1,
                                       const Rect& pixels) {
  requireRange("x", x0, x1);
  requireRange("y", y0, y1);
  const double scale = std::min(pixels.w / (x1 - x0), pixels.h / (y1 - y0));
  const double w = scale * (x1 - x0), h = scale * (y1 - y0);
  const Rect fitted{pixels.x + 0.5 * (pixels.w - w), pixels.y + 0.5 * (pixels.h - h), w, h};
  return WorldToPixel(x0, x1, y0, y1, fitted);
}

}  // namespace shakebox::render
