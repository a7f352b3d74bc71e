#include "edit/classify.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/parallel.hpp"
#include "edit/reach.hpp"
#include "pipeline/scene_render.hpp"
#include "scene/pack.hpp"
#include "state/surface.hpp"
#include "state/workspace.hpp"
#include "warp/warp.hpp"

namespace ibr {

RenderSettings classify_settings(const State& state) {
  RenderSettings rs;
  // The state's mode; line mode is a wireframe, not surfaces: classify against triangles.
  rs.mode = state.render.mode == RenderMode::kPoint ? RenderMode::kPoint : RenderMode::kTriangle;
  rs.skin_threshold = state.render.skin_threshold;
  rs.aovs.z = true;
  // Every reference's own surface decides what is seen under a selection (render/prune.hpp
  // changes which reference's sample of a surface wins a pixel; edits keep them all).
  rs.prune = false;
  return rs;
}

Result<RenderResult> render_view(RenderContext& ctx, const State& state, const DrawList& list,
                                 const Camera& display) {
  return render(ctx, list.items, display, classify_settings(state));
}

std::vector<float> hit_allowance(const Image& zb, const Selection* sel, double tolerance,
                                 const DepthUncertainty& noise) {
  const int W = zb.width, H = zb.height;
  std::vector<float> allow(std::size_t(W) * H, -1.f);
  for (int j = 0; j < H; ++j) {
    for (int i = 0; i < W; ++i) {
      const float z = zb.at(i, j);
      // Where the view shows the sky (core/conventions.hpp) nothing is hit: it is no surface.
      if (!(z > 0) || z >= kSkyZ || (sel && !sel->selected[std::size_t(j) * W + i])) continue;
      // Per axis, the smaller of the two one-sided z steps: on a grazing surface both are
      // the surface's step; at a silhouette one of them is the jump to the background, which
      // would let the background behind the outline pass (a one-pixel ghost in other views).
      float slope = 0;
      const int di[2] = {1, 0}, dj[2] = {0, 1};
      for (int k = 0; k < 2; ++k) {
        float step = std::numeric_limits<float>::infinity();
        for (int sign : {1, -1}) {
          const int x = i + sign * di[k], y = j + sign * dj[k];
          if (x < 0 || x >= W || y < 0 || y >= H || !(zb.at(x, y) > 0)) continue;
          step = std::min(step, std::abs(zb.at(x, y) - z));
        }
        if (std::isfinite(step)) slope = std::max(slope, step);
      }
      const double sigma = noise.exact() ? 0.0 : noise.sigma(z) + noise.step / std::sqrt(12.0);
      const double surface_slope = std::max(0.0, slope - 2 * std::sqrt(2.0) * sigma);
      allow[std::size_t(j) * W + i] = float(tolerance * z + surface_slope);
    }
  }
  return allow;
}

DepthUncertainty widest_uncertainty(const DrawList& list) {
  DepthUncertainty widest;
  for (const DrawItem& item : list.items) {
    const DepthUncertainty& u = item.info->uncertainty;
    widest = {std::max(widest.a, u.a), std::max(widest.b, u.b), std::max(widest.c, u.c),
              std::max(widest.step, u.step)};
  }
  return widest;
}

Result<Hits> classify(RenderContext& ctx, const State& state, const DrawList& list,
                      const DisplayView& view, const Selection& sel, double tolerance) {
  if (sel.width != view.camera.width || sel.height != view.camera.height) {
    return fail("selection size differs from the display view");
  }
  IBR_TRY(r, render(ctx, list.items, view.camera, classify_settings(state)));
  IBR_TRY(hits, classify_against(ctx.pool(), state, list, view, sel, tolerance, r.z, false));
  hits.render = r.stats;
  return hits;
}

namespace {

// The components to classify (state indices, ascending): on in some sublayer of `layer` and
// drawn by the state (not disabled), whatever the render's reference selection chose.
std::vector<std::size_t> components_to_classify(const State& state, const Layer& layer,
                                                const DrawList& list) {
  std::vector<std::size_t> comps;
  for (std::size_t c = 0; c < state.components.size(); ++c) {
    bool on = false;
    for (const Sublayer& sub : layer.sublayers) on = on || sub.masks[c] != "none";
    if (on && c < list.drawn.size() && list.drawn[c]) comps.push_back(c);
  }
  return comps;
}

// What every component is classified against: the display, its z-buffer `zb` (display z per
// pixel), allowed_depth's `allow` and their selection_window; with `landing`, where hits land.
struct HitTest {
  const Camera& display;
  const Image& zb;
  const std::vector<float>& allow;
  const SelectionWindow& window;
  bool landing;
  double behind;   // classify_against's
  bool keep_read;  // classify_against's
};

// One component's task result (classify_against), merged in component order.
struct ComponentHits {
  Status status;
  std::vector<Mask> masks;                     // per sublayer; empty: no hit
  std::vector<Mask> behind;                    // per sublayer, as Hits::behind
  Image read;                                  // as Hits::read
  std::vector<std::vector<std::uint32_t>> at;  // with landing: per sublayer, as Hits::landing
  std::uint64_t count = 0, tested = 0, tiles = 0, tiles_reached = 0;
  bool reached = false;
};

// A component's pixels: the draw list's disparity, or what is read here (open, read_tiles).
// `disparity` may point into the struct: it is neither copied nor moved.
struct ComponentPixels {
  Image own;
  ComponentData parts;
  DepthProxy proxy;
  const Image* disparity = nullptr;

  // From the draw list's `data` (null: the display does not draw the component) the
  // disparity and its proxy, or the proxy alone (packed; disparity stays null until read_tiles).
  Status open(const ComponentInfo& info, const std::string& name, const ComponentData* data) {
    // Components the display does not draw: their depth only. Packed: the proxy first, then only
    // the tiles that may reach the window; unpacked: the depth file whole.
    disparity = data ? &data->disparity : nullptr;
    if (!disparity && info.packed()) {
      auto p = load_proxy(info);
      if (!p) return fail_with(name, p.error());
      proxy = std::move(*p);
    } else if (!disparity) {
      auto depth = read_depth_file(info.depth_path, info.depth_channel);
      if (!depth) return fail_with(name, depth.error());
      if (depth->width != info.camera.width || depth->height != info.camera.height) {
        return fail(info.depth_path.string() + ": depth size differs from the color image's");
      }
      own = disparity_map(info.camera, *depth, info.depth_kind, info.depth_scale, info.depth_max);
      disparity = &own;
    }
    if (disparity) proxy = make_proxy(*disparity);
    return {};
  }
  // Without a disparity yet: the `wanted` tiles of the packed component's.
  Status read_tiles(const ComponentInfo& info, const std::string& name, const TileSet& wanted) {
    if (disparity) return {};
    auto loaded = load_component_parts(info, {false, &wanted});
    if (!loaded) return fail_with(name, loaded.error());
    parts = std::move(*loaded);
    disparity = &parts.disparity;
    return {};
  }
};

// The hits of component c (camera `info`) in sublayer q of `layer`, on the tiles `tiles` (of
// `proxy`) of its disparity `disparity`: o.masks[q] (and o.at[q], with landing) where any,
// counted in `o`.
Status sublayer_hits(const HitTest& t, const Layer& layer, std::size_t q, std::size_t c,
                     const ComponentInfo& info, const Image& disparity, const DepthProxy& proxy,
                     const TileSet& tiles, ComponentHits& o) {
  const Sublayer& sub = layer.sublayers[q];
  const glm::dmat4 A = warp_matrix(info.camera, sub.world_from_object, t.display);
  if (std::find(tiles.begin(), tiles.end(), 1) == tiles.end()) return {};
  IBR_TRY(mask, decode_mask(sub.masks[c], info.camera.width, info.camera.height));
  const int W = t.display.width, H = t.display.height;
  const bool landing = t.landing;
  Mask hit(mask.size(), 0), behind(t.behind > 0 ? mask.size() : 0, 0);
  std::vector<std::uint32_t> at(landing ? mask.size() : 0, ~0u);
  std::uint64_t n = 0, nb = 0;
  const int w = disparity.width, h = disparity.height;
  // A pixel on in the mask (not the sky) is tested: it hits where it lands within the allowed
  // depth difference of its display pixel.
  const auto test_pixel = [&](int i, int j, double x, double y, double disp) {
    const std::size_t p = std::size_t(j) * w + i;
    if (!mask[p] || is_sky(float(disp))) return;  // the sky is no surface
    ++o.tested;
    if (!(x >= 0 && x < W && y >= 0 && y < H)) return;
    const std::size_t kk = std::size_t(int(y)) * W + std::size_t(int(x));
    const float a = t.allow[kk];
    if (a < 0) return;
    const double dz = 1.0 / disp - t.zb.pixels[kk];
    if (std::abs(dz) > a) {
      if (dz > 0 && dz <= t.behind * t.zb.pixels[kk])
        behind[p] = 1, at[p] = std::uint32_t(kk), ++nb;
      return;
    }
    hit[p] = 1, ++n;
    if (landing) at[p] = std::uint32_t(kk);
  };
  for (int tj = 0; tj < proxy.tiles_y(); ++tj) {
    for (int ti = 0; ti < proxy.tiles_x(); ++ti) {
      if (!tiles[std::size_t(tj) * proxy.tiles_x() + ti]) continue;
      for_each_warped_pixel(A, disparity, ti * kBoundsTile, std::min(w, (ti + 1) * kBoundsTile),
                            tj * kBoundsTile, std::min(h, (tj + 1) * kBoundsTile), test_pixel);
    }
  }
  if (n) o.masks[q] = std::move(hit);
  if (nb) o.behind[q] = std::move(behind);
  if (landing && (n || nb)) o.at[q] = std::move(at);
  o.count += n;
  return {};
}

// One task of classify_against: component c's pixels (the draw list's, or its depth read
// here), then every sublayer's hits, into `o`.
Status classify_component(const State& state, const DrawList& list, const HitTest& t, std::size_t c,
                          ComponentHits& o) {
  const Layer& layer = state.layers[state.active_layer];
  o.masks.resize(layer.sublayers.size());
  o.behind.resize(layer.sublayers.size());
  if (t.landing) o.at.resize(layer.sublayers.size());
  const ComponentInfo& info = component_info(list.scenes, state, c);
  const ComponentData* data = nullptr;
  for (const DrawItem& it : list.items) {
    if (it.component == c) data = it.data;
  }
  ComponentPixels px;
  IBR_CHECK(px.open(info, state.components[c].name, data));
  const DepthProxy& proxy = px.proxy;
  // Per sublayer, the tiles that may reach the window. A sublayer's pixels with a surface of
  // their own (state/surface.hpp: a fill) draw at its disparity, whatever the reference's
  // (read here, or the draw list's data of another item): classified at it too, on every tile
  // that holds one (the proxy bounds the reference's depth there, not the surface's).
  const int w = info.camera.width;
  std::vector<TileSet> reach(layer.sublayers.size());
  std::vector<Surface> made(layer.sublayers.size());
  TileSet wanted(std::size_t(proxy.tiles_x()) * proxy.tiles_y(), 0);
  for (std::size_t q = 0; q < layer.sublayers.size(); ++q) {
    const Sublayer& sub = layer.sublayers[q];
    if (sub.masks[c] == "none") continue;
    const glm::dmat4 A = warp_matrix(info.camera, sub.world_from_object, t.display);
    reach[q] = reachable_tiles(proxy, A, t.window, &o.tiles_reached);
    made[q] = *surface_of(sub, c, w, info.camera.height);  // checked on read
    for (std::size_t p = 0; p < made[q].on.size(); ++p) {
      if (made[q].on[p])
        reach[q][std::size_t(int(p / w) / kBoundsTile) * proxy.tiles_x() +
                 int(p % w) / kBoundsTile] = 1;
    }
    o.tiles += reach[q].size();
    for (std::size_t k = 0; k < wanted.size(); ++k) wanted[k] |= reach[q][k];
  }
  if (std::find(wanted.begin(), wanted.end(), 1) == wanted.end()) return {};
  o.reached = true;
  IBR_CHECK(px.read_tiles(info, state.components[c].name, wanted));
  for (std::size_t q = 0; q < layer.sublayers.size(); ++q) {
    if (layer.sublayers[q].masks[c] == "none") continue;
    if (made[q].on.empty()) {
      IBR_CHECK(sublayer_hits(t, layer, q, c, info, *px.disparity, proxy, reach[q], o));
      continue;
    }
    Image surfaced = *px.disparity;
    for (std::size_t p = 0; p < surfaced.pixels.size(); ++p)
      surfaced.pixels[p] = drawn_disparity(made[q], p, surfaced.pixels[p]);
    IBR_CHECK(sublayer_hits(t, layer, q, c, info, surfaced, proxy, reach[q], o));
  }
  if (t.keep_read && px.disparity == &px.own) o.read = std::move(px.own);
  return {};
}

// The tasks' results `outs` (of components `comps`) as Hits, in component order; the first
// failed task's error.
Result<Hits> merge_hits(const State& state, const Layer& layer,
                        const std::vector<std::size_t>& comps, std::vector<ComponentHits>& outs,
                        bool landing) {
  Hits hits;
  hits.masks.assign(layer.sublayers.size(), std::vector<Mask>(state.components.size()));
  hits.behind = hits.masks;
  hits.read.resize(state.components.size());
  if (landing)
    hits.landing.assign(layer.sublayers.size(),
                        std::vector<std::vector<std::uint32_t>>(state.components.size()));
  for (std::size_t k = 0; k < comps.size(); ++k) {
    ComponentHits& o = outs[k];
    if (!o.status) return std::unexpected(o.status.error());
    for (std::size_t q = 0; q < layer.sublayers.size(); ++q) {
      hits.masks[q][comps[k]] = std::move(o.masks[q]);
      hits.behind[q][comps[k]] = std::move(o.behind[q]);
      hits.read[comps[k]] = std::move(o.read);
      if (landing) hits.landing[q][comps[k]] = std::move(o.at[q]);
    }
    hits.count += o.count;
    hits.pixels_tested += o.tested;
    hits.references_tested += 1;
    hits.references_reached += o.reached;
    hits.tiles += o.tiles;
    hits.tiles_reached += o.tiles_reached;
  }
  return hits;
}

}  // namespace

Result<Hits> classify_against(ThreadPool& pool, const State& state, const DrawList& list,
                              const DisplayView& view, const Selection& sel, double tolerance,
                              const Image& zb, bool landing, double behind, bool keep_read) {
  const Camera& display = view.camera;
  if (behind > 0 && !landing) return fail("classify_against: behind needs landing");
  if (sel.width != display.width || sel.height != display.height) {
    return fail("selection size differs from the display view");
  }
  const int W = display.width, H = display.height;
  if (zb.width != W || zb.height != H) return fail("z-buffer size differs from the display view");
  // Allowed depth difference per display pixel.
  const std::vector<float> allow = hit_allowance(zb, &sel, tolerance, widest_uncertainty(list));
  std::vector<float> reach = allow;  // the depth range the tiles are tested for
  for (std::size_t k = 0; k < reach.size(); ++k) {
    if (reach[k] >= 0) reach[k] = std::max(reach[k], float(behind * zb.pixels[k]));
  }
  const SelectionWindow window = selection_window(zb, reach);
  const Layer& layer = state.layers[state.active_layer];
  const std::vector<std::size_t> comps = components_to_classify(state, layer, list);
  // One task per component: its pixels (the draw list's, or its depth read here), then every
  // sublayer's hits. Results are merged in component order: the same whatever the threads.
  const HitTest test{display, zb, allow, window, landing, behind, keep_read};
  std::vector<ComponentHits> outs(comps.size());
  for_each_task(pool, comps.size(), [&](std::size_t k) {
    outs[k].status = classify_component(state, list, test, comps[k], outs[k]);
  });
  return merge_hits(state, layer, comps, outs, landing);
}

Result<Hits> classify_view(RenderContext& ctx, std::span<const Scene> scenes, const State& state,
                           const DisplayView& view, const Selection& selection, double tolerance) {
  const DrawSelection select{view.camera, {}};
  IBR_TRY(list, load_draw_list(ctx.pool(), scenes, state, {}, &select));
  return classify(ctx, state, list, view, selection, tolerance);
}

}  // namespace ibr
