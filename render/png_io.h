#pragma once
// PNG files: RGBA8 with text chunks saying what was drawn and by what.
#include <string>
#include <vector>

#include "render/image.h"

namespace shakebox::render {

// One text chunk. Keys: 1–79 Latin-1 characters (PNG's rule). The PNG
// standard keys used here are Title (what was drawn), Source (the data file),
// Software and Description; shakebox adds Renderer (the GL renderer string).
// ASCII values go into tEXt chunks; others into iTXt (UTF-8).
struct PngText {
  std::string key;
  std::string value;
};

// "shakebox <version> (<git describe>)", for the Software key.
std::string softwareString();

// The chunks every shakebox figure carries: Title (what was drawn), Source
// (the data file; left out when empty), Software, Renderer (GL_RENDERER).
std::vector<PngText> figureText(const std::string& title, const std::string& source,
                                const std::string& gl_renderer);

// Writes through a temporary file in the same folder, renamed into place, so
// that a failure never leaves a truncated PNG at `path`. A dpi > 0 goes into a
// pHYs chunk (the physical size viewers and LaTeX use). Throws
// std::runtime_error naming the path and the system's reason when the file
// cannot be written, std::invalid_argument for an empty image or a bad key.
void writePng(const std::string& path, const Image& image, const std::vector<PngText>& text = {},
              double dpi = 0.0);

struct PngFile {
  Image image;  // any PNG colour type and bit depth, decoded to RGBA8
  std::vector<PngText> text;
  double dpi = 0.0;  // from pHYs; 0 when absent
};

// Throws std::runtime_error naming the path when it cannot be read as PNG.
PngFile readPng(const std::string& path);

}  // namespace shakebox::render
