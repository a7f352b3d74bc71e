// Filling what a removal revealed (ibr-fill; docs/design.md §6.11): for the reference pixels a
// cut or delete took from the state's visible surface, the surface behind them, as a new layer
// whose pixels carry their own disparity (state/surface.hpp) and color (paint), so that the
// fill holds from every view and toggles, moves, exports and deletes like any layer.
//
// Per reference (in the state's component order):
//  1. real pixels: the state as it stands, rendered from that reference's camera in the window
//     of its removed pixels, without the reference itself (the kFillViews references that
//     cover that window best, pipeline/select.hpp, blended by ray angle); where
//     the render shows a surface behind the removed one (farther by more than the depth
//     uncertainty, so never the removed object again) and, where the pixel lies between two
//     rim points of one surface (step 2 from the rim alone), not more than 5% beyond
//     that surface, its color and depth are the fill's;
//  2. depth of the rest: interpolated along rows and columns from the region's rim and the
//     real pixels of 1, from two ends on one surface, else from the farther end
//     (edit/rim_depth.hpp), never from what lies in front of the removed surface;
//  3. color of the rest: carried from an earlier reference's fill where this one's surface,
//     projected there, lands on a filled pixel at the same depth (so references agree); then
//     exemplar inpainting (edit/inpaint.hpp) from the reference's own remaining pixels.
// Pixels of the last step stay unfilled with `inpaint` off (real pixels only).
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "render/render_context.hpp"
#include "scene/scene.hpp"
#include "state/state.hpp"

namespace ibr {

constexpr int kFillViews = 6;  // references rendered for a reference's real pixels (step 1)

struct FillOptions {
  bool clipboard_only = false;  // fill only the pixels the clipboard holds (the last cut)
  bool inpaint = true;          // false: real pixels only (steps 2-3 not run)
  int patch = 7;                // inpainting patch side, odd, 3..31 pixels
  std::string layer_name;       // empty: "fill", else "fill-2", "fill-3", ...
};

struct FillStats {
  std::uint64_t removed = 0;          // pixels to fill (removed, with depth, not covered)
  std::uint64_t from_references = 0;  // step 1: real pixels other references saw
  std::uint64_t carried = 0;          // step 3: from an earlier reference's fill
  std::uint64_t inpainted = 0;        // step 3: inpainted here
  std::uint64_t left = 0;             // unfilled (no surface around them, or no inpainting)
  std::uint64_t references = 0;       // references with pixels to fill
  double ms_load = 0, ms_render = 0, ms_depth = 0, ms_inpaint = 0;
};

// The removed pixels of component c: on in no sublayer of any layer; with `clipboard_only`,
// those the clipboard holds that no sublayer draws where they were captured (identity
// world_from_object). None for a component of an imported scene or one the state disables.
// Reads no pixel file: pixels without depth are dropped by fill_removal.
Mask removed_pixels(const State& state, std::size_t c, bool clipboard_only);

// Appends the fill layer to `state` (the active layer stays the same) and returns the counts.
// Nothing to fill is an error ("nothing to fill: ...") and leaves `state` as it was. The same
// state gives the same bytes at any thread count of ctx's pool. `scenes` as for
// load_draw_list.
Result<FillStats> fill_removal(RenderContext& ctx, std::span<const Scene> scenes, State& state,
                               const FillOptions& options);

}  // namespace ibr
