// The RenderContext of a tool that renders (render/render_context.hpp), from its flags and
// environment (common/tool.hpp: ProcessFlags, read by parse()).
#pragma once

#include <filesystem>

#include "common/tool.hpp"
#include "render/render_context.hpp"

namespace ibr::tool {

// --threads, --gl (else $IBR_GL) and the cache folder (ibr-render's --cache; none elsewhere).
inline RenderContextOptions context_options(const std::filesystem::path& cache_folder = {}) {
  const ProcessFlags& f = process_flags();
  return {f.threads, cache_folder, f.backend};
}

}  // namespace ibr::tool
