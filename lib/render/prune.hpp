// Pruning (docs/design.md §6.1): in a z-buffer triangle render, a reference's triangles that
// lie on what an earlier-ranked reference already draws are left out. Overlapping references
// show each surface several times over (five references of a room: every display pixel
// drawn four times), and llvmpipe's cost follows the pixels drawn; the z-test would keep one
// of those nearly equal samples, chosen by rounding. This is the pruner of MPEG Immersive
// Video's test model: a pixel of an additional view is pruned where it reprojects into a
// basic view with a consistent depth (J. Boyce et al., "MPEG Immersive Video Coding
// Standard", Proc. IEEE 109(9), 2021, §IV-B; TMIV's pruner), used here per frame on meshes.
//
// Coverage of B by A is a function of the two items alone (their references, masks and
// topologies), so it is computed once per pair and kept (PruneCache); a frame only ranks its
// items (prune_order) and reads the pairs. A corner pixel of B's quad or merged block is
// covered by A when it reprojects into a kept quad of A, a quad away from A's mesh border, whose
// disparity, interpolated on the quad's triangle as the mesh is drawn, agrees within
// kPruneTolerance; the block is covered (all its triangles) when its four corners are and A's
// mesh is whole in the box they land in (B's block is planar, so it projects inside that box;
// no border there, so no other surface of A in front of it). So what B leaves out lies on a
// surface A draws (or, where A left it out, a reference ranked before A): which reference's
// sample of a surface wins a pixel changes, not whether it has one (measured, docs/design.md
// §6.1). Lone points are never left out: they fill the pixels a mesh border's triangles miss,
// on the CPU, at little cost.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <tuple>
#include <vector>

#include "camera/camera.hpp"
#include "render/mesh.hpp"
#include "render/render.hpp"

namespace ibr {

// Relative disparity agreement of a covered pixel: 1e-4 of its depth (0.2 mm at 2 m), so thin
// layers (a plate on a table) stay apart; where the two references declare depth noise, the
// band in which the z-test takes their surfaces for one (render.hpp: kAgreeSigmas) if wider,
// so noisy captures are pruned too and what shows stays what the z-test would show.
constexpr double kPruneTolerance = 1e-4;

// What A covers of B, per topology part of B: a byte per triangle (nonzero = covered), in
// the part's order.
struct PairCover {
  std::array<std::vector<std::uint8_t>, 2> triangles;
  std::uint64_t key = 0;  // its content key (render/content_key.hpp: cover_key)
};

// The quads of a topology (its `kept`, width x height pixels) that a pixel of another
// reference must land in to count as covered: kept, with their eight neighbours kept (so the
// other reference's quads around it do not reach past this mesh's border, where its kept quads
// make a staircase); and their summed-area table, over quads [0, width - 1) x [0, height - 1).
struct InnerQuads {
  int width = 0;
  BigVector<std::uint8_t> map;   // per quad (j * width + i), nonzero = inner
  BigVector<std::uint32_t> sat;  // summed_area of map (render/mesh.hpp)
  // Whether quads [i0, i1] x [j0, j1] (inclusive, inside the grid) are all inner.
  bool all(int i0, int j0, int i1, int j1) const;
};
InnerQuads inner_quads(const ItemTopology& t, int width, int height);

// PairCover of b by a (a's inner_quads, b's topology tb): a and b draw at the same transform.
// Four reprojected corners and a box query per quad or block of b.
PairCover pair_cover(const DrawItem& a, const InnerQuads& inner_a, const DrawItem& b,
                     const ItemTopology& tb);

// Whether a may prune b: both at the same transform, in the same layer, with the same dim,
// drawing all their rows, and not the same reference data.
bool may_prune(const DrawItem& a, const DrawItem& b);

// The items' ranks for `display` (0 = first): by the distance from the display's eye to the
// item's reference eye, then by index. An item is pruned only by items of lower rank.
std::vector<int> prune_order(const std::vector<DrawItem>& items, const Camera& display);

class CacheFolder;  // render/disk_cache.hpp

// Pair covers kept across renders (RenderContext::prunes, render/render_context.hpp), keyed by
// both items' component indices and cover_key (of both topologies' content keys:
// render/content_key.hpp).
class PruneCache {
 public:
  // The cover of b by a if it is made already: kept here, or in `folder` (null: none;
  // render/disk_cache.hpp; read and kept here then), else null. Thread-safe.
  const PairCover* stored(const DrawItem& a, const ItemTopology& ta, const DrawItem& b,
                          const ItemTopology& tb, const CacheFolder* folder);
  // The cover of b by a, computed on first use (and stored in `folder`, if any) where stored()
  // has none, once another process that claimed it is done (render/disk_cache.hpp).
  // Thread-safe.
  const PairCover& get(const DrawItem& a, const ItemTopology& ta, const DrawItem& b,
                       const ItemTopology& tb, const CacheFolder* folder);
  // The same, or null while another process has it claimed (make what no other process is
  // making first, then get() the rest).
  const PairCover* try_get(const DrawItem& a, const ItemTopology& ta, const DrawItem& b,
                           const ItemTopology& tb, const CacheFolder* folder);
  // Covers read from a cache folder so far.
  std::uint64_t loads() const { return loads_; }
  // a's inner quads, computed on first use (get() asks for them). Thread-safe.
  const InnerQuads& inner(const DrawItem& a, const ItemTopology& ta);
  // The triangles of part p of `t` (ascending) that none of `covers` (covers of that
  // topology's item, from get()) covers, computed on first use: what a frame draws of the
  // item, before culling, while its ranking stays. Thread-safe.
  const std::vector<std::uint32_t>& survivors(const ItemTopology& t, int p,
                                              const std::vector<const PairCover*>& covers);
  // Deletes the covers, inner quads and survivors not asked for since the last call (a render
  // calls it once it holds its own), so a long path keeps about one frame's pairs, not every
  // pair its frames ever ranked. Not concurrently with the others.
  void drop_unused();

 private:
  const PairCover* obtain(const DrawItem& a, const ItemTopology& ta, const DrawItem& b,
                          const ItemTopology& tb, const CacheFolder* folder, bool wait);
  template <class V>
  struct Entry {
    V value;
    bool used = true;
  };
  using Key = std::tuple<std::uint32_t, std::uint32_t, std::uint64_t>;  // a, b, cover_key
  using InnerKey = std::pair<std::uint32_t, std::uint64_t>;             // a, its topology's key
  // The topology's key, the part, the covers' keys.
  using SurvivorKey = std::tuple<std::uint64_t, int, std::vector<std::uint64_t>>;
  std::mutex mutex_;
  std::uint64_t loads_ = 0;  // guarded by mutex_
  std::map<Key, Entry<PairCover>> covers_;
  std::map<InnerKey, Entry<InnerQuads>> inner_;
  std::map<SurvivorKey, Entry<std::vector<std::uint32_t>>> survivors_;
};

}  // namespace ibr
