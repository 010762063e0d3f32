#include "render/palette.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <libimagequant.h>

namespace shakebox::render {

MoviePalette::MoviePalette(const Image& first) : cache_(1u << 18, 0xFFFF) {
  liq_attr* attr = liq_attr_create();
  liq_set_max_colors(attr, 256);
  liq_image* image =
      liq_image_create_rgba(attr, first.bytes().data(), first.width(), first.height(), 0);
  liq_result* result = nullptr;
  const liq_error e = image ? liq_image_quantize(image, attr, &result) : LIQ_INVALID_POINTER;
  if (e == LIQ_OK) {
    const liq_palette* palette = liq_get_palette(result);
    count_ = palette->count;
    for (std::size_t i = 0; i < count_; ++i) {
      const liq_color c = palette->entries[i];
      rgb_[i] = {c.r, c.g, c.b};
    }
    liq_result_destroy(result);
  }
  if (image) liq_image_destroy(image);
  liq_attr_destroy(attr);
  if (e != LIQ_OK)
    throw std::runtime_error("libimagequant could not make a palette (error " +
                             std::to_string(static_cast<int>(e)) + ")");
  for (std::size_t i = 0; i < argb_.size(); ++i)
    argb_[i] = 0xFF000000u | (std::uint32_t(rgb_[i][0]) << 16) | (std::uint32_t(rgb_[i][1]) << 8) |
               std::uint32_t(rgb_[i][2]);
}

std::uint8_t MoviePalette::nearest(int r, int g, int b) {
  const std::size_t key =
      (std::size_t(r >> 2) << 12) | (std::size_t(g >> 2) << 6) | std::size_t(b >> 2);
  std::uint16_t& hit = cache_[key];
  if (hit != 0xFFFF) return static_cast<std::uint8_t>(hit);
  // The nearest entry to the centre of the cache cell.
  const int cr = (r & ~3) + 2, cg = (g & ~3) + 2, cb = (b & ~3) + 2;
  int best = 0, best_d = 1 << 30;
  for (std::size_t i = 0; i < count_; ++i) {
    const int dr = rgb_[i][0] - cr, dg = rgb_[i][1] - cg, db = rgb_[i][2] - cb;
    const int d = 2 * dr * dr + 4 * dg * dg + db * db;  // green weighs most, blue least
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  hit = static_cast<std::uint16_t>(best);
  return static_cast<std::uint8_t>(best);
}

void MoviePalette::map(const Image& image, float dithering, std::uint8_t* out, int stride) {
  const int w = image.width(), h = image.height();
  // Error carried in 1/16 levels, scaled by the dithering strength.
  const int strength = static_cast<int>(std::clamp(dithering, 0.0f, 1.0f) * 16.0f + 0.5f);
  error_.assign(static_cast<std::size_t>(2 * (w + 2) * 3), 0);
  for (int y = 0; y < h; ++y) {
    int* here = error_.data() + static_cast<std::size_t>((y % 2) * (w + 2) * 3);
    int* below = error_.data() + static_cast<std::size_t>(((y + 1) % 2) * (w + 2) * 3);
    std::fill(below, below + (w + 2) * 3, 0);
    const std::uint8_t* row = image.at(0, y);
    std::uint8_t* dst = out + static_cast<std::ptrdiff_t>(y) * stride;
    for (int x = 0; x < w; ++x) {
      int v[3];
      for (int c = 0; c < 3; ++c)
        v[c] = std::clamp(row[4 * x + c] + (here[3 * (x + 1) + c] * strength) / 256, 0, 255);
      const std::uint8_t index = nearest(v[0], v[1], v[2]);
      dst[x] = index;
      if (strength == 0) continue;
      for (int c = 0; c < 3; ++c) {
        const int e = v[c] - rgb_[index][c];  // levels; spread as e/16 parts times 16
        here[3 * (x + 2) + c] += 7 * e;
        below[3 * x + c] += 3 * e;
        below[3 * (x + 1) + c] += 5 * e;
        below[3 * (x + 2) + c] += 1 * e;
      }
    }
  }
}

}  // namespace shakebox::render
