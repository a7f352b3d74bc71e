// Rendering a scene and an edit state (state/state.hpp) from a display camera: the state's
// draw list (layers, sublayers, masks, transforms), loading only what is drawn (docs/design.md §7);
// writing the result; the mask sheet of ibr-info.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/json_io.hpp"
#include "pipeline/select.hpp"
#include "render/render.hpp"
#include "render/render_context.hpp"
#include "scene/scene.hpp"
#include "state/state.hpp"

namespace ibr {

struct SceneRenderStats {
  std::uint64_t components_loaded = 0;
  SelectStats selection;            // of --references (pipeline/select.hpp)
  std::uint64_t pixels_warped = 0;  // valid, on reference pixels sent through the warp
  double ms_context = 0, ms_select = 0, ms_load = 0, ms_write = 0;
  RenderStats render;
};

struct SceneRender {
  RenderResult result;
  SceneRenderStats stats;
};

// What a state draws (docs/design.md §6.1): for every visible layer (all, or only the active one
// with show_only_active) and sublayer, every component whose mask there is not "none" and that is
// neither disabled (the state's list or `disabled`) nor skipped, with the mask decoded.
// Sublayers of a component with equal transforms are drawn as one item, the union of their
// masks (so a cut pasted back without a move leaves no seam); such an item's layer is the
// lowest of theirs. Pixels with surfaces of their own (state/surface.hpp) draw with them:
// their item's data is a copy of the component's in `surfaced`, and a sublayer holding them
// merges only where no pixel would have two disparities (a fill beside the surface around it). With
// dim_inactive, inactive layers' items are drawn at kDimFactor of their color (and not merged with
// the active layer's). Components drawn by no item are not read from disk (docs/design.md §7).
// `items` point into this object and into the scene, which must outlive them.
struct DrawList {
  std::span<const Scene> scenes;    // the scenes it was loaded from
  std::vector<std::uint8_t> drawn;  // per state component: drawn by the state (before selection)
  std::vector<ComponentData> data;  // loaded components
  std::vector<Mask> masks;          // decoded masks the items point to
  std::vector<Image> colors;        // reference colors with paint applied, for painted items
  // Copies of components whose pixels some items draw with surfaces of their own
  // (state/surface.hpp: what ibr-fill made), those items' data.
  std::vector<ComponentData> surfaced;
  std::vector<DrawItem> items;
  std::uint64_t pixels_warped = 0;  // valid, on pixels of the items
  SelectStats selection;            // with a DrawSelection (of its last display)
  double ms_select = 0;             // of the selection (proxies read and warped)
  // With a DrawSelection, per display (`display`, or each of `displays`): per state component,
  // 1 when that display's choice draws it. Items of components no display chose are not loaded
  // (unless load_all), so filter the items by this for each display.
  std::vector<std::vector<std::uint8_t>> chosen;
};

// Which references draw a display (pipeline/select.hpp): only the components `choice` keeps
// among those the state draws are loaded (kNames: every name must be a drawn component).
// With `displays` (not empty, instead of `display`): the components any of them keeps, each
// display chosen for as if it were alone, on every candidate's proxy (so a display's choice
// never depends on the others); with `load_all`, every drawn component is loaded all the same;
// with `choose_only`, none is (the list holds `drawn` and `chosen` only).
struct DrawSelection {
  Camera display;
  ReferenceChoice choice;
  std::span<const Camera> displays = {};
  bool load_all = false;
  bool choose_only = false;
};
// Refuses a name in `names` that is no component of `state`: `no component named "x"
// (components: a, b)`; the caller prefixes where the names came from.
Status check_component_names(const State& state, const std::vector<std::string>& names);

// `scenes[k]` is the loaded scene of state.scenes[k] (state/workspace.hpp); the single-scene
// forms are for states without imports. Items' `component` is the state component index.
// Unknown names in `disabled` are check_component_names' error.
// With `select`, only the components it chooses (null: every drawn one).
// `needs`: what the caller reads beyond what drawing does (the defaults keep everything).
struct DrawListNeeds {
  // Every ComponentData::color the reference's own (relighting reads it), painted items'
  // colors in DrawList::colors. Without it a component's own color takes the paint when one
  // item alone draws each painted pixel, and no copy of the image is made.
  bool reference_colors = true;
  // ComponentData::depth (exporting a dataset writes it). Without it the depth is read, turned
  // into disparity in its own buffer, and left empty.
  bool depth = true;
};
// What a render needs: the colors it draws and the disparity.
inline constexpr DrawListNeeds kDrawOnly{false, false};
Result<DrawList> load_draw_list(ThreadPool& pool, std::span<const Scene> scenes, const State& state,
                                const std::vector<std::string>& disabled = {},
                                const DrawSelection* select = nullptr,
                                const DrawListNeeds& needs = {});
inline Result<DrawList> load_draw_list(ThreadPool& pool, const Scene& scene, const State& state,
                                       const std::vector<std::string>& disabled = {},
                                       const DrawSelection* select = nullptr,
                                       const DrawListNeeds& needs = {}) {
  return load_draw_list(pool, std::span<const Scene>(&scene, 1), state, disabled, select, needs);
}

// Renders the draw list of `state` (unknown names in `disabled` are an error) with the
// references `references` chooses for `display`, in `ctx`. Pass the disabled names to
// open_workspace too, so their files are never opened.
Result<SceneRender> render_scene(RenderContext& ctx, std::span<const Scene> scenes,
                                 const State& state, const Camera& display,
                                 const RenderSettings& settings,
                                 const std::vector<std::string>& disabled,
                                 const ReferenceChoice& references = {});
inline Result<SceneRender> render_scene(RenderContext& ctx, const Scene& scene, const State& state,
                                        const Camera& display, const RenderSettings& settings,
                                        const std::vector<std::string>& disabled,
                                        const ReferenceChoice& references = {}) {
  return render_scene(ctx, std::span<const Scene>(&scene, 1), state, display, settings, disabled,
                      references);
}

// Thesis Fig. 5.6: the masks of every layer over the reference images, one row per layer
// (then one for the clipboard, when it holds anything), one column per component, each cell
// box-filtered to fit thumb x thumb: off pixels black, on pixels the reference color tinted
// with the component's hue. Reads the components' color images.
Result<Image> mask_sheet(std::span<const Scene> scenes, const State& state, int thumb);

// Writes a render: .png is 8-bit sRGB RGBA (holes alpha 0); .exr linear float R, G, B, A plus
// the requested AOVs: Z (display z, 0 in holes), component, source (reference pixel index
// j * width + i), layer (ids as floats, exact below 2^24; -1 in holes). AOVs need .exr.
Status write_render(const std::filesystem::path& path, const RenderResult& r, const Aovs& aovs);

// --stats: one JSON object (counters and per-stage milliseconds).
Json stats_json(const SceneRenderStats& s);

}  // namespace ibr
