#include "render/gl_api.h"

#include <stdexcept>
#include <string>

namespace shakebox::render::detail {

GlApi::GlApi(const GlContext& context) {
#define SHAKEBOX_GL_LOAD(type, name)                                                  \
  name = reinterpret_cast<type>(context.proc("gl" #name));                            \
  if (name == nullptr) {                                                              \
    throw std::runtime_error(context.backend() +                                      \
                             " does not provide gl" #name                             \
                             " (an OpenGL 3.3 core entry point the renderer needs)"); \
  }
  SHAKEBOX_GL_FUNCTIONS(SHAKEBOX_GL_LOAD)
#undef SHAKEBOX_GL_LOAD
}

}  // namespace shakebox::render::detail
