#include "render/text.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <stdexcept>

namespace shakebox::render {

namespace {

enum class Script { Normal, Sub, Sup };

struct Run {
  std::u32string text;
  Script script = Script::Normal;
};

// Sub- and superscripts: 70 % size; baseline 0.38 em up or 0.16 em down (the
// proportions TeX uses for text-style scripts, rounded).
constexpr double kScriptScale = 0.7;
constexpr double kSupShift = 0.38;
constexpr double kSubShift = 0.16;

std::vector<Run> parseMarkup(const std::u32string& text) {
  std::vector<Run> runs(1);
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char32_t c = text[i];
    const bool opens = (c == U'_' || c == U'^') && i + 1 < text.size() && text[i + 1] == U'{' &&
                       runs.back().script == Script::Normal;
    if (opens) {
      runs.push_back({{}, c == U'_' ? Script::Sub : Script::Sup});
      ++i;
    } else if (c == U'}' && runs.back().script != Script::Normal) {
      runs.push_back({{}, Script::Normal});
    } else {
      runs.back().text.push_back(c);
    }
  }
  return runs;
}

const char* ftErrorName(FT_Error error) {
  return error == FT_Err_Cannot_Open_Resource  ? "cannot open file"
         : error == FT_Err_Unknown_File_Format ? "not a font file"
                                               : "FreeType error";
}

}  // namespace

struct Font::Impl {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  struct Metrics {
    long advance = 0;  // font units
    long top = 0;      // ink above the baseline
    long bottom = 0;   // ink below the baseline
  };
  std::map<std::uint32_t, Metrics> metrics;

  const Metrics& glyphMetrics(std::uint32_t glyph) {
    auto it = metrics.find(glyph);
    if (it != metrics.end()) return it->second;
    Metrics m;
    if (FT_Load_Glyph(face, glyph, FT_LOAD_NO_SCALE) == 0) {
      const FT_Glyph_Metrics& g = face->glyph->metrics;
      m.advance = g.horiAdvance;
      m.top = g.horiBearingY;
      m.bottom = g.height - g.horiBearingY;
    }
    return metrics.emplace(glyph, m).first->second;
  }
};

Font::Font(const std::string& path) : impl_(std::make_unique<Impl>()), path_(path) {
  if (FT_Init_FreeType(&impl_->library) != 0) {
    throw std::runtime_error("FreeType could not be initialised");
  }
  const FT_Error error = FT_New_Face(impl_->library, path.c_str(), 0, &impl_->face);
  if (error != 0) {
    FT_Done_FreeType(impl_->library);
    throw std::runtime_error("cannot load font '" + path + "': " + ftErrorName(error));
  }
  if (!FT_IS_SCALABLE(impl_->face)) {
    FT_Done_Face(impl_->face);
    FT_Done_FreeType(impl_->library);
    throw std::runtime_error("font '" + path +
                             "' is not scalable (a TrueType/OpenType font is needed)");
  }
  family_ = impl_->face->family_name != nullptr ? impl_->face->family_name : "";
}

Font::~Font() {
  FT_Done_Face(impl_->face);
  FT_Done_FreeType(impl_->library);
}

std::string Font::findDejaVuSans(FontWeight weight) {
  namespace fs = std::filesystem;
  const bool bold = weight == FontWeight::Bold;
  const char* variable = bold ? "SHAKEBOX_FONT_BOLD" : "SHAKEBOX_FONT";
  const std::string file = bold ? "DejaVuSans-Bold.ttf" : "DejaVuSans.ttf";
  if (const char* set = std::getenv(variable); set != nullptr && *set != '\0') {
    if (fs::is_regular_file(set)) return set;
    throw std::runtime_error(std::string("font file '") + set + "' named by $" + variable +
                             " does not exist");
  }
  std::vector<std::string> places{"/usr/share/fonts/truetype/dejavu",    // Debian, Ubuntu
                                  "/usr/share/fonts/TTF",                // Arch
                                  "/usr/share/fonts/dejavu-sans-fonts",  // Fedora
                                  "/usr/share/fonts/dejavu",
                                  "/usr/local/share/fonts",
                                  "/opt/homebrew/share/fonts",
                                  "/Library/Fonts"};
  if (const char* home = std::getenv("HOME"); home != nullptr) {
    places.push_back(std::string(home) + "/.local/share/fonts");
    places.push_back(std::string(home) + "/Library/Fonts");
  }
  std::string looked;
  for (const std::string& place : places) {
    const fs::path candidate = fs::path(place) / file;
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec)) return candidate.string();
    looked += (looked.empty() ? "" : ", ") + place;
  }
  throw std::runtime_error("font DejaVu Sans (" + file + ") not found; looked in " + looked +
                           ". Install it (Debian/Ubuntu: apt-get install fonts-dejavu-core) or "
                           "set $" +
                           variable + " to the .ttf file");
}

std::shared_ptr<const Font> Font::dejaVuSans(FontWeight weight) {
  static std::mutex cache_mutex;
  static std::shared_ptr<const Font> cache[2];
  const std::lock_guard<std::mutex> lock(cache_mutex);
  auto& slot = cache[weight == FontWeight::Bold ? 1 : 0];
  if (!slot) slot = std::make_shared<const Font>(findDejaVuSans(weight));
  return slot;
}

TextLayout Font::layout(std::string_view utf8, double size_px) const {
  if (!(size_px > 0.0) || !std::isfinite(size_px)) {
    throw std::invalid_argument("text size " + std::to_string(size_px) +
                                " px is not allowed; it must be positive");
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  FT_Face face = impl_->face;
  const double em = face->units_per_EM;
  const bool kerning = FT_HAS_KERNING(face);
  TextLayout out;
  out.ink_top_px = -1e30;
  out.ink_bottom_px = -1e30;
  double pen = 0.0;
  for (const Run& run : parseMarkup(decodeUtf8(utf8))) {
    const double size = run.script == Script::Normal ? size_px : size_px * kScriptScale;
    const double baseline = run.script == Script::Sup   ? -kSupShift * size_px
                            : run.script == Script::Sub ? kSubShift * size_px
                                                        : 0.0;
    const double scale = size / em;
    FT_UInt previous = 0;
    for (const char32_t c : run.text) {
      const FT_UInt glyph = FT_Get_Char_Index(face, c);
      if (kerning && previous != 0 && glyph != 0) {
        FT_Vector delta{0, 0};
        if (FT_Get_Kerning(face, previous, glyph, FT_KERNING_UNSCALED, &delta) == 0) {
          pen += static_cast<double>(delta.x) * scale;
        }
      }
      const Impl::Metrics& m = impl_->glyphMetrics(glyph);
      out.glyphs.push_back({this, glyph, size, pen, baseline});
      if (m.top != 0 || m.bottom != 0) {
        out.ink_top_px = std::max(out.ink_top_px, static_cast<double>(m.top) * scale - baseline);
        out.ink_bottom_px =
            std::max(out.ink_bottom_px, static_cast<double>(m.bottom) * scale + baseline);
      }
      pen += static_cast<double>(m.advance) * scale;
      previous = glyph;
    }
  }
  out.advance_px = pen;
  if (out.ink_top_px < -1e29) out.ink_top_px = out.ink_bottom_px = 0.0;  // blank text
  return out;
}

double Font::capHeight(double size_px) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  const FT_UInt glyph = FT_Get_Char_Index(impl_->face, 'H');
  return static_cast<double>(impl_->glyphMetrics(glyph).top) * size_px / impl_->face->units_per_EM;
}

double Font::descender(double size_px) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return -static_cast<double>(impl_->face->descender) * size_px / impl_->face->units_per_EM;
}

GlyphBitmap Font::rasterize(std::uint32_t glyph_index, double size_px) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  FT_Face face = impl_->face;
  GlyphBitmap out;
  const auto size_26_6 = static_cast<FT_F26Dot6>(std::lround(size_px * 64.0));
  if (FT_Set_Char_Size(face, 0, size_26_6, 72, 72) != 0 ||
      FT_Load_Glyph(face, glyph_index, FT_LOAD_NO_HINTING | FT_LOAD_RENDER) != 0) {
    return out;  // nothing drawn for a glyph FreeType cannot render
  }
  const FT_Bitmap& bitmap = face->glyph->bitmap;
  if (bitmap.pixel_mode != FT_PIXEL_MODE_GRAY) return out;
  out.width = static_cast<int>(bitmap.width);
  out.rows = static_cast<int>(bitmap.rows);
  out.left = face->glyph->bitmap_left;
  out.top = face->glyph->bitmap_top;
  out.coverage.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.rows));
  for (int y = 0; y < out.rows; ++y) {
    const unsigned char* row = bitmap.buffer + static_cast<std::ptrdiff_t>(y) * bitmap.pitch;
    std::copy(row, row + out.width,
              out.coverage.begin() + static_cast<std::ptrdiff_t>(y) * out.width);
  }
  return out;
}

std::u32string decodeUtf8(std::string_view utf8) {
  std::u32string out;
  std::size_t i = 0;
  while (i < utf8.size()) {
    const auto b0 = static_cast<unsigned char>(utf8[i]);
    int extra = b0 < 0x80           ? 0
                : (b0 >> 5) == 0x6  ? 1
                : (b0 >> 4) == 0xe  ? 2
                : (b0 >> 3) == 0x1e ? 3
                                    : -1;
    char32_t cp = extra == 0   ? b0
                  : extra == 1 ? (b0 & 0x1f)
                  : extra == 2 ? (b0 & 0x0f)
                               : (b0 & 0x07);
    bool valid = extra >= 0 && i + static_cast<std::size_t>(extra) < utf8.size();
    for (int k = 1; valid && k <= extra; ++k) {
      const auto b = static_cast<unsigned char>(utf8[i + static_cast<std::size_t>(k)]);
      valid = (b & 0xc0) == 0x80;
      cp = (cp << 6) | (b & 0x3f);
    }
    if (valid) {
      out.push_back(cp);
      i += 1 + static_cast<std::size_t>(extra);
    } else {
      out.push_back(U'\uFFFD');
      ++i;
    }
  }
  return out;
}

}  // namespace shakebox::render
