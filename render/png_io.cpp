#include "render/png_io.h"

#include <png.h>

#include <unistd.h>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "shakebox/version.h"

namespace shakebox::render {

namespace {

// libpng reports errors through longjmp. The functions that call libpng keep
// only trivially destructible locals so that the jump skips no destructor;
// the error text lands here and the C++ caller throws.
struct PngErrorBuffer {
  char message[256] = {};
};

void onPngError(png_structp png, png_const_charp message) {
  auto* buffer = static_cast<PngErrorBuffer*>(png_get_error_ptr(png));
  std::snprintf(buffer->message, sizeof buffer->message, "%s", message);
  png_longjmp(png, 1);
}

void onPngWarning(png_structp, png_const_charp) {}

bool isAscii(const std::string& s) {
  for (const char c : s) {
    if (static_cast<unsigned char>(c) >= 0x80) return false;
  }
  return true;
}

void checkKey(const std::string& key) {
  const bool ok =
      !key.empty() && key.size() <= 79 && key.front() != ' ' && key.back() != ' ' && isAscii(key);
  if (!ok) {
    throw std::invalid_argument("PNG text key '" + key +
                                "' is not allowed: it needs 1-79 ASCII characters, no leading or "
                                "trailing space");
  }
}

bool encode(std::FILE* file, const Image& image, png_text* text, int text_count,
            png_uint_32 pixels_per_metre, PngErrorBuffer* error) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, error, onPngError, onPngWarning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, file);
  const auto width = static_cast<png_uint_32>(image.width());
  const auto height = static_cast<png_uint_32>(image.height());
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (text_count > 0) png_set_text(png, info, text, text_count);
  if (pixels_per_metre > 0) {
    png_set_pHYs(png, info, pixels_per_metre, pixels_per_metre, PNG_RESOLUTION_METER);
  }
  png_write_info(png, info);
  const png_byte* base = image.bytes().data();
  for (png_uint_32 y = 0; y < height; ++y) {
    png_write_row(png, base + static_cast<std::size_t>(y) * width * 4);
  }
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

struct Decoder {
  std::FILE* file = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  PngErrorBuffer error;
};

bool decodeHeader(Decoder* d, png_uint_32* width, png_uint_32* height) {
  if (setjmp(png_jmpbuf(d->png))) return false;
  png_init_io(d->png, d->file);
  png_read_info(d->png, d->info);
  const png_byte color_type = png_get_color_type(d->png, d->info);
  png_set_expand(d->png);  // palette to RGB, grey below 8 bits to 8, tRNS to alpha
  png_set_strip_16(d->png);
  if (color_type == PNG_COLOR_TYPE_GRAY || color_type == PNG_COLOR_TYPE_GRAY_ALPHA) {
    png_set_gray_to_rgb(d->png);
  }
  png_set_add_alpha(d->png, 0xff, PNG_FILLER_AFTER);
  png_set_interlace_handling(d->png);
  png_read_update_info(d->png, d->info);
  *width = png_get_image_width(d->png, d->info);
  *height = png_get_image_height(d->png, d->info);
  if (png_get_rowbytes(d->png, d->info) != static_cast<std::size_t>(*width) * 4) {
    std::snprintf(d->error.message, sizeof d->error.message, "unexpected row size");
    return false;
  }
  return true;
}

bool decodeRows(Decoder* d, png_bytep* rows) {
  if (setjmp(png_jmpbuf(d->png))) return false;
  png_read_image(d->png, rows);
  png_read_end(d->png, d->info);
  return true;
}

}  // namespace

std::string softwareString() {
  return std::string("shakebox ") + kVersion + " (" + kGitVersion + ")";
}

std::vector<PngText> figureText(const std::string& title, const std::string& source,
                                const std::string& gl_renderer) {
  std::vector<PngText> text{{"Title", title}};
  if (!source.empty()) text.push_back({"Source", source});
  text.push_back({"Software", softwareString()});
  text.push_back({"Renderer", gl_renderer});
  return text;
}

void writePng(const std::string& path, const Image& image, const std::vector<PngText>& text,
              double dpi) {
  if (image.empty()) throw std::invalid_argument("writePng '" + path + "': the image is empty");
  if (!(dpi >= 0.0) || dpi > 1e5) {
    throw std::invalid_argument("writePng '" + path + "': dpi " + std::to_string(dpi) +
                                " is not allowed");
  }
  const auto pixels_per_metre = static_cast<png_uint_32>(std::lround(dpi / 0.0254));
  std::vector<png_text> chunks(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    checkKey(text[i].key);
    png_text& chunk = chunks[i];
    std::memset(&chunk, 0, sizeof chunk);
    chunk.key = const_cast<char*>(text[i].key.c_str());
    chunk.text = const_cast<char*>(text[i].value.c_str());
    if (isAscii(text[i].value)) {
      chunk.compression = PNG_TEXT_COMPRESSION_NONE;
      chunk.text_length = text[i].value.size();
    } else {
      chunk.compression = PNG_ITXT_COMPRESSION_NONE;
      chunk.itxt_length = text[i].value.size();
    }
  }
  const std::string temporary = path + ".tmp" + std::to_string(::getpid());
  std::FILE* file = std::fopen(temporary.c_str(), "wb");
  if (file == nullptr) {
    throw std::runtime_error("cannot write PNG '" + path + "': " + std::strerror(errno));
  }
  PngErrorBuffer error;
  const bool encoded =
      encode(file, image, chunks.data(), static_cast<int>(chunks.size()), pixels_per_metre, &error);
  const bool closed = std::fclose(file) == 0;
  if (!encoded || !closed) {
    const int saved = errno;
    std::remove(temporary.c_str());
    throw std::runtime_error("cannot write PNG '" + path +
                             "': " + (encoded ? std::strerror(saved) : error.message));
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    std::remove(temporary.c_str());
    throw std::runtime_error("cannot write PNG '" + path + "': " + std::strerror(saved));
  }
}

PngFile readPng(const std::string& path) {
  Decoder d;
  d.file = std::fopen(path.c_str(), "rb");
  if (d.file == nullptr) {
    throw std::runtime_error("cannot read PNG '" + path + "': " + std::strerror(errno));
  }
  png_byte signature[8] = {};
  const bool is_png = std::fread(signature, 1, 8, d.file) == 8 && png_sig_cmp(signature, 0, 8) == 0;
  if (!is_png) {
    std::fclose(d.file);
    throw std::runtime_error("cannot read PNG '" + path + "': not a PNG file");
  }
  d.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &d.error, onPngError, onPngWarning);
  d.info = d.png != nullptr ? png_create_info_struct(d.png) : nullptr;
  if (d.png != nullptr) png_set_sig_bytes(d.png, 8);
  png_uint_32 width = 0, height = 0;
  PngFile result;
  bool ok = d.info != nullptr && decodeHeader(&d, &width, &height);
  if (ok && (width == 0 || height == 0 || width > Image::kMaxSide || height > Image::kMaxSide)) {
    std::snprintf(d.error.message, sizeof d.error.message, "image size %ux%u is not supported",
                  width, height);
    ok = false;
  }
  if (ok) {
    result.image = Image(static_cast<int>(width), static_cast<int>(height));
    std::vector<png_bytep> rows(height);
    for (png_uint_32 y = 0; y < height; ++y) {
      rows[y] = result.image.bytes().data() + static_cast<std::size_t>(y) * width * 4;
    }
    ok = decodeRows(&d, rows.data());
  }
  if (ok) {
    png_textp chunks = nullptr;
    const int count = png_get_text(d.png, d.info, &chunks, nullptr);
    for (int i = 0; i < count; ++i) {
      const std::size_t length = chunks[i].compression >= PNG_ITXT_COMPRESSION_NONE
                                     ? chunks[i].itxt_length
                                     : chunks[i].text_length;
      result.text.push_back({chunks[i].key, std::string(chunks[i].text, length)});
    }
    png_uint_32 res_x = 0, res_y = 0;
    int unit = 0;
    if (png_get_pHYs(d.png, d.info, &res_x, &res_y, &unit) != 0 && unit == PNG_RESOLUTION_METER) {
      result.dpi = static_cast<double>(res_x) * 0.0254;
    }
  }
  png_destroy_read_struct(&d.png, &d.info, nullptr);
  std::fclose(d.file);
  if (!ok) throw std::runtime_error("cannot read PNG '" + path + "': " + d.error.message);
  return result;
}

}  // namespace shakebox::render
