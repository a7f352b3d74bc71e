// gl/context.hpp: the driver's threads, loading the backend once per process, and the definitions
// of gl/gl.hpp's entry points, filled from its get-proc-address.
#include "gl/context.hpp"

#include <cstdlib>
#include <mutex>
#include <string>

#include "gl/backend.hpp"
#include "gl/gl.hpp"

#define IBR_GL_DEFINE(ret, name, params) PFN_ibr_gl##name ibr_gl##name = nullptr;
IBR_GL_FUNCTIONS(IBR_GL_DEFINE)
#undef IBR_GL_DEFINE

namespace ibr::gl {
namespace {

std::mutex g_mutex;
Backend g_loaded = Backend::kAuto;  // guarded by g_mutex; kAuto: none loaded yet

// Fills gl.hpp's entry points; every one must resolve.
Status load_functions(detail::ProcLoader get, Backend b) {
#define IBR_GL_LOAD(ret, name, params)                                                \
  ibr_gl##name = reinterpret_cast<PFN_ibr_gl##name>(get("gl" #name));                 \
  if (!ibr_gl##name) {                                                                \
    return fail(std::string(backend_name(b)) + ": the OpenGL driver lacks gl" #name); \
  }
  IBR_GL_FUNCTIONS(IBR_GL_LOAD)
#undef IBR_GL_LOAD
  return {};
}

Status load(Backend b) {
  auto get = b == Backend::kOsMesa ? detail::load_osmesa() : detail::load_egl();
  if (!get) return std::unexpected(get.error());
  return load_functions(*get, b);
}

// The backend this process uses, loading it on the first call.
Result<Backend> ensure_loaded(Backend want) {
  std::lock_guard lock(g_mutex);
  if (g_loaded != Backend::kAuto) {
    if (want == Backend::kAuto || want == g_loaded) return g_loaded;
    return fail(std::string("OpenGL backend ") + backend_name(want) +
                " asked for, but this process already uses " + backend_name(g_loaded) +
                " (one backend per process)");
  }
  if (want != Backend::kAuto) {
    IBR_CHECK(load(want));
    return g_loaded = want;
  }
  auto osmesa = load(Backend::kOsMesa);  // auto: OSMesa first, the reference renderer
  if (osmesa) return g_loaded = Backend::kOsMesa;
  auto egl = load(Backend::kEgl);
  if (egl) return g_loaded = Backend::kEgl;
  return fail("no OpenGL backend: " + osmesa.error().message + "; " + egl.error().message);
}

std::string gl_string(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : "unknown";
}

}  // namespace

Result<Backend> parse_backend(std::string_view name) {
  if (name == "auto") return Backend::kAuto;
  if (name == "osmesa") return Backend::kOsMesa;
  if (name == "egl") return Backend::kEgl;
  std::string msg = "'";  // (built step by step: g++ 12 warns, wrongly, on a + chain here)
  msg.append(name);
  msg += "' is not an OpenGL backend (auto, osmesa or egl)";
  return fail(msg);
}

const char* backend_name(Backend b) {
  switch (b) {
    case Backend::kOsMesa:
      return "osmesa";
    case Backend::kEgl:
      return "egl";
    default:
      return "auto";
  }
}

void set_driver_threads(int n) {
  if (n < 1) return;
  ::setenv("LP_NUM_THREADS", std::to_string(n == 1 ? 0 : n).c_str(), 0);
}

std::string Context::backend_name() const {
  return gl::backend_name(backend());
}
std::string Context::renderer() const {
  return gl_string(GL_RENDERER);
}
std::string Context::version() const {
  return gl_string(GL_VERSION);
}

Result<Backend> load_backend(Backend want) {
  return ensure_loaded(want);
}

Result<std::unique_ptr<Context>> create_context(Backend want) {
  IBR_TRY(b, load_backend(want));
  return b == Backend::kOsMesa ? detail::create_osmesa() : detail::create_egl();
}

}  // namespace ibr::gl
