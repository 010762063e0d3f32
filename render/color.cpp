#include "render/color.h"

#include <array>
#include <stdexcept>
#include <string>

namespace shakebox::render {

namespace {

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

Color Color::hex(std::string_view rgb) {
  const bool ok_length = rgb.size() == 7 || rgb.size() == 9;
  if (!ok_length || rgb[0] != '#') {
    throw std::invalid_argument("colour '" + std::string(rgb) +
                                "' is not of the form #rrggbb or #rrggbbaa");
  }
  std::array<float, 4> channel{0.0f, 0.0f, 0.0f, 1.0f};
  for (std::size_t i = 0; 1 + 2 * i < rgb.size(); ++i) {
    const int hi = hexDigit(rgb[1 + 2 * i]), lo = hexDigit(rgb[2 + 2 * i]);
    if (hi < 0 || lo < 0) {
      throw std::invalid_argument("colour '" + std::string(rgb) + "' has a non-hex digit");
    }
    channel[i] = static_cast<float>(hi * 16 + lo) / 255.0f;
  }
  return {channel[0], channel[1], channel[2], channel[3]};
}

Color Color::mix(const Color& other, float t) const {
  return {r + (other.r - r) * t, g + (other.g - g) * t, b + (other.b - b) * t,
          a + (other.a - a) * t};
}

Color seriesColor(std::size_t i) {
  // Okabe & Ito (2008), "Color Universal Design"; yellow left out (too light on white).
  static const std::array<Color, 7> kPalette{Color::rgb8(0, 0, 0),     Color::rgb8(230, 159, 0),
                                             Color::rgb8(0, 114, 178), Color::rgb8(213, 94, 0),
                                             Color::rgb8(0, 158, 115), Color::rgb8(204, 121, 167),
                                             Color::rgb8(86, 180, 233)};
  return kPalette[i % kPalette.size()];
}

}  // namespace shakebox::render
