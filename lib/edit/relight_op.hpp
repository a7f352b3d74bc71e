// Re-lighting a display view as one library call (thesis §6.3, docs/design.md §6.9): normals from
// the display's z-buffer, the light direction (given, or the normal at a clicked pixel), and the
// light applied once per stroke (strokes compound) or once over a selection (edit/paint.hpp's
// apply_light). ibr-relight parses its command line and calls relight_view.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "edit/classify.hpp"
#include "edit/paint.hpp"
#include "edit/paint_op.hpp"
#include "raster/selection.hpp"
#include "render/normals.hpp"

namespace ibr {

struct RelightRequest {
  Light light;  // its direction is used unless direction_from is given
  // d = the display normal at this display pixel (x, y), which must be on a surface.
  std::optional<glm::dvec2> direction_from;
  std::vector<std::vector<double>> strokes;  // display polylines x0, y0, x1, y1, ...
  // What errors call direction_from and a stroke (a tool names its options: "--stroke").
  std::string direction_from_where = "direction point", stroke_where = "stroke";
  double brush = kDefaultBrush;                       // stroke diameter in display pixels
  std::optional<Selection> selection;                 // lit once, before the strokes
  double tolerance = kDefaultTolerance;               // of a hit (edit/classify.hpp)
  double normal_threshold = kDefaultNormalThreshold;  // normals_from_z's
};

struct RelightResult {
  NormalMap normals;  // of the display view
  std::uint64_t touched_pixels = 0, hits = 0;
  double ms_normals = 0, ms_light = 0;
};

// Lights `state` (in place) as seen in `view`, whose render is `shown` (colors and z) and draw
// list `list`. Errors, before anything changes: direction_from outside the view or on a hole,
// a stroke check_stroke refuses or wholly outside the view.
Result<RelightResult> relight_view(ThreadPool& pool, State& state, const DrawList& list,
                                   const DisplayView& view, const RenderResult& shown,
                                   const RelightRequest& request);

// The normal map as a 3-channel image (x, y, z of each world unit normal; 0 where none).
Image normals_image(const NormalMap& normals, int width, int height);

}  // namespace ibr
