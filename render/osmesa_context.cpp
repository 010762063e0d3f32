#include "render/osmesa_context.h"

#include <GL/osmesa.h>

#include <array>
#include <stdexcept>

#include "render/shared_library.h"

// gcc says __SANITIZE_ADDRESS__; clang answers __has_feature(address_sanitizer).
#if defined(__SANITIZE_ADDRESS__)
#define SHAKEBOX_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SHAKEBOX_ADDRESS_SANITIZER 1
#endif
#endif

#if defined(SHAKEBOX_ADDRESS_SANITIZER)
// Mesa 22's OSMesa never frees the buffer it makes in OSMesaMakeCurrent (480
// bytes; a C program that creates, binds, unbinds and destroys one context
// shows the same). Keep LeakSanitizer quiet about that one library so that
// sanitizer builds of shakebox and its tests report only real leaks. (One
// definition per program: another module needing suppressions adds its line here.)
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libOSMesa.so\n";
}
#endif

namespace shakebox::render {

namespace {

// The five entry points of libOSMesa, opened on the first context
// (render/shared_library.h says why not at program start).
struct OsmesaApi {
  decltype(&::OSMesaCreateContextAttribs) createContextAttribs = nullptr;
  decltype(&::OSMesaDestroyContext) destroyContext = nullptr;
  decltype(&::OSMesaGetCurrentContext) getCurrentContext = nullptr;
  decltype(&::OSMesaMakeCurrent) makeCurrent = nullptr;
  decltype(&::OSMesaGetProcAddress) getProcAddress = nullptr;

  OsmesaApi() {
    const SharedLibrary library("libOSMesa.so.8", "libosmesa6");
    library.bind(createContextAttribs, "OSMesaCreateContextAttribs");
    library.bind(destroyContext, "OSMesaDestroyContext");
    library.bind(getCurrentContext, "OSMesaGetCurrentContext");
    library.bind(makeCurrent, "OSMesaMakeCurrent");
    library.bind(getProcAddress, "OSMesaGetProcAddress");
  }
};

const OsmesaApi& osmesa() {
  static const OsmesaApi api;
  return api;
}

}  // namespace

struct OsmesaContext::Impl {
  OSMesaContext context = nullptr;
  // OSMesa needs a colour buffer to make a context current; drawing goes to
  // framebuffer objects, so one pixel is enough.
  std::array<unsigned char, 4> buffer{};
};

OsmesaContext::OsmesaContext() : impl_(std::make_unique<Impl>()) {
  // GL 3.3 core: what llvmpipe (GL 4.5) and softpipe (GL 3.3) both give.
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_ACCUM_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  impl_->context = osmesa().createContextAttribs(attributes, nullptr);
  if (impl_->context == nullptr) {
    throw std::runtime_error(
        "OSMesa could not create an OpenGL 3.3 core-profile context (Mesa's software renderer, "
        "libOSMesa, is needed; GALLIUM_DRIVER=llvmpipe or softpipe)");
  }
  try {
    makeCurrent();
  } catch (...) {
    osmesa().destroyContext(impl_->context);
    throw;
  }
}

OsmesaContext::~OsmesaContext() {
  // Unbind first, so that Mesa can free the buffer it made for our surface.
  const OsmesaApi& api = osmesa();
  if (api.getCurrentContext() == impl_->context) {
    api.makeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
  }
  api.destroyContext(impl_->context);
}

void OsmesaContext::makeCurrent() {
  if (!osmesa().makeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, 1, 1)) {
    throw std::runtime_error("OSMesaMakeCurrent failed");
  }
}

GlProc OsmesaContext::proc(const char* name) const {
  return reinterpret_cast<GlProc>(osmesa().getProcAddress(name));
}

}  // namespace shakebox::render
