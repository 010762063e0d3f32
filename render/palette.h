#pragma once
// One 256-colour palette for a whole GIF movie: chosen by libimagequant from
// the first frame (a movie frame's colour bar holds every colour of its
// scale), then kept fixed, every frame mapped onto it by nearest colour with
// Floyd–Steinberg dithering. A palette refined frame by frame would need a
// local colour table per frame; one fixed palette keeps the file small and
// the colours steady.
#include <array>
#include <cstdint>
#include <vector>

#include "render/image.h"

namespace shakebox::render {

class MoviePalette {
 public:
  // Throws std::runtime_error when libimagequant fails.
  explicit MoviePalette(const Image& first_frame);

  // Palette indices of `image`, row by row into `out` (`stride` bytes a row).
  // dithering: 0 (nearest colour only) .. 1 (full Floyd–Steinberg).
  void map(const Image& image, float dithering, std::uint8_t* out, int stride);

  // 0xAARRGGBB, opaque; entries past size() are black.
  const std::array<std::uint32_t, 256>& argb() const { return argb_; }
  std::size_t size() const { return count_; }

 private:
  std::uint8_t nearest(int r, int g, int b);

  std::array<std::array<int, 3>, 256> rgb_{};
  std::array<std::uint32_t, 256> argb_{};
  std::size_t count_ = 0;
  // Nearest index by colour, 6 bits a channel; 0xFFFF: not yet looked up.
  std::vector<std::uint16_t> cache_;
  std::vector<int> error_;  // two rows of RGB error, for the dithering
};

}  // namespace shakebox::render
