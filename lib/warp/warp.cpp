#include "warp/warp.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <thread>

#include "core/parallel.hpp"

namespace ibr {

double disparity_of(const Camera& cam, double x, double y, double depth, DepthKind kind) {
  if (!(depth > 0) || !std::isfinite(depth)) return 0.0;
  if (kind == DepthKind::kZ) return 1.0 / depth;  // n_hat . P x_hat == 1 (canonical P)
  return glm::length(cam.ray(x, y)) / depth;
}

double depth_from_disparity(const Camera& cam, double x, double y, double delta, DepthKind kind) {
  if (is_sky(float(delta))) return std::numeric_limits<double>::infinity();
  if (kind == DepthKind::kZ) return 1.0 / delta;
  return glm::length(cam.ray(x, y)) / delta;
}

Image disparity_map(const Camera& cam, const Image& depth, DepthKind kind, double depth_scale,
                    double depth_max) {
  Image out(depth.width, depth.height, 1);
  for (int j = 0; j < depth.height; ++j) {
    for (int i = 0; i < depth.width; ++i) {
      out.at(i, j) = stored_disparity(cam, i, j, depth.at(i, j, 0), kind, depth_scale, depth_max);
    }
  }
  return out;
}

glm::dvec3 world_point(const Camera& cam, double x, double y, double delta) {
  return cam.eyep + cam.ray(x, y) / delta;
}

Projected project_h(const glm::dmat4& image_from_x, const glm::dvec4& point_h) {
  glm::dvec4 q = image_from_x * point_h;
  Projected p;
  double inv_c = 1.0 / q.z;
  double disp = q.w * inv_c;
  p.in_front = disp > 0 && disp < HUGE_VAL;
  if (p.in_front) {
    p.x = q.x * inv_c;
    p.y = q.y * inv_c;
    p.z = 1.0 / disp;
  }
  return p;
}

Projected project(const Camera& cam, const glm::dvec3& world) {
  return project_h(cam.image_from_world(), glm::dvec4(world, 1.0));
}

glm::dmat4 warp_matrix(const Camera& src, const glm::dmat4& world_from_object, const Camera& dst) {
  return dst.image_from_world() * world_from_object * src.world_from_image();
}

namespace {

// The per-pixel arithmetic of for_each_warped_pixel for pixel i of a row whose pixel 0 maps
// to `base`; returns the disparity read. Inlined into the row loops below so they vectorize.
[[gnu::always_inline]] inline double warp_pixel(float disparity, int i, const double* base,
                                                const double* a0, const double* a3, double& x,
                                                double& y, double& disp) {
  const double d = disparity;
  const double di = i;
  const double a = base[0] + di * a0[0] + d * a3[0];
  const double b = base[1] + di * a0[1] + d * a3[1];
  const double c = base[2] + di * a0[2] + d * a3[2];
  const double q = base[3] + di * a0[3] + d * a3[3];
  const double inv_c = 1.0 / c;
  disp = q * inv_c;
  x = a * inv_c;
  y = b * inv_c;
  return d;
}

// One reference row of splat_depth, pass 1: the per-pixel arithmetic of
// for_each_warped_pixel, written without branches so that it vectorizes. Writes for each
// pixel its destination index (-1 when it has no data, is behind the camera or lands
// outside) and its destination disparity. IEEE +, *, / and truncation give the same bits in
// every clone, so the result does not depend on the instruction set chosen at run time.
__attribute__((target_clones("avx2", "default"))) void warp_row(
    const float* __restrict disparity, int n, const double* __restrict base,
    const double* __restrict a0, const double* __restrict a3, double W, double H, int dst_w,
    std::int32_t* __restrict index, float* __restrict disp_out) {
  for (int i = 0; i < n; ++i) {
    double x, y, disp;
    const double d = warp_pixel(disparity[i], i, base, a0, a3, x, y, disp);
    const bool ok =
        (d > 0) & (disp > 0) & (disp < HUGE_VAL) & (x >= 0) & (x < W) & (y >= 0) & (y < H);
    const double xs = ok ? x : 0.0, ys = ok ? y : 0.0;
    const std::int32_t k = static_cast<std::int32_t>(ys) * dst_w + static_cast<std::int32_t>(xs);
    index[i] = ok ? k : -1;
    disp_out[i] = static_cast<float>(disp);
  }
}

// The same arithmetic, keeping the continuous position: x, y and the destination disparity,
// which is 0 for pixels without data or not in front of the destination. (GCC 12 does not
// vectorize this loop, "control flow in loop"; it feeds the GL modes, not the splat.)
__attribute__((target_clones("avx2", "default"))) void warp_row_xy(
    const float* __restrict disparity, int n, const double* __restrict base,
    const double* __restrict a0, const double* __restrict a3, double* __restrict x_out,
    double* __restrict y_out, float* __restrict disp_out) {
  for (int i = 0; i < n; ++i) {
    double x, y, disp;
    const double d = warp_pixel(disparity[i], i, base, a0, a3, x, y, disp);
    const bool ok = (d > 0) & (disp > 0) & (disp < HUGE_VAL);
    x_out[i] = x;
    y_out[i] = y;
    disp_out[i] = ok ? static_cast<float>(disp) : 0.f;
  }
}

}  // namespace

void warp_positions(const glm::dmat4& A, const Image& disparity, BigVector<float>& xyz,
                    ThreadPool& pool, int threads, int row_begin, int row_end) {
  const int w = disparity.width, h = disparity.height;
  xyz.resize(std::size_t(w) * h * 3);
  const int r0 = std::clamp(row_begin, 0, h), r1 = row_end < 0 ? h : std::clamp(row_end, r0, h);
  const double a0[4] = {A[0].x, A[0].y, A[0].z, A[0].w}, a3[4] = {A[3].x, A[3].y, A[3].z, A[3].w};
  const int rows = r1 - r0;
  threads = band_threads(pool, threads, rows);
  run_threads(pool, threads, [&](int t) {
    std::vector<double> x(w), y(w);
    std::vector<float> disp(w);
    for (int j = r0 + rows * t / threads; j < r0 + rows * (t + 1) / threads; ++j) {
      const glm::dvec4 b = A * glm::dvec4(0.5, j + 0.5, 1.0, 0.0);
      const double base[4] = {b.x, b.y, b.z, b.w};
      warp_row_xy(disparity.pixels.data() + std::size_t(j) * w, w, base, a0, a3, x.data(), y.data(),
                  disp.data());
      float* out = xyz.data() + std::size_t(j) * w * 3;
      for (int i = 0; i < w; ++i) {
        const bool ok = disp[i] > 0;
        out[3 * i] = ok ? float(x[i]) : 0.f;
        out[3 * i + 1] = ok ? float(y[i]) : 0.f;
        out[3 * i + 2] = ok ? 1.f / disp[i] : 0.f;
      }
    }
  });
}

void warp_pixel_list(const glm::dmat4& A, const Image& disparity,
                     std::span<const std::uint32_t> pixels, BigVector<float>& xyz, ThreadPool& pool,
                     BigVector<float>* clip, int threads) {
  const int w = disparity.width;
  xyz.resize(pixels.size() * 3);
  if (clip) clip->resize(pixels.size() * 3);
  const double a0[4] = {A[0].x, A[0].y, A[0].z, A[0].w}, a3[4] = {A[3].x, A[3].y, A[3].z, A[3].w};
  for_each_band(pool, int(pixels.size()), band_threads(pool, threads, int(pixels.size()), 4096),
                [&](int, int k0, int k1) {
                  for (int k = k0; k < k1; ++k) {
                    const int i = int(pixels[k] % unsigned(w)), j = int(pixels[k] / unsigned(w));
                    const glm::dvec4 b = A * glm::dvec4(0.5, j + 0.5, 1.0, 0.0);
                    const double base[4] = {b.x, b.y, b.z, b.w};
                    double x, y, disp;
                    const double d =
                        warp_pixel(disparity.pixels[pixels[k]], i, base, a0, a3, x, y, disp);
                    const bool ok = (d > 0) & (disp > 0) & (disp < HUGE_VAL);
                    const float df = ok ? static_cast<float>(disp) : 0.f;
                    float* out = xyz.data() + 3 * std::size_t(k);
                    out[0] = df > 0 ? float(x) : 0.f;
                    out[1] = df > 0 ? float(y) : 0.f;
                    out[2] = df > 0 ? 1.f / df : 0.f;
                    if (clip) {
                      // (a, b, c) / w of the homogeneous image point (a, b, c, w), w = the
                      // reference disparity (> 0): finite in front of, on and behind the plane.
                      const double di = i, dd = d;
                      const double inv_q = 1.0 / (base[3] + di * a0[3] + dd * a3[3]);
                      float* o = clip->data() + 3 * std::size_t(k);
                      o[0] = float((base[0] + di * a0[0] + dd * a3[0]) * inv_q);
                      o[1] = float((base[1] + di * a0[1] + dd * a3[1]) * inv_q);
                      o[2] = float((base[2] + di * a0[2] + dd * a3[2]) * inv_q);
                    }
                  }
                });
}

namespace {

// Rows [j0, j1) of one reference into an IdBuffer with N x N point footprints.
std::uint64_t splat_id_rows(const SplatJob& job, std::uint32_t id_base, int n, int j0, int j1,
                            IdBuffer& buffer) {
  const glm::dmat4& A = job.A;
  const Image& disparity = *job.disparity;
  const int w = disparity.width, W = buffer.width, H = buffer.height;
  const double a0[4] = {A[0].x, A[0].y, A[0].z, A[0].w}, a3[4] = {A[3].x, A[3].y, A[3].z, A[3].w};
  std::vector<double> x(w), y(w);
  std::vector<float> disp(w);
  std::uint64_t* zb = buffer.packed.data();
  std::uint64_t landed = 0;
  const double half = 0.5 * n;
  if (n == 1) {  // one pixel per point: the branch-free index path of splat_depth
    std::vector<std::int32_t> index(w);
    std::uint64_t dummy = 0;
    for (int j = j0; j < j1; ++j) {
      const glm::dvec4 b = A * glm::dvec4(0.5, j + 0.5, 1.0, 0.0);
      const double base[4] = {b.x, b.y, b.z, b.w};
      warp_row(disparity.pixels.data() + std::size_t(j) * w, w, base, a0, a3, W, H, W, index.data(),
               disp.data());
      const std::uint32_t row_id = id_base + static_cast<std::uint32_t>(j * w);
      for (int i = 0; i < w; ++i) {
        const std::int32_t k = index[i];
        const bool in = k >= 0;
        landed += in;
        std::uint32_t bits;
        std::memcpy(&bits, &disp[i], sizeof bits);
        const std::uint64_t p =
            (std::uint64_t(bits) << 32) | ~(row_id + static_cast<std::uint32_t>(i));
        std::uint64_t* slot = in ? zb + k : &dummy;
        *slot = std::max(*slot, p);
      }
    }
    return landed;
  }
  for (int j = j0; j < j1; ++j) {
    const glm::dvec4 b = A * glm::dvec4(0.5, j + 0.5, 1.0, 0.0);
    const double base[4] = {b.x, b.y, b.z, b.w};
    warp_row_xy(disparity.pixels.data() + std::size_t(j) * w, w, base, a0, a3, x.data(), y.data(),
                disp.data());
    for (int i = 0; i < w; ++i) {
      if (!(disp[i] > 0)) continue;
      // Pixels whose centers lie in [x - n/2, x + n/2) x [y - n/2, y + n/2) (GL's square
      // points; n = 1 is the pixel the point falls in).
      const double fx0 = std::ceil(x[i] - half - 0.5), fy0 = std::ceil(y[i] - half - 0.5);
      if (!(fx0 < W && fy0 < H && fx0 + n > 0 && fy0 + n > 0)) continue;
      ++landed;
      std::uint32_t bits;
      std::memcpy(&bits, &disp[i], sizeof bits);
      const std::uint64_t p =
          (std::uint64_t(bits) << 32) | ~(id_base + static_cast<std::uint32_t>(j * w + i));
      const int x0 = std::max(0, int(fx0)), x1 = std::min(W, int(fx0) + n);
      const int y0 = std::max(0, int(fy0)), y1 = std::min(H, int(fy0) + n);
      for (int yy = y0; yy < y1; ++yy) {
        for (int xx = x0; xx < x1; ++xx) {
          std::uint64_t& slot = zb[std::size_t(yy) * W + xx];
          slot = std::max(slot, p);
        }
      }
    }
  }
  return landed;
}

}  // namespace

SplatStats splat_ids(const std::vector<SplatJob>& jobs, const std::vector<std::uint32_t>& id_base,
                     int point_size, IdBuffer& buffer, ThreadPool& pool, int threads) {
  int max_rows = 0;
  for (const SplatJob& job : jobs) max_rows = std::max(max_rows, job.disparity->height);
  threads = band_threads(pool, threads, max_rows);
  std::vector<IdBuffer> extra(threads - 1, IdBuffer(0, 0));
  std::vector<std::uint64_t> landed(threads, 0);
  run_threads(pool, threads, [&](int t) {
    IdBuffer& buf = t == 0 ? buffer : extra[t - 1];
    if (t > 0) buf = IdBuffer(buffer.width, buffer.height);
    for (std::size_t k = 0; k < jobs.size(); ++k) {
      const int h = jobs[k].disparity->height;
      landed[t] += splat_id_rows(jobs[k], id_base[k], point_size, h * t / threads,
                                 h * (t + 1) / threads, buf);
    }
  });
  run_threads(pool, threads, [&](int t) {  // merge by max: order-independent
    const std::size_t n = buffer.packed.size();
    for (const IdBuffer& b : extra) {
      for (std::size_t k = n * t / threads, e = n * (t + 1) / threads; k < e; ++k) {
        buffer.packed[k] = std::max(buffer.packed[k], b.packed[k]);
      }
    }
  });
  SplatStats stats;
  for (std::uint64_t l : landed) stats.pixels_landed += l;
  return stats;
}

float IdBuffer::disparity(std::size_t k) const {
  const std::uint32_t bits = static_cast<std::uint32_t>(packed[k] >> 32);
  float d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

namespace {

// Rows [j0, j1) of one reference into `buffer`.
std::uint64_t splat_rows(const glm::dmat4& A, const Image& disparity, int j0, int j1,
                         DepthBuffer& buffer) {
  const int w = disparity.width;
  const double a0[4] = {A[0].x, A[0].y, A[0].z, A[0].w}, a3[4] = {A[3].x, A[3].y, A[3].z, A[3].w};
  std::vector<std::int32_t> index(w);
  std::vector<float> disp(w);
  float* zb = buffer.disparity.data();
  std::uint64_t landed = 0;
  for (int j = j0; j < j1; ++j) {
    const glm::dvec4 b = A * glm::dvec4(0.5, j + 0.5, 1.0, 0.0);  // center of pixel (0, j)
    const double base[4] = {b.x, b.y, b.z, b.w};
    warp_row(disparity.pixels.data() + std::size_t(j) * w, w, base, a0, a3, buffer.width,
             buffer.height, buffer.width, index.data(), disp.data());
    // Pass 2, the z-test, branch-free: pixels that did not land update a dummy word.
    float dummy = 0.f;
    for (int i = 0; i < w; ++i) {
      const std::int32_t k = index[i];
      const bool in = k >= 0;
      landed += in;
      float* slot = in ? zb + k : &dummy;
      *slot = std::max(*slot, disp[i]);
    }
  }
  return landed;
}

}  // namespace

SplatStats splat_depth(const glm::dmat4& A, const Image& disparity, DepthBuffer& buffer) {
  return SplatStats{splat_rows(A, disparity, 0, disparity.height, buffer)};
}

SplatStats splat_depth(const std::vector<SplatJob>& jobs, DepthBuffer& buffer, ThreadPool& pool,
                       int threads) {
  int max_rows = 0;
  for (const SplatJob& job : jobs) max_rows = std::max(max_rows, job.disparity->height);
  threads = band_threads(pool, threads, max_rows);
  std::vector<DepthBuffer> extra(threads - 1, DepthBuffer(0, 0));
  std::vector<std::uint64_t> landed(threads, 0);
  run_threads(pool, threads, [&](int t) {
    DepthBuffer& buf = t == 0 ? buffer : extra[t - 1];
    if (t > 0) buf = DepthBuffer(buffer.width, buffer.height);
    for (const SplatJob& job : jobs) {
      const int h = job.disparity->height;
      landed[t] += splat_rows(job.A, *job.disparity, h * t / threads, h * (t + 1) / threads, buf);
    }
  });
  run_threads(pool, threads, [&](int t) {  // merge by max: order-independent
    const std::size_t n = buffer.disparity.size();
    float* out = buffer.disparity.data();
    for (const DepthBuffer& b : extra) {
      const float* in = b.disparity.data();
      for (std::size_t k = n * t / threads, e = n * (t + 1) / threads; k < e; ++k) {
        out[k] = std::max(out[k], in[k]);
      }
    }
  });
  SplatStats stats;
  for (std::uint64_t l : landed) stats.pixels_landed += l;
  return stats;
}

}  // namespace ibr
