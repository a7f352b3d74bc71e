// Between gl/context.cpp (the backend setting, the loading, the GL entry points) and the
// two backends, context_osmesa.cpp and context_egl.cpp. Private to lib/gl.
#pragma once

#include <memory>

#include "core/result.hpp"
#include "gl/context.hpp"

namespace ibr::gl::detail {

using Proc = void (*)();
using ProcLoader = Proc (*)(const char* name);

// Each backend: load_*() dlopens its library, resolves what it needs and returns its
// get-proc-address, with which context.cpp fills gl/gl.hpp's entry points. It runs at most
// once per process that succeeds, under context.cpp's lock; create_*() runs only after it
// succeeded. A backend whose headers were missing at build time fails to load ("not built").
Result<ProcLoader> load_osmesa();
Result<std::unique_ptr<Context>> create_osmesa();
Result<ProcLoader> load_egl();
Result<std::unique_ptr<Context>> create_egl();

}  // namespace ibr::gl::detail
