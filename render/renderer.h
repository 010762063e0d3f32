#pragma once
// Turns a Canvas into pixels with OpenGL on an offscreen context. One
// Renderer owns one context (RAII) and its GL objects; reuse it for many
// canvases. Output is deterministic: same canvas, same driver, same bytes.
#include <memory>
#include <string>

#include "render/canvas.h"
#include "render/gl_context.h"
#include "render/image.h"

namespace shakebox::render {

class Renderer {
 public:
  // Takes ownership of `context` (default: createOffscreenContext()). Throws
  // std::runtime_error when the context lacks OpenGL 3.3 or a shader fails.
  explicit Renderer(std::unique_ptr<GlContext> context = nullptr);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws the canvas in tiles of supersampled pixels and box-filters each tile
  // down to output pixels. Throws std::runtime_error on a GL error.
  Image render(const Canvas& canvas);

  const std::string& glRenderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  const std::string& glVersion() const;   // GL_VERSION
  const GlContext& context() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace shakebox::render
