// Layer operations (thesis §3.5, §3.7, §3.12, §5.8, §5.9, §6.1; docs/design.md §6.4-6.5): address,
// activate, combine, delete, rename, and the hand tool: move and scale a layer with motion
// typed in a display camera's axes, applied to the sublayer transforms so that every display
// view sees the same 3D motion.
#pragma once

#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "camera/motion.hpp"  // the motions transform_layer applies
#include "pipeline/scene_render.hpp"
#include "state/state.hpp"

namespace ibr {

// A layer by 0-based index ("2") or by name; out of range / unknown is an error naming the
// valid range.
Result<std::uint32_t> find_layer(const State& state, const std::string& which);

Status combine_layers(State& state, const std::vector<std::uint32_t>& layers);  // into the first
Status delete_layer(State& state, std::uint32_t layer);
Status rename_layer(State& state, std::uint32_t layer, const std::string& name);
// Names are nonempty, unique (`except` = the layer being renamed, or -1) and not all digits.
Status check_layer_name(const State& state, const std::string& name, std::int64_t except);

// Left-multiplies every sublayer transform of `layer` by `world_motion` (an affine 4x4).
void transform_layer(State& state, std::uint32_t layer, const glm::dmat4& world_motion);

// The 3D centroid of a layer's on, valid reference pixels (world space, after transforms).
// `scenes` as for load_draw_list (pipeline/scene_render.hpp).
Result<glm::dvec3> layer_centroid(std::span<const Scene> scenes, const State& state,
                                  std::uint32_t layer);

}  // namespace ibr
