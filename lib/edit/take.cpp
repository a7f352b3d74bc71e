#include "edit/take.hpp"

#include <algorithm>
#include <memory>

#include "core/parallel.hpp"
#include "scene/pack.hpp"
#include "state/paint.hpp"
#include "state/workspace.hpp"
#include "warp/warp.hpp"

namespace ibr {
namespace {

// The colors a component shows: its own with the state's paint over them (every layer's, on
// the pixels each sublayer has on); null when nothing of it is painted.
std::unique_ptr<Image> painted_colors(const State& state, std::size_t c, const Image& own) {
  std::unique_ptr<Image> out;
  const ComponentRef& cr = state.components[c];
  for (const Layer& layer : state.layers) {
    for (const Sublayer& sub : layer.sublayers) {
      const auto it = sub.paint.find(std::uint32_t(c));
      if (it == sub.paint.end()) continue;
      const Paint paint = *decode_paint(it->second, cr.width, cr.height);  // valid: read checked
      const Mask on = *decode_mask(sub.masks[c], cr.width, cr.height);
      if (!out) out = std::make_unique<Image>(own);
      for (std::size_t k = 0; k < on.size(); ++k) {
        if (!paint.painted[k] || !on[k]) continue;
        for (int ch = 0; ch < 3; ++ch) out->pixels[k * out->channels + ch] = paint.color[k][ch];
      }
    }
  }
  return out;
}

// The pixels of the components a take reads: the draw list's, or read here once (color and
// depth) when a selection's hits or a reference mask need them; and the colors they show.
struct Pixels {
  std::vector<const ComponentData*> data;  // per state component; null: not read
  std::vector<std::unique_ptr<ComponentData>> owned;
  std::vector<const Image*> colors;  // per component read: what it shows (painted_colors)
  std::vector<std::unique_ptr<Image>> painted;

  Pixels(const State& state, const DrawList& list)
      : data(state.components.size(), nullptr), colors(state.components.size(), nullptr) {
    for (const DrawItem& it : list.items) data[it.component] = it.data;
  }
  // The colors component c (read) shows.
  const Image& shows(const State& state, std::size_t c) {
    if (colors[c]) return *colors[c];
    auto p = painted_colors(state, c, data[c]->color);
    if (!p) return *(colors[c] = &data[c]->color);
    painted.push_back(std::move(p));
    return *(colors[c] = painted.back().get());
  }
  // shows() for every component read, so that tasks only read `colors`.
  void show_all(const State& state) {
    for (std::size_t c = 0; c < data.size(); ++c) {
      if (data[c]) shows(state, c);
    }
  }
  Result<const ComponentData*> get(const State& state, const DrawList& list, std::size_t c) {
    if (data[c]) return data[c];
    auto loaded = load_component(component_info(list.scenes, state, c));
    if (!loaded) return fail_with(state.components[c].name, loaded.error());
    owned.push_back(std::make_unique<ComponentData>(std::move(*loaded)));
    return data[c] = owned.back().get();
  }
  // Every component with a mask in `masks` ([sublayer][component]) read, in parallel; where
  // `read` (Hits::read) holds its disparity already, only its colors are read.
  Status get_all(const State& state, const DrawList& list,
                 const std::vector<std::vector<Mask>>& masks, std::vector<Image>& read,
                 ThreadPool& pool) {
    std::vector<std::size_t> wanted;
    for (std::size_t c = 0; c < data.size(); ++c) {
      bool any = false;
      for (const auto& sub : masks) any = any || !sub[c].empty();
      if (any && !data[c]) wanted.push_back(c);
    }
    std::vector<const ComponentInfo*> whole, color_only;
    std::vector<std::size_t> whole_c, color_only_c;
    for (std::size_t c : wanted) {
      const bool has = c < read.size() && read[c].width > 0;
      (has ? color_only : whole).push_back(&component_info(list.scenes, state, c));
      (has ? color_only_c : whole_c).push_back(c);
    }
    auto loaded = load_components(whole, pool.size(), false);
    for (std::size_t k = 0; k < whole.size(); ++k) {
      if (!loaded[k]) return fail_with(state.components[whole_c[k]].name, loaded[k].error());
      owned.push_back(std::make_unique<ComponentData>(std::move(*loaded[k])));
      data[whole_c[k]] = owned.back().get();
    }
    std::vector<Result<Image>> color(color_only.size());
    for_each_task(pool, color_only.size(),
                  [&](std::size_t k) { color[k] = load_component_color(*color_only[k]); });
    for (std::size_t k = 0; k < color_only.size(); ++k) {
      if (!color[k]) return fail_with(state.components[color_only_c[k]].name, color[k].error());
      auto d = std::make_unique<ComponentData>();
      d->color = std::move(*color[k]);
      d->disparity = std::move(read[color_only_c[k]]);
      owned.push_back(std::move(d));
      data[color_only_c[k]] = owned.back().get();
    }
    return {};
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

// The surfaces a selection holds: the view's pixels (`zb` its z, `shown` its colors) grouped
// into surfaces, 4-neighbours whose depths agree within the hit allowance and whose colors are
// within kGrowColorGap, and of them those with at least kHeldFraction of their pixels selected
// and not farther than kHeldDepthReach behind the largest of them (by mean depth). Per view
// pixel, 1 where held: the teapot a selection outlines is held; the wall and the table a loose
// outline grazes, and the wall seen through the teapot's handle, are not.
Mask held_surfaces(const Image& zb, const Image& shown, const Selection& sel, double tolerance,
                   const DepthUncertainty& noise) {
  const int W = zb.width, H = zb.height;
  const std::vector<float> allow = hit_allowance(zb, nullptr, tolerance, noise);
  std::vector<std::uint32_t> parent(std::size_t(W) * H);
  for (std::size_t p = 0; p < parent.size(); ++p) parent[p] = std::uint32_t(p);
  const auto root = [&](std::uint32_t p) {
    while (parent[p] != p) p = parent[p] = parent[parent[p]];
    return p;
  };
  const auto color = [&](std::size_t p) { return shown.pixels.data() + p * shown.channels; };
  const auto join = [&](std::size_t a, std::size_t b) {
    if (allow[a] < 0 || allow[b] < 0) return;
    if (std::abs(zb.pixels[a] - zb.pixels[b]) > std::max(allow[a], allow[b])) return;
    if (color_gap(color(a), color(b)) > kGrowColorGap) return;
    const std::uint32_t ra = root(std::uint32_t(a)), rb = root(std::uint32_t(b));
    if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
  };
  for (int j = 0; j < H; ++j) {
    for (int i = 0; i < W; ++i) {
      const std::size_t p = std::size_t(j) * W + i;
      if (i + 1 < W) join(p, p + 1);
      if (j + 1 < H) join(p, p + W);
    }
  }
  std::vector<std::uint32_t> total(parent.size(), 0), selected(parent.size(), 0);
  std::vector<double> depth(parent.size(), 0.0);  // per surface, the sum of its z
  for (std::size_t p = 0; p < parent.size(); ++p) {
    const std::uint32_t r = root(std::uint32_t(p));
    ++total[r], selected[r] += sel.selected[p] != 0, depth[r] += allow[p] < 0 ? 0 : zb.pixels[p];
  }
  const auto is_held = [&](std::uint32_t r) {
    return allow[r] >= 0 && selected[r] && selected[r] >= kHeldFraction * total[r];
  };
  // The largest held surface's mean depth: held surfaces much farther (the wall seen between a
  // teapot's lid and handle) are background the outline holds, not the object.
  std::uint32_t largest = 0;
  for (std::uint32_t r = 0; r < parent.size(); ++r) {
    if (parent[r] == r && is_held(r) && selected[r] > selected[largest]) largest = r;
  }
  const double far =
      (1 + kHeldDepthReach) * depth[largest] / std::max<std::uint32_t>(total[largest], 1);
  Mask held(parent.size(), 0);
  std::size_t count = 0, selection = 0;
  for (std::size_t p = 0; p < parent.size(); ++p) {
    const std::uint32_t r = root(std::uint32_t(p));
    held[p] = sel.selected[p] && is_held(r) && depth[r] / total[r] <= far && zb.pixels[p] <= far;
    count += held[p], selection += sel.selected[p] != 0;
  }
  // Surfaces that hold less than half the selection: the object runs into its support in the
  // view's colors (a dark cup's foot on a dark table); the selection itself is the object.
  if (2 * count < selection) {
    for (std::size_t p = 0; p < parent.size(); ++p) held[p] = sel.selected[p] != 0;
  }
  return held;
}

// The hits (with landing) that seed an object: those that land inside the selection `sel`
// (their display pixel's 3x3 neighbourhood selected: a hit on the outline may be the table
// round a plate) on a surface it holds (`held`), where the color of the reference pixel is the
// color the view shows there (`shown`, the view's size; within kCarryColorGap): a hit may be a
// surface the view does not show, the table just behind a plate's rim within the tolerance.
Result<std::vector<std::vector<Mask>>> shown_seeds(ThreadPool& pool, const State& state,
                                                   const DrawList& list, Pixels& px,
                                                   const Hits& hits, const Selection& sel,
                                                   const Mask& held, const Image& shown,
                                                   bool chroma_only = false) {
  std::vector<std::vector<Mask>> seeds = hits.masks;
  const int W = sel.width, H = sel.height;
  const auto inside = [&](std::uint32_t k) {
    if (!held[k]) return false;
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
      if (!seeds[q][c].empty()) IBR_CHECK(px.get(state, list, c));  // read: get_all
    }
    px.show_all(state);
    // Per component, in parallel: each task writes its own mask.
    for_each_task(pool, seeds[q].size(), [&](std::size_t c) {
      Mask& seed = seeds[q][c];
      if (seed.empty()) return;
      const Image& color = *px.colors[c];
      const std::vector<std::uint32_t>& at = hits.landing[q][c];
      for (std::size_t p = 0; p < seed.size(); ++p) {
        if (!seed[p] || !inside(at[p])) {
          seed[p] = 0;
          continue;
        }
        const float* a = color.pixels.data() + p * color.channels;
        const float* b = shown.pixels.data() + std::size_t(at[p]) * shown.channels;
        seed[p] = (chroma_only ? chroma_gap(a, b) : color_gap(a, b)) <= kCarryColorGap;
      }
    });
  }
  return seeds;
}

// Drops the hits (with landing, their components in `px`) whose hue is not the one the view
// shows where they land (chroma_gap above kCarryColorGap). On captured depth the table just
// behind a plate's rim lies within the noise of the plate's depth, and only its hue tells it
// from the plate (tests/unit/test_cut_captured.cpp: at 0.8% noise the cut took 0.56% of its
// pixels from the table, 0 with this test; exact depth is classified by depth alone).
void drop_other_hues(ThreadPool& pool, const State& state, Pixels& px, Hits& hits,
                     const Image& shown) {
  px.show_all(state);
  for (std::size_t q = 0; q < hits.masks.size(); ++q) {
    for_each_task(pool, hits.masks[q].size(), [&](std::size_t c) {
      Mask& hit = hits.masks[q][c];
      if (hit.empty()) return;
      const Image& color = *px.colors[c];
      const std::vector<std::uint32_t>& at = hits.landing[q][c];
      for (std::size_t p = 0; p < hit.size(); ++p) {
        if (!hit[p]) continue;
        const float* a = color.pixels.data() + p * color.channels;
        const float* b = shown.pixels.data() + std::size_t(at[p]) * shown.channels;
        hit[p] = chroma_gap(a, b) <= kCarryColorGap;
      }
    });
  }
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
    // On captured depth a hit must also have the hue the view shows (drop_other_hues).
    const bool hue = r.removal && r.shown && !widest_uncertainty(list).exact();
    const bool landing = r.whole || hue;
    IBR_TRY(hits, classify_against(ctx.pool(), state, list, *r.view, *r.selection, r.tolerance, zb,
                                   landing, r.whole ? kWholeBehind : 0.0, landing));
    if (hue) {
      IBR_CHECK(px.get_all(state, list, hits.masks, hits.read, ctx.pool()));
      drop_other_hues(ctx.pool(), state, px, hits, *r.shown);
    }
    if (r.whole) {
      IBR_CHECK(px.get_all(state, list, hits.masks, hits.read, ctx.pool()));
      IBR_CHECK(px.get_all(state, list, hits.behind, hits.read, ctx.pool()));
      if (r.shown) {
        const Mask held =
            held_surfaces(zb, *r.shown, *r.selection, r.tolerance, widest_uncertainty(list));
        IBR_TRY(s, shown_seeds(ctx.pool(), state, list, px, hits, *r.selection, held, *r.shown));
        seeds = std::move(s);
        // What lies just behind the surface the view shows and has its hue (the other face of a
        // chair's backrest, lit otherwise) seeds and is taken too.
        Hits back;
        back.masks = std::move(hits.behind), back.landing = hits.landing;
        IBR_TRY(b,
                shown_seeds(ctx.pool(), state, list, px, back, *r.selection, held, *r.shown, true));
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
    IBR_CHECK(px.get_all(state, list, hits.masks, hits.read, ctx.pool()));
    const Mask held =
        held_surfaces(guard.zbuffer, data->color, guard.selection, r.tolerance, info.uncertainty);
    IBR_TRY(more,
            shown_seeds(ctx.pool(), state, list, px, hits, guard.selection, held, data->color));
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
    px.show_all(state);
    IBR_TRY(stats, grow_whole(ctx.pool(), state, list, guards, {r.tolerance, r.whole_limit}, seeds,
                              px.data, px.colors, out.hits));
    out.grow = stats;
  }
  return out;
}

}  // namespace ibr
