// What the render caches key their values by (in memory: render/render_context.hpp; in a cache
// folder: render/disk_cache.hpp): 64-bit content keys (XXH64) of what a value is made from
// and of the version of the code that makes it, never an address. Two items with the same
// reference, mask and colors share their values, wherever they live; an item whose bytes
// changed gets new keys, so no cache can serve a stale value.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "render/render.hpp"
#include "scene/fingerprint.hpp"

namespace ibr {

// The version of the code that makes the cached values: the library's version and a hash of
// the sources of meshing, pruning, the warp and the caches (taken at configure time, see
// lib/CMakeLists.txt), e.g. "0.9.0+3f2a...". Every key holds it, so a folder kept across an
// upgrade, or any change of that code, misses instead of serving a stale value.
std::string_view cache_code_version();

// The content key of component k of a loaded scene (its data: color, depth, disparity,
// camera): XXH64 of the scene's fingerprint of it (the scene's top-level fields, the
// component's fields and its files' identities: scene/fingerprint.hpp), so keying a loaded
// scene reads no pixel again.
std::uint64_t component_key(const SceneFingerprint& scene, std::size_t k);

// Sets the item's keys that are 0 (DrawItem::geometry_key, color_key): geometry from
// `component` (a component_key; 0: XXH64 of its disparity), its reference camera and its
// mask's bytes; colors from `component` when it draws its component's colors as loaded
// (`as_loaded`: no paint changed them), else XXH64 of the colors drawn. load_draw_list keys
// its items; render() keys the ones it gets unkeyed.
void key_item(DrawItem& item, std::uint64_t component = 0, bool as_loaded = false);

// The content key of build_topology(item, threshold, merge, split): of a format tag, `code`,
// the item's geometry_key (which must be set) and the arguments.
std::uint64_t topology_key(const DrawItem& item, double threshold, bool merge, int split,
                           std::string_view code = cache_code_version());
// The content key of pair_cover(a, inner_quads(ta), b, tb): of the two topologies' keys (the
// references' cameras are in them) and `code`.
std::uint64_t cover_key(std::uint64_t topology_a, std::uint64_t topology_b,
                        std::string_view code = cache_code_version());

}  // namespace ibr
