// The RenderContext of a test binary (render/render_context.hpp): one for the process, made on
// first use on the test thread and never destroyed (its GL context lives until the process
// ends, after every test), so tests share its pool and caches as a tool's renders do.
#pragma once

#include "render/render_context.hpp"

namespace ibr::testdata {

inline RenderContext& context() {
  static RenderContext* ctx = new RenderContext();
  return *ctx;
}
inline ThreadPool& pool() {
  return context().pool();
}

}  // namespace ibr::testdata
