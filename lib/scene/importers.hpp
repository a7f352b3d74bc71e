// Converters from other scene descriptions to an ibr manifest (DESIGN §5.1): nerfstudio /
// instant-ngp transforms.json, COLMAP text models plus depth maps, and the thesis' own list
// of (image, depth/camera EXR) pairs. Each returns the manifest document, with file paths
// written relative to `out_manifest`'s folder, and validated by scene_from_json (so an
// importer never produces a manifest that ibr would refuse).
#pragma once

#include <filesystem>
#include <string>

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

// The thesis' input: one "image depth_camera.exr" pair per line ('#' starts a comment); the
// EXR holds range depth in its first channel and the header attributes ibr:eyep (3 numbers)
// and ibr:P (9 numbers, rows of P), float or double.
Result<Json> manifest_from_list(const std::filesystem::path& list,
                                const std::filesystem::path& out_manifest);

}  // namespace ibr
