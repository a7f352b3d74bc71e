// ibr-synth's two jobs: write a synthetic scene as an ibr scene (manifest, color PNG, depth
// EXR and object-id EXR per reference view), and render the ground truth of any camera.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "camera/camera.hpp"
#include "core/result.hpp"
#include "gl/context.hpp"
#include "synth/depth_noise.hpp"
#include "synth/synth.hpp"

namespace ibr::synth {

struct WriteStats {
  std::size_t views = 0, triangles = 0;
};

// Writes DIR/scene.json and, per view k, refK.png (sRGB color), refK_depth.exr (channel Z,
// the view's depth kind, 0 = no data) and refK_object.exr (channel "object": object id, 0 =
// background). Creates DIR if needed; every file is written atomically, each view's as soon
// as it is rendered (peak memory is one view's images, whatever the view count). 1..256
// views placed by `layout` (synth.hpp), rasterized on a GL context of `backend`. With depth
// `noise` (synth/depth_noise.hpp; view k draws the k-th random stream), refK_depth.exr holds
// the degraded depth, refK_depth_exact.exr the exact one (the ground truth), and the manifest
// the model's "depth_uncertainty".
Result<WriteStats> write_scene(const std::string& name, const std::filesystem::path& dir, int views,
                               int width, int height, Layout layout = Layout::kFront,
                               gl::Backend backend = gl::Backend::kAuto,
                               const DepthNoise& noise = {});

struct GroundTruthOptions {
  std::vector<std::string> without;  // objects left out
  bool z = false, object = false;    // AOVs (EXR only)
  gl::Backend backend = gl::Backend::kAuto;  // of the GL context it rasterizes on
};

// Renders the named scene from `camera` to `out`: .png (sRGB RGBA) or .exr (linear R, G, B, A
// plus Z and object when asked). Alpha is 1 where a surface is hit, 0 on the background.
Status write_ground_truth(const std::string& name, const Camera& camera,
                          const GroundTruthOptions& options, const std::filesystem::path& out);

}  // namespace ibr::synth
