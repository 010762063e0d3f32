#pragma once
// Colours in sRGB with straight (not premultiplied) alpha, each channel in [0, 1].
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace shakebox::render {

struct Color {
  float r = 0.0f, g = 0.0f, b = 0.0f, a = 1.0f;

  // "#rrggbb" or "#rrggbbaa"; throws std::invalid_argument naming the string.
  static Color hex(std::string_view rgb);
  static Color rgb8(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    return {r / 255.0f, g / 255.0f, b / 255.0f, 1.0f};
  }
  Color withAlpha(float alpha) const { return {r, g, b, alpha}; }
  // Linear mix toward `other` by t in [0, 1] (t = 0 gives *this).
  Color mix(const Color& other, float t) const;
  // Toward white by t (a faded version that stays opaque).
  Color faded(float t) const { return mix({1.0f, 1.0f, 1.0f, a}, t); }
  Color darker(float t) const { return mix({0.0f, 0.0f, 0.0f, a}, t); }
};

namespace colors {
inline constexpr Color kBlack{0.0f, 0.0f, 0.0f, 1.0f};
inline constexpr Color kWhite{1.0f, 1.0f, 1.0f, 1.0f};
inline constexpr Color kTransparent{0.0f, 0.0f, 0.0f, 0.0f};
inline constexpr Color kGrey{0.5f, 0.5f, 0.5f, 1.0f};
}  // namespace colors

// Series colour i of the Okabe–Ito palette (distinct for the common forms of
// colour blindness; yellow left out), black first; cycles after seven.
Color seriesColor(std::size_t i);

}  // namespace shakebox::render
