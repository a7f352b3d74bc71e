#include "edit/classify.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "render/scene_render.hpp"
#include "warp/warp.hpp"

namespace ibr {

RenderSettings classify_settings(const State& state) {
  RenderSettings rs;
  // The state's mode; line mode is a wireframe, not surfaces: classify against triangles.
  rs.mode = state.render.mode == RenderMode::kPoint ? RenderMode::kPoint : RenderMode::kTriangle;
  rs.skin_threshold = state.render.skin_threshold;
  rs.aovs.z = true;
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
      if (!(z > 0) || !sel.selected[std::size_t(j) * W + i]) continue;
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
  Hits hits;
  const Layer& layer = state.layers[state.active_layer];
  hits.masks.resize(layer.sublayers.size());
  if (landing) hits.landing.resize(layer.sublayers.size());
  for (std::size_t q = 0; q < layer.sublayers.size(); ++q) {
    const Sublayer& sub = layer.sublayers[q];
    hits.masks[q].resize(state.components.size());
    if (landing) hits.landing[q].resize(state.components.size());
    for (std::size_t c = 0; c < state.components.size(); ++c) {
      if (sub.masks[c] == "none") continue;
      // The component's pixels, from the draw list (not drawn: not visible, not hit).
      const ComponentInfo* info = nullptr;
      const ComponentData* data = nullptr;
      for (const DrawItem& it : list.items) {
        if (it.component == c) info = it.info, data = it.data;
      }
      if (!data) continue;
      IBR_TRY(mask, decode_mask(sub.masks[c], info->camera.width, info->camera.height));
      Mask hit(mask.size(), 0);
      std::vector<std::uint32_t> at(landing ? mask.size() : 0, ~0u);
      std::uint64_t n = 0;
      const glm::dmat4 A = warp_matrix(info->camera, sub.world_from_object, display);
      for_each_warped_pixel(A, data->disparity, 0, data->disparity.height,
                            [&](int i, int j, double x, double y, double disp) {
                              const std::size_t p = std::size_t(j) * data->disparity.width + i;
                              if (!mask[p]) return;
                              ++hits.pixels_tested;
                              if (!(x >= 0 && x < W && y >= 0 && y < H)) return;
                              const std::size_t k = std::size_t(int(y)) * W + std::size_t(int(x));
                              const float a = allow[k];
                              if (a < 0) return;
                              if (std::abs(1.0 / disp - zb.pixels[k]) > a) return;
                              hit[p] = 1, ++n;
                              if (landing) at[p] = std::uint32_t(k);
                            });
      if (n) {
        hits.masks[q][c] = std::move(hit);
        if (landing) hits.landing[q][c] = std::move(at);
        hits.count += n;
      }
    }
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
  IBR_TRY(list, load_draw_list(scenes, state));
  return classify(state, list, view, selection, tolerance, context.get());
}

}  // namespace ibr
