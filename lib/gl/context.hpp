// An offscreen OpenGL 4.5 core-profile context. Rendering goes into framebuffer objects
// (gl/framebuffer.hpp), never into the context's own buffer, so the backend only has to
// provide a current context: today OSMesa (Mesa's llvmpipe); an EGL surfaceless backend can
// implement the same interface (OSMesa is gone from Mesa 25.1).
// A context is current on the thread that created it; contexts nest: when one is destroyed,
// the context that was current before it was created is current again.
#pragma once

#include <memory>
#include <string>

#include "core/result.hpp"

namespace ibr::gl {

class Context {
 public:
  virtual ~Context() = default;
  virtual std::string renderer() const = 0;  // e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
};

// Creates a context and makes it current on the calling thread.
Result<std::unique_ptr<Context>> create_context();

}  // namespace ibr::gl
