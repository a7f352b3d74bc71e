// ibr-export's nerfstudio datasets (edit/export.hpp); the frames' shared parts are in
// export_frames.cpp, PLY in export_ply.cpp, COLMAP in export_colmap.cpp, scenes in
// export_scene.cpp.
#include "edit/export.hpp"

#include <algorithm>
#include <cmath>
#include <future>

#include "core/file_io.hpp"
#include "core/image.hpp"
#include "core/json_io.hpp"
#include "core/timer.hpp"
#include "edit/export_detail.hpp"

namespace ibr {

namespace fs = std::filesystem;
using namespace export_detail;

Result<ExportStats> export_nerfstudio(RenderContext& ctx, std::span<const Scene> scenes,
                                      const State& state, const fs::path& out_dir,
                                      const NerfstudioOptions& options) {
  ExportStats stats;
  IBR_TRY(setup, start_frame_export(scenes, state, out_dir, options, CameraAxes::kOpenGL,
                                    {"images", "depth", "masks"}));
  const std::vector<Frame>& frames = setup.frames;
  const std::vector<Pinhole>& pinholes = setup.pinholes;
  TempFolder& folder = setup.folder;
  const char* depth_ext = options.depth_exr ? ".exr" : ".png";
  Json out_frames = Json::array();
  auto write_frame = [&](std::size_t k, FrameImages& im) -> Status {
    const auto t0 = Clock::now();
    const Frame& f = frames[k];
    const int w = f.camera.width, h = f.camera.height;
    Image mask(w, h, 1), depth = im.z;
    double zmin = 0, zmax = 0;
    for (std::size_t p = 0; p < depth.pixels.size(); ++p) {
      const float z = depth.pixels[p];
      if (z == 0) continue;
      // The sky's colors are trained on too (its depth is 0: none); with mask_filled, not what
      // a fill made.
      mask.pixels[p] = im.filled.empty() || !im.filled[p] ? 1.f : 0.f;
      if (z < 0) {
        depth.pixels[p] = 0.f;
        continue;
      }
      zmin = zmin == 0 ? z : std::min(zmin, double(z));
      zmax = std::max(zmax, double(z));
    }
    if (!options.depth_exr) {
      if (zmax > 65.535 || (zmin > 0 && zmin < 0.0005)) {
        return fail("frame " + f.name + ": depth " + num(zmin) + " .. " + num(zmax) +
                    " does not fit a 16-bit PNG in millimetres (0.0005 .. 65.535; use --depth "
                    "exr)");
      }
      for (float& v : depth.pixels) v = float(std::round(double(v) * 1000.0) / 65535.0);
    }
    const std::string image = "images/" + f.stem + ".png",
                      dfile = "depth/" + f.stem + depth_ext, mfile = "masks/" + f.stem + ".png";
    // The color file, the largest to encode, on a thread of its own beside depth and mask.
    auto color_written =
        std::async(std::launch::async, [&] { return write_image(folder.temp / image, im.color); });
    WriteOptions dopt;
    dopt.png_bits = 16;
    const Status depth_written = write_image(folder.temp / dfile, depth, dopt);
    const Status mask_written = depth_written ? write_image(folder.temp / mfile, mask) : Status{};
    const Status color_status = color_written.get();
    IBR_CHECK(color_status);
    IBR_CHECK(depth_written);
    IBR_CHECK(mask_written);
    const Pinhole& ph = pinholes[k];
    out_frames.push_back(Json{{"file_path", image},
                              {"depth_file_path", dfile},
                              {"mask_path", mfile},
                              {"transform_matrix", rows_of(ph.world_from_camera)},
                              {"fl_x", ph.fx},
                              {"fl_y", ph.fy},
                              {"cx", ph.cx},
                              {"cy", ph.cy},
                              {"w", w},
                              {"h", h}});
    stats.ms_write += ms_since(t0);
    return {};
  };
  // The PLY from the references the frames were drawn with (loaded once for both).
  auto write_ply = [&](const DrawList& list) -> Status {
    const auto t0 = Clock::now();
    auto ply = ply_bytes(ctx.pool(), list, options.ply_options);
    if (!ply) return fail_with("sparse_pc.ply", ply.error());
    stats.points = ply->points;
    IBR_CHECK(write_file_atomic(folder.temp / "sparse_pc.ply", ply->bytes));
    stats.ms_write += ms_since(t0);
    return {};
  };
  IBR_CHECK(render_frames(ctx, scenes, state, frames, options, write_frame, stats,
                          options.ply ? std::function<Status(const DrawList&)>(write_ply)
                                      : std::function<Status(const DrawList&)>()));
  const auto t0 = Clock::now();
  Json doc{{"camera_model", "OPENCV"},
           {"depth_unit_scale_factor", options.depth_exr ? 1.0 : 0.001},
           {"frames", std::move(out_frames)}};
  if (options.ply) doc["ply_file_path"] = "sparse_pc.ply";
  IBR_CHECK(write_file_atomic(folder.temp / "transforms.json", dump_json(doc)));
  IBR_CHECK(finish_folder(folder));
  stats.ms_write += ms_since(t0);
  return stats;
}

}  // namespace ibr
