// EGL backend of gl/context.hpp: libEGL.so.1 loaded with dlopen; one display per process, a
// GPU through EGL_EXT_platform_device when there is one (a device without
// EGL_MESA_device_software), else EGL_MESA_platform_surfaceless (llvmpipe); OpenGL 4.5 core
// contexts made current without a surface (EGL_KHR_surfaceless_context). OpenGL's entry points
// come from eglGetProcAddress, which resolves core functions too
// (EGL_KHR_get_all_proc_addresses). Built when EGL/egl.h and EGL/eglext.h are there.
#include "gl/backend.hpp"

#if !defined(IBR_GL_NO_EGL) && __has_include(<EGL/egl.h>) && __has_include(<EGL/eglext.h>)
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>

#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace ibr::gl::detail {
namespace {

// Filled once by load_egl() (under context.cpp's lock), then only read.
struct Api {
  decltype(&::eglGetProcAddress) get_proc_address = nullptr;
  decltype(&::eglGetError) get_error = nullptr;
  decltype(&::eglQueryString) query_string = nullptr;
  decltype(&::eglInitialize) initialize = nullptr;
  decltype(&::eglBindAPI) bind_api = nullptr;
  decltype(&::eglChooseConfig) choose_config = nullptr;
  decltype(&::eglCreateContext) create_context = nullptr;
  decltype(&::eglDestroyContext) destroy_context = nullptr;
  decltype(&::eglMakeCurrent) make_current = nullptr;
  decltype(&::eglGetCurrentContext) get_current_context = nullptr;
  decltype(&::eglGetCurrentDisplay) get_current_display = nullptr;
  decltype(&::eglGetCurrentSurface) get_current_surface = nullptr;
  PFNEGLGETPLATFORMDISPLAYEXTPROC get_platform_display = nullptr;
  PFNEGLQUERYDEVICESEXTPROC query_devices = nullptr;
  PFNEGLQUERYDEVICESTRINGEXTPROC query_device_string = nullptr;
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLConfig config = EGL_NO_CONFIG_KHR;
} api;

bool has_extension(const char* list, std::string_view name) {
  std::string_view l = list ? list : "";
  for (std::size_t p = 0; p < l.size();) {
    std::size_t e = l.find(' ', p);
    if (e == std::string_view::npos) e = l.size();
    if (l.substr(p, e - p) == name) return true;
    p = e + 1;
  }
  return false;
}

std::string egl_error(const char* what) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", unsigned(api.get_error()));
  return std::string("egl: ") + what + " failed (EGL error " + code + ")";
}

// A display that can make OpenGL 4.5 core contexts current without a surface; its config
// (EGL_NO_CONFIG_KHR where EGL_KHR_no_config_context allows it).
Status open_display(EGLDisplay d) {
  EGLint major = 0, minor = 0;
  if (d == EGL_NO_DISPLAY || !api.initialize(d, &major, &minor))
    return fail(egl_error("eglInitialize"));
  const char* ext = api.query_string(d, EGL_EXTENSIONS);
  if (!has_extension(ext, "EGL_KHR_surfaceless_context"))
    return fail("egl: the display lacks EGL_KHR_surfaceless_context");
  if (!has_extension(ext, "EGL_KHR_create_context") && (major < 1 || (major == 1 && minor < 5)))
    return fail("egl: the display cannot create OpenGL core contexts (EGL 1.5)");
  EGLConfig config = EGL_NO_CONFIG_KHR;
  if (!has_extension(ext, "EGL_KHR_no_config_context")) {
    const EGLint want[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, 0, EGL_NONE};
    EGLint n = 0;
    if (!api.choose_config(d, want, &config, 1, &n) || n < 1)
      return fail("egl: no config for OpenGL");
  }
  api.display = d;
  api.config = config;
  return {};
}

// The first device that is not Mesa's software renderer, if any opens.
bool open_gpu(const char* client) {
  if (!api.query_devices || !api.query_device_string ||
      !has_extension(client, "EGL_EXT_platform_device"))
    return false;
  EGLint n = 0;
  if (!api.query_devices(0, nullptr, &n) || n <= 0) return false;
  std::vector<EGLDeviceEXT> devices(n);
  if (!api.query_devices(n, devices.data(), &n)) return false;
  for (EGLint k = 0; k < n; ++k) {
    const char* ext = api.query_device_string(devices[k], EGL_EXTENSIONS);
    if (has_extension(ext, "EGL_MESA_device_software")) continue;
    if (open_display(api.get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[k], nullptr)))
      return true;
  }
  return false;
}

class EglContext final : public Context {
 public:
  explicit EglContext(EGLContext ctx) : ctx_(ctx) {
    // Contexts nest on a thread: remember what was current, to make it current again.
    prev_ctx_ = api.get_current_context();
    if (prev_ctx_ != EGL_NO_CONTEXT) {
      prev_display_ = api.get_current_display();
      prev_draw_ = api.get_current_surface(EGL_DRAW);
      prev_read_ = api.get_current_surface(EGL_READ);
    }
  }
  ~EglContext() override {
    if (prev_ctx_ != EGL_NO_CONTEXT)
      api.make_current(prev_display_, prev_draw_, prev_read_, prev_ctx_);
    else
      api.make_current(api.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    api.destroy_context(api.display, ctx_);
  }
  Backend backend() const override { return Backend::kEgl; }
  Status make_current() override {
    if (!api.make_current(api.display, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_))
      return fail(egl_error("eglMakeCurrent"));
    return {};
  }

 private:
  EGLContext ctx_;
  EGLContext prev_ctx_ = EGL_NO_CONTEXT;
  EGLDisplay prev_display_ = EGL_NO_DISPLAY;
  EGLSurface prev_draw_ = EGL_NO_SURFACE, prev_read_ = EGL_NO_SURFACE;
};

Proc get_proc(const char* name) {
  return reinterpret_cast<Proc>(api.get_proc_address(name));
}

}  // namespace

Result<ProcLoader> load_egl() {
  void* lib = dlopen("libEGL.so.1", RTLD_NOW | RTLD_LOCAL);
  if (!lib) {
    const char* e = dlerror();
    return fail(std::string("cannot load libEGL.so.1: ") + (e ? e : "unknown error"));
  }
  // Never closed: the entry points stay valid for the life of the process.
  const char* missing = nullptr;
  auto sym = [&](auto& slot, const char* name) {
    slot = reinterpret_cast<std::remove_reference_t<decltype(slot)>>(dlsym(lib, name));
    if (!slot && !missing) missing = name;
  };
  sym(api.get_proc_address, "eglGetProcAddress");
  sym(api.get_error, "eglGetError");
  sym(api.query_string, "eglQueryString");
  sym(api.initialize, "eglInitialize");
  sym(api.bind_api, "eglBindAPI");
  sym(api.choose_config, "eglChooseConfig");
  sym(api.create_context, "eglCreateContext");
  sym(api.destroy_context, "eglDestroyContext");
  sym(api.make_current, "eglMakeCurrent");
  sym(api.get_current_context, "eglGetCurrentContext");
  sym(api.get_current_display, "eglGetCurrentDisplay");
  sym(api.get_current_surface, "eglGetCurrentSurface");
  if (missing) return fail(std::string("libEGL.so.1 lacks ") + missing);
  auto ext_proc = [&](auto& slot, const char* name) {
    slot = reinterpret_cast<std::remove_reference_t<decltype(slot)>>(api.get_proc_address(name));
  };
  ext_proc(api.get_platform_display, "eglGetPlatformDisplayEXT");
  ext_proc(api.query_devices, "eglQueryDevicesEXT");
  ext_proc(api.query_device_string, "eglQueryDeviceStringEXT");
  const char* client = api.query_string(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!api.get_platform_display || !has_extension(client, "EGL_EXT_platform_base"))
    return fail("egl: no EGL_EXT_platform_base");
  // Without it, eglGetProcAddress need not resolve core OpenGL functions.
  if (!has_extension(client, "EGL_KHR_client_get_all_proc_addresses"))
    return fail("egl: no EGL_KHR_client_get_all_proc_addresses");
  if (!open_gpu(client)) {
    if (!has_extension(client, "EGL_MESA_platform_surfaceless"))
      return fail("egl: no GPU device and no EGL_MESA_platform_surfaceless");
    IBR_CHECK(open_display(
        api.get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr)));
  }
  return &get_proc;
}

Result<std::unique_ptr<Context>> create_egl() {
  if (!api.bind_api(EGL_OPENGL_API)) return fail(egl_error("eglBindAPI(EGL_OPENGL_API)"));
  const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                            4,
                            EGL_CONTEXT_MINOR_VERSION,
                            5,
                            EGL_CONTEXT_OPENGL_PROFILE_MASK,
                            EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                            EGL_NONE};
  EGLContext ctx = api.create_context(api.display, api.config, EGL_NO_CONTEXT, attribs);
  if (ctx == EGL_NO_CONTEXT)
    return fail(egl_error("creating an OpenGL 4.5 core context (eglCreateContext)"));
  auto c = std::make_unique<EglContext>(ctx);
  if (!api.make_current(api.display, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx))
    return fail(egl_error("eglMakeCurrent"));
  return std::unique_ptr<Context>(std::move(c));
}

}  // namespace ibr::gl::detail

#else  // no EGL/egl.h or EGL/eglext.h at build time

namespace ibr::gl::detail {

Result<ProcLoader> load_egl() {
  return fail("egl: not built (EGL/egl.h or EGL/eglext.h was missing at build time)");
}
Result<std::unique_ptr<Context>> create_egl() {
  return fail("egl: not built");
}

}  // namespace ibr::gl::detail

#endif
