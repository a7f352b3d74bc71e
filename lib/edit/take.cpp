#include "edit/take.hpp"

#include <algorithm>

#include "state/workspace.hpp"
#include "warp/warp.hpp"

namespace ibr {
namespace {

// The reference's own view of its pixels as a guard: its camera, its z (0: no data; the sky
// at kSkyZ) and the mask.
GuardView reference_guard(const ComponentInfo& info, const Image& disparity, const Mask& mask) {
  GuardView g{info.camera,
              Image(info.camera.width, info.camera.height, 1, 0.f),
              {info.camera.width, info.camera.height, mask}};
  for (std::size_t p = 0; p < disparity.pixels.size(); ++p) {
    const float d = disparity.pixels[p];
    g.zbuffer.pixels[p] = is_sky(d) ? float(kSkyZ) : d > 0 ? 1.f / d : 0.f;
  }
  return g;
}

// The hits that seed an object: those where the color of the reference pixel is the color the
// view shows where it lands (`shown`; null: every hit).
std::vector<std::vector<Mask>> shown_seeds(const DrawList& list, const Hits& hits,
                                           const Image* shown) {
  std::vector<std::vector<Mask>> seeds = hits.masks;
  for (std::size_t q = 0; q < seeds.size(); ++q) {
    for (std::size_t c = 0; c < seeds[q].size(); ++c) {
      Mask& seed = seeds[q][c];
      if (seed.empty()) continue;
      const ComponentData* data = nullptr;
      for (const DrawItem& it : list.items) data = it.component == c ? it.data : data;
      const std::vector<std::uint32_t>& at = hits.landing[q][c];
      for (std::size_t p = 0; p < seed.size(); ++p) {
        if (!seed[p]) continue;
        // A reference the view does not draw: its colors are not at hand.
        if (!shown || !data) continue;
        const float* a = data->color.pixels.data() + p * data->color.channels;
        const float* b = shown->pixels.data() + std::size_t(at[p]) * shown->channels;
        seed[p] = color_gap(a, b) <= kCarryColorGap;
      }
    }
  }
  return seeds;
}

}  // namespace

Result<Taken> take(RenderContext& ctx, const State& state, const DrawList& list,
                   const TakeRequest& r) {
  Taken out;
  const Layer& layer = state.layers[state.active_layer];
  std::vector<GuardView> guards;
  std::vector<std::vector<Mask>> seeds;  // [sublayer][component], as Hits::masks
  if (r.selection) {
    Image zb = *r.zbuffer;
    if (r.removal) {
      IBR_TRY(z, removal_zbuffer(ctx, state, list, r.view->camera, *r.zbuffer, &out.removed_drawn));
      zb = std::move(z);
    }
    IBR_TRY(hits, classify_against(ctx.pool(), state, list, *r.view, *r.selection, r.tolerance, zb,
                                   r.whole));
    out.hits = std::move(hits);
    if (r.whole) {
      seeds = shown_seeds(list, out.hits, r.shown);
      guards.push_back({r.view->camera, std::move(zb), *r.selection});
    }
    out.hits.landing.clear();
  } else {
    out.hits.masks.assign(layer.sublayers.size(), std::vector<Mask>(state.components.size()));
  }
  if (seeds.empty())
    seeds.assign(layer.sublayers.size(), std::vector<Mask>(state.components.size()));
  for (const RefMask& m : r.ref_masks) {
    const ComponentRef& cr = state.components[m.component];
    if (m.component >= list.drawn.size() || !list.drawn[m.component])
      return fail("reference \"" + cr.name + "\" is disabled in the state: its mask takes nothing");
    for (std::size_t q = 0; q < layer.sublayers.size(); ++q) {
      const std::string& text = layer.sublayers[q].masks[m.component];
      if (text == "none") continue;
      const Mask on = *decode_mask(text, cr.width, cr.height);  // valid: checked on read
      Mask& hit = out.hits.masks[q][m.component];
      Mask& seed = seeds[q][m.component];
      if (hit.empty()) hit.assign(on.size(), 0);
      if (seed.empty()) seed.assign(on.size(), 0);
      for (std::size_t p = 0; p < on.size(); ++p) {
        const bool take = on[p] && m.mask[p];
        hit[p] = hit[p] || take, seed[p] = seed[p] || take;
      }
    }
    if (!r.whole) continue;
    // With whole, the mask is also a selection in the reference's own view, its own depth the
    // z-buffer (what it shows): the other references' pixels that land in it, where their
    // color is the reference's own there, seed too (and only those are taken: a hit that is no
    // seed would stop the grow there; the grow takes it if it belongs).
    const ComponentInfo& info = component_info(list.scenes, state, m.component);
    const ComponentData* data = nullptr;
    for (const DrawItem& it : list.items) data = it.component == m.component ? it.data : data;
    ComponentData own;
    if (!data) {
      IBR_TRY(loaded, load_component(info));
      own = std::move(loaded);
      data = &own;
    }
    GuardView guard = reference_guard(info, data->disparity, m.mask);
    const DisplayView view{cr.name, info.camera};
    IBR_TRY(hits, classify_against(ctx.pool(), state, list, view, guard.selection, r.tolerance,
                                   guard.zbuffer, true));
    const auto more = shown_seeds(list, hits, &data->color);
    for (std::size_t q = 0; q < hits.masks.size(); ++q) {
      for (std::size_t c = 0; c < hits.masks[q].size(); ++c) {
        const Mask& h = hits.masks[q][c];
        if (h.empty()) continue;
        Mask& into = out.hits.masks[q][c];
        Mask& seed = seeds[q][c];
        if (into.empty()) into.assign(h.size(), 0);
        if (seed.empty()) seed.assign(h.size(), 0);
        for (std::size_t p = 0; p < h.size(); ++p) {
          into[p] = into[p] || more[q][c][p], seed[p] = seed[p] || more[q][c][p];
        }
      }
    }
    guards.push_back(std::move(guard));
  }
  out.hits.count = 0;
  for (std::size_t q = 0; q < out.hits.masks.size(); ++q) {
    for (std::size_t c = 0; c < out.hits.masks[q].size(); ++c) {
      const Mask& m = out.hits.masks[q][c];
      out.hits.count += std::uint64_t(std::count_if(m.begin(), m.end(), [](auto b) { return b; }));
    }
  }
  if (r.whole && out.hits.count) {
    IBR_TRY(stats, grow_whole(ctx.pool(), state, list, guards, {r.tolerance, r.whole_limit}, seeds,
                              out.hits));
    out.grow = stats;
  }
  return out;
}

}  // namespace ibr
