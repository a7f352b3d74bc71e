// McMillan & Bishop 3D image warping, as in the thesis §4.5 (with docs/design.md §4's corrections).
//   L. McMillan, G. Bishop, "Plenoptic Modeling: An Image-Based Rendering System",
//   SIGGRAPH 1995; L. McMillan, "An Image-Based Approach to Three-Dimensional Computer
//   Graphics", PhD thesis, UNC 1997.
// A reference pixel (x, y) with generalized disparity delta is the homogeneous point
// world_from_image * (x, y, 1, delta); projecting it with A = image_from_world(dst) *
// world_from_object * world_from_image(src) gives q = A (x, y, 1, 0) + delta * A[3], so along
// a row only delta * A[3] and one division are per-pixel work. Conventions:
// core/conventions.hpp (pixel centers, canonical P, disparity, visibility c/w > 0).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
#include <span>
#include <utility>
#include <vector>

#include "camera/camera.hpp"
#include "core/conventions.hpp"
#include "core/image.hpp"
#include "core/thread_pool.hpp"

namespace ibr {

enum class DepthKind { kRange, kZ };

// A reference's depth uncertainty (docs/design.md §3, "Captured depth"): the standard
// deviation of its depth at z-depth z, sigma(z) = a + b z + c z² (scene units), and the step
// its stored values are quantized to (scene units; 0: none). Structured light is about
// c = 1.5e-3 / m with a 1 mm step, good time-of-flight or multi-view stereo b = 0.002-0.003.
// All zero, as a manifest without "depth_uncertainty" says: exact depth.
struct DepthUncertainty {
  double a = 0, b = 0, c = 0, step = 0;
  double sigma(double z) const { return a + z * (b + z * c); }
  // sigma(z)² plus the variance of the rounding to `step` (step² / 12): scene units².
  double variance(double z) const {
    const double s = sigma(z);
    return s * s + step * step / 12;
  }
  bool exact() const { return a == 0 && b == 0 && c == 0 && step == 0; }
  bool operator==(const DepthUncertainty&) const = default;
};

// Generalized disparity of continuous pixel (x, y) with scene-unit depth d of `kind`:
// |P x_hat| / d for range, 1 / d for z (canonical P). Returns 0 ("no data") when d is not
// a positive finite number.
double disparity_of(const Camera& cam, double x, double y, double depth, DepthKind kind);

// The inverse: the scene-unit depth of `kind` of continuous pixel (x, y) with disparity `delta`
// (> 0); +Inf for the sky (is_sky).
double depth_from_disparity(const Camera& cam, double x, double y, double delta, DepthKind kind);

// The disparity of pixel (i, j) (its center) with stored depth `stored`: multiplied by
// depth_scale first; values >= depth_max (when > 0; +Inf too) are sky, kSkyDisparity
// (core/conventions.hpp); invalid values give 0 (no data).
inline float stored_disparity(const Camera& cam, int i, int j, double stored, DepthKind kind,
                              double depth_scale, double depth_max) {
  if (depth_max > 0 && stored >= depth_max) return kSkyDisparity;
  return static_cast<float>(
      disparity_of(cam, pixel_center(i), pixel_center(j), stored * depth_scale, kind));
}

// Per-pixel disparity map (1 channel, float) of a depth image: stored_disparity of each pixel.
Image disparity_map(const Camera& cam, const Image& depth, DepthKind kind, double depth_scale,
                    double depth_max = 0.0);

// World point (non-homogeneous) of continuous pixel (x, y) with disparity delta > 0.
glm::dvec3 world_point(const Camera& cam, double x, double y, double delta);

// Projection of a world point into a camera.
struct Projected {
  double x = 0, y = 0;    // continuous pixel coordinates (a/c, b/c)
  double z = 0;           // z-depth along the camera's optical axis (c/w)
  bool in_front = false;  // c/w > 0 and finite; when false, x, y, z are meaningless
};
Projected project(const Camera& cam, const glm::dvec3& world);
Projected project_h(const glm::dmat4& image_from_x, const glm::dvec4& point_h);

// A = image_from_world(dst) * world_from_object * world_from_image(src), in double.
glm::dmat4 warp_matrix(const Camera& src, const glm::dmat4& world_from_object, const Camera& dst);

// Calls f(i, j, x, y, dst_disparity) for every reference pixel (i, j) with disparity > 0 that
// lands in front of the destination camera; (x, y) are continuous destination coordinates
// (not bounds-checked) and dst_disparity = 1 / z_dst > 0. Rows from j0 to j1, columns from i0
// to i1 (exclusive; the first form: every column).
// Per pixel: 4 fused multiply-adds, 1 division, 3 multiplies (the thesis' incremental form;
// the row term is evaluated as base + i * A[0] so no error accumulates along the row).
template <class F>
inline void for_each_warped_pixel(const glm::dmat4& A, const Image& disparity, int i0, int i1,
                                  int j0, int j1, F&& f) {
  const int w = disparity.width;
  const glm::dvec4 a0 = A[0], a3 = A[3];
  for (int j = j0; j < j1; ++j) {
    const glm::dvec4 base = A * glm::dvec4(0.5, j + 0.5, 1.0, 0.0);  // center of pixel (0, j)
    const float* row = disparity.pixels.data() + static_cast<std::size_t>(j) * w;
    for (int i = i0; i < i1; ++i) {
      const double d = row[i];
      if (!(d > 0)) continue;
      const double di = i;
      const double a = base.x + di * a0.x + d * a3.x;
      const double b = base.y + di * a0.y + d * a3.y;
      const double c = base.z + di * a0.z + d * a3.z;
      const double q = base.w + di * a0.w + d * a3.w;
      const double inv_c = 1.0 / c;
      const double disp = q * inv_c;  // 1 / z_dst; > 0 iff in front (c/w > 0)
      if (!(disp > 0 && disp < HUGE_VAL)) continue;
      f(i, j, a * inv_c, b * inv_c, disp);
    }
  }
}
template <class F>
inline void for_each_warped_pixel(const glm::dmat4& A, const Image& disparity, int j0, int j1,
                                  F&& f) {
  for_each_warped_pixel(A, disparity, 0, disparity.width, j0, j1, std::forward<F>(f));
}

// A depth buffer of warped points: per destination pixel the largest disparity 1/z (the
// nearest point) that landed in it; 0 = hole. Which reference pixel is visible there is
// found by warping again and comparing (thesis §5.3.3), so the z-test touches 4 bytes.
struct DepthBuffer {
  int width = 0, height = 0;
  std::vector<float> disparity;

  DepthBuffer(int w, int h)
      : width(w), height(h), disparity(static_cast<std::size_t>(w) * h, 0.f) {}
};

struct SplatStats {
  std::uint64_t pixels_landed = 0;  // valid reference pixels in front and inside the image
};

// Warps every valid pixel of one reference into `buffer` with a z-test (the nearest point
// wins; the result does not depend on the order of calls), the core of point-mode rendering
// and of classification. Same arithmetic as for_each_warped_pixel, in two passes per row: a
// branch-free transform that vectorizes, then a branch-free max into the buffer.
SplatStats splat_depth(const glm::dmat4& A, const Image& disparity, DepthBuffer& buffer);

// One reference of a multi-reference splat: its warp matrix and disparity map.
struct SplatJob {
  glm::dmat4 A;
  const Image* disparity;
};
// Splats several references in `threads` bands of rows on the pool (0: the pool's size):
// each band of every reference goes into its own buffer, then the buffers are merged by max.
// Max is commutative, so the buffer is bit-identical to calling splat_depth on each job in
// turn, whatever the band count.
SplatStats splat_depth(const std::vector<SplatJob>& jobs, DepthBuffer& buffer, ThreadPool& pool,
                       int threads = 0);

// Destination position of every reference pixel, 3 floats per pixel (row-major): continuous
// x, y and z (c/w); z = 0 for pixels without data or not in front. Computed in double (the
// arithmetic of for_each_warped_pixel), stored in float for the GPU. Only rows [row_begin,
// row_end) are computed (row_end < 0: to the last); `xyz` is sized for the whole image. Row
// bands on the pool (`threads` of them, 0: the pool's size); any count gives the same bytes.
void warp_positions(const glm::dmat4& A, const Image& disparity, BigVector<float>& xyz,
                    ThreadPool& pool, int threads = 0, int row_begin = 0, int row_end = -1);
// warp_positions for the listed reference pixels only (j * width + i each): 3 floats per
// listed pixel, in list order, the same values warp_positions gives those pixels. With
// `clip`, also (x z, y z, z) for every listed pixel, behind the display too (z < 0): the
// homogeneous position a rasterizer clips correctly (A's last row must keep w, as warp_matrix
// does, and the pixels must have disparity > 0).
void warp_pixel_list(const glm::dmat4& A, const Image& disparity,
                     std::span<const std::uint32_t> pixels, BigVector<float>& xyz, ThreadPool& pool,
                     BigVector<float>* clip = nullptr, int threads = 0);

// A z-buffer that also keeps which point won: per destination pixel one 64-bit word,
//   bits 63..32: the point's destination disparity 1/z as float bits (positive floats order
//                like their bit patterns; larger = nearer), 0 = hole;
//   bits 31..0:  ~id, id = id_base of its job + reference pixel index, so an exact depth tie
//                goes to the smaller id, whatever the order of work.
struct IdBuffer {
  int width = 0, height = 0;
  BigVector<std::uint64_t> packed;  // core/big_buffer.hpp

  IdBuffer(int w, int h) : width(w), height(h), packed(static_cast<std::size_t>(w) * h, 0) {}
  bool filled(std::size_t k) const { return packed[k] != 0; }
  float disparity(std::size_t k) const;  // 0 for a hole
  std::uint32_t id(std::size_t k) const { return ~static_cast<std::uint32_t>(packed[k]); }
};

// Point-mode splat with ids: every valid pixel of every job covers the destination pixels
// whose centers lie in the point_size x point_size square around its position (GL's square
// points), with the z-test above. `threads` row bands on the pool (0: its size), merged by
// max: the same bytes for any band count.
SplatStats splat_ids(const std::vector<SplatJob>& jobs, const std::vector<std::uint32_t>& id_base,
                     int point_size, IdBuffer& buffer, ThreadPool& pool, int threads = 0);

}  // namespace ibr
