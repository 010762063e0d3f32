#pragma once
// Internal to render/: what a Canvas records and a Renderer replays. Plain
// data, so that recording needs no GL context and replay needs no font.
#include <cstdint>
#include <map>
#include <tuple>
#include <vector>

#include "render/color.h"
#include "render/geometry.h"

namespace shakebox::render {
class Font;
}

namespace shakebox::render::detail {

// How the fragment shader computes a fragment's coverage (shaders in renderer.cpp).
enum class Shape : int {
  Solid = 0,    // coverage 1 inside the triangle (edges antialiased by supersampling)
  Disk = 1,     // local = offset from the centre (px); p = (radius, edge width)
  Segment = 2,  // local = (along, across) (px); p = (length, half width, dash offset, round cap); q
                // = dash
  Glyph = 3,    // local = atlas texel coordinates
};

struct Vertex {
  float x, y;            // output pixels
  float r, g, b, a;      // fill colour, straight alpha
  float r2, g2, b2, a2;  // edge colour (disks)
  float u, v;            // shape-local coordinates
  float p[4];
  float q[4];
  float shape;
};

struct Batch {
  enum class Kind { Triangles, StencilFill } kind = Kind::Triangles;
  std::size_t first = 0;  // vertices: the triangles, or the polygon's fan
  std::size_t count = 0;
  std::size_t cover_first = 0;  // StencilFill: the quad that paints where the fan left odd parity
  std::size_t cover_count = 0;
  bool clipped = false;
  Rect clip;  // output pixels
};

struct AtlasEntry {
  int x = 0, y = 0, width = 0, rows = 0, left = 0, top = 0;
};

// Glyph bitmaps at supersampled size, packed in shelves, 8-bit coverage.
struct GlyphAtlas {
  static constexpr int kWidth = 2048;
  int height = 0;
  int shelf_x = 0, shelf_y = 0, shelf_height = 0;
  std::vector<std::uint8_t> pixels;  // kWidth × height
  std::map<std::tuple<const Font*, std::uint32_t, long>, AtlasEntry> entries;
};

struct DrawList {
  int width = 0;
  int height = 0;
  int supersample = 1;
  Color background;
  std::vector<Vertex> vertices;
  std::vector<Batch> batches;
  GlyphAtlas atlas;
};

}  // namespace shakebox::render::detail
