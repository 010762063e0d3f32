#include "render/gl_context.h"

#include "render/osmesa_context.h"

namespace shakebox::render {

// The one place that picks a backend; an EGL-surfaceless context goes here
// once OSMesa is gone (Mesa >= 25.1).
std::unique_ptr<GlContext> createOffscreenContext() {
  return std::make_unique<OsmesaContext>();
}

}  // namespace shakebox::render
