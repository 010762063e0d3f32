#pragma once
// An RGBA8 image, rows top to bottom, straight alpha: what a Renderer
// produces and what PNG files decode to.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace shakebox::render {

class Image {
 public:
  Image() = default;
  // Filled with `fill` (RGBA); throws std::invalid_argument for a zero or
  // negative size or one above kMaxSide.
  Image(int width, int height, std::array<std::uint8_t, 4> fill = {255, 255, 255, 255});

  static constexpr int kMaxSide = 32768;

  int width() const { return width_; }
  int height() const { return height_; }
  bool empty() const { return pixels_.empty(); }
  // The 4 bytes of pixel (x, y); no bounds check beyond an assertion.
  std::uint8_t* at(int x, int y) { return pixels_.data() + offset(x, y); }
  const std::uint8_t* at(int x, int y) const { return pixels_.data() + offset(x, y); }
  std::vector<std::uint8_t>& bytes() { return pixels_; }
  const std::vector<std::uint8_t>& bytes() const { return pixels_; }

 private:
  std::size_t offset(int x, int y) const;
  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint8_t> pixels_;
};

}  // namespace shakebox::render
