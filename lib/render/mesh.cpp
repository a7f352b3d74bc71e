// The meshes of mesh.hpp: thesis §4.6 (triangle meshes of pixel quads), §4.7 (skin removal by
// the Threshold lever), planar quads merged in quad-tree blocks (the regular-grid terrain
// simplification of Lindstrom et al., "Real-time, continuous level of detail rendering of
// height fields", SIGGRAPH 1996, with an exact planarity test instead of a view-dependent
// error, and zero-area seams instead of restricted splits against T-junctions). Row bands on
// every hardware thread, concatenated in band order so nothing depends on the thread count.
#include "render/mesh.hpp"

#include <algorithm>
#include <cmath>

#include "core/parallel.hpp"
#include "core/timer.hpp"
#include "render/content_key.hpp"
#include "render/disk_cache.hpp"

namespace ibr {
namespace {

bool on(const DrawItem& item, std::size_t k) {
  return item.data->disparity.pixels[k] > 0 && (!item.mask || (*item.mask)[k]);
}

// Whether the display x, y of three vertices are finite, as the culling's integer casts need
// (a display camera 1e20 units away makes them inf or NaN in float): one sum, since an
// infinity or NaN anywhere makes it non-finite (as does an overflow, which is conservative).
bool finite_xy(const float* a, const float* b, const float* c) {
  return std::isfinite(double(a[0]) + a[1] + b[0] + b[1] + c[0] + c[1]);
}

}  // namespace

bool ViewCull::may_cover(std::uint32_t ia, std::uint32_t ib, std::uint32_t ic) const {
  const float *a = xyz + 3 * std::size_t(ia), *b = xyz + 3 * std::size_t(ib),
              *c = xyz + 3 * std::size_t(ic);
  if (!(a[2] > 0 && b[2] > 0 && c[2] > 0)) return true;  // let the GPU clip it
  if (!finite_xy(a, b, c)) return true;  // (a far display camera) nothing to cull on
  // llvmpipe snaps vertices to 1/256 px; a margin of 1/64 px stays clear of any snapping.
  const float e = 1.f / 64;
  // The box, clamped to the display plus a margin; floor without a libm call (generic x86-64
  // has no rounding instruction): truncation after an offset that makes the value positive.
  const double ox = width + 8.0, oy = height + 8.0;
  auto cx = [&](float v) { return std::clamp(double(v), -2.0, width + 2.0); };
  auto cy = [&](float v) { return std::clamp(double(v), -2.0, height + 2.0); };
  auto floor_x = [&](double v) { return int(v + ox) - int(ox); };
  auto floor_y = [&](double v) { return int(v + oy) - int(oy); };
  const double x0 = cx(std::min(a[0], std::min(b[0], c[0])) - e);
  const double x1 = cx(std::max(a[0], std::max(b[0], c[0])) + e);
  const double y0 = cy(std::min(a[1], std::min(b[1], c[1])) - e);
  const double y1 = cy(std::max(a[1], std::max(b[1], c[1])) + e);
  // Pixel centers k + 0.5 in [x0, x1]: ceil(x0 - 0.5) <= k <= floor(x1 - 0.5), inside the
  // display; ceil(v) = -floor(-v).
  const int kx0 = std::max(-floor_x(0.5 - x0), 0), kx1 = std::min(floor_x(x1 - 0.5), width - 1);
  const int ky0 = std::max(-floor_y(0.5 - y0), 0), ky1 = std::min(floor_y(y1 - 0.5), height - 1);
  if (kx0 > kx1 || ky0 > ky1) return false;
  if ((kx1 - kx0 + 1) * (ky1 - ky0 + 1) > 4) return true;  // big enough: certainly drawn
  // Few candidate centers: test each against the three edges. A triangle is culled only when
  // every candidate lies outside some edge by more than e (so GL's fill rule at an edge can
  // never be contradicted); zero-area triangles make no fragment at all.
  const double ax = a[0], ay = a[1], bx = b[0], by = b[1], qx = c[0], qy = c[1];
  const double area2 = (bx - ax) * (qy - ay) - (by - ay) * (qx - ax);
  if (area2 == 0) return false;
  const double sgn = area2 > 0 ? 1.0 : -1.0;
  const double ex[3] = {bx - ax, qx - bx, ax - qx}, ey[3] = {by - ay, qy - by, ay - qy};
  const double ox_[3] = {ax, bx, qx}, oy_[3] = {ay, by, qy};
  double margin[3];
  for (int k = 0; k < 3; ++k) margin[k] = -double(e) * std::sqrt(ex[k] * ex[k] + ey[k] * ey[k]);
  for (int ky = ky0; ky <= ky1; ++ky) {
    for (int kx = kx0; kx <= kx1; ++kx) {
      const double px = kx + 0.5, py = ky + 0.5;
      bool inside = true;
      for (int k = 0; k < 3 && inside; ++k) {
        inside = sgn * (ex[k] * (py - oy_[k]) - ey[k] * (px - ox_[k])) >= margin[k];
      }
      if (inside) return true;
    }
  }
  return false;
}

bool ViewCull::seam_may_cover(std::uint32_t ia, std::uint32_t ib, std::uint32_t ic) const {
  const float *a = xyz + 3 * std::size_t(ia), *b = xyz + 3 * std::size_t(ib),
              *c = xyz + 3 * std::size_t(ic);
  if (!(a[2] > 0 && b[2] > 0 && c[2] > 0)) return true;  // let the GPU clip it
  if (!finite_xy(a, b, c)) return true;
  // In the frame of the segment's longer axis u (v the other): the centers within r of the
  // line whose u lies within r of the segment's, a superset of those within r of the segment.
  const bool along_x = std::abs(c[0] - a[0]) >= std::abs(c[1] - a[1]);
  const int iu = along_x ? 0 : 1, iv = 1 - iu;
  const double u0 = a[iu], v0 = a[iv], du = double(c[iu]) - u0, dv = double(c[iv]) - v0;
  const double len = std::sqrt(du * du + dv * dv);
  if (!(len > 0)) return true;  // a point: the GPU makes no fragment of it, or decides
  const double off = std::abs(du * (double(b[iv]) - v0) - dv * (double(b[iu]) - u0)) / len;
  // 1/128 px: four times what llvmpipe's 1/256 px snapping moves an edge. The triangle lies
  // within off of the segment.
  const double r = 1.0 / 128 + 2 * off;
  const double slope = dv / du, reach = r * len / std::abs(du);  // r / cos at fixed u
  if (reach >= 0.5) return true;                                 // some center in every column
  const int nu = along_x ? width : height, nv = along_x ? height : width;
  // (Clamped on both sides, so that a segment far off the display casts no huge value to int.)
  const double lo = std::clamp(std::min(u0, u0 + du) - r, -1.0, nu + 1.0);
  const double hi = std::clamp(std::max(u0, u0 + du) + r, -1.0, nu + 1.0);
  // Centers u = k + 0.5 in [lo, hi] (floor without a libm call: truncation of values made
  // positive); at each, whether the center nearest the line's v, m + 0.5 with m = floor(v),
  // is within reach of it.
  const int f0 = int(lo + 1.5) - 2;  // floor(lo - 0.5), lo >= -1
  const int k0 = std::max(f0 + (f0 < lo - 0.5), 0), k1 = std::min(int(hi + 7.5) - 8, nu - 1);
  double v = v0 + (k0 + 0.5 - u0) * slope;
  for (int k = k0; k <= k1; ++k, v += slope) {
    if (!(v > -1.0 && v < nv + 1.0)) continue;
    const int m = int(v + 8.0) - 8;
    if (m >= 0 && m < nv && std::abs(m + 0.5 - v) <= reach) return true;
  }
  return false;
}

namespace {

// One row of pixels for the skin test, structure of arrays: the reference rays (base + P0 i)
// and the points relative to the eye (ray / disparity; disparity 1 where off, so no pixel
// divides by zero), and whether each pixel is on and valid.
struct SkinRow {
  std::vector<double> rx, ry, rz, px, py, pz;
  std::vector<std::uint8_t> ok;
  // Captured depth: per pixel, kSkinNoiseSigmas standard deviations of its point along its
  // ray (sigma(z) |ray|, the step's rounding included), squared; empty for exact depth.
  std::vector<double> noise2;
  explicit SkinRow(int w) : rx(w), ry(w), rz(w), px(w), py(w), pz(w), ok(w) {}
};

// SkinRow::noise2 of row `d` (its rays filled) under `u`.
void skin_noise(const float* d, const DepthUncertainty& u, SkinRow& r) {
  const std::size_t w = r.rx.size();
  r.noise2.resize(w);
  for (std::size_t i = 0; i < w; ++i) {
    const double z = d[i] > 0 ? 1.0 / double(d[i]) : 0.0;
    const double rr = r.rx[i] * r.rx[i] + r.ry[i] * r.ry[i] + r.rz[i] * r.rz[i];
    r.noise2[i] = kSkinNoiseSigmas * kSkinNoiseSigmas * u.variance(z) * rr;
  }
}

// Fills one SkinRow (its arrays passed one by one, so the loop vectorizes) from pixel row d
// (and its mask row, or null), whose rays are base + p0 i.
__attribute__((target_clones("avx2", "default"))) void skin_row(
    const float* __restrict d, const std::uint8_t* __restrict mask, int w, const double* base,
    const double* p0, double* __restrict rx, double* __restrict ry, double* __restrict rz,
    double* __restrict px, double* __restrict py, double* __restrict pz,
    std::uint8_t* __restrict ok) {
  for (int i = 0; i < w; ++i) {
    const double di = double(i);
    const double x = base[0] + p0[0] * di, y = base[1] + p0[1] * di, z = base[2] + p0[2] * di;
    const bool on = d[i] > 0 && (!mask || mask[i]);
    const double dd = on ? double(d[i]) : 1.0;
    rx[i] = x, ry[i] = y, rz[i] = z;
    px[i] = x / dd, py[i] = y / dd, pz[i] = z / dd;
    ok[i] = on;
  }
}

// Thesis §4.7 for the quads of pixel rows j (a) and j + 1 (b), p3 = pixel (i, j): a quad is
// dropped when an edge from p3 runs along p3's reference ray, (r . v)^2 > T^2 |r|^2 |v|^2.
// With kNoisy (captured depth), of each edge's part along the ray, a = (r . v) / |r|, what
// the two pixels' noise explains, sqrt(noise2 p3 + noise2 k), is taken off first:
// (|a| - that)+^2 > T^2 ((|a| - that)+^2 + |v|^2 - a^2), which is the test above for noise 0.
// Writes kept[i] (four pixels on and not a skin) for i < w - 1; returns the quads with four
// pixels on, and adds the skins to `skins`. Branch-free so that it vectorizes; IEEE +, *, /
// in the same order as glm::dot give the same bits in every clone.
template <bool kNoisy>
[[gnu::always_inline]] inline std::uint64_t skin_quads_of(const SkinRow& a, const SkinRow& b, int w,
                                                          double t2, std::uint8_t* __restrict kept,
                                                          std::uint64_t& skins) {
  std::uint64_t four = 0, skin_count = 0;
  for (int i = 0; i + 1 < w; ++i) {
    const double rx = a.rx[i], ry = a.ry[i], rz = a.rz[i];
    const double qx = a.px[i], qy = a.py[i], qz = a.pz[i];
    const double rr = rx * rx + ry * ry + rz * rz;
    const double kx[3] = {a.px[i + 1], b.px[i], b.px[i + 1]};
    const double ky[3] = {a.py[i + 1], b.py[i], b.py[i + 1]};
    const double kz[3] = {a.pz[i + 1], b.pz[i], b.pz[i + 1]};
    bool skin = false;
    for (int k = 0; k < 3; ++k) {
      const double vx = kx[k] - qx, vy = ky[k] - qy, vz = kz[k] - qz;
      const double rv = rx * vx + ry * vy + rz * vz;
      if constexpr (kNoisy) {
        const double kn[3] = {a.noise2[i + 1], b.noise2[i], b.noise2[i + 1]};
        const double along2 = rv * rv / rr, across2 = vx * vx + vy * vy + vz * vz - along2;
        const double left = std::max(std::sqrt(along2) - std::sqrt(a.noise2[i] + kn[k]), 0.0);
        skin |= left * left > t2 * (left * left + std::max(across2, 0.0));
      } else {
        skin |= rv * rv > t2 * rr * (vx * vx + vy * vy + vz * vz);
      }
    }
    const bool all = a.ok[i] & a.ok[i + 1] & b.ok[i] & b.ok[i + 1];
    four += all;
    skin_count += all & skin;
    kept[i] = all & !skin;
  }
  skins += skin_count;
  return four;
}

__attribute__((target_clones("avx2", "default"))) std::uint64_t skin_quads(
    const SkinRow& a, const SkinRow& b, int w, double t2, std::uint8_t* __restrict kept,
    std::uint64_t& skins) {
  return skin_quads_of<false>(a, b, w, t2, kept, skins);
}

__attribute__((target_clones("avx2", "default"))) std::uint64_t skin_quads_noisy(
    const SkinRow& a, const SkinRow& b, int w, double t2, std::uint8_t* __restrict kept,
    std::uint64_t& skins) {
  return skin_quads_of<true>(a, b, w, t2, kept, skins);
}

// Phase 1, bands of quad rows: kept[j * w + i] for the quad of pixels (i..i+1, j..j+1): its four
// pixels on and valid, and not a skin.
BigVector<std::uint8_t> kept_quads(const DrawItem& item, double threshold, ThreadPool& pool,
                                   std::uint64_t& built_out, std::uint64_t& skins_out) {
  const Image& disp = item.data->disparity;
  const Camera& cam = item.info->camera;
  const int w = disp.width, h = disp.height;
  const double t2 = threshold * threshold;
  const int threads = pool.size();
  BigVector<std::uint8_t> kept(std::size_t(w) * h, 0);
  std::vector<std::uint64_t> built(threads, 0), skins(threads, 0);
  const double p0[3] = {cam.P[0].x, cam.P[0].y, cam.P[0].z};
  const bool noisy = !item.info->uncertainty.exact();
  for_each_band(pool, std::max(h - 1, 0), threads, [&](int t, int j0, int j1) {
    SkinRow r0(w), r1(w);
    auto row = [&](int j, SkinRow& r) {
      const glm::dvec3 b = cam.P[2] + cam.P[1] * pixel_center(j) + cam.P[0] * 0.5;
      const double base[3] = {b.x, b.y, b.z};
      const std::uint8_t* mask = item.mask ? item.mask->data() + std::size_t(j) * w : nullptr;
      skin_row(disp.pixels.data() + std::size_t(j) * w, mask, w, base, p0, r.rx.data(), r.ry.data(),
               r.rz.data(), r.px.data(), r.py.data(), r.pz.data(), r.ok.data());
      if (noisy) skin_noise(disp.pixels.data() + std::size_t(j) * w, item.info->uncertainty, r);
    };
    if (j0 < j1) row(j0, r1);
    for (int j = j0; j < j1; ++j) {
      std::swap(r0, r1);
      row(j + 1, r1);
      std::uint8_t* out = kept.data() + std::size_t(j) * w;
      built[t] += 2 * (noisy ? skin_quads_noisy(r0, r1, w, t2, out, skins[t])
                             : skin_quads(r0, r1, w, t2, out, skins[t]));
    }
  });
  for (int t = 0; t < threads; ++t) built_out += built[t], skins_out += 2 * skins[t];
  return kept;
}

struct Block {
  int x, y, s;  // quads [x, x + s) x [y, y + s)
};

// The quad-tree split of one part's kMaxBlock tiles into blocks (phase 2).
struct Blocker {
  const float* d;            // disparity, w per row
  int w, qw;                 // pixels and quads per row
  const std::uint32_t* sat;  // kept quads' summed-area table, (qw + 1) per row
  bool merge;

  std::uint32_t kept_in(int x0, int y0, int x1, int y1) const {  // quads [x0, x1) x [y0, y1)
    const std::size_t s = std::size_t(qw) + 1;
    return sat[y1 * s + x1] - sat[y0 * s + x1] - sat[y1 * s + x0] + sat[y0 * s + x0];
  }
  bool planar(const Block& b) const {
    const float* o = d + std::size_t(b.y) * w + b.x;
    const double d00 = o[0], gx = (double(o[b.s]) - d00) / b.s,
                 gy = (double(o[std::size_t(b.s) * w]) - d00) / b.s;
    for (int v = 0; v <= b.s; ++v) {
      const float* row = o + std::size_t(v) * w;
      const double base = d00 + gy * v;
      for (int u = 0; u <= b.s; ++u) {
        const double fit = base + gx * u;
        if (!(std::abs(row[u] - fit) <= kPlanarTolerance * fit)) return false;
      }
    }
    return true;
  }
  // Quads [x, x + s) x [y, y + s) clipped to columns < qw and rows < y_end.
  void split(int x, int y, int s, int y_end, std::vector<Block>& out) const {
    const int x1 = std::min(x + s, qw), y1 = std::min(y + s, y_end);
    if (x >= x1 || y >= y1) return;
    const std::uint32_t kept = kept_in(x, y, x1, y1);
    if (kept == 0) return;
    if (s == 1 || (merge && x1 == x + s && y1 == y + s && kept == std::uint32_t(s) * s &&
                   planar({x, y, s}))) {
      out.push_back({x, y, s});
      return;
    }
    const int h = s / 2;
    split(x, y, h, y_end, out), split(x + h, y, h, y_end, out);
    split(x, y + h, h, y_end, out), split(x + h, y + h, h, y_end, out);
  }
};

// Phase 2: per row of kMaxBlock tiles (at least one row), its blocks in split order; the rows
// are split in parallel.
std::vector<std::vector<Block>> block_rows(const Blocker& blocker, int qw, int qh, int tile_rows,
                                           ThreadPool& pool) {
  std::vector<std::vector<Block>> band(std::max(tile_rows, 1));
  for_each_task(pool, std::size_t(tile_rows), [&](std::size_t r) {
    const int y = int(r) * kMaxBlock;
    for (int x = 0; x < qw; x += kMaxBlock) blocker.split(x, y, kMaxBlock, qh, band[r]);
  });
  return band;
}

// Per pixel (j * w + i) of a w x h image: 1 at a corner of some block of `band`. Adds the quads
// inside blocks of more than one quad to `quads_merged`.
BigVector<std::uint8_t> block_corners(const std::vector<std::vector<Block>>& band, int w, int h,
                                      std::uint64_t& quads_merged) {
  BigVector<std::uint8_t> corner(std::size_t(w) * h, 0);
  for (const std::vector<Block>& blocks : band) {
    for (const Block& b : blocks) {
      const std::size_t a = std::size_t(b.y) * w + b.x, s = std::size_t(b.s);
      corner[a] = corner[a + s] = corner[a + s * w] = corner[a + s * w + s] = 1;
      if (b.s > 1) quads_merged += s * s;
    }
  }
  return corner;
}

// Per pixel of `item`: 1 at a lone point (on, with fewer than four kept quads around; `kept` as
// ItemTopology::kept). Adds each tile row's lone points to work[row] (tile_rows of them).
BigVector<std::uint8_t> lone_points(const DrawItem& item, const BigVector<std::uint8_t>& kept,
                                    int tile_rows, std::vector<std::uint64_t>& work) {
  const int w = item.data->disparity.width, h = item.data->disparity.height;
  BigVector<std::uint8_t> lone(std::size_t(w) * h, 0);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const std::size_t a = std::size_t(j) * w + i;
      if (!on(item, a)) continue;
      const int quads = (i > 0 && j > 0 && kept[a - w - 1]) + (j > 0 && kept[a - w]) +
                        (i > 0 && kept[a - 1]) + kept[a];
      lone[a] = quads < 4;
      work[std::min(j / kMaxBlock, std::max(tile_rows - 1, 0))] += lone[a];
    }
  }
  return lone;
}

// The pixel row, a tile-row boundary, that best balances the two parts' primitives (h when no
// boundary does): `work` holds each tile row's points; the blocks' triangles are added to it.
int balanced_split(const std::vector<std::vector<Block>>& band, int tile_rows, int h,
                   std::vector<std::uint64_t>& work) {
  for (std::size_t r = 0; r < band.size(); ++r) {
    for (const Block& b : band[r]) work[r] += b.s == 1 ? 2 : 4 * std::uint64_t(b.s);
  }
  std::uint64_t total = 0, above = 0, best = ~0ull;
  for (std::uint64_t v : work) total += v;
  int split = h;
  for (int r = 1; r < tile_rows; ++r) {
    above += work[r - 1];
    const std::uint64_t gap = above > total - above ? 2 * above - total : total - 2 * above;
    if (gap < best) best = gap, split = r * kMaxBlock;
  }
  return split;
}

constexpr std::uint32_t kNoVertex = ~0u;

// Phase 4 for one part, over pixels w per row: `corner` is block_corners', `index` maps each
// pixel to its vertex in `part` (kNoVertex where it has none, as finish() leaves it again).
struct PartBuilder {
  using Bounds = std::array<std::uint16_t, 4>;
  int w;
  const BigVector<std::uint8_t>& corner;
  std::vector<std::uint32_t>& index;
  ItemTopology::Part& part;
  std::vector<std::uint32_t> seams = {};  // after every other triangle (Part::first_seam)
  std::vector<Bounds> seam_blocks = {};
  std::vector<std::uint32_t> line = {};  // one edge's corners, in order
  std::vector<std::pair<std::size_t, std::size_t>> ranges = {};

  std::uint32_t at(int i, int j) const { return index[std::size_t(j) * w + i]; }

  // The part's vertices (the pixels its triangles and points use, ascending): the corners on
  // each of `blocks`' borders and the lone points of pixel rows < split (first part) or >= split.
  void add_vertices(const std::vector<Block>& blocks, const BigVector<std::uint8_t>& lone, int h,
                    bool first, int split) {
    BigVector<std::uint8_t> used(std::size_t(w) * h, 0);
    for (const Block& b : blocks) {  // the corners on each block's border
      const std::size_t a = std::size_t(b.y) * w + b.x, s = std::size_t(b.s);
      for (std::size_t k = 0; k <= s; ++k) {
        for (std::size_t q : {a + k, a + s * w + k, a + k * w, a + k * w + s}) used[q] = corner[q];
      }
    }
    for (int j = 0; j < h; ++j) {
      for (int i = 0; i < w; ++i) {
        const std::size_t a = std::size_t(j) * w + i;
        const bool point = lone[a] && (first ? j < split : j >= split);
        if (!used[a] && !point) continue;
        index[a] = std::uint32_t(part.vertices.size());
        part.vertices.push_back(std::uint32_t(a));
        if (point) part.points.push_back(index[a]);
      }
    }
  }

  // Block b's triangles, and its seams (kept for finish()); its vertices are added.
  void add_block(const Block& b) {
    const int x1 = b.x + b.s, y1 = b.y + b.s;
    const Bounds bounds = {std::uint16_t(b.x), std::uint16_t(b.y), std::uint16_t(x1),
                           std::uint16_t(y1)};
    // Every block's triangles start at its bottom-left corner: the GL's provoking vertex,
    // which carries the block to the fragments (gl_cache.hpp). One quad: thesis §4.6's two
    // triangles, (a, c, b) and (b, c, d), as (c, b, a) and (c, d, b).
    if (b.s == 1) {
      const std::size_t a = std::size_t(b.y) * w + b.x;
      const std::uint32_t ia = index[a], ib = index[a + 1], ic = index[a + w],
                          id = index[a + w + 1];
      part.triangles.insert(part.triangles.end(), {ic, ib, ia, ic, id, ib});
      part.blocks.insert(part.blocks.end(), {bounds, bounds});
      return;
    }
    // The block's two triangles over its four corners, as a quad's; then, along each edge
    // with corners of finer neighbours on it, seams over them: triangles of no area in exact
    // arithmetic (the corners lie on the edge's chord, the block being planar) that fill,
    // once warped and rounded, the slivers between the chord and the neighbours' edges,
    // vertex for vertex.
    const std::uint32_t tl = at(b.x, b.y), tr = at(x1, b.y), bl = at(b.x, y1), br = at(x1, y1);
    part.triangles.insert(part.triangles.end(), {bl, tr, tl, bl, br, tr});
    part.blocks.insert(part.blocks.end(), {bounds, bounds});
    add_edge_seams(b, bounds, x1, b.y, 0, 1);   // right, down
    add_edge_seams(b, bounds, x1, y1, -1, 0);   // bottom, left
    add_edge_seams(b, bounds, b.x, y1, 0, -1);  // left, up
    add_edge_seams(b, bounds, b.x, b.y, 1, 0);  // top, right
  }

  // The seams of one edge of block b: b.s steps of (di, dj) from its corner (i0, j0).
  void add_edge_seams(const Block& b, const Bounds& bounds, int i0, int j0, int di, int dj) {
    line.clear();
    for (int k = 0; k <= b.s; ++k) {
      const int i = i0 + k * di, j = j0 + k * dj;
      if (k == 0 || k == b.s || corner[std::size_t(j) * w + i]) line.push_back(at(i, j));
    }
    // The polygon of the edge's corners, closed by its chord, split in halves: triangle
    // (first, middle, last) of each index range, then its two halves. Each level's
    // triangles together span the edge once, so the seams total O(s log s) in length (a
    // fan from the first corner would total O(s^2)): less for the culling and the
    // rasterizer, whose cost follows a triangle's length even when it covers no pixel.
    ranges.assign(1, {0, line.size() - 1});
    while (!ranges.empty()) {
      const auto [lo, hi] = ranges.back();
      ranges.pop_back();
      if (hi - lo < 2) continue;
      const std::size_t mid = (lo + hi) / 2;
      seams.insert(seams.end(), {line[lo], line[mid], line[hi]});
      seam_blocks.push_back(bounds);
      ranges.push_back({mid, hi});
      ranges.push_back({lo, mid});
    }
  }

  // The seams after every block's triangles; `index` back to kNoVertex.
  void finish() {
    part.first_seam = std::uint32_t(part.blocks.size());
    part.triangles.insert(part.triangles.end(), seams.begin(), seams.end());
    part.blocks.insert(part.blocks.end(), seam_blocks.begin(), seam_blocks.end());
    for (std::uint32_t a : part.vertices) index[a] = kNoVertex;
  }
};

}  // namespace

BigVector<std::uint32_t> summed_area(const std::uint8_t* values, int width, int height,
                                     std::size_t stride) {
  const std::size_t s = std::size_t(width) + 1;
  BigVector<std::uint32_t> sat(s * (std::size_t(height) + 1), 0);
  for (int j = 0; j < height; ++j) {
    std::uint32_t run = 0;
    for (int i = 0; i < width; ++i) {
      run += values[std::size_t(j) * stride + i] != 0;
      sat[(std::size_t(j) + 1) * s + i + 1] = sat[std::size_t(j) * s + i + 1] + run;
    }
  }
  return sat;
}

ItemTopology build_topology(const DrawItem& item, double threshold, bool merge, int split,
                            ThreadPool& pool) {
  const Image& disp = item.data->disparity;
  const int w = disp.width, h = disp.height;
  ItemTopology topo;
  if (w < 1 || h < 1) return topo;
  topo.kept = kept_quads(item, threshold, pool, topo.triangles_built, topo.triangles_skin);
  const BigVector<std::uint8_t>& kept = topo.kept;
  const int qw = std::max(w - 1, 0), qh = std::max(h - 1, 0);
  const BigVector<std::uint32_t> sat = summed_area(kept.data(), qw, qh, std::size_t(w));
  // Phase 2: blocks, tile rows in parallel, concatenated in order.
  const Blocker blocker{disp.pixels.data(), w, qw, sat.data(), merge};
  const int tile_rows = (qh + kMaxBlock - 1) / kMaxBlock;
  const std::vector<std::vector<Block>> band = block_rows(blocker, qw, qh, tile_rows, pool);
  // Phase 3: vertices, the corners of every block and the lone points (on pixels with fewer
  // than four kept quads around: a sample exactly on a bottom or right mesh edge belongs to no
  // triangle under GL's fill rule, so it is also drawn as a point, behind any triangle at the
  // same depth: the z-test is strict).
  const BigVector<std::uint8_t> corner = block_corners(band, w, h, topo.quads_merged);
  std::vector<std::uint64_t> work(std::max(tile_rows, 1), 0);  // primitives per tile row
  const BigVector<std::uint8_t> lone = lone_points(item, kept, tile_rows, work);
  // The split: the given row, or (split < 0) the tile-row boundary that best balances the
  // primitives (triangles about 2 per quad or 1 per border corner of a block, and points)
  // of the two parts. A tile-row boundary is a block boundary, so the blocks stay as built.
  if (split < 0) split = balanced_split(band, tile_rows, h, work);
  // A given split inside the image is rounded down to the tile grid.
  split = split >= h ? h : std::max(split, 0) / kMaxBlock * kMaxBlock;
  topo.split = split;
  std::array<std::vector<Block>, 2> blocks;
  for (const std::vector<Block>& b : band) {
    for (const Block& block : b) blocks[block.y < split ? 0 : 1].push_back(block);
  }
  // Phase 4, per part: its vertices (the pixels its triangles and points use, ascending);
  // each block's triangles (PartBuilder).
  std::vector<std::uint32_t> index(std::size_t(w) * h, kNoVertex);
  for (int p = 0; p < 2; ++p) {
    PartBuilder builder{w, corner, index, topo.parts[p]};
    builder.add_vertices(blocks[p], lone, h, p == 0, split);
    for (const Block& b : blocks[p]) builder.add_block(b);
    builder.finish();
  }
  return topo;
}

const ItemTopology& MeshCache::get(const DrawItem& item, double threshold, bool merge, int split,
                                   ThreadPool& pool, const CacheFolder* folder) {
  return *obtain(item, threshold, merge, split, pool, folder, true);
}

const ItemTopology* MeshCache::try_get(const DrawItem& item, double threshold, bool merge,
                                       int split, ThreadPool& pool, const CacheFolder* folder) {
  return obtain(item, threshold, merge, split, pool, folder, false);
}

const ItemTopology* MeshCache::obtain(const DrawItem& item, double threshold, bool merge, int split,
                                      ThreadPool& pool, const CacheFolder* folder, bool wait) {
  const std::uint64_t k = topology_key(item, threshold, merge, split);
  Entry* e = nullptr;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    e = &topologies_.try_emplace(Key{item.component, k}).first->second;
    e->used = true;
  }
  // Made outside the map's lock, so the pool's threads build other items' topologies (and
  // help with this one's bands) meanwhile; a second asker of the same key waits for it.
  std::lock_guard<std::mutex> making(e->mutex);
  if (e->made) return &e->topology;
  ItemTopology t;
  if (folder) {
    const int w = item.data->disparity.width, h = item.data->disparity.height;
    std::optional<ItemTopology> stored = folder->load_topology(k, w, h);
    std::optional<CacheClaim> claimed;
    if (!stored) {
      claimed = wait ? std::optional(folder->claim(CacheKind::kTopology, k))
                     : folder->try_claim(CacheKind::kTopology, k);
      if (!claimed) return nullptr;
      stored = folder->load_topology(k, w, h);  // stored by a process that held the claim before
    }
    if (stored) {
      t = std::move(*stored);
      std::lock_guard<std::mutex> lock(mutex_);
      ++loads_;
    } else {
      t = build_topology(item, threshold, merge, split, pool);
      folder->store_topology(k, t);
    }
  } else {
    t = build_topology(item, threshold, merge, split, pool);
  }
  t.content_key = k;
  e->topology = std::move(t);
  e->made = true;
  return &e->topology;
}

void MeshCache::drop_unused() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::erase_if(topologies_, [](const auto& kv) { return !kv.second.used; });
  for (auto& [key, e] : topologies_) e.used = false;
}

ItemMesh build_mesh(const DrawItem& item, double threshold, RenderStats& stats,
                    const ViewCull* cull) {
  ThreadPool pool;
  const ItemTopology topo =
      build_topology(item, threshold, false, item.data->disparity.height, pool);
  ItemMesh mesh;
  for (const ItemTopology::Part& part : topo.parts) {
    for (std::size_t k = 0; k < part.triangles.size(); k += 3) {
      const std::uint32_t a = part.vertices[part.triangles[k]],
                          b = part.vertices[part.triangles[k + 1]],
                          c = part.vertices[part.triangles[k + 2]];
      if (cull && !cull->may_cover(a, b, c)) {
        ++stats.triangles_culled;
        continue;
      }
      mesh.triangles.insert(mesh.triangles.end(), {a, b, c});
    }
    for (std::uint32_t v : part.points) mesh.points.push_back(part.vertices[v]);
  }
  stats.triangles_built += topo.triangles_built;
  stats.triangles_skin += topo.triangles_skin;
  stats.triangles_drawn += mesh.triangles.size() / 3;
  stats.points_drawn += mesh.points.size();
  return mesh;
}

}  // namespace ibr
