#include "render/canvas.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "render/image.h"

namespace shakebox::render {

namespace {

using detail::Batch;
using detail::Shape;
using detail::Vertex;

void requireFinite(const char* primitive, std::initializer_list<double> values) {
  for (const double v : values) {
    if (!std::isfinite(v)) {
      std::ostringstream msg;
      msg << "Canvas::" << primitive << ": a coordinate or size is " << v << "; all must be finite";
      throw std::invalid_argument(msg.str());
    }
  }
}

void requireNonNegative(const char* primitive, const char* what, double v) {
  if (v < 0.0) {
    std::ostringstream msg;
    msg << "Canvas::" << primitive << ": " << what << " " << v << " is negative";
    throw std::invalid_argument(msg.str());
  }
}

void requirePoints(const char* primitive, std::span<const Point> points, std::size_t minimum) {
  if (points.size() < minimum) {
    std::ostringstream msg;
    msg << "Canvas::" << primitive << ": needs at least " << minimum << " points, got "
        << points.size();
    throw std::invalid_argument(msg.str());
  }
  for (const Point& p : points) requireFinite(primitive, {p.x, p.y});
}

Vertex makeVertex(Point pos, const Color& fill, const Color& edge, Point local, Shape shape,
                  const std::array<float, 4>& p, const std::array<float, 4>& q) {
  return {static_cast<float>(pos.x),
          static_cast<float>(pos.y),
          fill.r,
          fill.g,
          fill.b,
          fill.a,
          edge.r,
          edge.g,
          edge.b,
          edge.a,
          static_cast<float>(local.x),
          static_cast<float>(local.y),
          {p[0], p[1], p[2], p[3]},
          {q[0], q[1], q[2], q[3]},
          static_cast<float>(static_cast<int>(shape))};
}

bool sameRect(const Rect& a, const Rect& b) {
  return a.x == b.x && a.y == b.y && a.w == b.w && a.h == b.h;
}

// Rotation by angle_deg counter-clockwise on the image (y down); exact for
// multiples of 90 degrees so that upright and vertical text stay on the pixel grid.
struct Rotation {
  double c = 1.0, s = 0.0;
  bool grid_aligned = true;
  explicit Rotation(double angle_deg) {
    const double quarter = angle_deg / 90.0;
    if (quarter == std::floor(quarter)) {
      const int k = static_cast<int>(((static_cast<long>(quarter) % 4) + 4) % 4);
      constexpr double kCos[] = {1, 0, -1, 0}, kSin[] = {0, 1, 0, -1};
      c = kCos[k];
      s = kSin[k];
    } else {
      c = std::cos(angle_deg * M_PI / 180.0);
      s = std::sin(angle_deg * M_PI / 180.0);
      grid_aligned = false;
    }
  }
  Point operator()(Point v) const { return {v.x * c + v.y * s, -v.x * s + v.y * c}; }
};

}  // namespace

Canvas::Canvas(int width_px, int height_px, CanvasOptions options) {
  if (width_px <= 0 || height_px <= 0 || width_px > Image::kMaxSide ||
      height_px > Image::kMaxSide) {
    throw std::invalid_argument(
        "canvas size " + std::to_string(width_px) + "x" + std::to_string(height_px) +
        " is not allowed; each side must be in 1.." + std::to_string(Image::kMaxSide) + " pixels");
  }
  if (options.supersample < 1 || options.supersample > 8) {
    throw std::invalid_argument("supersample factor " + std::to_string(options.supersample) +
                                " is not allowed; it must be in 1..8");
  }
  list_.width = width_px;
  list_.height = height_px;
  list_.supersample = options.supersample;
  list_.background = options.background;
  font_ = options.font ? options.font : Font::dejaVuSans(FontWeight::Regular);
  bold_font_ = options.bold_font;
  if (!bold_font_) {
    try {
      bold_font_ = Font::dejaVuSans(FontWeight::Bold);
    } catch (const std::runtime_error&) {
      bold_font_ = font_;  // bold is a nicety; regular text must be there
    }
  }
}

const Font& Canvas::font(FontWeight weight) const {
  return weight == FontWeight::Bold ? *bold_font_ : *font_;
}

void Canvas::append(Batch::Kind kind, std::size_t count) {
  const bool clipped = !clips_.empty();
  const Rect clip = clipped ? clips_.back() : Rect{};
  auto& batches = list_.batches;
  if (kind == Batch::Kind::Triangles && !batches.empty() &&
      batches.back().kind == Batch::Kind::Triangles && batches.back().clipped == clipped &&
      sameRect(batches.back().clip, clip)) {
    batches.back().count += count;
    return;
  }
  Batch batch;
  batch.kind = kind;
  batch.first = list_.vertices.size() - count;
  batch.count = count;
  batch.clipped = clipped;
  batch.clip = clip;
  batches.push_back(batch);
}

void Canvas::quad(const std::array<Point, 4>& corners, const std::array<Point, 4>& local,
                  const Color& fill, const Color& edge, Shape shape, const std::array<float, 4>& p,
                  const std::array<float, 4>& q) {
  // corners in order around the quad: 0-1-2 and 0-2-3
  for (const int i : {0, 1, 2, 0, 2, 3}) {
    list_.vertices.push_back(makeVertex(corners[i], fill, edge, local[i], shape, p, q));
  }
  append(Batch::Kind::Triangles, 6);
}

void Canvas::fillRect(const Rect& rect, const Color& color) {
  requireFinite("fillRect", {rect.x, rect.y, rect.w, rect.h});
  requireNonNegative("fillRect", "width", rect.w);
  requireNonNegative("fillRect", "height", rect.h);
  if (rect.w == 0.0 || rect.h == 0.0) return;
  const std::array<Point, 4> c{Point{rect.x, rect.y}, Point{rect.right(), rect.y},
                               Point{rect.right(), rect.bottom()}, Point{rect.x, rect.bottom()}};
  quad(c, {}, color, color, Shape::Solid, {}, {});
}

void Canvas::strokeRect(const Rect& rect, const Stroke& stroke) {
  requireFinite("strokeRect", {rect.x, rect.y, rect.w, rect.h, stroke.width_px});
  requireNonNegative("strokeRect", "line width", stroke.width_px);
  if (!stroke.dash.solid()) {
    const std::array<Point, 5> ring{Point{rect.x, rect.y}, Point{rect.right(), rect.y},
                                    Point{rect.right(), rect.bottom()},
                                    Point{rect.x, rect.bottom()}, Point{rect.x, rect.y}};
    polyline(ring, stroke);
    return;
  }
  // Four bands centred on the edges: square corners, no pixel painted twice.
  const double hw = 0.5 * stroke.width_px, w = stroke.width_px;
  fillRect({rect.x - hw, rect.y - hw, rect.w + w, w}, stroke.color);
  fillRect({rect.x - hw, rect.bottom() - hw, rect.w + w, w}, stroke.color);
  const double inner = std::max(0.0, rect.h - w);
  fillRect({rect.x - hw, rect.y + hw, w, inner}, stroke.color);
  fillRect({rect.right() - hw, rect.y + hw, w, inner}, stroke.color);
}

void Canvas::fillDisk(Point center, double radius_px, const Color& fill) {
  disk(center, radius_px, fill, fill, 0.0);
}

void Canvas::disk(Point center, double radius_px, const Color& fill, const Color& edge,
                  double edge_width_px) {
  requireFinite("disk", {center.x, center.y, radius_px, edge_width_px});
  requireNonNegative("disk", "radius", radius_px);
  requireNonNegative("disk", "edge width", edge_width_px);
  if (radius_px == 0.0) return;
  const double e = radius_px + 1.0;  // room for the antialiased rim
  const std::array<Point, 4> c{Point{center.x - e, center.y - e}, Point{center.x + e, center.y - e},
                               Point{center.x + e, center.y + e},
                               Point{center.x - e, center.y + e}};
  const std::array<Point, 4> local{Point{-e, -e}, Point{e, -e}, Point{e, e}, Point{-e, e}};
  quad(c, local, fill, edge, Shape::Disk,
       {static_cast<float>(radius_px), static_cast<float>(edge_width_px), 0.0f, 0.0f}, {});
}

void Canvas::segment(Point a, Point b, const Stroke& stroke, double dash_offset_px) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double length = std::hypot(dx, dy);
  const Point d = length > 0.0 ? Point{dx / length, dy / length} : Point{1.0, 0.0};
  const Point n{-d.y, d.x};
  const double hw = 0.5 * stroke.width_px;
  const bool round = stroke.cap == LineCap::Round;
  const double across = hw + 1.0, before = (round ? hw : 0.0) + 1.0;
  auto at = [&](double along, double side) {
    return Point{a.x + d.x * along + n.x * side, a.y + d.y * along + n.y * side};
  };
  const std::array<Point, 4> c{at(-before, -across), at(length + before, -across),
                               at(length + before, across), at(-before, across)};
  const std::array<Point, 4> local{Point{-before, -across}, Point{length + before, -across},
                                   Point{length + before, across}, Point{-before, across}};
  const auto& pattern = stroke.dash.pattern_px;
  quad(c, local, stroke.color, stroke.color, Shape::Segment,
       {static_cast<float>(length), static_cast<float>(hw), static_cast<float>(dash_offset_px),
        round ? 1.0f : 0.0f},
       {static_cast<float>(pattern[0]), static_cast<float>(pattern[1]),
        static_cast<float>(pattern[2]), static_cast<float>(pattern[3])});
}

void Canvas::line(Point a, Point b, const Stroke& stroke) {
  requireFinite("line", {a.x, a.y, b.x, b.y, stroke.width_px});
  requireNonNegative("line", "line width", stroke.width_px);
  for (const double v : stroke.dash.pattern_px) requireNonNegative("line", "dash length", v);
  if (stroke.width_px == 0.0) return;
  segment(a, b, stroke, 0.0);
}

void Canvas::polyline(std::span<const Point> points, const Stroke& stroke) {
  requirePoints("polyline", points, 1);
  requireFinite("polyline", {stroke.width_px});
  requireNonNegative("polyline", "line width", stroke.width_px);
  for (const double v : stroke.dash.pattern_px) requireNonNegative("polyline", "dash length", v);
  if (stroke.width_px == 0.0) return;
  if (points.size() == 1) {
    segment(points[0], points[0], stroke, 0.0);
    return;
  }
  double travelled = 0.0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    segment(points[i], points[i + 1], stroke, travelled);
    travelled += std::hypot(points[i + 1].x - points[i].x, points[i + 1].y - points[i].y);
  }
}

void Canvas::fillConvex(std::span<const Point> points, const Color& color) {
  requirePoints("fillConvex", points, 3);
  for (std::size_t i = 1; i + 1 < points.size(); ++i) {
    for (const Point& p : {points[0], points[i], points[i + 1]}) {
      list_.vertices.push_back(makeVertex(p, color, color, {}, Shape::Solid, {}, {}));
    }
  }
  append(Batch::Kind::Triangles, 3 * (points.size() - 2));
}

void Canvas::fillPolygon(std::span<const Point> points, const Color& color) {
  requirePoints("fillPolygon", points, 3);
  // Stencil, then cover: a fan from the first point toggles the stencil bit of
  // every sample it covers; samples covered an odd number of times are inside.
  Batch batch;
  batch.kind = Batch::Kind::StencilFill;
  batch.first = list_.vertices.size();
  double x0 = points[0].x, x1 = x0, y0 = points[0].y, y1 = y0;
  for (std::size_t i = 1; i + 1 < points.size(); ++i) {
    for (const Point& p : {points[0], points[i], points[i + 1]}) {
      list_.vertices.push_back(makeVertex(p, color, color, {}, Shape::Solid, {}, {}));
    }
  }
  for (const Point& p : points) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  batch.count = list_.vertices.size() - batch.first;
  batch.cover_first = list_.vertices.size();
  for (const Point& p :
       {Point{x0, y0}, Point{x1, y0}, Point{x1, y1}, Point{x0, y0}, Point{x1, y1}, Point{x0, y1}}) {
    list_.vertices.push_back(makeVertex(p, color, color, {}, Shape::Solid, {}, {}));
  }
  batch.cover_count = 6;
  batch.clipped = !clips_.empty();
  if (batch.clipped) batch.clip = clips_.back();
  list_.batches.push_back(batch);
}

void Canvas::arrow(Point tail, Point tip, const ArrowStyle& style) {
  requireFinite("arrow", {tail.x, tail.y, tip.x, tip.y, style.shaft_width_px, style.head_length_px,
                          style.head_width_px});
  requireNonNegative("arrow", "shaft width", style.shaft_width_px);
  requireNonNegative("arrow", "head length", style.head_length_px);
  requireNonNegative("arrow", "head width", style.head_width_px);
  const double dx = tip.x - tail.x, dy = tip.y - tail.y;
  const double length = std::hypot(dx, dy);
  if (length == 0.0) return;
  const Point d{dx / length, dy / length}, n{-d.y, d.x};
  const double head = std::min(style.head_length_px, length);
  const double shrink = style.head_length_px > 0.0 ? head / style.head_length_px : 0.0;
  const double half_width = 0.5 * style.head_width_px * shrink;
  const Point base{tip.x - d.x * head, tip.y - d.y * head};
  if (length > head) {
    // The shaft runs a little into the head so that no gap shows between them.
    const double overlap = std::min(0.5 * head, 1.0);
    line(tail, {base.x + d.x * overlap, base.y + d.y * overlap},
         {style.color, style.shaft_width_px, Dash::none(), LineCap::Butt});
  }
  if (head > 0.0 && half_width > 0.0) {
    const std::array<Point, 3> triangle{
        tip, Point{base.x + n.x * half_width, base.y + n.y * half_width},
        Point{base.x - n.x * half_width, base.y - n.y * half_width}};
    fillConvex(triangle, style.color);
  }
}

TextExtent Canvas::measureText(std::string_view text, double size_px, FontWeight weight) const {
  const TextLayout layout = font(weight).layout(text, size_px);
  return {layout.advance_px, layout.ink_top_px, layout.ink_bottom_px};
}

namespace {

// Where the baseline starts relative to the anchor, before rotation.
Point alignmentOffset(const Font& font, const TextLayout& layout, const TextStyle& style) {
  const double x = style.halign == HAlign::Left     ? 0.0
                   : style.halign == HAlign::Center ? -0.5 * layout.advance_px
                                                    : -layout.advance_px;
  const double y = style.valign == VAlign::Top      ? font.capHeight(style.size_px)
                   : style.valign == VAlign::Middle ? 0.5 * font.capHeight(style.size_px)
                   : style.valign == VAlign::Bottom ? -font.descender(style.size_px)
                                                    : 0.0;
  return {x, y};
}

Rect rotatedBounds(Point anchor, const Rotation& rot, double x0, double y0, double x1, double y1) {
  double bx0 = 1e300, by0 = 1e300, bx1 = -1e300, by1 = -1e300;
  for (const Point& corner : {Point{x0, y0}, Point{x1, y0}, Point{x1, y1}, Point{x0, y1}}) {
    const Point r = rot(corner);
    bx0 = std::min(bx0, anchor.x + r.x);
    bx1 = std::max(bx1, anchor.x + r.x);
    by0 = std::min(by0, anchor.y + r.y);
    by1 = std::max(by1, anchor.y + r.y);
  }
  return {bx0, by0, bx1 - bx0, by1 - by0};
}

// A line of text laid out and aligned: the glyphs, where its baseline starts
// relative to the anchor (before rotation), and its ink box on the image.
struct PlacedText {
  TextLayout layout;
  Point origin;
  Rect bounds;
};

PlacedText place(const Font& font, Point anchor, std::string_view text, const TextStyle& style) {
  requireFinite("text", {anchor.x, anchor.y, style.size_px, style.angle_deg});
  PlacedText p{font.layout(text, style.size_px), {}, {}};
  p.origin = alignmentOffset(font, p.layout, style);
  p.bounds =
      rotatedBounds(anchor, Rotation(style.angle_deg), p.origin.x, p.origin.y - p.layout.ink_top_px,
                    p.origin.x + p.layout.advance_px, p.origin.y + p.layout.ink_bottom_px);
  return p;
}

}  // namespace

Rect Canvas::textBounds(Point anchor, std::string_view text, const TextStyle& style) const {
  return place(font(style.weight), anchor, text, style).bounds;
}

const detail::AtlasEntry& Canvas::glyph(const PlacedGlyph& g) {
  detail::GlyphAtlas& atlas = list_.atlas;
  const double size = g.size_px * list_.supersample;
  const auto key = std::make_tuple(g.font, g.glyph_index, std::lround(size * 64.0));
  if (auto it = atlas.entries.find(key); it != atlas.entries.end()) return it->second;
  const GlyphBitmap bitmap = g.font->rasterize(g.glyph_index, size);
  detail::AtlasEntry entry{0, 0, bitmap.width, bitmap.rows, bitmap.left, bitmap.top};
  if (bitmap.width > 0 && bitmap.rows > 0) {
    if (bitmap.width + 1 > detail::GlyphAtlas::kWidth) {
      throw std::invalid_argument("text size " + std::to_string(g.size_px) +
                                  " px is too large to rasterise");
    }
    if (atlas.shelf_x + bitmap.width + 1 > detail::GlyphAtlas::kWidth) {
      atlas.shelf_y += atlas.shelf_height + 1;
      atlas.shelf_x = 0;
      atlas.shelf_height = 0;
    }
    entry.x = atlas.shelf_x;
    entry.y = atlas.shelf_y;
    atlas.shelf_x += bitmap.width + 1;
    atlas.shelf_height = std::max(atlas.shelf_height, bitmap.rows);
    const int needed = atlas.shelf_y + bitmap.rows + 1;
    if (needed > 16384) {
      throw std::runtime_error(
          "glyph atlas full: too many distinct glyphs and sizes on one canvas");
    }
    if (needed > atlas.height) {
      atlas.height = std::max(needed, std::min(16384, 2 * atlas.height));
      atlas.pixels.resize(static_cast<std::size_t>(detail::GlyphAtlas::kWidth) *
                          static_cast<std::size_t>(atlas.height));
    }
    for (int y = 0; y < bitmap.rows; ++y) {
      std::copy_n(
          bitmap.coverage.begin() + static_cast<std::ptrdiff_t>(y) * bitmap.width, bitmap.width,
          atlas.pixels.begin() +
              static_cast<std::ptrdiff_t>(entry.y + y) * detail::GlyphAtlas::kWidth + entry.x);
    }
  }
  return atlas.entries.emplace(key, entry).first->second;
}

Rect Canvas::text(Point anchor, std::string_view text, const TextStyle& style) {
  const PlacedText placed = place(font(style.weight), anchor, text, style);
  const TextLayout& layout = placed.layout;
  const Point o = placed.origin;
  const Rotation rot(style.angle_deg);
  const double k = list_.supersample;
  for (const PlacedGlyph& g : layout.glyphs) {
    const detail::AtlasEntry& e = glyph(g);
    if (e.width == 0 || e.rows == 0) continue;
    // Pen position in supersampled pixels; on the sample grid when upright or vertical.
    const Point pen = rot({o.x + g.x, o.y + g.y});
    Point origin{(anchor.x + pen.x) * k, (anchor.y + pen.y) * k};
    if (rot.grid_aligned) origin = {std::round(origin.x), std::round(origin.y)};
    auto corner = [&](double bx, double by) {
      const Point r = rot({bx, by});
      return Point{(origin.x + r.x) / k, (origin.y + r.y) / k};
    };
    const double left = e.left, top = -e.top, right = e.left + e.width, bottom = e.rows - e.top;
    const std::array<Point, 4> c{corner(left, top), corner(right, top), corner(right, bottom),
                                 corner(left, bottom)};
    const std::array<Point, 4> uv{Point{double(e.x), double(e.y)},
                                  Point{double(e.x + e.width), double(e.y)},
                                  Point{double(e.x + e.width), double(e.y + e.rows)},
                                  Point{double(e.x), double(e.y + e.rows)}};
    quad(c, uv, style.color, style.color, Shape::Glyph, {}, {});
  }
  return placed.bounds;
}

void Canvas::pushClip(const Rect& rect) {
  requireFinite("pushClip", {rect.x, rect.y, rect.w, rect.h});
  clips_.push_back(clips_.empty() ? intersect(rect, bounds()) : intersect(rect, clips_.back()));
}

void Canvas::popClip() {
  if (clips_.empty()) throw std::logic_error("Canvas::popClip without a matching pushClip");
  clips_.pop_back();
}

}  // namespace shakebox::render
