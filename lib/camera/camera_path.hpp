// Camera paths (docs/design.md §5.6): nerfstudio's camera_path.json, the format its viewer saves
// and ns-render reads, so paths made there render here and ours render there; and the paths
// ibr-view makes (an orbit about a pivot, a smooth interpolation through keyframes).
//   {"camera_type": "perspective", "render_width": W, "render_height": H, "fps": F,
//    "seconds": S, "camera_path": [{"camera_to_world": 16 numbers, row-major, OpenGL axes
//    (+x right, +y up, looking down -z), "fov": vertical degrees, "aspect": W/H}, ...]}
// A frame's camera is W x H with square pixels and the principal point at the image center, as
// ns-render makes it ("aspect" is the viewer's, and not used for the camera).
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "camera/camera.hpp"
#include "core/json_io.hpp"
#include "core/result.hpp"

namespace ibr {

struct PathFrame {
  glm::dmat4 camera_to_world{1.0};  // rigid, OpenGL axes
  double fov_deg = 50.0;            // vertical, in (0, 180)
  double aspect = 1.0;              // > 0
};

struct CameraPath {
  int width = 0, height = 0;  // render_width, render_height: 1..16384
  double fps = 24.0;          // > 0
  std::vector<PathFrame> frames;
};

// Parses a camera_path.json document. Refuses, naming the field and the frame index
// ("path.json: camera_path[3].fov: ..."): a missing or non-numeric render_width /
// render_height / fps, a camera_type other than "perspective", an empty camera_path, a
// camera_to_world that is not 16 finite numbers or whose rotation is not orthonormal with
// determinant +1 (within 1e-6, as a viewer writes it) or whose last row is not 0 0 0 1, a fov
// out of (0, 180), an aspect not positive. Other keys (keyframes, smoothness_value, ...) are
// kept by nobody and ignored.
Result<CameraPath> parse_camera_path(const Json& doc, const std::string& source);
Result<CameraPath> read_camera_path(const std::filesystem::path& path);

// The document parse_camera_path reads, with "seconds" = frames / fps and "camera_type"
// "perspective"; deterministic bytes through dump_json.
Json camera_path_json(const CameraPath& path);

// Frame k's camera (k < frames.size()).
Result<Camera> path_camera(const CameraPath& path, std::size_t k);
// A camera's path frame: its pose, vertical field of view and aspect. Refuses what
// pinhole_of refuses; a camera whose principal point is off center or whose pixels are not
// square is taken as centered with the vertical focal length (the format has no room for
// more).
Result<PathFrame> path_frame_of(const Camera& camera);

// `frames` cameras rotating `start` rigidly about the line through `pivot` along `up` (a unit
// world vector: the scene's up), after a tilt of `elevation` degrees that raises the eye
// towards `up` (positive: the camera rises and looks down at the pivot; about the horizontal
// axis up x (eye - pivot), or the camera's x axis where the eye lies on the up line). Frame k
// is turned by from + (to - from) k / frames degrees, right-handed about up (counterclockwise
// seen from above); with `ends`, by from + (to - from) k / (frames - 1), so that a sweep
// reaches both ends (frames >= 2). A full turn without ends does not repeat its first frame.
struct OrbitTurn {
  double from = 0, to = 360;
  bool ends = false;
};
std::vector<Camera> orbit_path(const Camera& start, const glm::dvec3& pivot, const glm::dvec3& up,
                               int frames, const OrbitTurn& turn, double elevation);

// `frames` (>= 2) cameras through `keys` (>= 2, all the size of the first), from the first to
// the last, evenly in the keys' parameter: positions on a Catmull-Rom spline through the
// keys' eyes (the end segments with mirrored end points), rotations by slerp between
// consecutive keys, vertical field of view linearly. Refuses keys pinhole_of refuses.
Result<std::vector<Camera>> interpolate_path(std::span<const Camera> keys, int frames);

}  // namespace ibr
