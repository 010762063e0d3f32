#pragma once
// Text through FreeType, so that labels are real type. Layout is done in font
// units without hinting, so that a string's width scales exactly with its size
// and does not depend on the supersampling factor. A tiny markup gives
// sub- and superscripts: "j_{centre}", "cm s^{-1}" (or Unicode "cm s⁻¹").
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace shakebox::render {

enum class FontWeight { Regular, Bold };

class Font;

// One glyph at a place on the line: pen position relative to the start of the
// baseline, in pixels, y down.
struct PlacedGlyph {
  const Font* font = nullptr;
  std::uint32_t glyph_index = 0;
  double size_px = 0.0;
  double x = 0.0;
  double y = 0.0;
};

struct TextLayout {
  std::vector<PlacedGlyph> glyphs;
  double advance_px = 0.0;     // width of the line, pen travel
  double ink_top_px = 0.0;     // how far ink reaches above the baseline (>= 0 for most text)
  double ink_bottom_px = 0.0;  // how far ink reaches below the baseline
};

// A glyph rasterised to 8-bit coverage, rows top to bottom; (left, top) is the
// offset of the bitmap's top-left corner from the pen position (top counts up).
struct GlyphBitmap {
  int width = 0;
  int rows = 0;
  int left = 0;
  int top = 0;
  std::vector<std::uint8_t> coverage;
};

class Font {
 public:
  // Loads a TrueType/OpenType file. Throws std::runtime_error naming the path.
  explicit Font(const std::string& path);
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  // DejaVu Sans, resolved at run time: $SHAKEBOX_FONT (or $SHAKEBOX_FONT_BOLD)
  // if set, else the usual install locations. Throws std::runtime_error listing
  // the places looked at and how to point shakebox at the font.
  static std::string findDejaVuSans(FontWeight weight = FontWeight::Regular);
  // Process-wide shared instance of findDejaVuSans(weight), loaded once.
  static std::shared_ptr<const Font> dejaVuSans(FontWeight weight = FontWeight::Regular);

  const std::string& path() const { return path_; }
  const std::string& familyName() const { return family_; }

  // One line of UTF-8 text with _{…}/^{…} markup; throws std::invalid_argument
  // for a size that is not positive and finite.
  TextLayout layout(std::string_view utf8, double size_px) const;
  // Height of capital letters above the baseline ('H').
  double capHeight(double size_px) const;
  // Distance of the font's descender below the baseline (positive).
  double descender(double size_px) const;
  GlyphBitmap rasterize(std::uint32_t glyph_index, double size_px) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  std::string family_;
  mutable std::mutex mutex_;  // one FreeType face is not safe to use from two threads
};

// Code points of a UTF-8 string; invalid sequences become U+FFFD.
std::u32string decodeUtf8(std::string_view utf8);

}  // namespace shakebox::render
