// The CPU mesh building of render.hpp (build_mesh, ViewCull): thesis §4.6 (triangle meshes of
// pixel quads), §4.7 (skin removal by the Threshold lever), in row bands on every hardware
// thread, concatenated in band order so the mesh does not depend on the thread count.
#include <algorithm>
#include <cmath>

#include "core/parallel.hpp"
#include "core/timer.hpp"
#include "render/render.hpp"

namespace ibr {
namespace {

bool on(const DrawItem& item, std::size_t k) {
  return item.data->disparity.pixels[k] > 0 && (!item.mask || (*item.mask)[k]);
}

}  // namespace

bool ViewCull::may_cover(std::uint32_t ia, std::uint32_t ib, std::uint32_t ic) const {
  const float *a = xyz + 3 * std::size_t(ia), *b = xyz + 3 * std::size_t(ib),
              *c = xyz + 3 * std::size_t(ic);
  if (!(a[2] > 0 && b[2] > 0 && c[2] > 0)) return true;  // let the GPU clip it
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

ItemMesh build_mesh(const DrawItem& item, double threshold, RenderStats& stats,
                    const ViewCull* cull) {
  const Image& disp = item.data->disparity;
  const Camera& cam = item.info->camera;
  const int w = disp.width, h = disp.height;
  const int r0 = std::clamp(item.row_begin, 0, h),
            r1 = item.row_end < 0 ? h : std::clamp(item.row_end, r0, h);
  const double t2 = threshold * threshold;
  const int threads = hardware_threads();
  // Phase 1, bands of quad rows: which quads are kept (on, valid, not a skin). Quad row
  // r0 - 1 is examined too (pixel row r0's points depend on it) but not counted or drawn.
  std::vector<std::uint8_t> kept(std::size_t(w) * h, 0);
  std::vector<std::uint64_t> built(threads, 0), skins(threads, 0);
  const int q0 = std::max(r0 - 1, 0), q1 = std::min(r1, h - 1);
  for_each_band(std::max(q1 - q0, 0), threads, [&](int t, int j0, int j1) {
    j0 += q0, j1 += q0;
    // Per row: the reference ray of each pixel and its point relative to the eye
    // (ray / disparity); valid = on and with depth.
    std::vector<glm::dvec3> ray0(w), ray1(w), pt0(w), pt1(w);
    std::vector<std::uint8_t> ok0(w), ok1(w);
    auto row = [&](int j, std::vector<glm::dvec3>& ray, std::vector<glm::dvec3>& pt,
                   std::vector<std::uint8_t>& ok) {
      const glm::dvec3 base = cam.P[2] + cam.P[1] * pixel_center(j) + cam.P[0] * 0.5;
      const float* d = disp.pixels.data() + std::size_t(j) * w;
      for (int i = 0; i < w; ++i) {
        ray[i] = base + cam.P[0] * double(i);
        ok[i] = on(item, std::size_t(j) * w + i);
        pt[i] = ok[i] ? ray[i] / double(d[i]) : glm::dvec3(0.0);
      }
    };
    if (j0 < j1) row(j0, ray1, pt1, ok1);
    for (int j = j0; j < j1; ++j) {
      std::swap(ray0, ray1), std::swap(pt0, pt1), std::swap(ok0, ok1);
      row(j + 1, ray1, pt1, ok1);
      for (int i = 0; i + 1 < w; ++i) {
        const std::size_t a = std::size_t(j) * w + i;
        if (!(ok0[i] & ok0[i + 1] & ok1[i] & ok1[i + 1])) continue;
        const bool mine = j >= r0;
        built[t] += mine ? 2 : 0;
        // Thesis §4.7 with p3 = pixel (i, j): drop the quad when an edge from p3 runs along
        // p3's reference ray: (r . v)^2 > T^2 |r|^2 |v|^2.
        const glm::dvec3& r = ray0[i];
        const glm::dvec3& p3 = pt0[i];
        const double rr = glm::dot(r, r);
        bool skin = false;
        for (const glm::dvec3* pk : {&pt0[i + 1], &pt1[i], &pt1[i + 1]}) {
          const glm::dvec3 v = *pk - p3;
          const double rv = glm::dot(r, v);
          skin |= rv * rv > t2 * rr * glm::dot(v, v);
        }
        if (skin) {
          skins[t] += mine ? 2 : 0;
        } else {
          kept[a] = 1;
        }
      }
    }
  });
  // Phase 2, bands of rows: triangles of kept quads; points for pixels on the mesh's border.
  // A pixel inside the mesh (its four quads kept) is covered by its triangles; one on the
  // border may not be (a sample exactly on a bottom or right edge belongs to no triangle
  // under GL's fill rule), so it is also drawn as a point, behind any triangle at the same
  // depth (the z-test is strict).
  std::vector<std::vector<std::uint32_t>> tris(threads), pts(threads);
  std::vector<std::uint64_t> culled(threads, 0);
  for_each_band(r1 - r0, threads, [&](int t, int j0, int j1) {
    j0 += r0, j1 += r0;
    std::vector<std::uint32_t>& out = tris[t];
    out.resize(std::size_t(j1 - j0) * w * 6);
    std::uint32_t* o = out.data();
    for (int j = j0; j < j1; ++j) {
      for (int i = 0; i < w; ++i) {
        const std::size_t a = std::size_t(j) * w + i;
        if (kept[a] && j < h - 1) {
          const std::uint32_t ua = std::uint32_t(a), ub = ua + 1, uc = ua + std::uint32_t(w),
                              ud = uc + 1;
          const bool first = !cull || cull->may_cover(ua, uc, ub);
          o[0] = ua, o[1] = uc, o[2] = ub;
          o += first ? 3 : 0;
          const bool second = !cull || cull->may_cover(ub, uc, ud);
          o[0] = ub, o[1] = uc, o[2] = ud;
          o += second ? 3 : 0;
          culled[t] += !first + !second;
        }
        if (!on(item, a)) continue;
        const int quads = (i > 0 && j > 0 && kept[a - w - 1]) + (j > 0 && kept[a - w]) +
                          (i > 0 && kept[a - 1]) + kept[a];
        if (quads < 4) pts[t].push_back(std::uint32_t(a));
      }
    }
    out.resize(std::size_t(o - out.data()));
  });
  ItemMesh mesh;
  for (int t = 0; t < threads; ++t) {
    mesh.triangles.insert(mesh.triangles.end(), tris[t].begin(), tris[t].end());
    mesh.points.insert(mesh.points.end(), pts[t].begin(), pts[t].end());
    stats.triangles_built += built[t];
    stats.triangles_skin += skins[t];
    stats.triangles_culled += culled[t];
  }
  stats.triangles_drawn += mesh.triangles.size() / 3;
  stats.points_drawn += mesh.points.size();
  return mesh;
}

}  // namespace ibr
