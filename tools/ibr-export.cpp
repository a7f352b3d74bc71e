// ibr-export: an edited scene out as a nerfstudio dataset, a COLMAP model with depth maps, a PLY
// point cloud or a flattened ibr scene (edit/export.hpp).
#include <iostream>
#include <sstream>

#include "common/progress.hpp"
#include "common/report_args.hpp"
#include "common/state_args.hpp"
#include "common/tool.hpp"
#include "edit/export.hpp"
#include "state/workspace.hpp"

int main(int argc, char** argv) {
  const std::string tool = "ibr-export";
  CLI::App app{"Export an edited scene: a nerfstudio dataset or a COLMAP model rendered from "
               "the references' cameras, the drawn pixels as a PLY point cloud, or the edited "
               "references as a new scene.",
               tool};
  ibr::tool::add_version(app);
  ibr::tool::add_gl_option(app);
  ibr::tool::add_threads_option(app);
  std::string scene_path, state_path, format, output, depth = "png", layers;
  std::vector<std::string> cameras = {"references"};
  bool fill_holes = false, force = false, normals = false, ply_too = false, linear = false;
  double voxel = 0;
  ibr::tool::add_scene_state_options(app, scene_path, state_path);
  app.add_option("--format", format, "nerfstudio | colmap | ply | scene")
      ->required()
      ->check(CLI::IsMember({"nerfstudio", "colmap", "ply", "scene"}));
  app.add_option("-o,--output", output,
                 "output: a folder (nerfstudio: transforms.json, images/, depth/, masks/; "
                 "colmap: images/, sparse/0/, stereo/depth_maps/; scene: scene.json, images/, "
                 "depth/) or a .ply file")
      ->required();
  app.add_option("--cameras", cameras,
                 "nerfstudio, colmap: references (one frame per reference camera) | views "
                 "(the state's display views) | FILE... (camera files) (default references)")
      ->expected(1, -1);
  app.add_option("--depth", depth,
                 "nerfstudio: png (16-bit millimetres) | exr (float, scene units) (default png)")
      ->check(CLI::IsMember({"png", "exr"}));
  std::string references;
  ibr::tool::add_references_option(app, references);
  std::string progress_mode = "auto";
  ibr::tool::add_progress_option(app, progress_mode);
  app.add_flag("--fill-holes", fill_holes, "nerfstudio, colmap: fill the colors of holes");
  app.add_flag("--force", force, "folders: replace an existing non-empty output folder");
  app.add_flag("--ply", ply_too,
               "nerfstudio: also the drawn points as sparse_pc.ply (transforms.json's "
               "ply_file_path)");
  app.add_flag("--linear-colors", linear,
               "ply: add float linear colors (red_linear green_linear blue_linear, unclamped)");
  app.add_option("--layers", layers,
                 "ply: active | all | NAME-or-INDEX,... (default: the layers the state draws)");
  app.add_flag("--normals", normals, "ply: add normals (nx ny nz) from the references' depth");
  app.add_option("--voxel", voxel, "ply: merge the points of each voxel of this size into one")
      ->check(ibr::tool::positive_finite());
  ibr::tool::Report report(tool);
  report.add_to(app);
  if (int rc = ibr::tool::parse(app, argc, argv); rc >= 0) return rc;

  const bool ply = format == "ply", scene = format == "scene";
  const bool frames = !ply && !scene;
  auto only_for = [&](const std::vector<const char*>& options, bool allowed, const char* which) {
    for (const char* o : options) {
      if (!allowed && app.count(o)) return std::string(o) + " is for " + which;
    }
    return std::string();
  };
  for (const std::string& e :
       {only_for({"--cameras", "--references", "--fill-holes", "--progress"}, frames,
                 "nerfstudio and colmap"),
        only_for({"--depth", "--ply"}, format == "nerfstudio", "nerfstudio"),
        only_for({"--force"}, !ply, "the folder formats (nerfstudio, colmap, scene)"),
        only_for({"--layers"}, ply, "ply"),
        only_for({"--normals", "--voxel", "--linear-colors"}, ply || ply_too,
                 "ply (or nerfstudio with --ply)")}) {
    if (!e.empty()) return ibr::tool::usage_error(tool, e);
  }
  auto which = ibr::FrameOptions::Cameras::kFiles;
  if (cameras.size() == 1 && cameras[0] == "references") {
    which = ibr::FrameOptions::Cameras::kReferences;
  } else if (cameras.size() == 1 && cameras[0] == "views") {
    which = ibr::FrameOptions::Cameras::kViews;
  } else {
    for (const std::string& c : cameras) {
      if (c == "references" || c == "views")
        return ibr::tool::usage_error(tool, "--cameras: " + c + " goes alone, not with camera files");
    }
  }
  if (ply && std::filesystem::path(output).extension() != ".ply")
    return ibr::tool::usage_error(tool, "-o must end in .ply with --format ply");
  const auto choice = ibr::tool::parse_references_option(references);
  if (!choice) return ibr::tool::usage_error(tool, choice.error().message);
  auto work = ibr::open_workspace(scene_path, state_path);
  if (!work) return ibr::tool::report(tool, work.error());
  if (auto c = ibr::check_component_names(work->state, choice->names); !c)
    return ibr::tool::report(tool, ibr::fail_with("--references", c.error()).error());
  report.stage("open");
  ibr::Result<ibr::ExportStats> r;
  // The state file is an input the output folder must not hold (the scenes' files are known).
  std::vector<std::filesystem::path> inputs;
  if (!state_path.empty() && state_path != "-") inputs.push_back(state_path);
  ibr::tool::Progress progress(report, 4, progress_mode == "json");
  if (ply) {
    ibr::PlyOptions o;
    std::istringstream in(layers);
    for (std::string l; std::getline(in, l, ',');) o.layers.push_back(l);
    o.normals = normals;
    o.linear_colors = linear;
    o.voxel = voxel;
    r = ibr::export_ply(work->scenes, work->state, output, o);
  } else if (scene) {
    r = ibr::export_scene(work->scenes, work->state, output, force, inputs);
  } else {
    ibr::NerfstudioOptions o;
    o.cameras = which;
    if (which == ibr::FrameOptions::Cameras::kFiles)
      o.camera_files.assign(cameras.begin(), cameras.end());
    o.ply = ply_too;
    o.ply_options.normals = normals;
    o.ply_options.linear_colors = linear;
    o.ply_options.voxel = voxel;
    o.depth_exr = depth == "exr";
    o.fill_holes = fill_holes;
    o.references = *choice;
    o.force = force;
    o.inputs = inputs;
    o.progress = [&](std::size_t k, std::size_t n, const std::string& name) {
      progress.frame(k, n, name);
    };
    o.written = [&](std::size_t k, std::size_t n, const std::string& name, double ms) {
      progress.written(k, n, ms, name);
    };
    r = format == "colmap" ? ibr::export_colmap(work->scenes, work->state, output, o)
                           : ibr::export_nerfstudio(work->scenes, work->state, output, o);
  }
  if (!r) progress.abandon();
  else progress.finish();
  if (!r) return ibr::tool::report(tool, r.error());
  report.record("load", r->ms_load);
  report.record("render", r->ms_render);
  report.record("write", r->ms_write);
  if (r->sky_pixels)
    report.info(std::to_string(r->sky_pixels) +
                " frame pixels of sky written with depth 0 (no depth)");
  report.counters = {{"frames", r->frames},
                     {"points", r->points},
                     {"components", r->components},
                     {"pixels_warped", r->pixels_warped},
                     {"sky_pixels", r->sky_pixels}};
  report.print_stats();
  return ibr::tool::kOk;
}
