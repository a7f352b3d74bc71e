// The triangle meshes of line and triangle modes (thesis §4.6-4.7; docs/design.md §6.1): which
// triangles and points an item draws, independent of the display, and the per-view culling.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <tuple>
#include <vector>

#include "core/thread_pool.hpp"
#include "render/render.hpp"

namespace ibr {

// A block of quads is planar when every pixel's disparity is within this fraction of the
// plane through its three corners' disparities (disparity is affine in pixel coordinates
// exactly on a plane, warp/warp.hpp). 1e-5 moves a vertex along its reference ray by 1e-5
// of its depth: 0.006 px for a display of 600 px focal length with a baseline as long as the
// depth. Stored float depth rounds at ~6e-8, so captured (noisy) depth never merges.
constexpr double kPlanarTolerance = 1e-5;
// The largest merged block: kMaxBlock x kMaxBlock quads (aligned to this grid).
constexpr int kMaxBlock = 64;

// What an item draws, for every display (build_topology). Quads are merged into square
// blocks (quad-tree cells of the kMaxBlock grid) where they are all kept and planar; each
// block is the two triangles over its four corners plus, along each edge that neighbours'
// corners split, seams over those corners (triangles of no area in exact arithmetic, below),
// so blocks of different sizes share edges vertex for vertex (no T-junction cracks). A block
// of one quad is the two triangles of thesis §4.6, split along its top-right to bottom-left
// diagonal, as are a bigger block's corner triangles; each block's triangles start at its
// bottom-left corner. The colors come from the reference image (render.cpp samples it per
// fragment, linearly on the quad's triangles), so merging changes no color, only the
// triangle count.
struct ItemTopology {
  struct Part {
    // The arrays are BigVectors (core/big_buffer.hpp): a 1024² reference's are megabytes.
    BigVector<std::uint32_t> vertices;   // reference pixel index (j * width + i), ascending
    BigVector<std::uint32_t> triangles;  // 3 indices into `vertices` per triangle
    // Per triangle: its block's first and last pixel column and row (i0, j0, i1, j1).
    BigVector<std::array<std::uint16_t, 4>> blocks;
    BigVector<std::uint32_t> points;  // indices into `vertices`: the lone points
    // Triangles [first_seam, count) are the blocks' seams: their three corners lie on one
    // block edge, in order (corner 0 and corner 2 are the ends), so they have no area in
    // exact arithmetic, and a rasterizer's plane through them is ill-conditioned: render.cpp
    // draws them with depth and colors from their block's plane (shaders.hpp, SEAM).
    std::uint32_t first_seam = 0;
  };
  int split = 0;
  // Quad rows [0, split) with the lone points of pixel rows [0, split), then the rest: the
  // two parts render() draws on two contexts.
  std::array<Part, 2> parts;
  std::uint64_t triangles_built = 0;  // as RenderStats: quads' triangles considered
  std::uint64_t triangles_skin = 0;   // dropped by the skin test
  std::uint64_t quads_merged = 0;     // quads inside blocks of more than one quad
  // Per pixel (j * width + i): nonzero where the quad with that top-left pixel is kept (on,
  // valid, past the skin test), merged or not (render/prune.hpp reads it).
  BigVector<std::uint8_t> kept;
  // Its content key (render/content_key.hpp: topology_key; the covers' keys use it), set by
  // MeshCache; 0 when built outside one.
  std::uint64_t content_key = 0;
};

// The summed-area table of a width x height byte map (nonzero counts 1; row j starts at
// values + j * stride): (width + 1) x (height + 1) counts, entry (i, j) the nonzero values in
// columns < i of rows < j.
BigVector<std::uint32_t> summed_area(const std::uint8_t* values, int width, int height,
                                     std::size_t stride);

// The topology of `item` (its data, mask and skin threshold; not its transform): quads kept
// by the skin test (thesis §4.7; on captured depth, with the noise its DepthUncertainty
// explains taken off each edge: kSkinNoiseSigmas), merged when `merge`, split in two parts at
// pixel row `split`
// (>= the height: one part; inside the image: rounded down to a multiple of kMaxBlock; < 0:
// the multiple of kMaxBlock that best balances the parts' triangles and points, for the two
// contexts of render()). Row bands on the pool; any thread count gives the same result.
// Pixel coordinates must fit 16 bits.
ItemTopology build_topology(const DrawItem& item, double threshold, bool merge, int split,
                            ThreadPool& pool);

class CacheFolder;  // render/disk_cache.hpp

// Topologies kept across renders (RenderContext::meshes, render/render_context.hpp: a camera
// path's frames, an export's), keyed by the item's component index and topology_key (its
// geometry_key, which must be set, and the arguments: render/content_key.hpp).
class MeshCache {
 public:
  // The topology for these arguments, made on first use: read from `folder` where it holds
  // it (null: none; render/disk_cache.hpp), else built (and stored there), once another
  // process that claimed it is done. Thread-safe.
  const ItemTopology& get(const DrawItem& item, double threshold, bool merge, int split,
                          ThreadPool& pool, const CacheFolder* folder);
  // The same, or null while another process has it claimed (render/disk_cache.hpp: build what
  // no other process is building first, then get() the rest).
  const ItemTopology* try_get(const DrawItem& item, double threshold, bool merge, int split,
                              ThreadPool& pool, const CacheFolder* folder);
  // Topologies read from a cache folder so far.
  std::uint64_t loads() const { return loads_; }
  // Deletes the topologies not asked for since the last call (render() calls it after each
  // render: a long path keeps what its current frame draws, not every reference it ever
  // drew).
  void drop_unused();

 private:
  const ItemTopology* obtain(const DrawItem& item, double threshold, bool merge, int split,
                             ThreadPool& pool, const CacheFolder* folder, bool wait);
  struct Entry {
    std::mutex mutex;  // held while the topology is made
    bool made = false;
    ItemTopology topology;
    bool used = true;  // guarded by MeshCache::mutex_
  };
  std::uint64_t loads_ = 0;  // guarded by mutex_
  using Key = std::pair<std::uint32_t, std::uint64_t>;  // component, topology_key
  std::mutex mutex_;
  std::map<Key, Entry> topologies_;
};

// Per-view culling: a triangle that contains no display pixel center (or lies off the
// display) makes no fragment, so leaving it out changes nothing but the rasterizer's work.
// Tested with a 1/64 px margin in the triangle's favour (GPUs snap vertices to a subpixel grid).
struct ViewCull {
  const float* xyz;  // display x, y, z of each vertex index the triangles use
  int width, height;
  bool may_cover(std::uint32_t a, std::uint32_t b, std::uint32_t c) const;
  // A seam (ItemTopology::Part::first_seam; a and c its ends, b between them): whether a
  // display pixel center lies within r = 1/128 px plus twice b's distance from the line ac of
  // that line, where the segment ac is within r along its longer axis (the triangle lies
  // within b's distance of the segment).
  bool seam_may_cover(std::uint32_t a, std::uint32_t b, std::uint32_t c) const;
};

// The mesh of one item for one view, unmerged, in reference pixel indices (tests, skin
// scores): two triangles per 2x2 pixel quad whose four pixels are on and valid, minus the
// quads the skin test drops (thesis §4.7, with p3 = the quad's top-left pixel; the test uses
// the reference's own 3D points, so it does not depend on the display camera). On, valid
// pixels on the mesh's border or in no triangle (silhouettes, thin features, single pixels)
// are also listed as points, so no pixel disappears from the render. `cull` indexes xyz by
// reference pixel. Counts into `stats`.
ItemMesh build_mesh(const DrawItem& item, double threshold, RenderStats& stats,
                    const ViewCull* cull = nullptr);

}  // namespace ibr
