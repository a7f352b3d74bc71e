// What render() keeps across renders of the same items (a camera path's frames, an export's):
// the items' topologies, the pruning covers of their pairs (render/prune.hpp) and, in line and
// triangle modes, each GL context's objects (the
// reference colors, vertex and index storage, render targets, programs) and the second
// context with its thread (render/gl_cache.hpp), and the frames' read-back images for reuse
// (core/image_pool.hpp). Per frame, only what depends on the display is computed and
// written: the warped vertices and the culled index lists.
#pragma once

#include <memory>

#include "core/image_pool.hpp"
#include "render/mesh.hpp"
#include "render/prune.hpp"

namespace ibr {

namespace gl_cache {
struct Lanes;  // render/gl_cache.hpp
}

// Pass one to every render() of a sequence of displays of the same items. The items' data,
// masks and colors must live, and not change, while the cache is used (they are keyed by
// address). GL objects and pruning covers a render did not use are dropped after it, so the
// cache holds about one frame's worth of them (and every item's topology). A cache used for line or
// triangle modes must be destroyed on the thread whose context those renders used, while it is
// current (before that context is destroyed).
class RenderCache {
 public:
  RenderCache();
  ~RenderCache();
  RenderCache(const RenderCache&) = delete;
  RenderCache& operator=(const RenderCache&) = delete;

  MeshCache meshes;
  // The frames' read-back images, given back by whoever finishes with a frame (a sequence's
  // writer, which may outlive the cache: hence shared).
  std::shared_ptr<ImagePool> images = std::make_shared<ImagePool>();
  PruneCache prunes;                       // the items' pair covers (z-buffer triangle mode)
  std::unique_ptr<gl_cache::Lanes> lanes;  // made by the first line or triangle render
};

}  // namespace ibr
