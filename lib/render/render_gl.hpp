// Line and triangle modes on OpenGL (render.hpp; docs/design.md §6.1): the items' meshes
// (mesh.hpp), warped into the display per frame, rasterized with a z-buffer or the weighted
// blend, and read back. Internal to lib/render: render() calls it with the topologies and
// the pruning it computed.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/image_pool.hpp"
#include "core/thread_pool.hpp"
#include "render/gl_cache.hpp"
#include "render/mesh.hpp"
#include "render/render.hpp"

namespace ibr {

// Per item and part, the triangles pruning leaves (PruneCache::survivors, ascending); empty,
// or null for an item or part: all.
using Survivors = std::vector<std::array<const std::vector<std::uint32_t>*, 2>>;

// Draws `items` (topologies[k] the topology of items[k]) seen by `display` on the current GL
// context (culling with ViewCull unless !cull_empty: render_shortcuts.hpp) and, in the
// z-buffer modes with a pool of more than one thread, a second one on its own thread
// (lanes.second, made on first use). The CPU's work runs on `pool`. out.z holds display z where the
// render needs it (the Z AOV, the lone points, fill and downsample), else nothing. Objects the
// render did not use are dropped from the lanes after it. Read-back images come from `images`, and
// those only the render used go back to it.
Result<RenderResult> render_gl(const std::vector<DrawItem>& items,
                               const std::vector<const ItemTopology*>& topologies,
                               const Survivors& survivors, const Camera& display,
                               const RenderSettings& s, bool cull_empty, gl_cache::Lanes& lanes,
                               ImagePool& images, ThreadPool& pool);

}  // namespace ibr
