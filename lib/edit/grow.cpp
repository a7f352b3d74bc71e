#include "edit/grow.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <unordered_map>

#include "core/parallel.hpp"
#include "render/render.hpp"
#include "state/workspace.hpp"
#include "warp/warp.hpp"

namespace ibr {
namespace {

struct Box {
  glm::dvec3 lo{std::numeric_limits<double>::infinity()}, hi{-lo};
  void add(const glm::dvec3& p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
  bool empty() const { return !(lo.x <= hi.x); }
  bool contains(const glm::dvec3& p) const {
    return p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x && p.y <= hi.y && p.z <= hi.z;
  }
};

}  // namespace

double chroma_gap(const float* a, const float* b) {
  const double sa = std::max(double(a[0]) + a[1] + a[2], kChromaFloor);
  const double sb = std::max(double(b[0]) + b[1] + b[2], kChromaFloor);
  double gap = 0;
  for (int k = 0; k < 3; ++k) gap = std::max(gap, std::abs(double(a[k]) / sa - double(b[k]) / sb));
  return kChromaWeight * gap;
}

double color_gap(const float* a, const float* b) {
  double gap = 0, bright = 0.05;
  for (int k = 0; k < 3; ++k) {
    gap = std::max(gap, std::abs(double(a[k]) - double(b[k])));
    bright = std::max({bright, double(a[k]), double(b[k])});
  }
  // Hue: shading scales a color, which keeps its chromaticity (rgb / (r + g + b)); a red cup
  // on a brown table differs more there (dark pixels, whose chromaticity is noise, count less).
  return std::max(gap / bright, chroma_gap(a, b));
}

namespace {

// The pixel rectangle [x0, x1) x [y0, y1) of `cam`'s image that may see points of `box`: the
// corners' image rectangle, a pixel wider, clamped to the image; the whole image when a corner
// lies behind the eye; empty (x0 >= x1) when the box is out of the image.
struct Rect {
  int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
};
Rect image_rect(const Camera& cam, const Box& box) {
  double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
  for (int k = 0; k < 8; ++k) {
    const glm::dvec3 p{k & 1 ? box.hi.x : box.lo.x, k & 2 ? box.hi.y : box.lo.y,
                       k & 4 ? box.hi.z : box.lo.z};
    const Projected q = project(cam, p);
    if (!q.in_front) return {0, cam.width, 0, cam.height};
    x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
  }
  const auto clamp = [](double v, int n) { return int(std::clamp(v, 0.0, double(n))); };
  return {clamp(std::floor(x0) - 1, cam.width), clamp(std::ceil(x1) + 1, cam.width),
          clamp(std::floor(y0) - 1, cam.height), clamp(std::ceil(y1) + 1, cam.height)};
}

// A guard view made ready: its hit allowance everywhere, and its selection grown by kGuardMargin.
struct Guard {
  const GuardView* view;
  std::vector<float> allow;
  std::vector<std::uint8_t> near;
};

Guard make_guard(const GuardView& v, double tolerance, const DepthUncertainty& noise) {
  Guard g{&v, hit_allowance(v.zbuffer, nullptr, tolerance, noise), {}};
  const int W = v.selection.width, H = v.selection.height, r = kGuardMargin;
  // Separable dilation by a (2r + 1)² square: rows, then columns.
  std::vector<std::uint8_t> rows(std::size_t(W) * H, 0);
  for (int j = 0; j < H; ++j) {
    for (int i = 0; i < W; ++i) {
      if (!v.selection.selected[std::size_t(j) * W + i]) continue;
      for (int x = std::max(0, i - r); x <= std::min(W - 1, i + r); ++x)
        rows[std::size_t(j) * W + x] = 1;
    }
  }
  g.near.assign(rows.size(), 0);
  for (int j = 0; j < H; ++j) {
    for (int i = 0; i < W; ++i) {
      if (!rows[std::size_t(j) * W + i]) continue;
      for (int y = std::max(0, j - r); y <= std::min(H - 1, j + r); ++y)
        g.near[std::size_t(y) * W + i] = 1;
    }
  }
  return g;
}

// One reference of one sublayer: its pixels, its object, and what a round seeds and adds.
struct Ref {
  std::size_t c = 0;
  const ComponentInfo* info = nullptr;
  const ComponentData* data = nullptr;
  Mask on;                             // the sublayer's mask
  Mask object;                         // the object so far (the hits to start with)
  Mask reached;                        // grown from: seeds, and pixels grown or carried to
  std::vector<std::uint8_t> usable;    // per pixel: 0 not known yet, 1 may be taken, 2 not
  std::vector<std::uint8_t> core;      // per pixel: 0 not known yet, 1 core (core()), 2 not
  std::vector<glm::dmat4> to_guard;    // warp into each guard view
  std::vector<std::uint32_t> seeds;    // this round's, already in `object`
  std::vector<std::uint32_t> sources;  // this round's pixels to carry
  std::uint64_t grown = 0, carried = 0;

  int w() const { return info->camera.width; }
  int h() const { return info->camera.height; }
  float disparity(std::size_t p) const { return data->disparity.pixels[p]; }
  const Image* colors = nullptr;  // what it shows (paint applied)
  const float* color(std::size_t p) const {
    return colors->pixels.data() + p * std::size_t(colors->channels);
  }
};

// What every Ref is grown under.
struct Grow {
  const std::vector<Guard>& guards;
  Box limit;
  double skin_t2;    // the state's skin threshold, squared
  double tolerance;  // GrowOptions::tolerance
};

// Whether pixel p of `r` may be taken (computed once): on in the sublayer, a surface (not the
// sky, not a hole), inside the limit box, and seen by no guard view outside its selection.
bool may_take(const Grow& g, Ref& r, std::size_t p) {
  if (r.usable[p]) return r.usable[p] == 1;
  const float d = r.disparity(p);
  bool ok = r.on[p] && d > 0 && !is_sky(d);
  const double x = pixel_center(int(p % r.w())), y = pixel_center(int(p / r.w()));
  ok = ok && g.limit.contains(world_point(r.info->camera, x, y, d));
  for (std::size_t k = 0; ok && k < g.guards.size(); ++k) {
    const Guard& guard = g.guards[k];
    const Projected q = project_h(r.to_guard[k], glm::dvec4(x, y, 1.0, d));
    const Camera& gc = guard.view->camera;
    if (!q.in_front || !(q.x >= 0 && q.x < gc.width && q.y >= 0 && q.y < gc.height)) continue;
    const std::size_t kk = std::size_t(int(q.y)) * gc.width + std::size_t(int(q.x));
    const float a = guard.allow[kk];
    if (guard.near[kk] || a < 0) continue;
    ok = std::abs(q.z - guard.view->zbuffer.pixels[kk]) > a;
  }
  r.usable[p] = ok ? 1 : 2;
  return ok;
}

// Whether neighbours p and n = p + step of `r` lie on one surface by depth: the edge between
// them is no skin (render/mesh.cpp's test, with the declared noise taken off).
bool no_skin(const Grow& g, const Ref& r, std::size_t p, std::size_t n) {
  const Camera& cam = r.info->camera;
  const int w = r.w();
  const glm::dvec3 rp = cam.ray(pixel_center(int(p % w)), pixel_center(int(p / w)));
  const glm::dvec3 rn = cam.ray(pixel_center(int(n % w)), pixel_center(int(n / w)));
  const double dp = r.disparity(p), dn = r.disparity(n);
  const glm::dvec3 v = rn / dn - rp / dp;
  const double rr = glm::dot(rp, rp), rv = glm::dot(rp, v), vv = glm::dot(v, v);
  const DepthUncertainty& u = r.info->uncertainty;
  if (u.exact()) return !(rv * rv > g.skin_t2 * rr * vv);
  const double noise =
      kSkinNoiseSigmas * std::sqrt(u.variance(1 / dp) * rr + u.variance(1 / dn) * glm::dot(rn, rn));
  const double along2 = rv * rv / rr;
  const double left = std::max(std::sqrt(along2) - noise, 0.0);
  return !(left * left > g.skin_t2 * (left * left + std::max(vv - along2, 0.0)));
}

// Whether pixel p of `r` is a core pixel (computed once): its 8 neighbours with depth are all
// within kGrowColorGap of its color. A pixel on a color edge, or one that mixes the two sides
// (an anti-aliased or blurred outline), is not; the grow passes only from core to core, so a
// chain of mixed pixels never bridges a plate and its table.
bool core(Ref& r, std::size_t p) {
  if (r.core[p]) return r.core[p] == 1;
  const int w = r.w(), h = r.h(), i = int(p % w), j = int(p / w);
  bool ok = true;
  for (int y = std::max(0, j - 1); ok && y <= std::min(h - 1, j + 1); ++y) {
    for (int x = std::max(0, i - 1); ok && x <= std::min(w - 1, i + 1); ++x) {
      const std::size_t n = std::size_t(y) * w + x;
      ok = !(r.disparity(n) > 0) || color_gap(r.color(p), r.color(n)) <= kGrowColorGap;
    }
  }
  r.core[p] = ok ? 1 : 2;
  return ok;
}

// Grows r's object from its seeds over core pixels that may be taken and are one surface with
// a neighbour in it (breadth first; the result is the seeds' connected part, whatever the
// order); the pixels this round added (seeds included, all core) are what carry() sends on.
void grow(const Grow& g, Ref& r) {
  const int w = r.w(), h = r.h();
  std::vector<std::uint32_t> queue = r.seeds;
  for (std::size_t k = 0; k < queue.size(); ++k) {
    const std::size_t p = queue[k];
    const int i = int(p % w), j = int(p / w);
    const std::ptrdiff_t steps[4] = {-1, 1, -w, w};
    const bool inside[4] = {i > 0, i + 1 < w, j > 0, j + 1 < h};
    for (int s = 0; s < 4; ++s) {
      if (!inside[s]) continue;
      const std::size_t n = std::size_t(std::ptrdiff_t(p) + steps[s]);
      if (r.reached[n] || !may_take(g, r, n) || !core(r, n) || !no_skin(g, r, p, n) ||
          color_gap(r.color(p), r.color(n)) > kGrowColorGap)
        continue;
      r.grown += !r.object[n];
      r.object[n] = 1, r.reached[n] = 1;
      queue.push_back(std::uint32_t(n));
    }
  }
  r.sources = std::move(queue);
  r.seeds.clear();
}

// The outline the grow leaves (pixels that are not core, and silhouettes the skin test cuts
// off), kOutlinePasses pixels deep: a pixel that may be taken, 4-adjacent to the object, joins
// the side its depth is on (its depth within a quarter of the difference to the other side's
// nearest neighbour), and where the depth does not tell (a contact: both sides continuous),
// the side its color is nearest (a mixed pixel goes with the side it is most like); in the
// first kColorOutlinePasses, also where its color is clearly the object's. Each pass sees only
// the pixels before it.
void attach_outline(const Grow& g, Ref& r) {
  const int w = r.w(), h = r.h();
  // The pixels to decide: those not in the object next to it (then next to what joined).
  std::vector<std::uint32_t> next;
  const auto around = [&](std::size_t p, std::vector<std::uint32_t>& out) {
    const int i = int(p % w), j = int(p / w);
    if (i > 0 && !r.object[p - 1]) out.push_back(std::uint32_t(p - 1));
    if (i + 1 < w && !r.object[p + 1]) out.push_back(std::uint32_t(p + 1));
    if (j > 0 && !r.object[p - w]) out.push_back(std::uint32_t(p - w));
    if (j + 1 < h && !r.object[p + w]) out.push_back(std::uint32_t(p + w));
  };
  for (std::size_t p = 0; p < r.object.size(); ++p) {
    if (r.object[p]) around(p, next);
  }
  for (int pass = 0; pass < kOutlinePasses && !next.empty(); ++pass) {
    std::sort(next.begin(), next.end());
    next.erase(std::unique(next.begin(), next.end()), next.end());
    std::vector<std::uint32_t> join, keep;
    for (const std::uint32_t p : next) {
      if (!may_take(g, r, p)) continue;
      const int i = int(p % w), j = int(p / w);
      const std::ptrdiff_t steps[4] = {-1, 1, -w, w};
      const bool inside[4] = {i > 0, i + 1 < w, j > 0, j + 1 < h};
      // Per side (0 out, 1 in): the nearest depth and the nearest color among the neighbours.
      double dz[2] = {HUGE_VAL, HUGE_VAL}, gap[2] = {HUGE_VAL, HUGE_VAL};
      double out_gap = HUGE_VAL;  // the nearest color outside, settled or not
      const double z = 1.0 / r.disparity(p);
      for (int s = 0; s < 4; ++s) {
        if (!inside[s]) continue;
        const std::size_t n = std::size_t(std::ptrdiff_t(p) + steps[s]);
        const float d = r.disparity(n);
        if (!(d > 0) || is_sky(d)) continue;
        const int side = r.object[n] ? 1 : 0;
        dz[side] = std::min(dz[side], std::abs(1.0 / d - z));
        // Colors of settled pixels only: the object's, and other surfaces' core pixels (an
        // outline pixel not joined yet may be the object's still).
        const double cg = color_gap(r.color(p), r.color(n));
        if (side == 1 || core(r, n)) gap[side] = std::min(gap[side], cg);
        if (side == 0) out_gap = std::min(out_gap, cg);
      }
      const bool by_depth = 4 * dz[1] < dz[0], not_by_depth = 4 * dz[0] < dz[1];
      // The first kColorOutlinePasses: a pixel of the object's color, twice as near it as to any
      // pixel outside, joins whatever its depth (a silhouette pixel whose depth is the
      // background's, blended or filled in; a plate's pixel beside a white teapot, like the
      // plate pixels around it, does not).
      const bool by_color =
          pass < kColorOutlinePasses && gap[1] <= kGrowColorGap && 2 * gap[1] < out_gap;
      const bool joins = by_depth || by_color || (!not_by_depth && gap[1] <= gap[0]);
      (joins ? join : keep).push_back(p);
    }
    for (const std::uint32_t p : join) r.object[p] = 1;
    r.grown += join.size();
    next = std::move(keep);
    for (const std::uint32_t p : join) around(p, next);
  }
}

// Seeds `to` with the pixels of the other references' sources that land on its core pixels of
// the same surface: the pixel they land in, whose depth agrees (the hit tolerance, its own slope
// and 3 sigmas of the two depths' declared noise) and whose color is the source's (kCarryColorGap);
// the sources on a grid of kCarryStride pixels only.
void carry(const Grow& g, const std::vector<Ref>& refs, Ref& to) {
  const Camera& cam = to.info->camera;
  const int w = to.w(), h = to.h();
  const DepthUncertainty& u = to.info->uncertainty;
  const auto z_at = [&](int i, int j) {
    const float d = to.disparity(std::size_t(j) * w + i);
    return d > 0 && !is_sky(d) ? 1.0 / d : 0.0;
  };
  for (const Ref& from : refs) {
    if (&from == &to || from.sources.empty()) continue;
    const glm::dmat4 A = warp_matrix(from.info->camera, glm::dmat4(1.0), cam);
    const int fw = from.w();
    for (const std::uint32_t p : from.sources) {
      // Every other pixel on both axes: a carried pixel seeds a grow, which fills the rest, and
      // carrying was half the time of a 64-view grow.
      if ((p % fw) % kCarryStride || (p / fw) % kCarryStride) continue;
      const Projected q = project_h(
          A,
          glm::dvec4(pixel_center(int(p % fw)), pixel_center(int(p / fw)), 1.0, from.disparity(p)));
      if (!q.in_front || !(q.x >= 0 && q.x < w && q.y >= 0 && q.y < h)) continue;
      const int i = int(q.x), j = int(q.y);
      const std::size_t t = std::size_t(j) * w + i;
      if (to.reached[t] || !may_take(g, to, t) || !core(to, t)) continue;
      const double z = z_at(i, j);
      double slope = 0;  // as hit_allowance's: per axis the smaller one-sided step
      for (const auto& [di, dj] : {std::pair{1, 0}, std::pair{0, 1}}) {
        double s = std::numeric_limits<double>::infinity();
        for (int sign : {1, -1}) {
          const int x = i + sign * di, y = j + sign * dj;
          if (x >= 0 && x < w && y >= 0 && y < h && z_at(x, y) > 0)
            s = std::min(s, std::abs(z_at(x, y) - z));
        }
        if (std::isfinite(s)) slope = std::max(slope, s);
      }
      const double noise = kSkinNoiseSigmas * std::sqrt(2 * u.variance(z));
      if (std::abs(q.z - z) > g.tolerance * z + slope + noise) continue;
      if (color_gap(from.color(p), to.color(t)) > kCarryColorGap) continue;
      to.carried += !to.object[t];
      to.object[t] = 1, to.reached[t] = 1;
      to.seeds.push_back(std::uint32_t(t));
    }
  }
}

// Seeds, in every reference, the core pixels that may be taken, are not grown from yet and lie
// near a pixel some reference grew from, of their hue (chroma_gap within kCarryColorGap): parts
// of the object that no reference sees together with the rest (a chair's legs under the table)
// join by their 3D nearness. Near: in the 3x3x3 cells of size `eps` (scene units) around it.
// Per cell a few hues of the grown pixels in it are kept (kLinkHues, the first ones unlike those
// before them, in reference and pixel order), so the result does not depend on the threads.
bool link_3d(const Grow& g, ThreadPool& pool, std::vector<Ref>& refs, double eps) {
  const auto cell = [&](const glm::dvec3& p) { return glm::i64vec3(glm::floor(p / eps)); };
  const auto key = [](const glm::i64vec3& c) {
    return std::uint64_t(c.x & 0x1fffff) << 42 | std::uint64_t(c.y & 0x1fffff) << 21 |
           std::uint64_t(c.z & 0x1fffff);
  };
  std::unordered_map<std::uint64_t, std::vector<const float*>> hues;
  Box grown;
  for (const Ref& r : refs) {
    for (std::size_t p = 0; p < r.reached.size(); ++p) {
      if (!r.reached[p]) continue;
      const glm::dvec3 at = world_point(r.info->camera, pixel_center(int(p % r.w())),
                                        pixel_center(int(p / r.w())), r.disparity(p));
      grown.add(at);
      std::vector<const float*>& h = hues[key(cell(at))];
      if (h.size() >= kLinkHues) continue;
      bool known = false;
      for (const float* c : h) known = known || chroma_gap(c, r.color(p)) <= kCarryColorGap / 2;
      if (!known) h.push_back(r.color(p));
    }
  }
  if (grown.empty()) return false;
  grown.lo -= glm::dvec3(eps), grown.hi += glm::dvec3(eps);
  for_each_task(pool, refs.size(), [&](std::size_t k) {
    Ref& r = refs[k];
    const Rect rect = image_rect(r.info->camera, grown);
    for (int j = rect.y0; j < rect.y1; ++j) {
      for (int i = rect.x0; i < rect.x1; ++i) {
        const std::size_t p = std::size_t(j) * r.w() + i;
        const float d = r.disparity(p);
        if (r.reached[p] || !r.on[p] || !(d > 0) || is_sky(d)) continue;
        const glm::dvec3 at = world_point(r.info->camera, pixel_center(i), pixel_center(j), d);
        if (!grown.contains(at) || !g.limit.contains(at)) continue;
        const glm::i64vec3 c = cell(at);
        bool near = false;
        for (int n = 0; n < 27 && !near; ++n) {
          const auto it = hues.find(key(c + glm::i64vec3(n % 3 - 1, n / 3 % 3 - 1, n / 9 - 1)));
          if (it == hues.end()) continue;
          for (const float* h : it->second)
            near = near || chroma_gap(h, r.color(p)) <= kCarryColorGap;
        }
        if (!near || !core(r, p) || !may_take(g, r, p)) continue;
        r.carried += !r.object[p];
        r.object[p] = 1, r.reached[p] = 1;
        r.seeds.push_back(std::uint32_t(p));
      }
    }
  });
  bool any = false;
  for (const Ref& r : refs) any = any || !r.seeds.empty();
  return any;
}

}  // namespace

namespace {

// The seeds of sublayer q per component: the pixels of `given` whose 4 neighbours are in it
// too (empty where none); returns the box of all of `given`, in the scene's frame (the
// references').
Box seed_box(const State& state, const DrawList& list, const std::vector<Mask>& given,
             std::vector<std::vector<std::uint32_t>>& seeds,
             const std::vector<const ComponentData*>& data) {
  Box box;
  seeds.assign(state.components.size(), {});
  for (std::size_t c = 0; c < state.components.size(); ++c) {
    const Mask& seed = given[c];
    if (seed.empty() || !data[c]) continue;
    const ComponentInfo& info = component_info(list.scenes, state, c);
    const int w = info.camera.width, h = info.camera.height;
    for (int j = 0; j < h; ++j) {
      for (int i = 0; i < w; ++i) {
        const std::size_t p = std::size_t(j) * w + i;
        if (!seed[p]) continue;
        const float d = data[c]->disparity.pixels[p];
        box.add(world_point(info.camera, pixel_center(i), pixel_center(j), d));
        if (i == 0 || j == 0 || i + 1 == w || j + 1 == h) continue;
        if (seed[p] && seed[p - 1] && seed[p + 1] && seed[p - w] && seed[p + w])
          seeds[c].push_back(std::uint32_t(p));
      }
    }
  }
  return box;
}

// Whether `cam` may see some point of `box`.
bool may_see(const Camera& cam, const Box& box) {
  const Rect r = image_rect(cam, box);
  return r.x0 < r.x1 && r.y0 < r.y1;
}

}  // namespace

Result<GrowStats> grow_whole(ThreadPool& pool, const State& state, const DrawList& list,
                             std::span<const GuardView> guard_views, const GrowOptions& options,
                             const std::vector<std::vector<Mask>>& given,
                             std::vector<const ComponentData*> data,
                             std::vector<const Image*> colors, Hits& hits) {
  GrowStats stats;
  const Layer& layer = state.layers[state.active_layer];
  const DepthUncertainty noise = widest_uncertainty(list);
  std::vector<Guard> guards;
  for (const GuardView& v : guard_views) guards.push_back(make_guard(v, options.tolerance, noise));
  // Components' pixels: the draw list's, or read here (owned), when a sublayer needs them.
  data.resize(state.components.size(), nullptr);
  for (const DrawItem& it : list.items) data[it.component] = it.data;
  std::vector<std::unique_ptr<ComponentData>> owned;
  for (std::size_t q = 0; q < layer.sublayers.size(); ++q) {
    const Sublayer& sub = layer.sublayers[q];
    // Hits of components the list lacks: read them first, for the seeds' box.
    std::vector<std::size_t> wanted;
    for (std::size_t c = 0; c < state.components.size(); ++c) {
      if (!data[c] && !given[q][c].empty()) wanted.push_back(c);
    }
    const auto read = [&](const std::vector<std::size_t>& cs) -> Status {
      std::vector<const ComponentInfo*> infos;
      for (std::size_t c : cs) infos.push_back(&component_info(list.scenes, state, c));
      auto loaded = load_components(infos, pool.size(), false);
      for (std::size_t k = 0; k < cs.size(); ++k) {
        if (!loaded[k]) return fail_with(state.components[cs[k]].name, loaded[k].error());
        owned.push_back(std::make_unique<ComponentData>(std::move(*loaded[k])));
        data[cs[k]] = owned.back().get();
      }
      return {};
    };
    IBR_CHECK(read(wanted));
    std::vector<std::vector<std::uint32_t>> seeds;
    Box box = seed_box(state, list, given[q], seeds, data);
    if (box.empty()) continue;
    const glm::dvec3 size = box.hi - box.lo;
    const double reach = options.limit >= 0 ? options.limit : std::max({size.x, size.y, size.z});
    box.lo -= glm::dvec3(reach), box.hi += glm::dvec3(reach);
    // The references that may see the box, read where the list lacks them.
    std::vector<std::size_t> comps;
    wanted.clear();
    for (std::size_t c = 0; c < state.components.size(); ++c) {
      if (sub.masks[c] == "none" || c >= list.drawn.size() || !list.drawn[c]) continue;
      if (!may_see(component_info(list.scenes, state, c).camera, box)) continue;
      comps.push_back(c);
      if (!data[c]) wanted.push_back(c);
    }
    IBR_CHECK(read(wanted));
    std::vector<Ref> refs(comps.size());
    for_each_task(pool, comps.size(), [&](std::size_t k) {
      Ref& r = refs[k];
      r.c = comps[k];
      r.info = &component_info(list.scenes, state, r.c);
      r.data = data[r.c];
      r.colors = r.c < colors.size() && colors[r.c] ? colors[r.c] : &r.data->color;
      const std::size_t n = std::size_t(r.w()) * r.h();
      r.on = *decode_mask(sub.masks[r.c], r.w(), r.h());  // valid: checked on read
      r.object = hits.masks[q][r.c].empty() ? Mask(n, 0) : hits.masks[q][r.c];
      r.usable.assign(n, 0);
      r.core.assign(n, 0);
      for (const Guard& g : guards)
        r.to_guard.push_back(warp_matrix(r.info->camera, sub.world_from_object, g.view->camera));
      r.reached.assign(n, 0);
      for (const std::uint32_t p : seeds[r.c]) {
        if (core(r, p)) r.seeds.push_back(p), r.reached[p] = 1;
      }
    });
    for (const Ref& r : refs) stats.seeds += r.seeds.size();
    stats.references += refs.size();
    const Grow g{guards, box, state.render.skin_threshold * state.render.skin_threshold,
                 options.tolerance};
    // Grow and carry until nothing changes, link what lies near in 3D and grow again, then
    // attach the outline. (Letting the outline grow on joined a cup's handle, and ran every
    // object over the table: 1-6%.)
    const double eps = kLinkFraction * std::max({size.x, size.y, size.z});
    for (int link = 0; link <= kLinkRounds; ++link) {
      if (link > 0 && !link_3d(g, pool, refs, eps)) break;
      for (int round = 0; round < kMaxGrowRounds; ++round) {
        ++stats.rounds;
        for_each_task(pool, refs.size(), [&](std::size_t k) { grow(g, refs[k]); });
        for_each_task(pool, refs.size(), [&](std::size_t k) { carry(g, refs, refs[k]); });
        bool more = false;
        for (const Ref& r : refs) more = more || !r.seeds.empty();
        if (!more) break;
      }
    }
    for_each_task(pool, refs.size(), [&](std::size_t k) { attach_outline(g, refs[k]); });
    for (Ref& r : refs) {
      r.grown += r.carried;
      stats.grown += r.grown, stats.carried += r.carried;
      if (r.grown) hits.masks[q][r.c] = std::move(r.object);
    }
  }
  hits.count = 0;
  for (const auto& sub : hits.masks) {
    for (const Mask& m : sub)
      hits.count +=
          std::uint64_t(std::count_if(m.begin(), m.end(), [](std::uint8_t b) { return b != 0; }));
  }
  return stats;
}

}  // namespace ibr
