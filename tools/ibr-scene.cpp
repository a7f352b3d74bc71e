// ibr-scene: make, convert, validate and pack scene manifests (docs/design.md §5.1, §9).
#include <iostream>

#include "common/report_args.hpp"
#include "common/tool.hpp"
#include "core/file_io.hpp"
#include "scene/check_json.hpp"
#include "scene/describe.hpp"
#include "scene/importers.hpp"
#include "scene/pack.hpp"
#include "scene/scene.hpp"
#include "scene/sky.hpp"

int main(int argc, char** argv) {
  const std::string tool = "ibr-scene";
  CLI::App app{
      "Convert scene descriptions to an ibr scene manifest, check a manifest, or pack a "
      "scene.",
      tool};
  ibr::tool::add_version(app);
  std::string transforms, colmap, list, check, pack, output, depth_dir, image_dir;
  double depth_scale = 1.0, depth_max = 0;
  bool as_json = false;
  auto* m1 = app.add_option("--from-transforms", transforms,
                            "nerfstudio / instant-ngp transforms.json to convert");
  auto* m2 = app.add_option("--from-colmap", colmap,
                            "COLMAP text model folder (cameras.txt, images.txt) to convert");
  auto* m3 = app.add_option("--from-list", list,
                            "thesis list file of 'image depth_camera.exr' pairs to convert");
  auto* m4 = app.add_option(
      "--check", check, "manifest to validate: loads every file, prints one line per component");
  auto* m5 = app.add_option("--pack", pack,
                            "manifest to pack into the folder -o: one tiled OpenEXR file per "
                            "component and a manifest naming them");
  m1->excludes(m2, m3, m4, m5);
  m2->excludes(m3, m4, m5);
  m3->excludes(m4, m5);
  m4->excludes(m5);
  app.add_option("--depth-dir", depth_dir, "with --from-colmap: folder of depth maps")->needs(m2);
  app.add_option("--image-dir", image_dir,
                 "with --from-colmap: folder of images (default ../images or ../../images)")
      ->needs(m2);
  app.add_option("--depth-scale", depth_scale,
                 "with --from-colmap: stored depth x scale = scene units (default 1)")
      ->needs(m2)
      ->check(ibr::tool::positive_finite());
  auto* dmax = app.add_option("--depth-max", depth_max,
                              "conversions: stored depth at or beyond this is sky (no ray hit; "
                              "default: found in the depth, with a warning)")
                   ->check(ibr::tool::positive_finite());
  app.add_option("-o,--output", output,
                 "output manifest (conversions; '-' = stdout), or folder (--pack)");
  app.add_flag("--json", as_json,
               "with --check: print one JSON array, an object per component (see the man page)");
  ibr::tool::Report report(tool);
  report.add_to(app, false);
  if (int rc = ibr::tool::parse(app, argc, argv); rc >= 0) return rc;

  if (!check.empty()) {
    if (!output.empty()) return ibr::tool::usage_error(tool, "--check writes no output; drop -o");
    auto scene = ibr::load_scene(check);
    if (!scene) return ibr::tool::report(tool, scene.error());
    auto lines = ibr::check_scene(*scene);
    if (!lines) return ibr::tool::report(tool, lines.error());
    report.stage("check");
    if (as_json) {
      std::cout << ibr::check_lines_json(*lines, scene->units).dump() << "\n";
    } else {
      for (const auto& c : *lines) std::cout << ibr::format_check_line(c, scene->units) << "\n";
    }
    return ibr::tool::kOk;
  }
  if (as_json) return ibr::tool::usage_error(tool, "--json goes with --check");
  if (dmax->count() && (!check.empty() || !pack.empty()))
    return ibr::tool::usage_error(tool, "--depth-max goes with a conversion (--from-...)");
  if (!pack.empty()) {
    if (output.empty() || output == "-")
      return ibr::tool::usage_error(tool, "--pack needs -o/--output FOLDER");
    std::error_code ec;
    if (std::filesystem::exists(output, ec) &&
        (!std::filesystem::is_directory(output, ec) || !std::filesystem::is_empty(output, ec))) {
      return ibr::tool::report(tool, ibr::Error{output + ": exists and is not an empty folder"});
    }
    auto text = ibr::read_text_file(pack, ibr::JsonLimits{}.max_bytes);
    if (!text) return ibr::tool::report(tool, text.error());
    auto doc = ibr::parse_json(*text, pack);
    if (!doc) return ibr::tool::report(tool, doc.error());
    auto scene = ibr::scene_from_json(*doc, pack);
    if (!scene) return ibr::tool::report(tool, scene.error());
    report.stage("load");
    auto stats = ibr::pack_scene(*scene, *doc, output);
    if (!stats) return ibr::tool::report(tool, stats.error());
    report.stage("pack");
    char size[64];
    std::snprintf(size, sizeof size, "%.1f MB", double(stats->bytes) / 1e6);
    report.info("wrote " + output + " (" + std::to_string(stats->components) + " components, " +
                size + ")");
    return ibr::tool::kOk;
  }
  if (transforms.empty() && colmap.empty() && list.empty()) {
    return ibr::tool::usage_error(
        tool, "give one of --from-transforms, --from-colmap, --from-list, --check, --pack");
  }
  if (output.empty()) return ibr::tool::usage_error(tool, "a conversion needs -o/--output");
  if (!colmap.empty() && depth_dir.empty()) {
    return ibr::tool::usage_error(tool, "--from-colmap needs --depth-dir");
  }
  if (auto w = ibr::check_writable_target(output); !w) return ibr::tool::report(tool, w.error());
  const std::string& input = !transforms.empty() ? transforms : !colmap.empty() ? colmap : list;
  std::error_code ec;
  if (output != "-" && std::filesystem::exists(output, ec) &&
      std::filesystem::equivalent(output, input, ec)) {
    return ibr::tool::report(tool, ibr::Error{output + ": refusing to overwrite the input"});
  }
  std::filesystem::path out_path =
      output == "-" ? std::filesystem::path("scene.json") : std::filesystem::path(output);
  ibr::Result<ibr::Json> manifest =
      !transforms.empty() ? ibr::manifest_from_transforms(transforms, out_path)
      : !colmap.empty()
          ? ibr::manifest_from_colmap({colmap, depth_dir, image_dir, depth_scale}, out_path)
          : ibr::manifest_from_list(list, out_path);
  if (!manifest) return ibr::tool::report(tool, manifest.error());
  report.stage("convert");
  auto sky = ibr::declare_sky(*manifest, out_path,
                              dmax->count() ? std::optional(depth_max) : std::nullopt);
  if (!sky) return ibr::tool::report(tool, sky.error());
  report.stage("sky");
  if (!dmax->count() && sky->components > 0)
    std::cerr << tool << ": warning: " << ibr::sky_warning(*sky) << "\n";
  if (auto w = ibr::write_manifest(output, *manifest); !w)
    return ibr::tool::report(tool, w.error());
  report.stage("write");
  if (output != "-") {
    report.info("wrote " + output + " (" + std::to_string((*manifest)["components"].size()) +
                " components)");
  }
  return ibr::tool::kOk;
}
