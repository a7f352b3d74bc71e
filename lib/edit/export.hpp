// Exporting an edited scene (docs/design.md §6.10): the state rendered from a set of cameras
// as a nerfstudio dataset (transforms.json with color, depth and mask images, which
// ibr-scene --from-transforms reads back) or a COLMAP model with dense depth maps (which
// COLMAP and ibr-scene --from-colmap read), the drawn pixels of chosen layers as a point
// cloud in a binary PLY file, or the edited references as a new ibr scene. ibr-export parses
// its command line and calls one of export_nerfstudio, export_colmap, export_ply and
// export_scene. Output bytes do not depend on the thread count.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "camera/camera.hpp"
#include "core/result.hpp"
#include "pipeline/scene_render.hpp"
#include "scene/scene.hpp"
#include "state/state.hpp"

namespace ibr {

// What the frame exports (nerfstudio, COLMAP) take.
struct FrameOptions {
  enum class Cameras { kReferences, kViews, kFiles };
  // kReferences: one frame per state component, from its reference camera at its size, in
  // the state's order; kViews: one per display view of the state, in its order; kFiles: one
  // per camera file of `camera_files` (docs/design.md §5.4), in that order, named by its stem.
  Cameras cameras = Cameras::kReferences;
  std::vector<std::filesystem::path> camera_files;
  bool fill_holes = false;  // colors of holes filled (render/post.hpp); their depth stays 0
  // Frames know which pixels a fill (ibr-fill: state/surface.hpp) drew (FrameImages::filled);
  // nerfstudio's masks leave them out.
  bool mask_filled = false;
  bool force = false;       // replace an existing non-empty output folder
  // Files besides the scenes' own and the camera files that the output folder must not hold
  // (the state file): start_folder refuses such a folder.
  std::vector<std::filesystem::path> inputs;
  // Which of the loaded references draw each frame (pipeline/select.hpp, chosen per frame from
  // proxies of the loaded depth): auto, as ibr-render draws a view, by default.
  ReferenceChoice references;
  // Called before each frame is rendered: (index, count, frame name).
  std::function<void(std::size_t, std::size_t, const std::string&)> progress;
  // Called (on the writer thread) once frame k of n is written: its color image's path in
  // the output folder (images/NAME.png) and milliseconds from the start of its render to the
  // end of its files.
  std::function<void(std::size_t k, std::size_t n, const std::string&, double ms)> written;
};

struct PlyOptions {
  // Layers: empty = what the state draws (all its layers, or the active one with
  // show_only_active); else "active", "all", or layer names or indices.
  std::vector<std::string> layers;
  bool normals = false;       // nx ny nz from the reference's depth (render/normals.hpp)
  // Also red_linear green_linear blue_linear: float linear colors, unclamped (light above 1
  // kept), after the 8-bit sRGB red green blue every reader takes.
  bool linear_colors = false;
  double voxel = 0;           // > 0: one point per voxel of this size (the mean of its points)
};

struct NerfstudioOptions : FrameOptions {
  // Depth files: 16-bit PNG in millimetres (depth_unit_scale_factor 0.001: stored value /
  // 1000 = scene units; 0 = no data), or float EXR in scene units (factor 1). Both z-depth.
  bool depth_exr = false;
  // Also the drawn points as sparse_pc.ply (export_ply with `ply`), named by transforms.json's
  // ply_file_path (splatfacto's initial points).
  bool ply = false;
  PlyOptions ply_options;
};

struct ExportStats {
  std::uint64_t frames = 0;
  std::uint64_t points = 0;  // PLY vertices; COLMAP points3D
  std::uint64_t components = 0;  // scene export
  std::uint64_t pixels_warped = 0;
  std::uint64_t sky_pixels = 0;  // frame pixels of sky, written with depth 0 (no depth)
  double ms_load = 0, ms_render = 0, ms_write = 0;
};

// Frame exports: every reference the state draws is loaded once for all frames (one GL
// context); each frame is `state` rendered in its mode from the frame's camera with the
// references options.references chooses for it, as ibr-render draws that camera with the same
// --references. Everything is written into a temporary folder beside `out_dir`, renamed at
// the end. Errors, with nothing written: `out_dir` exists and is not an empty folder (without
// force), its parent folder does not exist or is not writable, a camera file that does not
// read (read_camera_file's error, with the file), a camera pinhole_of refuses.

// Writes `out_dir`/transforms.json (camera_model OPENCV, depth_unit_scale_factor; per frame
// file_path images/NAME.png, depth_file_path depth/NAME.png|.exr, mask_path masks/NAME.png,
// transform_matrix camera-to-world with OpenGL axes, fl_x fl_y cx cy w h). Colors 8-bit sRGB
// RGB (holes black unless filled); masks 8-bit, 255 where a reference pixel landed, 0 in
// holes (and, with mask_filled, where the pixel drawn is one ibr-fill made). NAME is the
// component's or view's name where it is a plain file name, else "frame<k>". Also refused: a 16-bit
// PNG depth out of 0.5 mm .. 65.535 m (naming the frame and its depth range).
Result<ExportStats> export_nerfstudio(RenderContext& ctx, std::span<const Scene> scenes,
                                      const State& state, const std::filesystem::path& out_dir,
                                      const NerfstudioOptions& options);

// Writes a COLMAP text model and dense depth maps, as COLMAP's own dense workspace lays them
// out: `out_dir`/images/NAME.png (8-bit sRGB RGB); sparse/0/cameras.txt (PINHOLE; one camera
// per distinct size and intrinsics to 1e-6 pixel, with the first such frame's values, in
// first-use order); images.txt (world-to-camera Hamilton quaternion QW QX QY QZ with QW >= 0,
// TX TY TZ, OpenCV axes; then the image's 2D points, to 1e-4 pixel; other numbers exactly, as
// std::to_chars' shortest form); points3D.txt; stereo/depth_maps/NAME.png.geometric.bin
// (COLMAP's binary depth map: "W&H&1&" then float32 z-depth rows, 0 = no data).
// The 3D points sample each frame's rendered depth on a grid of about
// colmap_points_per_frame(frames) cells (a bounded total, so that finding the tracks, points x
// frames, stays linear in the frames). A point's track lists every frame that sees it: it
// projects inside that frame, in front, with that frame's rendered depth at the projected
// pixel within 1% of the point's depth. Colors are the frame's sRGB color, ERROR 0 (the points
// are measured, not triangulated).
constexpr int kColmapPointsMax = 65536, kColmapPointsPerFrameMax = 1024;
constexpr int colmap_points_per_frame(std::size_t frames) {
  const std::size_t share = frames ? kColmapPointsMax / frames : kColmapPointsPerFrameMax;
  if (share < 64) return 64;
  return share > std::size_t(kColmapPointsPerFrameMax) ? kColmapPointsPerFrameMax : int(share);
}
Result<ExportStats> export_colmap(RenderContext& ctx, std::span<const Scene> scenes,
                                  const State& state, const std::filesystem::path& out_dir,
                                  const FrameOptions& options);

// Writes `out_dir`/scene.json and one color EXR (float linear RGB) and one depth EXR (float
// range, 0 = no data) per drawn item, in draw-list order: a scene whose references are the
// edited ones. Colors carry paint and light, inactive layers undimmed; pixels an item's mask
// turns off are no data; an item placed by a layer transform M gets the camera (M eyep,
// M_linear P), so rendering the scene (every component drawn) equals rendering the state's
// layers as drawn. The first item of each state component keeps the component's name, later
// ones are "LAYER.NAME" (made unique with _2, _3 ...); files are images/component<k>.exr and
// depth/component<k>.exr. Written through a temporary folder
// as the frame exports are; refused: an output folder that exists and is not empty (unless
// force) or that holds an input (the scenes' files, `inputs`), a state that draws nothing.
Result<ExportStats> export_scene(RenderContext& ctx, std::span<const Scene> scenes,
                                 const State& state, const std::filesystem::path& out_dir,
                                 bool force, std::span<const std::filesystem::path> inputs = {});

// Writes a binary little-endian PLY file (atomically): vertex x y z (float, world
// coordinates: each sublayer's world_from_object applied), red green blue (uchar, sRGB of the
// drawn color, paint applied), then with linear_colors red_linear green_linear blue_linear
// (float), then with normals nx ny nz (float). One vertex per drawn valid on-pixel of the chosen layers, item by item in
// draw-list order and row-major within each; with a voxel size, one per occupied voxel in
// ascending (x, y, z) voxel index order.
// Inactive layers are never dimmed. Errors: an unknown layer ("no layer \"x\" (layers: ...)"),
// no point to write, the file not writable.
Result<ExportStats> export_ply(RenderContext& ctx, std::span<const Scene> scenes,
                               const State& state, const std::filesystem::path& out,
                               const PlyOptions& options);

}  // namespace ibr
