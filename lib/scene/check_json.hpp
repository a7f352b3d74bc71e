// The JSON form of `ibr-scene --check` (its man page documents the schema).
#pragma once

#include <string>
#include <vector>

#include "core/json_io.hpp"
#include "scene/describe.hpp"

namespace ibr {

// [{"name", "width", "height", "depth_kind": "z"|"range"|..., "valid_fraction" (0..1),
//   "depth_min", "depth_max" (scene units, over valid pixels), "units"}], in manifest order.
Json check_lines_json(const std::vector<ComponentCheck>& checks, const std::string& units);

}  // namespace ibr
