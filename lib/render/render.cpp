// The renderer of render.hpp: thesis §4.5 (warping every reference pixel), §3.4 (shade
// components), docs/design.md §6.1. Point mode splats on the CPU (points.hpp); line and
// triangle modes draw the items' topologies (mesh.hpp), minus what pruning leaves out
// (prune.hpp), on OpenGL (render_gl.hpp).
#include "render/render.hpp"

#include <algorithm>

#include "core/parallel.hpp"
#include "core/timer.hpp"
#include "render/content_key.hpp"
#include "render/disk_cache.hpp"
#include "render/mesh.hpp"
#include "render/points.hpp"
#include "render/post.hpp"
#include "render/prune.hpp"
#include "render/render_context.hpp"
#include "render/render_gl.hpp"
#include "render/render_shortcuts.hpp"

namespace ibr {
namespace {

Status check_settings(const RenderSettings& s) {
  if (s.point_size < 1 || s.point_size > 64) return fail("point size must be in 1..64");
  if (s.supersample < 1 || s.supersample > 8) return fail("supersample must be in 1..8");
  if (!(s.skin_threshold > 0 && s.skin_threshold <= 1)) return fail("threshold must be in (0, 1]");
  return {};
}

// `display` rendered at ss x its size: the same view, ss x the pixels.
Camera supersampled(Camera display, int ss) {
  display.width *= ss;
  display.height *= ss;
  display.P[0] /= ss;
  display.P[1] /= ss;
  return display;
}

// The indices of the entries of `got` still null.
template <class T>
std::vector<std::size_t> missing(const std::vector<T*>& got) {
  std::vector<std::size_t> m;
  for (std::size_t k = 0; k < got.size(); ++k) {
    if (!got[k]) m.push_back(k);
  }
  return m;
}

// `items`, keyed (render/content_key.hpp): themselves when they are, else a keyed copy.
const std::vector<DrawItem>& keyed(const std::vector<DrawItem>& items,
                                   std::vector<DrawItem>& copy) {
  if (std::all_of(items.begin(), items.end(),
                  [](const DrawItem& it) { return it.geometry_key && it.color_key; }))
    return items;
  copy = items;
  for (DrawItem& it : copy) key_item(it);
  return copy;
}

// The items' topologies (split where it balances the two contexts), from the context or made.
// With a cache folder, the ones no other process is making first (claims,
// render/disk_cache.hpp), then the others, made meanwhile.
std::vector<const ItemTopology*> item_topologies(const std::vector<DrawItem>& items,
                                                 const RenderSettings& s, bool merge_planar,
                                                 RenderContext& ctx) {
  const bool merge = merge_planar && s.mode == RenderMode::kTriangle;
  const CacheFolder* folder = ctx.folder();
  ThreadPool& pool = ctx.pool();
  std::vector<const ItemTopology*> topologies(items.size());
  for_each_task(pool, items.size(), [&](std::size_t k) {
    topologies[k] = folder ? ctx.meshes.try_get(items[k], s.skin_threshold, merge, -1, pool, folder)
                           : &ctx.meshes.get(items[k], s.skin_threshold, merge, -1, pool, folder);
  });
  const std::vector<std::size_t> claimed = missing(topologies);  // by other processes
  for_each_task(pool, claimed.size(), [&](std::size_t t) {
    const std::size_t k = claimed[t];
    topologies[k] = &ctx.meshes.get(items[k], s.skin_threshold, merge, -1, pool, folder);
  });
  return topologies;
}

// Pruning (prune.hpp): each item leaves out what an item nearer the display covers; the
// covers are built once per pair and kept in the context. Returns each item's and part's
// surviving triangles (render_gl.hpp).
Survivors pruned_triangles(const std::vector<DrawItem>& items,
                           const std::vector<const ItemTopology*>& topologies,
                           const Camera& display, RenderContext& ctx) {
  const std::vector<int> rank = prune_order(items, display);
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  // (a, b): a prunes b
  for (std::size_t b = 0; b < items.size(); ++b) {
    for (std::size_t a = 0; a < items.size(); ++a) {
      if (rank[a] < rank[b] && may_prune(items[a], items[b])) pairs.push_back({a, b});
    }
  }
  // The pairs made already (kept, or in the cache folder); with a cache folder, the pairs
  // no other process is making; then, for the others, each pruning item's inner quads
  // once (none where a process is making them: they come from the folder), then those
  // pairs.
  PruneCache& prunes = ctx.prunes;
  const CacheFolder* folder = ctx.folder();
  ThreadPool& pool = ctx.pool();
  std::vector<const PairCover*> got(pairs.size());
  for_each_task(pool, pairs.size(), [&](std::size_t k) {
    const auto [a, b] = pairs[k];
    got[k] = prunes.stored(items[a], *topologies[a], items[b], *topologies[b], folder);
  });
  if (folder) {
    const std::vector<std::size_t> unmade = missing(got);
    for_each_task(pool, unmade.size(), [&](std::size_t t) {
      const auto [a, b] = pairs[unmade[t]];
      got[unmade[t]] = prunes.try_get(items[a], *topologies[a], items[b], *topologies[b], folder);
    });
  }
  std::vector<std::size_t> pruners;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const std::size_t a = pairs[k].first;
    if (!got[k] && std::find(pruners.begin(), pruners.end(), a) == pruners.end())
      pruners.push_back(a);
  }
  for_each_task(pool, folder ? 0 : pruners.size(),
                [&](std::size_t k) { prunes.inner(items[pruners[k]], *topologies[pruners[k]]); });
  for_each_task(pool, pairs.size(), [&](std::size_t k) {
    const auto [a, b] = pairs[k];
    if (!got[k]) got[k] = &prunes.get(items[a], *topologies[a], items[b], *topologies[b], folder);
  });
  prunes.drop_unused();  // what this render holds stays
  std::vector<std::vector<const PairCover*>> covers(items.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) covers[pairs[k].second].push_back(got[k]);
  Survivors survivors(items.size(), {nullptr, nullptr});
  for_each_task(pool, 2 * items.size(), [&](std::size_t t) {
    const std::size_t k = t / 2;
    if (!covers[k].empty())
      survivors[k][t % 2] = &prunes.survivors(*topologies[k], int(t % 2), covers[k]);
  });
  return survivors;
}

// Line and triangle modes: the topologies and pruning (the mesh stage of the stats), then
// the GL draw.
Result<RenderResult> render_meshes(const std::vector<DrawItem>& items, const Camera& display,
                                   const RenderSettings& s, const RenderShortcuts& x,
                                   RenderContext& ctx) {
  IBR_CHECK(ctx.gl());
  const auto t0 = Clock::now();
  const std::uint64_t loads = ctx.meshes.loads() + ctx.prunes.loads();
  const std::vector<const ItemTopology*> topologies =
      item_topologies(items, s, x.merge_planar, ctx);
  const bool prune = s.prune && s.mode == RenderMode::kTriangle && s.blend == BlendMode::kZBuffer;
  const Survivors survivors =
      prune && items.size() > 1 ? pruned_triangles(items, topologies, display, ctx) : Survivors{};
  const double ms_topology = ms_since(t0);
  const std::uint64_t cache_loads = ctx.meshes.loads() + ctx.prunes.loads() - loads;
  IBR_TRY(out, render_gl(items, topologies, survivors, display, s, x.cull_empty, ctx.lanes(),
                         *ctx.images, ctx.pool()));
  out.stats.ms_mesh += ms_topology;
  out.stats.cache_loads = cache_loads;
  for (const ItemTopology* t : topologies) {
    out.stats.triangles_built += t->triangles_built;
    out.stats.triangles_skin += t->triangles_skin;
    out.stats.quads_merged += t->quads_merged;
  }
  return out;
}

}  // namespace

// docs/design.md §6.1: warp every on-pixel of every item into the (supersampled) display and
// draw it (points, or its topology's triangles less what pruning leaves out), then fill the
// holes and filter down.
Result<RenderResult> render(RenderContext& ctx, const std::vector<DrawItem>& items,
                            const Camera& display_in, const RenderSettings& s,
                            const RenderShortcuts& x) {
  IBR_CHECK(check_settings(s));
  const Camera display = supersampled(display_in, s.supersample);
  RenderResult out;
  if (s.mode == RenderMode::kPoint) {
    IBR_CHECK(check_render_targets(display.width, display.height, s.aovs.ids()));
    out = render_points(items, display, s, *ctx.images, ctx.pool());
  } else {
    std::vector<DrawItem> copy;
    IBR_TRY(r, render_meshes(keyed(items, copy), display, s, x, ctx));
    out = std::move(r);
  }
  const auto t0 = Clock::now();
  // Holes are filled per sample, before the box filter, so every pixel's samples are all
  // covered: filled pixels end with alpha 1, supersampled or not.
  if (s.fill_holes != HoleFill::kNone) {
    const int reach =
        s.fill_holes == HoleFill::kAll
            ? std::max(display.width, display.height)
            : std::max(
                  1, int(std::lround(kFillNearFraction * std::max(display.width, display.height))));
    fill_holes(out.color, out.z, reach);
  }
  if (s.supersample > 1) downsample(s.supersample, out.color, out.z, out.ids);
  out.stats.ms_post = ms_since(t0);
  if (!s.aovs.z) {
    ctx.images->give(std::move(out.z));
    out.z = Image();
  }
  return out;
}

Result<RenderResult> render(RenderContext& ctx, const std::vector<DrawItem>& items,
                            const Camera& display, const RenderSettings& settings) {
  return render(ctx, items, display, settings, RenderShortcuts{});
}

}  // namespace ibr
