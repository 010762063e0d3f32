#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "render/gl_api.h"

namespace shakebox::render {

namespace {

using detail::Batch;
using detail::Vertex;

const char* const kVertexShader = R"(#version 330 core
in vec2 a_pos;
in vec4 a_color;
in vec4 a_color2;
in vec2 a_local;
in vec4 a_p;
in vec4 a_q;
in float a_shape;
uniform vec2 u_origin;  // tile origin, supersampled pixels
uniform vec2 u_size;    // tile size, supersampled pixels
uniform float u_k;      // supersampling factor
out vec4 v_color;
out vec2 v_local;
flat out vec4 v_color2;
flat out vec4 v_p;
flat out vec4 v_q;
flat out int v_shape;
void main() {
  // Image row r lands in framebuffer row r, so glReadPixels returns rows top first.
  vec2 s = a_pos * u_k - u_origin;
  gl_Position = vec4(s / u_size * 2.0 - 1.0, 0.0, 1.0);
  v_color = a_color;
  v_color2 = a_color2;
  v_local = a_local;
  v_p = a_p;
  v_q = a_q;
  v_shape = int(a_shape + 0.5);
}
)";

// Coverage from a signed distance d (output pixels, > 0 inside): a linear ramp
// one supersampled pixel wide, so that edges are smooth even before the box filter.
const char* const kFragmentShader = R"(#version 330 core
in vec4 v_color;
in vec2 v_local;
flat in vec4 v_color2;
flat in vec4 v_p;
flat in vec4 v_q;
flat in int v_shape;
uniform sampler2D u_atlas;
uniform float u_k;
out vec4 o_color;

float coverage(float d) { return clamp(d * u_k + 0.5, 0.0, 1.0); }

float inInterval(float s, float a, float b) { return min(s - a, b - s); }

// Signed distance of arc length s to the nearest "on" part of the dash pattern.
float dashDistance(float s, vec4 q) {
  float period = q.x + q.y + q.z + q.w;
  float m = mod(s, period);
  float d = max(inInterval(m, 0.0, q.x), inInterval(m, period, period + q.x));
  if (q.z > 0.0) d = max(d, inInterval(m, q.x + q.y, q.x + q.y + q.z));
  return d;
}

void main() {
  vec4 color = v_color;
  float alpha = 1.0;
  if (v_shape == 1) {  // disk with an edge ring of width p.y
    float r = length(v_local);
    alpha = coverage(v_p.x - r);
    if (v_p.y > 0.0) color = mix(v_color2, v_color, coverage(v_p.x - v_p.y - r));
  } else if (v_shape == 2) {  // segment of length p.x, half width p.y
    float along = v_local.x;
    float across = abs(v_local.y);
    float d;
    if (v_p.w > 0.5) {
      d = v_p.y - length(vec2(along - clamp(along, 0.0, v_p.x), across));
    } else {
      d = min(v_p.y - across, min(along, v_p.x - along));
    }
    alpha = coverage(d);
    if (v_q.x > 0.0) alpha *= coverage(dashDistance(v_p.z + clamp(along, 0.0, v_p.x), v_q));
  } else if (v_shape == 3) {  // glyph from the atlas, one texel per supersampled pixel
    alpha = texelFetch(u_atlas, ivec2(floor(v_local)), 0).r;
  }
  float a = color.a * alpha;
  if (a <= 0.0) discard;
  o_color = vec4(color.rgb * a, a);  // premultiplied
}
)";

constexpr int kMaxTile = 2048;

}  // namespace

struct Renderer::Impl {
  std::unique_ptr<GlContext> context;
  detail::GlApi gl;
  std::string renderer;
  std::string version;
  GLuint program = 0, vao = 0, vbo = 0, atlas = 0, fbo = 0, color_rb = 0, stencil_rb = 0;
  GLint u_origin = -1, u_size = -1, u_k = -1, u_atlas = -1;
  int tile = 0;  // allocated framebuffer side, supersampled pixels

  explicit Impl(std::unique_ptr<GlContext> c) : context(std::move(c)), gl(*context) {
    context->makeCurrent();
    renderer = glString(GL_RENDERER);
    version = glString(GL_VERSION);
    buildProgram();
    gl.GenVertexArrays(1, &vao);
    gl.GenBuffers(1, &vbo);
    gl.GenTextures(1, &atlas);
    gl.GenFramebuffers(1, &fbo);
    gl.GenRenderbuffers(1, &color_rb);
    gl.GenRenderbuffers(1, &stencil_rb);
    gl.BindVertexArray(vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo);
    attribute(0, 2, offsetof(Vertex, x));
    attribute(1, 4, offsetof(Vertex, r));
    attribute(2, 4, offsetof(Vertex, r2));
    attribute(3, 2, offsetof(Vertex, u));
    attribute(4, 4, offsetof(Vertex, p));
    attribute(5, 4, offsetof(Vertex, q));
    attribute(6, 1, offsetof(Vertex, shape));
    checkError("setting up the renderer");
  }

  ~Impl() {
    context->makeCurrent();
    gl.DeleteRenderbuffers(1, &stencil_rb);
    gl.DeleteRenderbuffers(1, &color_rb);
    gl.DeleteFramebuffers(1, &fbo);
    gl.DeleteTextures(1, &atlas);
    gl.DeleteBuffers(1, &vbo);
    gl.DeleteVertexArrays(1, &vao);
    gl.DeleteProgram(program);
  }

  std::string glString(GLenum name) const {
    const GLubyte* s = gl.GetString(name);
    return s != nullptr ? reinterpret_cast<const char*>(s) : "";
  }

  void checkError(const char* during) const {
    const GLenum error = gl.GetError();
    if (error != GL_NO_ERROR) {
      std::ostringstream msg;
      msg << "OpenGL error 0x" << std::hex << error << " while " << during << " (" << renderer
          << ")";
      throw std::runtime_error(msg.str());
    }
  }

  void attribute(GLuint index, GLint size, std::size_t offset) {
    gl.EnableVertexAttribArray(index);
    gl.VertexAttribPointer(index, size, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                           reinterpret_cast<const void*>(offset));
  }

  GLuint compile(GLenum type, const char* source) {
    const GLuint shader = gl.CreateShader(type);
    gl.ShaderSource(shader, 1, &source, nullptr);
    gl.CompileShader(shader);
    GLint ok = 0;
    gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[2048] = {};
      gl.GetShaderInfoLog(shader, sizeof log, nullptr, log);
      gl.DeleteShader(shader);
      throw std::runtime_error(std::string("shader compilation failed on ") + renderer + ": " +
                               log);
    }
    return shader;
  }

  void buildProgram() {
    const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
    program = gl.CreateProgram();
    gl.AttachShader(program, vs);
    gl.AttachShader(program, fs);
    const char* names[] = {"a_pos", "a_color", "a_color2", "a_local", "a_p", "a_q", "a_shape"};
    for (GLuint i = 0; i < 7; ++i) gl.BindAttribLocation(program, i, names[i]);
    gl.LinkProgram(program);
    gl.DeleteShader(vs);
    gl.DeleteShader(fs);
    GLint ok = 0;
    gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[2048] = {};
      gl.GetProgramInfoLog(program, sizeof log, nullptr, log);
      throw std::runtime_error(std::string("shader link failed on ") + renderer + ": " + log);
    }
    u_origin = gl.GetUniformLocation(program, "u_origin");
    u_size = gl.GetUniformLocation(program, "u_size");
    u_k = gl.GetUniformLocation(program, "u_k");
    u_atlas = gl.GetUniformLocation(program, "u_atlas");
  }

  int tileSide(int k) const {
    GLint max_rb = 0, max_viewport[2] = {0, 0};
    gl.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_rb);
    gl.GetIntegerv(GL_MAX_VIEWPORT_DIMS, max_viewport);
    const int side = std::min({kMaxTile, int(max_rb), int(max_viewport[0]), int(max_viewport[1])});
    return side - side % k;
  }

  void ensureFramebuffer(int side) {
    if (side == tile) return;
    gl.BindRenderbuffer(GL_RENDERBUFFER, color_rb);
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, side, side);
    gl.BindRenderbuffer(GL_RENDERBUFFER, stencil_rb);
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, side, side);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                               stencil_rb);
    const GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      std::ostringstream msg;
      msg << "offscreen framebuffer of " << side << "x" << side << " is incomplete (0x" << std::hex
          << status << ") on " << renderer;
      throw std::runtime_error(msg.str());
    }
    tile = side;
  }

  void uploadAtlas(const detail::GlyphAtlas& a) {
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_2D, atlas);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    const std::uint8_t blank = 0;
    const bool empty = a.height == 0;
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_R8, empty ? 1 : detail::GlyphAtlas::kWidth,
                  empty ? 1 : a.height, 0, GL_RED, GL_UNSIGNED_BYTE,
                  empty ? &blank : a.pixels.data());
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }

  // Scissor box for a batch inside the tile at (tx, ty) of size tw × th.
  void scissor(const Batch& b, int k, int tx, int ty, int tw, int th) {
    if (!b.clipped) {
      gl.Scissor(0, 0, tw, th);
      return;
    }
    auto clampTo = [](long v, int hi) { return int(std::clamp(v, 0L, long(hi))); };
    const int x0 = clampTo(std::lround(b.clip.x * k) - tx, tw);
    const int x1 = clampTo(std::lround(b.clip.right() * k) - tx, tw);
    const int y0 = clampTo(std::lround(b.clip.y * k) - ty, th);
    const int y1 = clampTo(std::lround(b.clip.bottom() * k) - ty, th);
    gl.Scissor(x0, y0, x1 - x0, y1 - y0);
  }

  void drawBatches(const detail::DrawList& list, int tx, int ty, int tw, int th) {
    const int k = list.supersample;
    for (const Batch& b : list.batches) {
      scissor(b, k, tx, ty, tw, th);
      if (b.kind == Batch::Kind::Triangles) {
        gl.DrawArrays(GL_TRIANGLES, GLint(b.first), GLsizei(b.count));
        continue;
      }
      gl.Enable(GL_STENCIL_TEST);
      gl.ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
      gl.StencilMask(1);
      gl.StencilFunc(GL_ALWAYS, 0, 1);
      gl.StencilOp(GL_KEEP, GL_KEEP, GL_INVERT);
      gl.DrawArrays(GL_TRIANGLES, GLint(b.first), GLsizei(b.count));
      gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
      gl.StencilFunc(GL_NOTEQUAL, 0, 1);
      gl.StencilOp(GL_ZERO, GL_ZERO, GL_ZERO);  // leaves the stencil clear for the next polygon
      gl.DrawArrays(GL_TRIANGLES, GLint(b.cover_first), GLsizei(b.cover_count));
      gl.Disable(GL_STENCIL_TEST);
    }
  }

  Image render(const detail::DrawList& list) {
    context->makeCurrent();
    const int k = list.supersample;
    const int side = tileSide(k);
    if (side < k) throw std::runtime_error("GL framebuffer limits too small on " + renderer);
    ensureFramebuffer(side);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo);
    gl.UseProgram(program);
    gl.BindVertexArray(vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo);
    gl.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(list.vertices.size() * sizeof(Vertex)),
                  list.vertices.empty() ? nullptr : list.vertices.data(), GL_STATIC_DRAW);
    uploadAtlas(list.atlas);
    gl.Uniform1i(u_atlas, 0);
    gl.Uniform1f(u_k, float(k));
    gl.Disable(GL_DEPTH_TEST);
    gl.Disable(GL_CULL_FACE);
    gl.Disable(GL_DITHER);
    gl.Enable(GL_BLEND);
    gl.BlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    gl.Enable(GL_SCISSOR_TEST);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    checkError("preparing to draw");

    const Color bg = list.background;
    Image out(list.width, list.height);
    std::vector<std::uint8_t> samples(std::size_t(side) * std::size_t(side) * 4);
    const int full_w = list.width * k, full_h = list.height * k;
    for (int ty = 0; ty < full_h; ty += side) {
      for (int tx = 0; tx < full_w; tx += side) {
        const int tw = std::min(side, full_w - tx), th = std::min(side, full_h - ty);
        gl.Viewport(0, 0, tw, th);
        gl.Scissor(0, 0, tw, th);
        gl.Uniform2f(u_origin, float(tx), float(ty));
        gl.Uniform2f(u_size, float(tw), float(th));
        gl.ClearColor(bg.r * bg.a, bg.g * bg.a, bg.b * bg.a, bg.a);
        gl.ClearStencil(0);
        gl.StencilMask(1);
        gl.Clear(GL_COLOR_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
        drawBatches(list, tx, ty, tw, th);
        gl.ReadPixels(0, 0, tw, th, GL_RGBA, GL_UNSIGNED_BYTE, samples.data());
        checkError("drawing a tile");
        downsample(samples, k, tw, th, tx / k, ty / k, out);
      }
    }
    return out;
  }

  // Box filter over k × k samples of premultiplied colour, then back to
  // straight alpha; integer arithmetic, rounding to nearest.
  static void downsample(const std::vector<std::uint8_t>& samples, int k, int tw, int th, int ox,
                         int oy, Image& out) {
    const unsigned n = unsigned(k * k);
    for (int y = 0; y < th / k; ++y) {
      for (int x = 0; x < tw / k; ++x) {
        unsigned sum[4] = {0, 0, 0, 0};
        for (int sy = 0; sy < k; ++sy) {
          const std::uint8_t* row =
              samples.data() + (std::size_t(y * k + sy) * std::size_t(tw) + std::size_t(x * k)) * 4;
          for (int sx = 0; sx < k * 4; ++sx) sum[sx & 3] += row[sx];
        }
        std::uint8_t* px = out.at(ox + x, oy + y);
        const unsigned a = (sum[3] + n / 2) / n;
        for (int c = 0; c < 3; ++c) {
          // premultiplied average → straight: c / a, all in 8-bit levels
          const unsigned premultiplied = (sum[c] + n / 2) / n;
          px[c] = a == 0 ? 0 : std::uint8_t(std::min(255u, (premultiplied * 255u + a / 2) / a));
        }
        px[3] = std::uint8_t(a);
      }
    }
  }
};

Renderer::Renderer(std::unique_ptr<GlContext> context)
    : impl_(std::make_unique<Impl>(context ? std::move(context) : createOffscreenContext())) {}

Renderer::~Renderer() = default;

Image Renderer::render(const Canvas& canvas) {
  return impl_->render(canvas.drawList());
}

const std::string& Renderer::glRenderer() const {
  return impl_->renderer;
}
const std::string& Renderer::glVersion() const {
  return impl_->version;
}
const GlContext& Renderer::context() const {
  return *impl_->context;
}

}  // namespace shakebox::render
