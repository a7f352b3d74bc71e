// Classification (thesis §5.3.3, docs/design.md §6.3), the core of every edit: which reference
// pixels of the active layer a display-space selection hits. The display view is rendered (all
// visible layers, the state's mode) for its z-buffer; every on-pixel of the active layer's
// sublayers is warped into the display, and it is a hit when it lands in a selected pixel
// and its depth matches the z-buffer there: |z - z_buffer| <= tolerance * z_buffer + slope,
// slope = the largest z step from that pixel to its 4 neighbours (so grazing surfaces, whose
// depth changes fast across a pixel, are hit without speckles); where the references declare
// depth noise, less what that noise makes of a step, 2 sqrt(2) sigma(z_buffer) (the widest
// declared; hit_allowance). Only visible pixels are hit.
#pragma once

#include <cstdint>
#include <vector>

#include "pipeline/scene_render.hpp"
#include "raster/selection.hpp"
#include "render/render.hpp"
#include "scene/scene.hpp"
#include "state/state.hpp"

namespace ibr {

// Default relative depth tolerance: 1% of the z-buffer depth (plus the local slope). At 1%
// the plate-on-table cut of the tests takes >= 99% of the plate and < 0.1% of the table.
constexpr double kDefaultTolerance = 0.01;

struct Hits {
  // [sublayer of the active layer][component]: a mask of hit reference pixels, empty when
  // nothing of that component was hit.
  std::vector<std::vector<Mask>> masks;
  // With `landing`: [sublayer][component] the display pixel index (y * width + x) each hit
  // reference pixel landed on (~0 elsewhere); empty where masks is.
  std::vector<std::vector<std::vector<std::uint32_t>>> landing;
  // With classify_against's `behind`: [sublayer][component] the pixels that landed in a
  // selected pixel behind the z-buffer's surface by more than the allowance and at most
  // behind x z_buffer (their landing too); not hits, not counted. Empty elsewhere.
  std::vector<std::vector<Mask>> behind;
  // With `keep_read`: per state component, the disparity classify read whole (an unpacked component
  // the draw list lacks), so whoever reads the component next need not decode it again; empty
  // (0 x 0) elsewhere.
  std::vector<Image> read;
  std::uint64_t count = 0;          // hit reference pixels
  std::uint64_t pixels_tested = 0;  // on-pixels of the active layer warped
  // References on in the active layer and drawn by the state; those of them with a tile that
  // may reach the selection (edit/reach.hpp); their tiles (one count per sublayer), and those
  // that may reach it (only their pixels are warped).
  std::uint64_t references_tested = 0, references_reached = 0, tiles = 0, tiles_reached = 0;
  RenderStats render;               // of the z-buffer render
};

// Per pixel of the z-buffer `zb` (display z; 0: no surface, >= kSkyZ: the sky), the depth
// difference a hit there may have from zb: tolerance * z + the slope term above, with the
// declared noise `noise` (the widest of the drawn references': widest_uncertainty) taken off
// the slope; -1 where nothing is hit (no surface, the sky, or outside `sel` when given). The
// tolerance itself is not widened by the noise: a plate's height on the table is within 2
// sigmas of 0.8% noise, and widening to that took 3.4% of the cut from the table
// (tests/unit/test_cut_captured.cpp, measured).
std::vector<float> hit_allowance(const Image& zb, const Selection* sel, double tolerance,
                                 const DepthUncertainty& noise);
DepthUncertainty widest_uncertainty(const DrawList& list);

// The z-buffer a removal (cut, copy, more, the scalpel) classifies against: `zb` (the view as
// drawn, classify_settings) with, where nearer, the surface of what earlier removals took from
// the active layer and left in the clipboard only (in no layer, so not drawn): a selection
// over the hole they opened hits what stood at their depth (the rest of the object), never
// what the hole shows behind it (docs/design.md §6.3, "No tunnelling"). Only references of
// `list` are drawn. `zb` itself when the clipboard holds no such pixel; `drawn` counts them.
Result<Image> removal_zbuffer(RenderContext& ctx, const State& state, const DrawList& list,
                              const Camera& display, const Image& zb,
                              std::uint64_t* drawn = nullptr);

// `list` is load_draw_list(scenes, state) (pipeline/scene_render.hpp): what the view shows, and
// the loaded pixels. Every component the state draws (list.drawn) is classified, also those
// the list's reference selection left out (their depth is read here, when their frustum may
// reach the selection: edit/reach.hpp), so an edit holds from every view. Components the state
// does not draw (disabled) are not hit.
Result<Hits> classify(RenderContext& ctx, const State& state, const DrawList& list,
                      const DisplayView& view, const Selection& selection, double tolerance);

// The render classify makes for its z-buffer: the state's mode (line mode as triangles), its
// skin threshold, the Z AOV. Its colors are the display the user sees (paint tools reuse it).
RenderSettings classify_settings(const State& state);

// That render of `display` in `ctx` (colors the user sees, and the z-buffer).
Result<RenderResult> render_view(RenderContext& ctx, const State& state, const DrawList& list,
                                 const Camera& display);

// classify against a z-buffer already rendered with classify_settings (no render); with
// `landing`, also where each hit landed, and with `behind` > 0 (needs landing) the pixels
// just behind what the view shows (Hits::behind: the back of a thin object, edit/grow.hpp);
// with `keep_read`, the disparities it read whole (Hits::read);
// the components are classified in parallel on the pool. `render` stats are left empty.
Result<Hits> classify_against(ThreadPool& pool, const State& state, const DrawList& list,
                              const DisplayView& view, const Selection& selection, double tolerance,
                              const Image& zbuffer, bool landing, double behind = 0,
                              bool keep_read = false);

// The same for a tool: loads the state's draw list with the references --references auto
// chooses for the view (the display every edit classifies against, whatever a tool shows:
// docs/design.md §7.2) and renders in `ctx`. `scenes` as for load_draw_list.
Result<Hits> classify_view(RenderContext& ctx, std::span<const Scene> scenes, const State& state,
                           const DisplayView& view, const Selection& selection, double tolerance);
inline Result<Hits> classify_view(RenderContext& ctx, const Scene& scene, const State& state,
                                  const DisplayView& view, const Selection& selection,
                                  double tolerance) {
  return classify_view(ctx, std::span<const Scene>(&scene, 1), state, view, selection, tolerance);
}

}  // namespace ibr
