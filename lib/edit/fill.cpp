// ibr-fill (edit/fill.hpp; docs/design.md §6.11). Real pixels first, as in the multi-view
// inpainting of Thonat et al. 2016 ("Multi-View Inpainting for Image-Based Scene Editing and
// Rendering") and Philip and Drettakis 2018 ("Plane-Based Multi-View Inpainting for
// Image-Based Rendering in Large Scenes"): what another reference photographed behind the
// removed object is taken from it; the depth of the rest from the background side of the
// region's rim (as MPEG's TMIV inpaints depth); the rest's color inpainted once and carried to
// every later reference through that depth, so that the references agree.
#include "edit/fill.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/timer.hpp"
#include "edit/classify.hpp"
#include "edit/inpaint.hpp"
#include "edit/layers.hpp"
#include "edit/rim_depth.hpp"
#include "pipeline/scene_render.hpp"
#include "state/surface.hpp"
#include "state/workspace.hpp"
#include "warp/warp.hpp"

namespace ibr {

namespace {

// How much farther than the removed surface a revealed one must lie (relative z), at least:
// what a rendered surface's interpolation may put in front of its own samples. The depth's
// declared uncertainty (2 sigmas) widens it.
constexpr double kRevealGap = 0.002;
// A carried color's surface and the earlier fill's pixel it lands on agree to this (relative z).
constexpr double kCarryGap = 0.01;
// How much farther than the surface the rim continues a real pixel may lie (relative disparity).
constexpr double kBeyondRim = 0.05;

enum class From : std::uint8_t { kNone, kReference, kCarried, kInpainted };

// One reference's fill in progress.
struct RefFill {
  std::size_t c = 0;
  const ComponentInfo* info = nullptr;
  Mask removed;                  // the pixels to fill
  Mask kept;                     // pixels the state draws where they were captured
  std::vector<From> from;        // per pixel: what filled it
  std::vector<float> disparity;  // kept pixels' own, filled pixels' fill
  Image color;                   // the colors the state shows there, the fill's where filled
  std::array<int, 4> window{};   // x0, y0, x1, y1 (exclusive): the removed pixels' box
};

// One reference's finished fill, kept for the references after it and for the layer: its
// window's pixels only.
struct Filled {
  std::size_t c = 0;
  const ComponentInfo* info = nullptr;
  std::array<int, 4> window{};
  std::vector<From> from;  // window pixels, row-major
  std::vector<float> disparity;
  std::vector<glm::vec3> color;
  // The window index of image pixel (i, j), or -1 outside the window.
  std::int64_t at(int i, int j) const {
    if (i < window[0] || j < window[1] || i >= window[2] || j >= window[3]) return -1;
    return std::int64_t(j - window[1]) * (window[2] - window[0]) + (i - window[0]);
  }
};

Filled finished(const RefFill& f) {
  Filled out{f.c, f.info, f.window, {}, {}, {}};
  const int w = f.info->camera.width;
  for (int j = f.window[1]; j < f.window[3]; ++j) {
    for (int i = f.window[0]; i < f.window[2]; ++i) {
      const std::size_t p = std::size_t(j) * w + i;
      out.from.push_back(f.from[p]);
      out.disparity.push_back(f.disparity[p]);
      out.color.push_back(
          {f.color.pixels[p * 3], f.color.pixels[p * 3 + 1], f.color.pixels[p * 3 + 2]});
    }
  }
  return out;
}

double reveal_gap(const ComponentInfo& info, double z) {
  if (!(z > 0) || !std::isfinite(z)) return kRevealGap;
  return std::max(kRevealGap, 2 * info.uncertainty.sigma(z) / z);
}

// The pixels of component c that some sublayer draws at `identity` placements only, or at any.
Mask covered(const State& state, std::size_t c, bool identity_only) {
  const ComponentRef& cr = state.components[c];
  Mask out(std::size_t(cr.width) * cr.height, 0);
  for (const Layer& l : state.layers) {
    for (const Sublayer& sub : l.sublayers) {
      if (sub.masks[c] == "none") continue;
      if (identity_only && sub.world_from_object != glm::dmat4(1.0)) continue;
      const Mask m = *decode_mask(sub.masks[c], cr.width, cr.height);  // checked on read
      for (std::size_t p = 0; p < m.size(); ++p) out[p] |= m[p];
    }
  }
  return out;
}

// Component c's data as the state draws it where captured (its identity item: with the
// disparities of earlier fills), or read here into `own`.
Result<std::pair<const ComponentData*, const Image*>> shown_data(
    std::span<const Scene> scenes, const State& state, const DrawList& list, std::size_t c,
    std::optional<ComponentData>& own) {
  for (const DrawItem& it : list.items) {
    if (it.component == c && it.world_from_object == glm::dmat4(1.0))
      return std::pair{it.data, &it.colors()};
  }
  auto loaded = load_component(component_info(scenes, state, c));
  if (!loaded) return fail_with(state.components[c].name, loaded.error());
  own = std::move(*loaded);
  return std::pair{&*own, &own->color};
}

// The window of a w x h image holding the pixels `on`: x0, y0, x1, y1 (exclusive).
std::array<int, 4> window_of(const Mask& on, int w, int h) {
  std::array<int, 4> b{w, h, 0, 0};
  for (std::size_t p = 0; p < on.size(); ++p) {
    if (!on[p]) continue;
    const int i = int(p % w), j = int(p / w);
    b = {std::min(b[0], i), std::min(b[1], j), std::max(b[2], i + 1), std::max(b[3], j + 1)};
  }
  return b;
}

// `camera` seen through `window` only: pixel (x, y) of the result is (x + x0, y + y0) of the
// image, on the same ray.
Camera windowed(const Camera& camera, const std::array<int, 4>& window) {
  Camera cam = camera;
  cam.P = cam.P * glm::dmat3(1, 0, 0, 0, 1, 0, window[0], window[1], 1);
  cam.width = window[2] - window[0], cam.height = window[3] - window[1];
  cam.read_as.reset();
  return cam;
}

// Step 1: the state rendered from c's camera in the window of its removed pixels (`display`
// of the draw list's selection: the references chosen to see that window), without c.
struct Seen {
  RenderResult r;
  std::array<int, 4> window;
  // Render pixel of reference pixel p, which lies in the window.
  std::size_t at(std::size_t p, int w) const {
    const int i = int(p % w) - window[0], j = int(p / w) - window[1];
    return std::size_t(j) * (window[2] - window[0]) + i;
  }
};
Result<Seen> render_others(RenderContext& ctx, const State& state, const DrawList& list,
                           std::size_t display, const RefFill& f) {
  std::vector<DrawItem> items;
  for (const DrawItem& it : list.items) {
    if (it.component != f.c && list.chosen[display][it.component]) items.push_back(it);
  }
  RenderSettings rs = classify_settings(state);
  rs.blend = BlendMode::kWeighted;
  rs.aovs.component = true;
  Seen seen;
  seen.window = f.window;
  IBR_TRY(r, render(ctx, items, windowed(f.info->camera, f.window), rs));
  seen.r = std::move(r);
  return seen;
}

// The disparity a removed pixel's revealed surface may have at most (what lies in front of
// the removed surface is no background), per pixel (w * h; 0 where not removed).
std::vector<float> fronts(const ComponentData& shown, const RefFill& f) {
  std::vector<float> out(f.removed.size(), 0.f);
  for (std::size_t p = 0; p < out.size(); ++p) {
    if (!f.removed[p]) continue;
    const double was = shown.disparity.pixels[p];
    out[p] = float(was * (1 + reveal_gap(*f.info, 1.0 / was)));
  }
  return out;
}

// Steps 1 and 2: the rim's depth (edit/rim_depth.hpp) over the removed pixels not filled yet,
// from the kept pixels and those filled (`unseen`: those it reached; `depth`: their disparity).
void rim_depth(const RefFill& f, const std::vector<float>& front, std::vector<float>& depth,
               std::vector<std::uint8_t>& unseen, std::vector<std::uint8_t>* enclosed = nullptr) {
  std::vector<std::uint8_t> known(f.removed.size(), 0);
  depth = f.disparity;
  for (std::size_t p = 0; p < known.size(); ++p) {
    unseen[p] = f.removed[p] && f.from[p] == From::kNone;
    known[p] = f.from[p] != From::kNone || (f.kept[p] && f.disparity[p] > 0);
  }
  depth_from_rim(f.info->camera.width, f.info->camera.height, depth, unseen, known, front, enclosed,
                 f.window);
}

// Step 1's test, per removed pixel: the render shows a surface behind the removed one and,
// where the pixel lies between two rim points of one surface (`enclosed`), not far beyond that
// surface (`rim`):
// a surface there that nobody photographed (the table under a teapot) hides what lies farther
// (the floor under the table, which other references saw).
void take_real(const Seen& s, const ComponentData& shown, const std::vector<float>& rim,
               const std::vector<std::uint8_t>& enclosed, RefFill& f, FillStats& stats) {
  const RenderResult& r = s.r;
  for (std::size_t p = 0; p < f.removed.size(); ++p) {
    if (!f.removed[p]) continue;
    const std::size_t q = s.at(p, f.info->camera.width);
    if (r.ids[4 * q] == ~0u) continue;
    const double z = r.z.pixels[q];
    const float seen = z >= kSkyZ ? kSkyDisparity : float(1.0 / z);
    const double was = shown.disparity.pixels[p];
    if (!(seen < was * (1 - reveal_gap(*f.info, 1.0 / was)))) continue;
    if (enclosed[p] && seen < rim[p] / (1 + kBeyondRim)) continue;
    f.from[p] = From::kReference;
    f.disparity[p] = seen;
    for (int k = 0; k < 3; ++k) f.color.pixels[p * 3 + k] = r.color.pixels[q * 4 + k];
    ++stats.from_references;
  }
}

// Step 3a: colors carried from the earlier fills `done` to the unseen pixels of f.
void carry(std::span<const Filled> done, RefFill& f, std::vector<std::uint8_t>& unseen,
           FillStats& stats) {
  const Camera& cam = f.info->camera;
  for (std::size_t p = 0; p < unseen.size(); ++p) {
    if (!unseen[p]) continue;
    const glm::dvec3 x = world_point(cam, pixel_center(int(p % cam.width)),
                                     pixel_center(int(p / cam.width)), f.disparity[p]);
    for (const Filled& e : done) {
      const Projected q = project(e.info->camera, x);
      if (!q.in_front || !(std::abs(q.x) < 1e9 && std::abs(q.y) < 1e9)) continue;
      const std::int64_t at = e.at(int(std::floor(q.x)), int(std::floor(q.y)));
      if (at < 0 || e.from[std::size_t(at)] == From::kNone) continue;
      const double there = 1.0 / e.disparity[std::size_t(at)];
      if (!(std::abs(there - q.z) <= kCarryGap * q.z)) continue;
      for (int k = 0; k < 3; ++k) f.color.pixels[p * 3 + k] = e.color[std::size_t(at)][k];
      f.from[p] = From::kCarried;
      unseen[p] = 0;
      ++stats.carried;
      break;
    }
  }
}

// Step 3b: exemplar inpainting of what is still unseen, from the kept and filled pixels.
void inpaint_rest(const FillOptions& o, RefFill& f, const std::vector<std::uint8_t>& unseen,
                  ThreadPool& pool, FillStats& stats) {
  std::vector<std::uint8_t> source(unseen.size(), 0), filled;
  for (std::size_t p = 0; p < source.size(); ++p)
    source[p] = (f.kept[p] && f.disparity[p] > 0) || f.from[p] != From::kNone;
  InpaintInput in;
  in.patch = o.patch, in.source = &source, in.target = &unseen, in.disparity = &f.disparity;
  stats.inpainted += inpaint(f.color, in, filled, pool);
  for (std::size_t p = 0; p < filled.size(); ++p) {
    if (filled[p]) f.from[p] = From::kInpainted;
  }
}

// The fill layer: one identity sublayer with each reference's filled pixels and their surface
// (disparities and colors).
Layer fill_layer(const State& state, const std::vector<Filled>& fills, const std::string& name) {
  Sublayer sub;
  sub.masks.assign(state.components.size(), "none");
  for (const Filled& f : fills) {
    const int w = f.info->camera.width, h = f.info->camera.height;
    PackedSurface surface{Mask(std::size_t(w) * h, 0), {}, {}};
    for (int j = f.window[1]; j < f.window[3]; ++j) {  // row-major: the packed form's order
      for (int i = f.window[0]; i < f.window[2]; ++i) {
        const std::size_t at = std::size_t(f.at(i, j));
        if (f.from[at] == From::kNone) continue;
        surface.on[std::size_t(j) * w + i] = 1;
        surface.colors.push_back(f.color[at]);
        surface.disparity.push_back(f.disparity[at]);
      }
    }
    if (surface.colors.empty()) continue;
    sub.masks[f.c] = encode_mask(surface.on);
    sub.surface[std::uint32_t(f.c)] = encode_packed_surface(surface);
  }
  return {name, {sub}};
}

std::string unused_name(const State& state, const std::string& wanted) {
  if (!wanted.empty()) return wanted;
  for (int k = 1;; ++k) {
    const std::string n = k == 1 ? "fill" : "fill-" + std::to_string(k);
    bool used = false;
    for (const Layer& l : state.layers) used = used || l.name == n;
    if (!used) return n;
  }
}

}  // namespace

Mask removed_pixels(const State& state, std::size_t c, bool clipboard_only) {
  const ComponentRef& cr = state.components[c];
  Mask out(std::size_t(cr.width) * cr.height, 0);
  const std::vector<std::string>& off = state.render.disabled;
  if (cr.scene != 0 || std::find(off.begin(), off.end(), cr.name) != off.end()) return out;
  if (!clipboard_only) {
    const Mask on = covered(state, c, false);
    for (std::size_t p = 0; p < out.size(); ++p) out[p] = !on[p];
    return out;
  }
  if (!state.clipboard) return out;
  const Mask in_place = covered(state, c, true);
  for (const Sublayer& sub : state.clipboard->sublayers) {
    if (sub.masks[c] == "none") continue;
    const Mask m = *decode_mask(sub.masks[c], cr.width, cr.height);
    for (std::size_t p = 0; p < out.size(); ++p) out[p] |= m[p] && !in_place[p];
  }
  return out;
}

Result<FillStats> fill_removal(RenderContext& ctx, std::span<const Scene> scenes, State& state,
                               const FillOptions& o) {
  if (o.patch < 3 || o.patch > 31 || o.patch % 2 == 0)
    return fail("patch: expected an odd size from 3 to 31 (got " + std::to_string(o.patch) + ")");
  const std::string name = unused_name(state, o.layer_name);
  IBR_CHECK(check_layer_name(state, name, -1));
  FillStats stats;
  std::vector<std::size_t> to_fill;  // components with removed pixels
  std::vector<Mask> removed;         // theirs
  std::vector<std::array<int, 4>> windows;
  std::vector<Camera> cameras;  // each one's window
  for (std::size_t c = 0; c < state.components.size(); ++c) {
    Mask r = removed_pixels(state, c, o.clipboard_only);
    if (std::find(r.begin(), r.end(), 1) == r.end()) continue;
    const Camera& cam = component_info(scenes, state, c).camera;
    to_fill.push_back(c);
    windows.push_back(window_of(r, cam.width, cam.height));
    cameras.push_back(windowed(cam, windows.back()));
    removed.push_back(std::move(r));
  }
  auto t0 = Clock::now();
  DrawList list;
  if (!to_fill.empty()) {
    DrawSelection select{cameras[0], {ReferenceChoice::Kind::kCount, kFillViews + 1, {}}};
    select.displays = cameras;  // only the references some window chooses are read
    IBR_TRY(loaded, load_draw_list(ctx.pool(), scenes, state, {}, &select, kDrawOnly));
    list = std::move(loaded);
  }
  stats.ms_load = ms_since(t0);
  RefFill f;  // one reference's workspace, its buffers reused from one to the next
  std::vector<float> rim;
  std::vector<std::uint8_t> unseen, enclosed;
  std::vector<Filled> done;
  for (std::size_t k = 0; k < to_fill.size(); ++k) {
    f.c = to_fill[k];
    f.info = &component_info(scenes, state, f.c);
    f.removed = std::move(removed[k]);
    std::optional<ComponentData> own;
    IBR_TRY(shown, shown_data(scenes, state, list, f.c, own));
    const ComponentData& data = *shown.first;
    const std::size_t n = f.removed.size();
    f.kept = covered(state, f.c, true);
    f.from.assign(n, From::kNone);
    f.disparity.assign(n, 0.f);
    f.color.width = f.info->camera.width, f.color.height = f.info->camera.height;
    f.color.channels = 3;
    f.color.pixels.resize(3 * n);
    std::uint64_t count = 0;
    for (std::size_t p = 0; p < n; ++p) {
      f.removed[p] = f.removed[p] && data.disparity.pixels[p] > 0;
      f.kept[p] = f.kept[p] && data.disparity.pixels[p] > 0;
      if (f.kept[p]) f.disparity[p] = data.disparity.pixels[p];
      for (int ch = 0; ch < 3; ++ch)
        f.color.pixels[p * 3 + ch] = shown.second->pixels[p * shown.second->channels + ch];
      count += f.removed[p];
    }
    if (count == 0) continue;  // only pixels without depth were off
    stats.removed += count;
    f.window = windows[k];
    auto t1 = Clock::now();
    const std::vector<float> front = fronts(data, f);
    unseen.assign(n, 0);
    rim_depth(f, front, rim, unseen, &enclosed);
    stats.ms_depth += ms_since(t1);
    auto t2 = Clock::now();
    IBR_TRY(seen, render_others(ctx, state, list, k, f));
    take_real(seen, data, rim, enclosed, f, stats);
    stats.ms_render += ms_since(t2);
    if (o.inpaint) {
      auto t3 = Clock::now();
      rim_depth(f, front, rim, unseen);
      for (std::size_t p = 0; p < n; ++p) {
        if (unseen[p]) f.disparity[p] = rim[p];
      }
      stats.ms_depth += ms_since(t3);
      auto t4 = Clock::now();
      carry(done, f, unseen, stats);
      inpaint_rest(o, f, unseen, ctx.pool(), stats);
      stats.ms_inpaint += ms_since(t4);
    }
    for (std::size_t p = 0; p < n; ++p) {
      if (f.removed[p] && f.from[p] == From::kNone) ++stats.left;
    }
    stats.references += 1;
    done.push_back(finished(f));
  }
  if (stats.removed == 0) {
    return fail(o.clipboard_only
                    ? "nothing to fill: the clipboard holds no removed pixel with depth"
                    : "nothing to fill: no reference pixel was removed (cut or delete first)");
  }
  state.layers.push_back(fill_layer(state, done, name));
  return stats;
}

}  // namespace ibr
