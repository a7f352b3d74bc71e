// Converters from other scene descriptions to an ibr manifest (docs/design.md §5.1): nerfstudio /
// instant-ngp transforms.json, COLMAP text models plus depth maps, and the thesis' own list
// of (image, depth/camera EXR) pairs. Each returns the manifest document, with file paths
// written relative to `out_manifest`'s folder, and validated by scene_from_json (so an
// importer never produces a manifest that ibr would refuse).
#pragma once

#include <filesystem>
#include <glm/glm.hpp>
#include <map>
#include <string>
#include <vector>

#include "core/json_io.hpp"
#include "core/result.hpp"

namespace ibr {

// transforms.json: intrinsics fl_x/fl_y/cx/cy/w/h at top level or per frame (camera_angle_x
// / camera_angle_y when fl_x / fl_y are absent; cx, cy default to w/2, h/2 in the corner
// convention); per frame file_path, depth_file_path and transform_matrix (camera-to-world,
// OpenGL axes); depth_unit_scale_factor becomes depth_scale. Depth is z-depth, read from the
// depth file's first channel. Non-zero distortion coefficients are refused.
Result<Json> manifest_from_transforms(const std::filesystem::path& transforms,
                                      const std::filesystem::path& out_manifest);

struct ColmapImport {
  std::filesystem::path sparse_dir;  // holds cameras.txt and images.txt
  std::filesystem::path depth_dir;   // NAME.geometric.bin | NAME.photometric.bin | stem.exr ...
  std::filesystem::path image_dir;   // empty: sparse_dir/../images, then sparse_dir/../../images
  double depth_scale = 1.0;
};
// COLMAP text model: cameras.txt (PINHOLE, SIMPLE_PINHOLE; principal point in the corner
// convention) and images.txt (world-to-camera Hamilton quaternion QW QX QY QZ and TX TY TZ).
Result<Json> manifest_from_colmap(const ColmapImport& in,
                                  const std::filesystem::path& out_manifest);

// The text halves of manifest_from_colmap, without the file system (fuzz/colmap.cpp feeds
// them). `source` names the file in messages ("sparse/cameras.txt:3: ..."); lines starting
// with '#' are comments. cameras.txt: CAMERA_ID MODEL WIDTH HEIGHT PARAMS... per line, keyed
// by CAMERA_ID; images.txt: two lines per image, IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME
// then the (ignored) POINTS2D line. Both refuse an empty model, and a NAME that is not UTF-8
// or holds a NUL byte.
struct ColmapCamera {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // pixels; (cx, cy) in the corner convention
};
struct ColmapImage {
  int line = 0;  // of its image line in images.txt
  long long camera_id = 0;
  std::string name;
  glm::dmat4 world_from_camera{1.0};  // rigid: the inverse of the quaternion and translation
};
Result<std::map<long long, ColmapCamera>> parse_colmap_cameras(const std::string& text,
                                                               const std::string& source);
Result<std::vector<ColmapImage>> parse_colmap_images(const std::string& text,
                                                     const std::string& source);

// The thesis' input: one "image depth_camera.exr" pair per line ('#' starts a comment); the
// EXR holds range depth in its first channel and the header attributes ibr:eyep (3 numbers)
// and ibr:P (9 numbers, rows of P), float or double.
Result<Json> manifest_from_list(const std::filesystem::path& list,
                                const std::filesystem::path& out_manifest);

// The text half of manifest_from_list, without the file system (fuzz/list.cpp feeds it): the
// "IMAGE DEPTH_CAMERA_EXR" pairs with their line numbers; `source` names the list in
// messages. Refuses a line with one or three or more paths, a path that is not UTF-8 or holds
// a NUL byte, and a list of none.
struct ListEntry {
  int line = 0;
  std::string image, depth_camera;  // as written (relative to the list's folder)
};
Result<std::vector<ListEntry>> parse_list(const std::string& text, const std::string& source);

}  // namespace ibr
