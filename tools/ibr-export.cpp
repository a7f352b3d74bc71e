// ibr-export: an edited scene out as a nerfstudio dataset, a COLMAP model with depth maps, a PLY
// point cloud or a flattened ibr scene (edit/export.hpp).
#include <iostream>
#include <sstream>

#include "common/context.hpp"
#include "common/progress.hpp"
#include "common/report_args.hpp"
#include "common/state_args.hpp"
#include "common/tool.hpp"
#include "edit/export.hpp"
#include "state/workspace.hpp"

// The command line (add_options).
struct Options {
  std::string scene_path, state_path, format, output, depth = "png", layers;
  std::vector<std::string> cameras = {"references"};
  bool fill_holes = false, force = false, normals = false, ply_too = false, linear = false;
  bool mask_filled = false;
  double voxel = 0;
  std::string references;
  std::string progress_mode = "auto";
};

static void add_options(CLI::App& app, Options& args) {
  ibr::tool::add_version(app);
  ibr::tool::add_gl_option(app);
  ibr::tool::add_threads_option(app);
  ibr::tool::add_scene_state_options(app, args.scene_path, args.state_path);
  app.add_option("--format", args.format, "nerfstudio | colmap | ply | scene")
      ->required()
      ->check(CLI::IsMember({"nerfstudio", "colmap", "ply", "scene"}));
  app.add_option("-o,--output", args.output,
                 "output: a folder (nerfstudio: transforms.json, images/, depth/, masks/; "
                 "colmap: images/, sparse/0/, stereo/depth_maps/; scene: scene.json, images/, "
                 "depth/) or a .ply file")
      ->required();
  app.add_option("--cameras", args.cameras,
                 "nerfstudio, colmap: references (one frame per reference camera) | views "
                 "(the state's display views) | FILE... (camera files) (default references)")
      ->expected(1, -1);
  app.add_option("--depth", args.depth,
                 "nerfstudio: png (16-bit millimetres) | exr (float, scene units) (default png)")
      ->check(CLI::IsMember({"png", "exr"}));
  ibr::tool::add_references_option(app, args.references);
  ibr::tool::add_progress_option(app, args.progress_mode);
  app.add_flag("--fill-holes", args.fill_holes, "nerfstudio, colmap: fill the colors of holes");
  app.add_flag("--mask-filled", args.mask_filled,
               "nerfstudio: the masks leave out (0) the pixels ibr-fill made, so training sees "
               "only photographed pixels");
  app.add_flag("--force", args.force, "folders: replace an existing non-empty output folder");
  app.add_flag("--ply", args.ply_too,
               "nerfstudio: also the drawn points as sparse_pc.ply (transforms.json's "
               "ply_file_path)");
  app.add_flag("--linear-colors", args.linear,
               "ply: add float linear colors (red_linear green_linear blue_linear, unclamped)");
  app.add_option("--layers", args.layers,
                 "ply: active | all | NAME-or-INDEX,... (default: the layers the state draws)");
  app.add_flag("--normals", args.normals, "ply: add normals (nx ny nz) from the references' depth");
  app.add_option("--voxel", args.voxel, "ply: merge the points of each voxel of this size into one")
      ->check(ibr::tool::positive_finite());
}

// --cameras: references, views, or camera files.
static ibr::FrameOptions::Cameras cameras_kind(const std::vector<std::string>& cameras) {
  if (cameras.size() == 1 && cameras[0] == "references")
    return ibr::FrameOptions::Cameras::kReferences;
  if (cameras.size() == 1 && cameras[0] == "views") return ibr::FrameOptions::Cameras::kViews;
  return ibr::FrameOptions::Cameras::kFiles;
}

// The usage error of the command line (`app` tells which options were given); empty if none.
static std::string validate(const CLI::App& app, const Options& args) {
  const bool ply = args.format == "ply", scene = args.format == "scene";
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
        only_for({"--depth", "--ply", "--mask-filled"}, args.format == "nerfstudio", "nerfstudio"),
        only_for({"--force"}, !ply, "the folder formats (nerfstudio, colmap, scene)"),
        only_for({"--layers"}, ply, "ply"),
        only_for({"--normals", "--voxel", "--linear-colors"}, ply || args.ply_too,
                 "ply (or nerfstudio with --ply)")}) {
    if (!e.empty()) return e;
  }
  if (cameras_kind(args.cameras) == ibr::FrameOptions::Cameras::kFiles) {
    for (const std::string& c : args.cameras) {
      if (c == "references" || c == "views")
        return "--cameras: " + c + " goes alone, not with camera files";
    }
  }
  if (ply && std::filesystem::path(args.output).extension() != ".ply")
    return "-o must end in .ply with --format ply";
  return {};
}

// The export of --format, with `inputs` the files the output folder must not hold.
static ibr::Result<ibr::ExportStats> export_format(ibr::RenderContext& ctx, const Options& args,
                                                   const ibr::ReferenceChoice& choice,
                                                   const ibr::Workspace& work,
                                                   const std::vector<std::filesystem::path>& inputs,
                                                   ibr::tool::Progress& progress) {
  if (args.format == "ply") {
    ibr::PlyOptions o;
    std::istringstream in(args.layers);
    for (std::string l; std::getline(in, l, ',');) o.layers.push_back(l);
    o.normals = args.normals;
    o.linear_colors = args.linear;
    o.voxel = args.voxel;
    return ibr::export_ply(ctx, work.scenes, work.state, args.output, o);
  }
  if (args.format == "scene")
    return ibr::export_scene(ctx, work.scenes, work.state, args.output, args.force, inputs);
  ibr::NerfstudioOptions o;
  o.cameras = cameras_kind(args.cameras);
  if (o.cameras == ibr::FrameOptions::Cameras::kFiles)
    o.camera_files.assign(args.cameras.begin(), args.cameras.end());
  o.ply = args.ply_too;
  o.ply_options.normals = args.normals;
  o.ply_options.linear_colors = args.linear;
  o.ply_options.voxel = args.voxel;
  o.depth_exr = args.depth == "exr";
  o.fill_holes = args.fill_holes;
  o.mask_filled = args.mask_filled;
  o.references = choice;
  o.force = args.force;
  o.inputs = inputs;
  o.progress = [&](std::size_t k, std::size_t n, const std::string& name) {
    progress.frame(k, n, name);
  };
  o.written = [&](std::size_t k, std::size_t n, const std::string& name, double ms) {
    progress.written(k, n, ms, name);
  };
  return args.format == "colmap"
             ? ibr::export_colmap(ctx, work.scenes, work.state, args.output, o)
             : ibr::export_nerfstudio(ctx, work.scenes, work.state, args.output, o);
}

// Opens the workspace, exports it and reports.
static int run(const std::string& tool, const Options& args, const ibr::ReferenceChoice& choice,
               ibr::tool::Report& report) {
  auto work = ibr::open_workspace(args.scene_path, args.state_path);
  if (!work) return ibr::tool::report(tool, work.error());
  if (auto c = ibr::check_component_names(work->state, choice.names); !c)
    return ibr::tool::report(tool, ibr::fail_with("--references", c.error()).error());
  report.stage("open");
  // The state file is an input the output folder must not hold (the scenes' files are known).
  std::vector<std::filesystem::path> inputs;
  if (!args.state_path.empty() && args.state_path != "-") inputs.push_back(args.state_path);
  ibr::tool::Progress progress(report, 4, args.progress_mode == "json");
  ibr::RenderContext ctx(ibr::tool::context_options());
  ibr::Result<ibr::ExportStats> r = export_format(ctx, args, choice, *work, inputs, progress);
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

int main(int argc, char** argv) {
  const std::string tool = "ibr-export";
  CLI::App app{
      "Export an edited scene: a nerfstudio dataset or a COLMAP model rendered from "
      "the references' cameras, the drawn pixels as a PLY point cloud, or the edited "
      "references as a new scene.",
      tool};
  Options args;
  add_options(app, args);
  ibr::tool::Report report(tool);
  report.add_to(app);
  if (int rc = ibr::tool::parse(app, argc, argv); rc >= 0) return rc;

  if (std::string e = validate(app, args); !e.empty()) return ibr::tool::usage_error(tool, e);
  const auto choice = ibr::tool::parse_references_option(args.references);
  if (!choice) return ibr::tool::usage_error(tool, choice.error().message);
  return run(tool, args, *choice, report);
}
