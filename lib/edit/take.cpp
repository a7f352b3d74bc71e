#include "edit/take.hpp"

#include <algorithm>
#include <memory>

#include "state/workspace.hpp"
#include "warp/warp.hpp"

namespace ibr {
namespace {

// The pixels of the components a take reads: the draw list's, or read here once (color and
// depth) when a selection's hits or a reference mask need them.
struct Pixels {
  std::vector<const ComponentData*> data;  // per state component; null: not read
  std::vector<std::unique_ptr<ComponentData>> owned;

  Pixels(const State& state, const DrawList& list) : data(state.components.size(), nullptr) {
    for (const DrawItem& it : list.items) data[it.component] = it.data;
  }
  Result<const ComponentData*> get(const State& state, const DrawList& list, std::size_t c) {
    if (data[c]) return data[c];
    auto loaded = load_component(component_info(list.scenes, state, c));
    if (!loaded) return fail_with(state.components[c].name, loaded.error());
    owned.push_back(std::make_unique<ComponentData>(std::move(*loaded)));
    return data[c] = owned.back().get();
  }
};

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

// The hits (with landing) that seed an object: those that land inside the selection `sel`
// (their display pixel's 3x3 neighbourhood selected: a hit on the outline may be the table
// round a plate) where the color of the reference pixel is the color the view shows there
// (`shown`, the view's size; within kCarryColorGap): a hit may be a surface the view does not
// show, the table just behind a plate's rim within the hit tolerance.
Result<std::vector<std::vector<Mask>>> shown_seeds(const State& state, const DrawList& list,
                                                   Pixels& px, const Hits& hits,
                                                   const Selection& sel, const Image& shown,
                                                   bool chroma_only = false) {
  std::vector<std::vector<Mask>> seeds = hits.masks;
  const int W = sel.width, H = sel.height;
  const auto inside = [&](std::uint32_t k) {
    const int x = int(k % W), y = int(k / W);
    for (int j = std::max(0, y - 1); j <= std::min(H - 1, y + 1); ++j) {
      for (int i = std::max(0, x - 1); i <= std::min(W - 1, x + 1); ++i) {
        if (!sel.selected[std::size_t(j) * W + i]) return false;
      }
    }
    return true;
  };
  for (std::size_t q = 0; q < seeds.size(); ++q) {
    for (std::size_t c = 0; c < seeds[q].size(); ++c) {
      Mask& seed = seeds[q][c];
      if (seed.empty()) continue;
      IBR_TRY(data, px.get(state, list, c));
      const std::vector<std::uint32_t>& at = hits.landing[q][c];
      for (std::size_t p = 0; p < seed.size(); ++p) {
        if (!seed[p] || !inside(at[p])) {
          seed[p] = 0;
          continue;
        }
        const float* a = data->color.pixels.data() + p * data->color.channels;
        const float* b = shown.pixels.data() + std::size_t(at[p]) * shown.channels;
        seed[p] = (chroma_only ? chroma_gap(a, b) : color_gap(a, b)) <= kCarryColorGap;
      }
    }
  }
  return seeds;
}

// a |= b, where b is not empty (a sized to it when empty).
void add_mask(Mask& a, const Mask& b) {
  if (a.empty()) a.assign(b.size(), 0);
  for (std::size_t p = 0; p < b.size(); ++p) a[p] = a[p] || b[p];
}

}  // namespace

Result<Taken> take(RenderContext& ctx, const State& state, const DrawList& list,
                   const TakeRequest& r) {
  Taken out;
  const Layer& layer = state.layers[state.active_layer];
  const std::size_t subs = layer.sublayers.size(), comps = state.components.size();
  Pixels px(state, list);
  std::vector<GuardView> guards;
  std::vector<std::vector<Mask>> seeds(subs, std::vector<Mask>(comps));  // as Hits::masks
  out.hits.masks.assign(subs, std::vector<Mask>(comps));
  if (r.selection) {
    Image zb = *r.zbuffer;
    if (r.removal) {
      IBR_TRY(z, removal_zbuffer(ctx, state, list, r.view->camera, *r.zbuffer, &out.removed_drawn));
      zb = std::move(z);
    }
    IBR_TRY(hits, classify_against(ctx.pool(), state, list, *r.view, *r.selection, r.tolerance, zb,
                                   r.whole, r.whole ? kWholeBehind : 0.0));
    if (r.whole) {
      if (r.shown) {
        IBR_TRY(s, shown_seeds(state, list, px, hits, *r.selection, *r.shown));
        seeds = std::move(s);
        // What lies just behind the surface the view shows and has its hue (the other face of a
        // chair's backrest, lit otherwise) seeds and is taken too.
        Hits back;
        back.masks = std::move(hits.behind), back.landing = hits.landing;
        IBR_TRY(b, shown_seeds(state, list, px, back, *r.selection, *r.shown, true));
        for (std::size_t q = 0; q < subs; ++q) {
          for (std::size_t c = 0; c < comps; ++c) {
            if (b[q][c].empty()) continue;
            add_mask(hits.masks[q][c], b[q][c]);
            add_mask(seeds[q][c], b[q][c]);
          }
        }
      } else {
        seeds = hits.masks;
      }
      guards.push_back({r.view->camera, std::move(zb), *r.selection});
    }
    hits.landing.clear();
    out.hits = std::move(hits);
  }
  for (const RefMask& m : r.ref_masks) {
    const ComponentRef& cr = state.components[m.component];
    if (m.component >= list.drawn.size() || !list.drawn[m.component])
      return fail("reference \"" + cr.name + "\" is disabled in the state: its mask takes nothing");
    for (std::size_t q = 0; q < subs; ++q) {
      const std::string& text = layer.sublayers[q].masks[m.component];
      if (text == "none") continue;
      Mask taken = *decode_mask(text, cr.width, cr.height);  // valid: checked on read
      for (std::size_t p = 0; p < taken.size(); ++p) taken[p] = taken[p] && m.mask[p];
      add_mask(out.hits.masks[q][m.component], taken);
      add_mask(seeds[q][m.component], taken);
    }
    if (!r.whole) continue;
    // With whole, the mask is also a selection in the reference's own view, its own depth the
    // z-buffer (what it shows): the other references' pixels that seed there (shown_seeds,
    // the reference's colors what it shows) seed and are taken too; a hit that is no seed is
    // left to the grow.
    const ComponentInfo& info = component_info(list.scenes, state, m.component);
    IBR_TRY(data, px.get(state, list, m.component));
    GuardView guard = reference_guard(info, data->disparity, m.mask);
    const DisplayView view{cr.name, info.camera};
    IBR_TRY(hits, classify_against(ctx.pool(), state, list, view, guard.selection, r.tolerance,
                                   guard.zbuffer, true));
    IBR_TRY(more, shown_seeds(state, list, px, hits, guard.selection, data->color));
    for (std::size_t q = 0; q < subs; ++q) {
      for (std::size_t c = 0; c < comps; ++c) {
        if (more[q][c].empty()) continue;
        add_mask(out.hits.masks[q][c], more[q][c]);
        add_mask(seeds[q][c], more[q][c]);
      }
    }
    guards.push_back(std::move(guard));
  }
  out.hits.count = 0;
  for (const auto& sub : out.hits.masks) {
    for (const Mask& m : sub)
      out.hits.count += std::uint64_t(std::count_if(m.begin(), m.end(), [](auto b) { return b; }));
  }
  if (r.whole && out.hits.count) {
    IBR_TRY(stats, grow_whole(ctx.pool(), state, list, guards, {r.tolerance, r.whole_limit}, seeds,
                              px.data, out.hits));
    out.grow = stats;
  }
  return out;
}

}  // namespace ibr
