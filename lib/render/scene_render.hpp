// Rendering a scene's initial state (every valid pixel of every enabled component on, one
// layer, identity transforms) from a display camera, loading only what is drawn (DESIGN §7),
// and writing the result. The editing issues replace the initial state by a state file.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/json_io.hpp"
#include "render/render.hpp"
#include "scene/scene.hpp"

namespace ibr {

struct SceneRenderStats {
  std::uint64_t components_loaded = 0;
  std::uint64_t pixels_warped = 0;  // valid, on reference pixels sent through the warp
  double ms_context = 0, ms_load = 0, ms_write = 0;
  RenderStats render;
};

struct SceneRender {
  RenderResult result;
  SceneRenderStats stats;
};

// The initial state's draw list: every component not named in `disabled` and not skipped,
// loaded (pixels read), all valid pixels on, identity transforms, layer 0. `items` point into
// `data` and into the scene, which must outlive them.
struct InitialState {
  std::vector<ComponentData> data;
  std::vector<DrawItem> items;
  std::uint64_t pixels_warped = 0;  // valid pixels of the loaded components
};
Result<InitialState> load_initial_state(const Scene& scene,
                                        const std::vector<std::string>& disabled = {});

// Renders every component not named in `disabled` (unknown names are an error) and not
// skipped when the scene was loaded (load_scene's `skip`: pass the disabled names there too,
// so their files are never opened).
Result<SceneRender> render_scene(const Scene& scene, const Camera& display,
                                 const RenderSettings& settings,
                                 const std::vector<std::string>& disabled);

// The display camera for `width` x `height` from `camera`: same eye, axis and horizontal
// field of view, centered.
Result<Camera> resized(const Camera& camera, int width, int height);

// Writes a render: .png is 8-bit sRGB RGBA (holes alpha 0); .exr linear float R, G, B, A plus
// the requested AOVs: Z (display z, 0 in holes), component, source (reference pixel index
// j * width + i), layer (ids as floats, exact below 2^24; -1 in holes). AOVs need .exr.
Status write_render(const std::filesystem::path& path, const RenderResult& r, const Aovs& aovs);

// --stats: one JSON object (counters and per-stage milliseconds).
Json stats_json(const SceneRenderStats& s);

}  // namespace ibr
