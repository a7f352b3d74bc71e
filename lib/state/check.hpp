// The invariants of an edit state (docs/state.md), checked on the state in memory: the one
// validator that reading (parse_state, after the JSON's fields and types) and writing
// (write_state, before a byte is written) both use, so no tool can write a state that no tool
// reads back.
#pragma once

#include <glm/glm.hpp>

#include "core/result.hpp"
#include "state/state.hpp"

namespace ibr {

// A sublayer transform as states allow it: finite, affine (last row 0 0 0 1), and a linear
// part that is not singular: |det A| > 1e-12 · |a0| |a1| |a2| (the volume it keeps, relative
// to its axes, so scales of any size pass).
Status check_world_from_object(const glm::dmat4& m);

// Checks, in this order: at least one scene, each with a fingerprint; at most kMaxComponents
// components, each of an existing scene, with a nonempty name unique in the state, a size in
// 1 .. kMaxImagePixels pixels, and not listed twice for its scene; 1 .. kMaxLayers layers with
// nonempty names and at most kMaxLayers sublayers each; every sublayer (the clipboard's too)
// with check_world_from_object's transform, one mask per component decoding at its size
// (state/mask.hpp) and paint only for existing components, decoding at their size
// (state/paint.hpp); the active layer existing; 1 .. kMaxLayers display views with nonempty
// unique names, sizes in 1..65536 and finite cameras; the active view existing; the clipboard's
// source layer existing; a skin threshold in (0, 1] and disabled names that are components.
// The first violation is the error, named by its JSON path in the state file
// ("layers[0].sublayers[1].world_from_object: the transform is singular").
Status check_state(const State& state);

}  // namespace ibr
