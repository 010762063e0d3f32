#pragma once
// GlContext on Mesa's OSMesa (software rendering, llvmpipe or softpipe): no
// display, no GPU. Owns the OSMesa context and its 1×1 colour buffer.
#include <memory>

#include "render/gl_context.h"

namespace shakebox::render {

class OsmesaContext final : public GlContext {
 public:
  // Creates an OpenGL 3.3 core-profile context and makes it current. Throws
  // std::runtime_error when OSMesa cannot provide one.
  OsmesaContext();
  ~OsmesaContext() override;

  void makeCurrent() override;
  GlProc proc(const char* name) const override;
  std::string backend() const override { return "OSMesa"; }

 private:
  struct Impl;  // keeps osmesa.h (and its GL/gl.h) out of this header
  std::unique_ptr<Impl> impl_;
};

}  // namespace shakebox::render
