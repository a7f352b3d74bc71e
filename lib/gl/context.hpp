// An offscreen OpenGL 4.5 core-profile context. Rendering goes into framebuffer objects
// (gl/framebuffer.hpp), never into the context's own buffer, so a backend only has to
// provide a current context. Two backends, both loaded with dlopen when the first context is
// created (no ibr binary links a GL library, so a tool that never renders starts without one):
//   osmesa  libOSMesa.so.8 (Mesa's llvmpipe), the reference (gone from Mesa 25.1)
//   egl     libEGL.so.1: a GPU through EGL_EXT_platform_device when there is one, otherwise
//           EGL_MESA_platform_surfaceless (llvmpipe), made current without a surface
// The backend is asked for by whoever creates a context (a RenderContext's, from a tool's --gl
// or IBR_GL: render/render_context.hpp); auto prefers OSMesa and takes EGL where OSMesa is
// missing or fails to load. The GL entry points (gl/gl.hpp) are process-wide, so a process
// uses one backend: the first one loaded; asking for the other one afterwards is an error.
// A context is current on the thread that created it; contexts nest: when one is destroyed,
// the context that was current on that thread before it was created is current again.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "core/result.hpp"

namespace ibr::gl {

enum class Backend { kAuto, kOsMesa, kEgl };

// "auto", "osmesa", "egl".
Result<Backend> parse_backend(std::string_view name);
const char* backend_name(Backend b);

// The GL driver's own threads for a thread count of n (a tool's --threads): llvmpipe's
// rasterizer threads (LP_NUM_THREADS, by default the hardware's count) become n for n > 1,
// and none for n == 1 (it then rasterizes on the drawing thread). The count goes into the
// environment, unless that already sets LP_NUM_THREADS, so call this before any thread
// starts and before the first context (a tool's --threads, when parsing). A GPU driver
// ignores it.
void set_driver_threads(int n);

class Context {
 public:
  virtual ~Context() = default;
  virtual Backend backend() const = 0;  // kOsMesa or kEgl
  // Makes this context current on the calling thread again (after another one was made).
  virtual Status make_current() = 0;
  std::string backend_name() const;     // "osmesa" or "egl"
  std::string renderer() const;         // e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string version() const;          // e.g. "4.5 (Core Profile) Mesa 22.3.6"
};

// Loads backend `want`'s library and GL entry points now, if not yet loaded (what the first
// create_context() does otherwise); thread-safe, so a caller may overlap the load (tens of ms:
// libOSMesa brings LLVM) with other work. Returns the backend loaded, or why none was.
Result<Backend> load_backend(Backend want = Backend::kAuto);

// Creates a context of backend `want` and makes it current on the calling thread.
Result<std::unique_ptr<Context>> create_context(Backend want = Backend::kAuto);

}  // namespace ibr::gl
