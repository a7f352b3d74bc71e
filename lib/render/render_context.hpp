// What renders share in a process (docs/design.md §6.1): the thread pool every parallel step
// runs on, the GL context and its objects, the caches of what does not depend on the display
// (the items' topologies and the pruning covers of their pairs, in memory and in an optional
// cache folder shared with other processes, with its claims) and the frames' images for
// reuse. A tool makes one from its flags and environment (tools/common/tool.hpp) and passes it
// to render(), render_sequence() and the edit operations; the library reads no environment
// and keeps no process-wide setting of its own. (What is process-wide by nature stays so: the
// GL library loaded, gl/context.hpp; the image libraries' settings, OpenEXR's pool, the
// OpenImageIO plugin and the image-size limit that OpenImageIO's own mirrors, core/image.hpp.)
//
// Everything cached is keyed by content (render/content_key.hpp), never by address, so the
// caches may outlive any item, draw list or scene: a value is found again only where what it
// was made from is the same. Each render keeps what it used and drops the GL objects and
// pruning covers it did not (about one frame's worth); render_sequence drops the topologies a
// block of frames did not use (meshes.drop_unused()) after it.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>

#include "core/image_pool.hpp"
#include "core/result.hpp"
#include "core/thread_pool.hpp"
#include "gl/context.hpp"
#include "render/disk_cache.hpp"
#include "render/mesh.hpp"
#include "render/prune.hpp"

namespace ibr {

namespace gl_cache {
struct Lanes;  // render/gl_cache.hpp
}

struct RenderContextOptions {
  int threads = 0;                              // the pool's size (0: the hardware's count)
  std::filesystem::path cache_folder;           // empty: none (render/disk_cache.hpp)
  gl::Backend gl_backend = gl::Backend::kAuto;  // for line and triangle modes
};

// Not copyable or movable (the caches hand out references into themselves). With a GL
// context (line or triangle renders), it must be destroyed on the thread those renders ran
// on.
class RenderContext {
 public:
  explicit RenderContext(const RenderContextOptions& options = {});
  ~RenderContext();
  RenderContext(const RenderContext&) = delete;
  RenderContext& operator=(const RenderContext&) = delete;

  ThreadPool& pool() { return pool_; }
  // The cache folder, or null.
  const CacheFolder* folder() const { return folder_ ? &*folder_ : nullptr; }
  gl::Backend gl_backend() const { return backend_; }
  // The GL context of line and triangle renders, made on the calling thread on first use and
  // made current again by every later call (each render that draws); every one must run on
  // that thread.
  Result<gl::Context*> gl();

  MeshCache meshes;   // the items' topologies
  PruneCache prunes;  // the pairs' covers (z-buffer triangle mode)
  // The frames' read-back images, given back by whoever finishes with a frame (a sequence's
  // writer, which may outlive a render: hence shared).
  std::shared_ptr<ImagePool> images = std::make_shared<ImagePool>();
  // The GL context's objects and the second context of the split (render/gl_cache.hpp).
  gl_cache::Lanes& lanes();

 private:
  ThreadPool pool_;
  std::optional<CacheFolder> folder_;
  gl::Backend backend_;
  std::unique_ptr<gl::Context> gl_;
  std::unique_ptr<gl_cache::Lanes> lanes_;  // destroyed before gl_ (its objects are gl_'s)
};

}  // namespace ibr
