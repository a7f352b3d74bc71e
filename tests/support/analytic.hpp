// Analytic test scenes: a checkered ground plane (y = 0), a back wall (z = -6) and two
// spheres, ray-cast on the CPU in double precision, so every reference pixel's 3D point is
// known in closed form. Rays that miss everything have no depth (0). Used by the unit tests,
// the CLI fixtures, the warp benchmark and the foundation example.
#pragma once

#include <filesystem>
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "camera/camera.hpp"
#include "core/image.hpp"
#include "warp/warp.hpp"

namespace ibr::testdata {

struct Hit {
  glm::dvec3 point;
  int object = -1;  // 0 plane, 1 wall, 2 big sphere, 3 small sphere
};

// Nearest intersection of the ray eye + t * dir, t > 0, with the scene shifted by `offset`
// and scaled by `scale` (world = scale * (canonical point) + offset).
std::optional<Hit> trace(const glm::dvec3& eye, const glm::dvec3& dir,
                         const glm::dvec3& offset = {}, double scale = 1.0);

glm::dvec3 albedo(const Hit& hit, const glm::dvec3& offset = {}, double scale = 1.0);

struct Rendered {
  Image color;  // linear RGB
  Image depth;  // 1 channel, `kind` depth in scene units; 0 where no hit
};
Rendered render(const Camera& cam, DepthKind kind, const glm::dvec3& offset = {},
                double scale = 1.0);

// The cameras of the analytic scene: views looking at the spheres from around the front.
// `offset` and `scale` move the whole scene (the §8 hard cases).
LookAt view(int k, const glm::dvec3& offset = {}, double scale = 1.0);

// The pinhole description of a look-at camera (R = [du dv n], fx = fy = k, c = (w/2, h/2)).
Pinhole look_at_pinhole(const Camera& c, CameraAxes axes);

// Writes a native manifest with `n` components under `dir` (PNG color, EXR depth), cycling
// camera forms look_at, pinhole/opencv, pinhole/opengl, eyep+P and depth kinds z, range.
Status write_native_scene(const std::filesystem::path& dir, int n, int w, int h);
// Writes transforms.json (+ images) under `dir`: OpenGL camera-to-world, EXR depth in RGB.
// With `sky` > 0, the top fifth of every image is sky as a renderer writes it: that stored
// depth value (Blender: 1e10) and a sky-blue color.
Status write_transforms_scene(const std::filesystem::path& dir, int n, int w, int h,
                              double sky = 0);
// Writes a COLMAP text model: dir/sparse/{cameras,images}.txt, dir/images, dir/depth (.bin).
Status write_colmap_scene(const std::filesystem::path& dir, int n, int w, int h);
// Writes the thesis list: dir/list.txt with image + range EXR carrying ibr:eyep, ibr:P.
Status write_list_scene(const std::filesystem::path& dir, int n, int w, int h);

}  // namespace ibr::testdata
