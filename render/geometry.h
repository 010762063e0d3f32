#pragma once
// Points, rectangles and the world-to-pixel map. Pixel coordinates have their
// origin at the top-left corner of the image, x to the right, y down, in
// output pixels (fractions allowed). World coordinates (cm in the box) have y
// up, as in the simulation.
#include <algorithm>

namespace shakebox::render {

struct Point {
  double x = 0.0;
  double y = 0.0;
};

struct Rect {
  double x = 0.0;  // left edge
  double y = 0.0;  // top edge (pixels) or bottom edge (world)
  double w = 0.0;
  double h = 0.0;
  double right() const { return x + w; }
  double bottom() const { return y + h; }
  Point center() const { return {x + 0.5 * w, y + 0.5 * h}; }
  bool contains(Point p) const { return p.x >= x && p.x <= x + w && p.y >= y && p.y <= y + h; }
  // Shrinks by the given amounts on each side (negative grows).
  Rect inset(double left, double top, double right_, double bottom_) const {
    return {x + left, y + top, std::max(0.0, w - left - right_), std::max(0.0, h - top - bottom_)};
  }
};

// Intersection of two rectangles; zero size when they do not overlap.
inline Rect intersect(const Rect& a, const Rect& b) {
  const double x0 = std::max(a.x, b.x), y0 = std::max(a.y, b.y);
  const double x1 = std::min(a.right(), b.right()), y1 = std::min(a.bottom(), b.bottom());
  return {x0, y0, std::max(0.0, x1 - x0), std::max(0.0, y1 - y0)};
}

// Affine map from a world window [x0, x1] × [y0, y1] (y up) onto a pixel
// rectangle (y down). Axis scales may differ unless made with equalAspect.
class WorldToPixel {
 public:
  WorldToPixel() = default;
  // Throws std::invalid_argument when a window or pixel range is empty or not finite.
  WorldToPixel(double x0, double x1, double y0, double y1, const Rect& pixels);
  // The largest rectangle inside `pixels`, centred, whose aspect ratio is the
  // window's, so that a circle in the world stays a circle on screen.
  static WorldToPixel equalAspect(double x0, double x1, double y0, double y1, const Rect& pixels);

  Point operator()(Point world) const { return {px(world.x), py(world.y)}; }
  double px(double x_world) const { return pixels_.x + (x_world - x0_) * sx_; }
  double py(double y_world) const { return pixels_.bottom() - (y_world - y0_) * sy_; }
  Point toWorld(Point pixel) const {
    return {x0_ + (pixel.x - pixels_.x) / sx_, y0_ + (pixels_.bottom() - pixel.y) / sy_};
  }
  double pixelsPerUnitX() const { return sx_; }
  double pixelsPerUnitY() const { return sy_; }
  const Rect& pixels() const { return pixels_; }
  double x0() const { return x0_; }
  double x1() const { return x1_; }
  double y0() const { return y0_; }
  double y1() const { return y1_; }

 private:
  double x0_ = 0, x1_ = 1, y0_ = 0, y1_ = 1;
  Rect pixels_{0, 0, 1, 1};
  double sx_ = 1, sy_ = 1;
};

}  // namespace shakebox::render
