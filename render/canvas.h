#pragma once
// A picture of width × height pixels, recorded as drawing primitives and
// turned into pixels by a Renderer. Coordinates are output pixels from the
// top-left corner, y down (see geometry.h for the map from world units).
// Every primitive is antialiased: disks, lines and dashes by distance-based
// coverage in the fragment shader, everything by supersampling (the canvas is
// drawn at supersample × the size and box-filtered down in our own code).
// Primitives are painted in the order they are recorded.
#include <array>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "render/color.h"
#include "render/draw_list.h"
#include "render/geometry.h"
#include "render/text.h"

namespace shakebox::render {

enum class LineCap { Butt, Round };

// Dash pattern in pixels: on, off, on, off (zeros at the end allowed).
struct Dash {
  std::array<double, 4> pattern_px{0.0, 0.0, 0.0, 0.0};
  bool solid() const { return !(pattern_px[0] > 0.0); }
  static Dash none() { return {}; }
  static Dash dashed(double width_px) { return {{6.0 * width_px, 3.5 * width_px, 0.0, 0.0}}; }
  static Dash dotted(double width_px) { return {{1.2 * width_px, 2.0 * width_px, 0.0, 0.0}}; }
  static Dash dashDot(double width_px) {
    return {{6.0 * width_px, 2.5 * width_px, 1.2 * width_px, 2.5 * width_px}};
  }
};

struct Stroke {
  Color color = colors::kBlack;
  double width_px = 1.0;
  Dash dash;
  LineCap cap = LineCap::Round;
};

struct ArrowStyle {
  Color color = colors::kBlack;
  double shaft_width_px = 1.5;
  double head_length_px = 8.0;
  double head_width_px = 7.0;  // full width across the barbs
};

enum class HAlign { Left, Center, Right };
// Top: the cap height at the anchor; Middle: half the cap height; Bottom: the
// font's descender line; Baseline: the baseline.
enum class VAlign { Baseline, Top, Middle, Bottom };

struct TextStyle {
  double size_px = 12.0;
  Color color = colors::kBlack;
  HAlign halign = HAlign::Left;
  VAlign valign = VAlign::Baseline;
  double angle_deg = 0.0;  // counter-clockwise on the image; 90 reads bottom to top
  FontWeight weight = FontWeight::Regular;
};

struct TextExtent {
  double width_px = 0.0;
  double ink_top_px = 0.0;     // above the baseline
  double ink_bottom_px = 0.0;  // below the baseline
};

struct CanvasOptions {
  int supersample = 4;  // 1..8; 4 gives 17 coverage levels for straight polygon edges
  Color background = colors::kWhite;
  std::shared_ptr<const Font> font;       // default: DejaVu Sans
  std::shared_ptr<const Font> bold_font;  // default: DejaVu Sans Bold
};

class Canvas {
 public:
  // Throws std::invalid_argument for a size outside 1..Image::kMaxSide or a
  // supersample factor outside 1..8; std::runtime_error when the font is missing.
  Canvas(int width_px, int height_px, CanvasOptions options = {});

  int width() const { return list_.width; }
  int height() const { return list_.height; }
  Rect bounds() const { return {0.0, 0.0, double(list_.width), double(list_.height)}; }

  // Each primitive throws std::invalid_argument, naming the primitive, when a
  // coordinate or size is NaN or infinite, or a size is negative.
  void fillRect(const Rect& rect, const Color& color);
  void strokeRect(const Rect& rect, const Stroke& stroke);
  void fillDisk(Point center, double radius_px, const Color& fill);
  // A disk with an edge ring of the given width inside its radius.
  void disk(Point center, double radius_px, const Color& fill, const Color& edge,
            double edge_width_px);
  void line(Point a, Point b, const Stroke& stroke);
  // Connected segments with round joins; a dash pattern runs on across joins.
  void polyline(std::span<const Point> points, const Stroke& stroke);
  // Any polygon (self-intersecting ones by the even-odd rule), via the stencil buffer.
  void fillPolygon(std::span<const Point> points, const Color& color);
  // A convex polygon as a triangle fan; neighbours sharing an edge leave no seam.
  void fillConvex(std::span<const Point> points, const Color& color);
  // Shaft and filled head; the tip lands exactly at `tip`. An arrow shorter
  // than its head is drawn as a head scaled down to the arrow's length.
  void arrow(Point tail, Point tip, const ArrowStyle& style);
  // Draws one line of text (markup: text.h); returns its ink bounding box.
  Rect text(Point anchor, std::string_view text, const TextStyle& style);
  TextExtent measureText(std::string_view text, double size_px,
                         FontWeight weight = FontWeight::Regular) const;
  // The box text() would return, without drawing.
  Rect textBounds(Point anchor, std::string_view text, const TextStyle& style) const;
  const Font& font(FontWeight weight = FontWeight::Regular) const;

  // Restricts drawing to `rect` (intersected with the current clip) until popClip.
  void pushClip(const Rect& rect);
  void popClip();

  const detail::DrawList& drawList() const { return list_; }

 private:
  void append(detail::Batch::Kind kind, std::size_t count);
  void quad(const std::array<Point, 4>& corners, const std::array<Point, 4>& local,
            const Color& fill, const Color& edge, detail::Shape shape,
            const std::array<float, 4>& p, const std::array<float, 4>& q);
  void segment(Point a, Point b, const Stroke& stroke, double dash_offset_px);
  const detail::AtlasEntry& glyph(const PlacedGlyph& g);

  detail::DrawList list_;
  std::shared_ptr<const Font> font_;
  std::shared_ptr<const Font> bold_font_;
  std::vector<Rect> clips_;
};

}  // namespace shakebox::render
