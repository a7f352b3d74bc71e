// OSMesa backend of gl/context.hpp: libOSMesa (Mesa's llvmpipe) loaded with dlopen, its entry
// points with dlsym, OpenGL's with OSMesaGetProcAddress. Built when GL/osmesa.h is there.
#include "gl/backend.hpp"

#if !defined(IBR_GL_NO_OSMESA) && __has_include(<GL/osmesa.h>)
#include <GL/osmesa.h>
#include <dlfcn.h>

#include <string>

namespace ibr::gl::detail {
namespace {

// Filled once by load_osmesa() (under context.cpp's lock), then only read.
struct Api {
  decltype(&::OSMesaCreateContextAttribs) create_context_attribs = nullptr;
  decltype(&::OSMesaDestroyContext) destroy_context = nullptr;
  decltype(&::OSMesaMakeCurrent) make_current = nullptr;
  decltype(&::OSMesaGetCurrentContext) get_current_context = nullptr;
  decltype(&::OSMesaGetColorBuffer) get_color_buffer = nullptr;
  decltype(&::OSMesaGetProcAddress) get_proc_address = nullptr;
} api;

class OsMesaContext final : public Context {
 public:
  explicit OsMesaContext(OSMesaContext ctx) : ctx_(ctx) {
    // Contexts nest on a thread: remember the one that was current, to make it current again
    // when this one goes (a library call may create and drop its own context).
    prev_ = api.get_current_context();
    if (prev_) {
      GLint format = 0;
      api.get_color_buffer(prev_, &prev_w_, &prev_h_, &format, &prev_buffer_);
    }
  }
  ~OsMesaContext() override {
    api.destroy_context(ctx_);
    if (prev_ && prev_buffer_)
      api.make_current(prev_, prev_buffer_, GL_UNSIGNED_BYTE, prev_w_, prev_h_);
  }
  Backend backend() const override { return Backend::kOsMesa; }
  Status make_current() override {
    if (!api.make_current(ctx_, pixel_, GL_UNSIGNED_BYTE, 1, 1))
      return fail("osmesa: OSMesaMakeCurrent failed");
    return {};
  }
  unsigned char pixel_[4] = {0, 0, 0, 0};  // OSMesa needs a buffer; we draw into FBOs

 private:
  OSMesaContext ctx_;
  OSMesaContext prev_ = nullptr;
  void* prev_buffer_ = nullptr;
  GLint prev_w_ = 0, prev_h_ = 0;
};

Proc get_proc(const char* name) {
  return reinterpret_cast<Proc>(api.get_proc_address(name));
}

}  // namespace

Result<ProcLoader> load_osmesa() {
  void* lib = nullptr;
  std::string first_error;
  for (const char* name : {"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"}) {
    lib = dlopen(name, RTLD_NOW | RTLD_LOCAL);
    if (lib) break;
    if (first_error.empty()) {
      const char* e = dlerror();
      first_error = std::string("cannot load ") + name + ": " + (e ? e : "unknown error");
    }
  }
  if (!lib) return fail(first_error);
  // Never closed: the entry points stay valid for the life of the process.
  Api a;
  const char* missing = nullptr;
  auto sym = [&](auto& slot, const char* name) {
    slot = reinterpret_cast<std::remove_reference_t<decltype(slot)>>(dlsym(lib, name));
    if (!slot && !missing) missing = name;
  };
  sym(a.create_context_attribs, "OSMesaCreateContextAttribs");
  sym(a.destroy_context, "OSMesaDestroyContext");
  sym(a.make_current, "OSMesaMakeCurrent");
  sym(a.get_current_context, "OSMesaGetCurrentContext");
  sym(a.get_color_buffer, "OSMesaGetColorBuffer");
  sym(a.get_proc_address, "OSMesaGetProcAddress");
  if (missing) return fail(std::string("libOSMesa lacks ") + missing);
  api = a;
  return &get_proc;
}

Result<std::unique_ptr<Context>> create_osmesa() {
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
  OSMesaContext ctx = api.create_context_attribs(attribs, nullptr);
  if (!ctx) return fail("cannot create an OpenGL 4.5 core context with OSMesa");
  auto c = std::make_unique<OsMesaContext>(ctx);
  if (!api.make_current(ctx, c->pixel_, GL_UNSIGNED_BYTE, 1, 1)) {
    return fail("cannot make the OSMesa context current");
  }
  return std::unique_ptr<Context>(std::move(c));
}

}  // namespace ibr::gl::detail

#else  // no GL/osmesa.h at build time

namespace ibr::gl::detail {

Result<ProcLoader> load_osmesa() {
  return fail("osmesa: not built (GL/osmesa.h was missing at build time)");
}
Result<std::unique_ptr<Context>> create_osmesa() {
  return fail("osmesa: not built");
}

}  // namespace ibr::gl::detail

#endif
