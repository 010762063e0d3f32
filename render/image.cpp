#include "render/image.h"

#include <cassert>
#include <stdexcept>
#include <string>

namespace shakebox::render {

Image::Image(int width, int height, std::array<std::uint8_t, 4> fill)
    : width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > kMaxSide || height > kMaxSide) {
    throw std::invalid_argument(
        "image size " + std::to_string(width) + "x" + std::to_string(height) +
        " is not allowed; each side must be in 1.." + std::to_string(kMaxSide) + " pixels");
  }
  pixels_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  for (std::size_t i = 0; i < pixels_.size(); i += 4) {
    for (std::size_t c = 0; c < 4; ++c) pixels_[i + c] = fill[c];
  }
}

std::size_t Image::offset(int x, int y) const {
  assert(x >= 0 && x < width_ && y >= 0 && y < height_);
  return (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
          static_cast<std::size_t>(x)) *
         4;
}

}  // namespace shakebox::render
