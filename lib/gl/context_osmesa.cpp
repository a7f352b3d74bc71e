// OSMesa backend of gl/context.hpp.
#include <GL/osmesa.h>

#include "gl/context.hpp"
#include "gl/gl.hpp"

namespace ibr::gl {

PFNGLCLIPCONTROLPROC clip_control = nullptr;

namespace {

class OsMesaContext final : public Context {
 public:
  explicit OsMesaContext(OSMesaContext ctx) : ctx_(ctx) {
    // Contexts nest on a thread: remember the one that was current, to make it current again
    // when this one goes (a library call may create and drop its own context).
    prev_ = OSMesaGetCurrentContext();
    if (prev_) {
      GLint format = 0;
      OSMesaGetColorBuffer(prev_, &prev_w_, &prev_h_, &format, &prev_buffer_);
    }
  }
  ~OsMesaContext() override {
    OSMesaDestroyContext(ctx_);
    if (prev_ && prev_buffer_)
      OSMesaMakeCurrent(prev_, prev_buffer_, GL_UNSIGNED_BYTE, prev_w_, prev_h_);
  }
  std::string renderer() const override {
    const GLubyte* r = glGetString(GL_RENDERER);
    return r ? reinterpret_cast<const char*>(r) : "unknown";
  }
  unsigned char pixel_[4] = {0, 0, 0, 0};  // OSMesa needs a buffer; we draw into FBOs

 private:
  OSMesaContext ctx_;
  OSMesaContext prev_ = nullptr;
  void* prev_buffer_ = nullptr;
  GLint prev_w_ = 0, prev_h_ = 0;
};

}  // namespace

Result<std::unique_ptr<Context>> create_context() {
  // The context's own buffer gets no depth: depth lives in FBOs as 32-bit float.
  const int attribs[] = {OSMESA_FORMAT,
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
                         4,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         5,
                         0};
  OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!ctx) return fail("cannot create an OpenGL 4.5 core context with OSMesa");
  auto c = std::make_unique<OsMesaContext>(ctx);
  if (!OSMesaMakeCurrent(ctx, c->pixel_, GL_UNSIGNED_BYTE, 1, 1)) {
    return fail("cannot make the OSMesa context current");
  }
  clip_control = reinterpret_cast<PFNGLCLIPCONTROLPROC>(OSMesaGetProcAddress("glClipControl"));
  if (!clip_control) return fail("OpenGL driver lacks glClipControl (OpenGL 4.5)");
  return std::unique_ptr<Context>(std::move(c));
}

}  // namespace ibr::gl
