// Thesis §6.3.1 "Finding Normals": per-display-pixel normals from the display z-buffer, the
// mean of the unit normals of the four triangles a pixel forms with its 4-neighbours, the
// triangles with an edge longer than the threshold left out (they are skins joining distinct
// objects). Conventions: core/conventions.hpp.
//
// Numerics. The 3D point of pixel (x, y) with z-depth z is eyep + z r with r = P (x, y, 1)
// (canonical P). eyep cancels in every neighbour vector, so it is never added: the vectors are
// formed relative to the eye, and directly as differences, e.g.
//   e = c[i+1, j] - c[i, j] = z_e (r + du) - z r = (z_e - z) (r + du) + z du,
// and divided by z |du| (unit normals do not change; the threshold test |v| <= t z becomes
// |v| / (z |du|) <= t / |du|, and pixel-sized vectors are about 1 long whatever the units).
// So no large coordinate is ever subtracted from another, float arithmetic loses nothing to
// the distance of the scene from the origin or from the eye, and a scene 1e5 units away
// gives the same normals. Only P enters: two cameras with the same P at different eyes give
// bit-identical normals for the same z-buffer.
//
// Orientation. With e ~ +x, n ~ +y on the screen, the products n x w, e x n, s x e and w x s
// all point the same way, and det(c, e, n) = z z_e z_n det P: the triangle normal e x n faces
// away from the eye exactly when det P > 0, for every visible surface. Multiplying by
// -sign(det P) makes every normal face the camera.
#include "render/normals.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <glm/gtc/type_ptr.hpp>
#include <limits>
#include <thread>

#include "core/conventions.hpp"
#include "core/parallel.hpp"

namespace ibr {
namespace {

// 1 / sqrt(x) for x in [1e-30, 1e30]: the classic bit-level first guess and three Newton
// steps (to float precision). Only integer ops, IEEE * and - : it vectorizes (std::sqrt does
// not: GCC keeps its errno branch) and gives the same bits in every clone.
[[gnu::always_inline]] inline float rsqrt(float x) {
  float y = std::bit_cast<float>(0x5f3759dfu - (std::bit_cast<std::uint32_t>(x) >> 1));
  const float h = 0.5f * x;
  y = y * (1.5f - h * y * y);
  y = y * (1.5f - h * y * y);
  y = y * (1.5f - h * y * y);
  return y;
}

// v where ok, else +0 (also when v is NaN or infinite), by an integer mask: every float
// operation of the row loop then runs unconditionally, which GCC needs to if-convert and
// vectorize the loop (with -ftrapping-math it neither speculates nor re-hoists float
// operations that a select would have sunk into a branch).
[[gnu::always_inline]] inline float keep(bool ok, float v) {
  return std::bit_cast<float>(std::bit_cast<std::uint32_t>(v) & (0u - std::uint32_t(ok)));
}

// One display row: zu, zc, zd point at pixel 0 of the rows j-1, j, j+1 of the padded,
// sanitized z-buffer (holes, NaN and infinities are 0; index -1 and n exist and are 0).
// base, du, dv: r of pixel 0's center and the columns of P, all scaled by k = 1 / |du| so
// that a pixel-sized vector is about 1 long; t2 = (threshold k)^2. Writes n unit normals (or
// 0) to out, x y z interleaved. Branch-free so that it vectorizes; IEEE +, -, *, / give the
// same bits in every clone (no FMA contraction: -std=c++23), so the result does not depend
// on the instruction set chosen at run time.
__attribute__((target_clones("avx2", "default"))) void normals_row(
    const float* __restrict zu, const float* __restrict zc, const float* __restrict zd, int n,
    const float* __restrict base, const float* __restrict du, const float* __restrict dv,
    float sigma, float t2, float* __restrict out) {
  // A cross product whose squared length lies outside [kTiny, kHuge] is left out: degenerate
  // (collinear) or, with an absurd threshold, beyond float range (normal edges are ~1 here).
  constexpr float kTiny = 1e-30f, kHuge = 1e30f;
  const float ux = du[0], uy = du[1], uz = du[2];
  const float vx = dv[0], vy = dv[1], vz = dv[2];
  for (int i = 0; i < n; ++i) {
    const float fi = static_cast<float>(i);
    const float rx = base[0] + fi * ux, ry = base[1] + fi * uy, rz = base[2] + fi * uz;
    const float z = zc[i], ze = zc[i + 1], zw = zc[i - 1], zn = zd[i], zs = zu[i];
    const bool zok = z > 0;
    const float q = 1.f / z;  // inf on holes: every result there is masked out
    // Neighbour vectors divided by z |du| (see the file comment).
    const float ae = (ze - z) * q, aw = (zw - z) * q, an = (zn - z) * q, as = (zs - z) * q;
    const float ex = ae * (rx + ux) + ux, ey = ae * (ry + uy) + uy, ez = ae * (rz + uz) + uz;
    const float wx = aw * (rx - ux) - ux, wy = aw * (ry - uy) - uy, wz = aw * (rz - uz) - uz;
    const float nx_ = an * (rx + vx) + vx, ny_ = an * (ry + vy) + vy, nz_ = an * (rz + vz) + vz;
    const float sx = as * (rx - vx) - vx, sy = as * (ry - vy) - vy, sz = as * (rz - vz) - vz;
    const bool oke = zok & (ze > 0) & (ex * ex + ey * ey + ez * ez <= t2);
    const bool okw = zok & (zw > 0) & (wx * wx + wy * wy + wz * wz <= t2);
    const bool okn = zok & (zn > 0) & (nx_ * nx_ + ny_ * ny_ + nz_ * nz_ <= t2);
    const bool oks = zok & (zs > 0) & (sx * sx + sy * sy + sz * sz <= t2);
    float sumx = 0.f, sumy = 0.f, sumz = 0.f;
    // Adds the unit cross product a x b when `ok` (and it is in range).
    auto add = [&](bool ok, float ax, float ay, float az, float bx, float by, float bz) {
      const float cx = ay * bz - az * by, cy = az * bx - ax * bz, cz = ax * by - ay * bx;
      const float l2 = cx * cx + cy * cy + cz * cz;
      const bool use = ok & (l2 >= kTiny) & (l2 <= kHuge);
      const float inv = rsqrt(l2);
      sumx += keep(use, cx * inv);
      sumy += keep(use, cy * inv);
      sumz += keep(use, cz * inv);
    };
    add(okn & okw, nx_, ny_, nz_, wx, wy, wz);  // n x w
    add(oke & okn, ex, ey, ez, nx_, ny_, nz_);  // e x n
    add(oks & oke, sx, sy, sz, ex, ey, ez);     // s x e
    add(okw & oks, wx, wy, wz, sx, sy, sz);     // w x s
    // The sum of 1 to 4 unit vectors facing the camera: its squared length is in (0, 16].
    const float l2 = sumx * sumx + sumy * sumy + sumz * sumz;
    const bool use = zok & (l2 >= kTiny);
    const float inv = sigma * rsqrt(l2);
    out[3 * i] = keep(use, sumx * inv);
    out[3 * i + 1] = keep(use, sumy * inv);
    out[3 * i + 2] = keep(use, sumz * inv);
  }
}

}  // namespace

NormalMap normals_from_z(const Image& z, const Camera& display, ThreadPool& pool, double threshold,
                         int threads) {
  NormalMap out;
  out.width = z.width;
  out.height = z.height;
  const int w = z.width, h = z.height;
  if (w <= 0 || h <= 0 || z.channels <= 0) return out;
  out.n.resize(std::size_t(w) * h);  // every element is written below
  threads = band_threads(pool, threads, h);

  // The z-buffer with a border of holes, holes and non-finite values as 0.
  const std::size_t pw = std::size_t(w) + 2;
  std::vector<float> padded(pw * (h + 2), 0.f);
  // P scaled by k = 1 / |du|: pixel-sized vectors about 1 long, whatever the units and field.
  const double k = 1.0 / glm::length(display.P[0]);
  const glm::dvec3 du = k * display.P[0], dv = k * display.P[1], vp = k * display.P[2];
  const float duf[3] = {float(du.x), float(du.y), float(du.z)};
  const float dvf[3] = {float(dv.x), float(dv.y), float(dv.z)};
  const float sigma = glm::determinant(display.P) > 0 ? -1.f : 1.f;
  // |v| / z <= threshold, squared and in the scaled units; a negative (or NaN) threshold
  // accepts no edge.
  const float t2 = threshold >= 0 ? static_cast<float>(threshold * k * threshold * k) : -1.f;
  run_threads(pool, threads, [&](int t) {
    for (int j = h * t / threads; j < h * (t + 1) / threads; ++j) {
      float* row = padded.data() + (j + 1) * pw + 1;
      const float* in = z.pixels.data() + z.index(0, j);
      auto clean = [](float v) {  // not NaN, not infinite, positive
        return v > 0 && v <= std::numeric_limits<float>::max() ? v : 0.f;
      };
      if (z.channels == 1) {  // the usual case, contiguous: vectorizes
        for (int i = 0; i < w; ++i) row[i] = clean(in[i]);
      } else {
        for (int i = 0; i < w; ++i) row[i] = clean(in[std::size_t(i) * z.channels]);
      }
    }
  });
  run_threads(pool, threads, [&](int t) {
    for (int j = h * t / threads; j < h * (t + 1) / threads; ++j) {
      const glm::dvec3 r0 = vp + pixel_center(0) * du + pixel_center(j) * dv;
      const float base[3] = {float(r0.x), float(r0.y), float(r0.z)};
      const float* zc = padded.data() + (j + 1) * pw + 1;
      normals_row(zc - pw, zc, zc + pw, w, base, duf, dvf, sigma, t2,
                  glm::value_ptr(out.n[std::size_t(j) * w]));
    }
  });
  return out;
}

}  // namespace ibr
