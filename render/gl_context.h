#pragma once
// The offscreen OpenGL context behind a small interface: OSMesa today; Mesa
// 25.1 removed OSMesa, and EGL on a surfaceless platform is the successor
// (an EglContext would implement this same interface). Rendering never uses
// the context's own surface: it draws into framebuffer objects, so any
// backend that gives a current OpenGL 3.3 core context will do.
#include <memory>
#include <string>

namespace shakebox::render {

using GlProc = void (*)();

class GlContext {
 public:
  virtual ~GlContext() = default;
  GlContext() = default;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Makes the context current on the calling thread; throws std::runtime_error on failure.
  virtual void makeCurrent() = 0;
  // The address of a GL entry point, nullptr when the implementation lacks it.
  virtual GlProc proc(const char* name) const = 0;
  // The backend's name, e.g. "OSMesa".
  virtual std::string backend() const = 0;
};

// The default offscreen context: OSMesa with an OpenGL 3.3 core profile.
// Throws std::runtime_error saying what failed (no OSMesa, no GL 3.3).
std::unique_ptr<GlContext> createOffscreenContext();

}  // namespace shakebox::render
