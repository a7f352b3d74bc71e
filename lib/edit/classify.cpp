#include "edit/classify.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/parallel.hpp"
#include "edit/reach.hpp"
#include "pipeline/scene_render.hpp"
#include "scene/pack.hpp"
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

Result<RenderResult> render_view(const State& state, const DrawList& list, const Camera& display) {
  const RenderSettings rs = classify_settings(state);
  std::unique_ptr<gl::Context> context;
  if (rs.mode != RenderMode::kPoint) {
    IBR_TRY(c, gl::create_context());
    context = std::move(c);
  }
  return render(list.items, display, rs, context.get());
}

Result<Hits> classify(const State& state, const DrawList& list, const DisplayView& view,
                      const Selection& sel, double tolerance, gl::Context* context) {
  if (sel.width != view.camera.width || sel.height != view.camera.height) {
    return fail("selection size differs from the display view");
  }
  IBR_TRY(r, render(list.items, view.camera, classify_settings(state), context));
  IBR_TRY(hits, classify_against(state, list, view, sel, tolerance, r.z, false));
  hits.render = r.stats;
  return hits;
}

Result<Hits> classify_against(const State& state, const DrawList& list, const DisplayView& view,
                              const Selection& sel, double tolerance, const Image& zb,
                              bool landing) {
  const Camera& display = view.camera;
  if (sel.width != display.width || sel.height != display.height) {
    return fail("selection size differs from the display view");
  }
  const int W = display.width, H = display.height;
  if (zb.width != W || zb.height != H) return fail("z-buffer size differs from the display view");
  // Allowed depth difference per display pixel.
  std::vector<float> allow(std::size_t(W) * H, -1.f);
  for (int j = 0; j < H; ++j) {
    for (int i = 0; i < W; ++i) {
      const float z = zb.at(i, j);
      // Where the view shows the sky (core/conventions.hpp) nothing is hit: it is no surface.
      if (!(z > 0) || z >= kSkyZ || !sel.selected[std::size_t(j) * W + i]) continue;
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
      allow[std::size_t(j) * W + i] = float(tolerance) * z + slope;
    }
  }
  const SelectionWindow window = selection_window(zb, allow);
  const Layer& layer = state.layers[state.active_layer];
  // The components to classify: on in some sublayer of the active layer and drawn by the state
  // (not disabled), whatever the render's reference selection chose.
  std::vector<std::size_t> comps;
  for (std::size_t c = 0; c < state.components.size(); ++c) {
    bool on = false;
    for (const Sublayer& sub : layer.sublayers) on = on || sub.masks[c] != "none";
    if (on && c < list.drawn.size() && list.drawn[c]) comps.push_back(c);
  }
  // One task per component: its pixels (the draw list's, or its depth read here), then every
  // sublayer's hits. Results are merged in component order: the same whatever the threads.
  struct Out {
    Status status;
    std::vector<Mask> masks;  // per sublayer; empty: no hit
    std::vector<std::vector<std::uint32_t>> at;
    std::uint64_t count = 0, tested = 0, tiles = 0, tiles_reached = 0;
    bool reached = false;
  };
  std::vector<Out> outs(comps.size());
  for_each_task(comps.size(), 0, [&](std::size_t k) {
    const std::size_t c = comps[k];
    Out& o = outs[k];
    o.masks.resize(layer.sublayers.size());
    if (landing) o.at.resize(layer.sublayers.size());
    const ComponentInfo& info = component_info(list.scenes, state, c);
    const ComponentData* data = nullptr;
    for (const DrawItem& it : list.items) {
      if (it.component == c) data = it.data;
    }
    // Components the display does not draw: their depth only. Packed: the proxy first, then only
    // the tiles that may reach the window; unpacked: the depth file whole.
    Image own;
    const Image* disparity = data ? &data->disparity : nullptr;
    DepthProxy proxy;
    if (!disparity && info.packed()) {
      auto p = load_proxy(info);
      if (!p) {
        o.status = fail_with(state.components[c].name, p.error());
        return;
      }
      proxy = std::move(*p);
    } else if (!disparity) {
      auto depth = read_depth_file(info.depth_path, info.depth_channel);
      if (!depth) {
        o.status = fail_with(state.components[c].name, depth.error());
        return;
      }
      if (depth->width != info.camera.width || depth->height != info.camera.height) {
        o.status = fail(info.depth_path.string() + ": depth size differs from the color image's");
        return;
      }
      own = disparity_map(info.camera, *depth, info.depth_kind, info.depth_scale, info.depth_max);
      disparity = &own;
    }
    if (disparity) proxy = make_proxy(*disparity);
    // Per sublayer, the tiles that may reach the window.
    std::vector<TileSet> reach(layer.sublayers.size());
    TileSet wanted(std::size_t(proxy.tiles_x()) * proxy.tiles_y(), 0);
    for (std::size_t q = 0; q < layer.sublayers.size(); ++q) {
      if (layer.sublayers[q].masks[c] == "none") continue;
      const glm::dmat4 A = warp_matrix(info.camera, layer.sublayers[q].world_from_object, display);
      reach[q] = reachable_tiles(proxy, A, window, &o.tiles_reached);
      o.tiles += reach[q].size();
      for (std::size_t t = 0; t < wanted.size(); ++t) wanted[t] |= reach[q][t];
    }
    if (std::find(wanted.begin(), wanted.end(), 1) == wanted.end()) return;
    o.reached = true;
    ComponentData parts;
    if (!disparity) {
      auto loaded = load_component_parts(info, {false, &wanted});
      if (!loaded) {
        o.status = fail_with(state.components[c].name, loaded.error());
        return;
      }
      parts = std::move(*loaded);
      disparity = &parts.disparity;
    }
    for (std::size_t q = 0; q < layer.sublayers.size(); ++q) {
      const Sublayer& sub = layer.sublayers[q];
      if (sub.masks[c] == "none") continue;
      const glm::dmat4 A = warp_matrix(info.camera, sub.world_from_object, display);
      const TileSet& tiles = reach[q];
      if (std::find(tiles.begin(), tiles.end(), 1) == tiles.end()) continue;
      auto mask = decode_mask(sub.masks[c], info.camera.width, info.camera.height);
      if (!mask) {
        o.status = std::unexpected(mask.error());
        return;
      }
      Mask hit(mask->size(), 0);
      std::vector<std::uint32_t> at(landing ? mask->size() : 0, ~0u);
      std::uint64_t n = 0;
      const int w = disparity->width, h = disparity->height;
      for (int tj = 0; tj < proxy.tiles_y(); ++tj) {
        for (int ti = 0; ti < proxy.tiles_x(); ++ti) {
          if (!tiles[std::size_t(tj) * proxy.tiles_x() + ti]) continue;
          for_each_warped_pixel(
              A, *disparity, ti * kBoundsTile, std::min(w, (ti + 1) * kBoundsTile),
              tj * kBoundsTile, std::min(h, (tj + 1) * kBoundsTile),
              [&](int i, int j, double x, double y, double disp) {
                const std::size_t p = std::size_t(j) * w + i;
                if (!(*mask)[p] || is_sky(float(disp))) return;  // the sky is no surface
                ++o.tested;
                if (!(x >= 0 && x < W && y >= 0 && y < H)) return;
                const std::size_t kk = std::size_t(int(y)) * W + std::size_t(int(x));
                const float a = allow[kk];
                if (a < 0) return;
                if (std::abs(1.0 / disp - zb.pixels[kk]) > a) return;
                hit[p] = 1, ++n;
                if (landing) at[p] = std::uint32_t(kk);
              });
        }
      }
      if (n) {
        o.masks[q] = std::move(hit);
        if (landing) o.at[q] = std::move(at);
        o.count += n;
      }
    }
  });
  Hits hits;
  hits.masks.assign(layer.sublayers.size(), std::vector<Mask>(state.components.size()));
  if (landing)
    hits.landing.assign(layer.sublayers.size(),
                        std::vector<std::vector<std::uint32_t>>(state.components.size()));
  for (std::size_t k = 0; k < comps.size(); ++k) {
    Out& o = outs[k];
    if (!o.status) return std::unexpected(o.status.error());
    for (std::size_t q = 0; q < layer.sublayers.size(); ++q) {
      hits.masks[q][comps[k]] = std::move(o.masks[q]);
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

Result<Hits> classify_view(std::span<const Scene> scenes, const State& state,
                           const DisplayView& view, const Selection& selection, double tolerance) {
  std::unique_ptr<gl::Context> context;
  if (state.render.mode != RenderMode::kPoint) {
    IBR_TRY(c, gl::create_context());
    context = std::move(c);
  }
  const DrawSelection select{view.camera, {}};
  IBR_TRY(list, load_draw_list(scenes, state, {}, &select));
  return classify(state, list, view, selection, tolerance, context.get());
}

}  // namespace ibr
