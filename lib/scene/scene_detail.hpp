// Internal to lib/scene: what scene.cpp and pack.cpp share.
#pragma once

#include <filesystem>

#include "core/image.hpp"
#include "core/result.hpp"
#include "scene/proxy.hpp"
#include "scene/scene.hpp"

namespace ibr::detail {

// A component from its decoded pixels (raw stored depth): sizes checked, depth scaled,
// disparity computed. `color` may be empty (0 x 0: not loaded). With `whole`, a depth with no
// valid pixel is refused. Without `keep_depth`, the disparity is written over the depth (one
// image fewer) and ComponentData::depth is left empty; the rest is the same.
Result<ComponentData> finish_component(const ComponentInfo& info, Image color, Image depth,
                                       bool whole, bool keep_depth = true);

// The size of a packed file's "image" part, from its headers alone, after checking its layout
// (the three parts, their tiling, channels and sizes).
struct PackedSize {
  int width = 0, height = 0;
};
Result<PackedSize> read_packed_size(const std::filesystem::path& path);

// A packed component's color (R, G, B; when `color`) and raw depth (Z) of the wanted tiles
// (null or empty: all), other pixels 0. `color` left empty when not asked for.
Status read_packed_pixels(const ComponentInfo& info, bool color, const TileSet* tiles,
                          Image& color_out, Image& depth_out);

}  // namespace ibr::detail
