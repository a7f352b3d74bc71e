// Where a scene's surfaces lie (ibr-info --json "extent"): the axis-aligned bounding box and
// centroid, in world units, of the warped reference pixels that are on, per component and per
// layer. A component's points are its valid pixels that are on in some sublayer, each moved
// by that sublayer's world_from_object; a layer's the union of its sublayers' on pixels, moved
// likewise. Every pixel of every component the state uses is read (load_component).
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <span>
#include <string>
#include <vector>

#include "core/json_io.hpp"
#include "core/result.hpp"
#include "scene/scene.hpp"
#include "state/state.hpp"

namespace ibr {

struct Extent {
  std::uint64_t points = 0;  // pixels counted (a pixel on in two sublayers counts twice)
  glm::dvec3 min{0.0}, max{0.0}, centroid{0.0};  // all 0 when points == 0
};

struct SceneExtents {
  std::vector<std::string> component_names;  // the state's components, in order
  std::vector<Extent> components, layers;    // per state component, per layer
};

// The extents of `state` over `scenes` (as open_workspace gives them). Skipped components
// count no point.
Result<SceneExtents> scene_extents(std::span<const Scene> scenes, const State& state);

// {"components": [{"name", "points", "min": [x,y,z], "max", "centroid"}],
//  "layers": [{"name", "points", "min", "max", "centroid"}]}; min, max, centroid are null
// where points is 0.
Json extents_json(const SceneExtents& e, const State& state);

// ibr-info's text lines: "extent: N points, min (x, y, z), max (...), centroid (...)" over
// every layer, then one "  layer NAME: ..." per layer when there are several.
std::string format_extents(const SceneExtents& e, const State& state);

}  // namespace ibr
