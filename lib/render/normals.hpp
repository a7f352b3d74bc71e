// Per-display-pixel normals from a z-buffer (thesis §6.3.1, the first step of re-lighting):
// every display pixel center is back-projected with its z-depth, and each pixel's normal is
// the mean of the unit normals of the four triangles it forms with its 4-neighbours, skipping
// the triangles that span a depth discontinuity (a skin). Pixel, camera and depth
// conventions: core/conventions.hpp.
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "camera/camera.hpp"
#include "core/image.hpp"
#include "core/thread_pool.hpp"

namespace ibr {

// The default edge threshold of normals_from_z, RELATIVE to the pixel's depth: an edge to a
// neighbour's 3D point is a discontinuity when it is longer than 0.05 * z. At 1024 pixels
// across a 60° field of view a pixel spans about 0.001 * z on a surface facing the camera and
// 0.001 * z / cos(a) on one seen at a grazing angle a, so 0.05 keeps surfaces up to about 88°
// from the view direction, while a depth jump of 5 % of the depth is taken as a gap between
// objects. Being relative, it does not depend on the scene's units or distance.
constexpr double kDefaultNormalThreshold = 0.05;

struct NormalMap {
  int width = 0, height = 0;
  // World-space unit normals, row-major (index j * width + i), facing the camera
  // (n . (eyep - point) > 0); (0, 0, 0) where there is none.
  std::vector<glm::vec3> n;
};

// Normals of the display pixels of `z` (display z-depth, channel 0 read; z <= 0 or not finite
// is a hole) seen by `display` (only its P is used; z's size is the display's). For pixel
// (i, j) with 3D point c, the neighbour vectors n = c[i, j+1] - c, s = c[i, j-1] - c,
// w = c[i-1, j] - c and e = c[i+1, j] - c form the pairs (w, n), (e, n), (e, s), (w, s);
// each pair whose neighbours both exist, are not holes and lie within threshold * z(i, j) of
// c contributes its unit cross product (all four oriented alike, towards the camera); the
// normal is their normalized sum. Border pixels use the neighbours they have; holes and
// pixels without a valid pair get (0, 0, 0).
// The points are computed relative to the eye (never adding eyep), so the result does not
// depend on where the camera is: a scene far from the origin gives the same normals.
// `threads` row bands on the pool (0: its size); the result does not depend on the count.
NormalMap normals_from_z(const Image& z, const Camera& display, ThreadPool& pool,
                         double threshold = kDefaultNormalThreshold, int threads = 0);

}  // namespace ibr
