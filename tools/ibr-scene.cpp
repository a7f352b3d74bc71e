// ibr-scene: make, convert, validate and pack scene manifests (docs/design.md §5.1, §9).
#include <iostream>

#include "common/report_args.hpp"
#include "common/tool.hpp"
#include "core/file_io.hpp"
#include "scene/check_json.hpp"
#include "scene/depth_noise_estimate.hpp"
#include "scene/describe.hpp"
#include "scene/importers.hpp"
#include "scene/pack.hpp"
#include "scene/scene.hpp"
#include "scene/sky.hpp"

// The command line (add_options).
struct Options {
  std::string transforms, colmap, list, check, pack, output, depth_dir, image_dir;
  double depth_scale = 1.0, depth_max = 0;
  bool as_json = false, stored_depth = false, exact_depth = false;
  CLI::Option* dmax = nullptr;  // --depth-max, to tell whether it was given
};

static void add_options(CLI::App& app, Options& o) {
  ibr::tool::add_version(app);
  auto* m1 = app.add_option("--from-transforms", o.transforms,
                            "nerfstudio / instant-ngp transforms.json to convert");
  auto* m2 = app.add_option("--from-colmap", o.colmap,
                            "COLMAP text model folder (cameras.txt, images.txt) to convert");
  auto* m3 = app.add_option("--from-list", o.list,
                            "thesis list file of 'image depth_camera.exr' pairs to convert");
  auto* m4 = app.add_option(
      "--check", o.check, "manifest to validate: loads every file, prints one line per component");
  auto* m5 = app.add_option("--pack", o.pack,
                            "manifest to pack into the folder -o: one tiled OpenEXR file per "
                            "component and a manifest naming them");
  app.add_flag("--stored-depth", o.stored_depth,
               "with --pack: pack the stored depth as it is, also where the manifest declares "
               "depth noise; without it, such depth is fused across the references")
      ->needs(m5);
  m1->excludes(m2, m3, m4, m5);
  m2->excludes(m3, m4, m5);
  m3->excludes(m4, m5);
  m4->excludes(m5);
  app.add_option("--depth-dir", o.depth_dir, "with --from-colmap: folder of depth maps")->needs(m2);
  app.add_option("--image-dir", o.image_dir,
                 "with --from-colmap: folder of images (default ../images or ../../images)")
      ->needs(m2);
  app.add_option("--depth-scale", o.depth_scale,
                 "with --from-colmap: stored depth x scale = scene units (default 1)")
      ->needs(m2)
      ->check(ibr::tool::positive_finite());
  o.dmax = app.add_option("--depth-max", o.depth_max,
                          "conversions: stored depth at or beyond this is sky (no ray hit; "
                          "default: found in the depth, with a warning)")
               ->check(ibr::tool::positive_finite());
  app.add_option("-o,--output", o.output,
                 "output manifest (conversions; '-' = stdout), or folder (--pack)");
  app.add_flag("--exact-depth", o.exact_depth,
               "conversions: declare no depth noise; without it, each reference's noise is "
               "estimated from its depth and declared where it shows");
  app.add_flag("--json", o.as_json,
               "with --check: print one JSON array, an object per component (see the man page)");
}

// The usage error of the command line; empty if none.
static std::string validate(const Options& o) {
  if (!o.check.empty()) return o.output.empty() ? "" : "--check writes no output; drop -o";
  if (o.as_json) return "--json goes with --check";
  if (o.dmax->count() && (!o.check.empty() || !o.pack.empty()))
    return "--depth-max goes with a conversion (--from-...)";
  if (o.exact_depth && (!o.check.empty() || !o.pack.empty()))
    return "--exact-depth goes with a conversion (--from-...)";
  if (!o.pack.empty()) {
    if (o.output.empty() || o.output == "-") return "--pack needs -o/--output FOLDER";
    return {};
  }
  if (o.transforms.empty() && o.colmap.empty() && o.list.empty())
    return "give one of --from-transforms, --from-colmap, --from-list, --check, --pack";
  if (o.output.empty()) return "a conversion needs -o/--output";
  if (!o.colmap.empty() && o.depth_dir.empty()) return "--from-colmap needs --depth-dir";
  return {};
}

// --check: one line per component (or a JSON array) on stdout.
static int run_check(const std::string& tool, const Options& o, ibr::tool::Report& report) {
  auto scene = ibr::load_scene(o.check);
  if (!scene) return ibr::tool::report(tool, scene.error());
  auto lines = ibr::check_scene(*scene);
  if (!lines) return ibr::tool::report(tool, lines.error());
  report.stage("check");
  if (o.as_json) {
    std::cout << ibr::check_lines_json(*lines, scene->units).dump() << "\n";
  } else {
    for (const auto& c : *lines) std::cout << ibr::format_check_line(c, scene->units) << "\n";
  }
  return ibr::tool::kOk;
}

// --pack into the folder -o.
static int run_pack(const std::string& tool, const Options& o, ibr::tool::Report& report) {
  const std::string& output = o.output;
  std::error_code ec;
  if (std::filesystem::exists(output, ec) &&
      (!std::filesystem::is_directory(output, ec) || !std::filesystem::is_empty(output, ec))) {
    return ibr::tool::report(tool, ibr::Error{output + ": exists and is not an empty folder"});
  }
  auto text = ibr::read_text_file(o.pack, ibr::JsonLimits{}.max_bytes);
  if (!text) return ibr::tool::report(tool, text.error());
  auto doc = ibr::parse_json(*text, o.pack);
  if (!doc) return ibr::tool::report(tool, doc.error());
  auto scene = ibr::scene_from_json(*doc, o.pack);
  if (!scene) return ibr::tool::report(tool, scene.error());
  report.stage("load");
  auto stats = ibr::pack_scene(*scene, *doc, output, 0,
                               o.stored_depth ? ibr::PackDepth::kStored : ibr::PackDepth::kFused);
  if (!stats) return ibr::tool::report(tool, stats.error());
  report.stage("pack");
  char size[64];
  std::snprintf(size, sizeof size, "%.1f MB", double(stats->bytes) / 1e6);
  report.info("wrote " + output + " (" + std::to_string(stats->components) + " components, " +
              size + ")");
  if (const ibr::FusionStats& f = stats->fusion; f.pixels > 0) {
    char line[160];
    std::snprintf(line, sizeof line,
                  "fused depth: %zu pixels, %.1f%% supported by another view, %.2f%% dropped, "
                  "%zu holes filled",
                  f.pixels, 100.0 * double(f.supported) / double(f.pixels),
                  100.0 * double(f.dropped) / double(f.pixels), f.filled);
    report.info(line);
  }
  return ibr::tool::kOk;
}

// A conversion (--from-...) to the manifest -o, its sky declared.
static int run_convert(const std::string& tool, const Options& o, ibr::tool::Report& report) {
  const std::string& output = o.output;
  if (auto w = ibr::check_writable_target(output); !w) return ibr::tool::report(tool, w.error());
  const std::string& input = !o.transforms.empty() ? o.transforms
                             : !o.colmap.empty()   ? o.colmap
                                                   : o.list;
  std::error_code ec;
  if (output != "-" && std::filesystem::exists(output, ec) &&
      std::filesystem::equivalent(output, input, ec)) {
    return ibr::tool::report(tool, ibr::Error{output + ": refusing to overwrite the input"});
  }
  std::filesystem::path out_path =
      output == "-" ? std::filesystem::path("scene.json") : std::filesystem::path(output);
  ibr::Result<ibr::Json> manifest =
      !o.transforms.empty() ? ibr::manifest_from_transforms(o.transforms, out_path)
      : !o.colmap.empty()
          ? ibr::manifest_from_colmap({o.colmap, o.depth_dir, o.image_dir, o.depth_scale}, out_path)
          : ibr::manifest_from_list(o.list, out_path);
  if (!manifest) return ibr::tool::report(tool, manifest.error());
  report.stage("convert");
  auto sky = ibr::declare_sky(*manifest, out_path,
                              o.dmax->count() ? std::optional(o.depth_max) : std::nullopt);
  if (!sky) return ibr::tool::report(tool, sky.error());
  report.stage("sky");
  if (!o.dmax->count() && sky->components > 0)
    std::cerr << tool << ": warning: " << ibr::sky_warning(*sky) << "\n";
  if (!o.exact_depth) {
    auto noisy = ibr::declare_depth_noise(*manifest, out_path);
    if (!noisy) return ibr::tool::report(tool, noisy.error());
    report.stage("noise");
    if (*noisy > 0) {
      std::cerr << tool << ": warning: depth noise estimated from the depth of " << *noisy
                << " components and declared as depth_uncertainty (--exact-depth: none)\n";
    }
  }
  if (auto w = ibr::write_manifest(output, *manifest); !w)
    return ibr::tool::report(tool, w.error());
  report.stage("write");
  if (output != "-") {
    report.info("wrote " + output + " (" + std::to_string((*manifest)["components"].size()) +
                " components)");
  }
  return ibr::tool::kOk;
}

int main(int argc, char** argv) {
  const std::string tool = "ibr-scene";
  CLI::App app{
      "Convert scene descriptions to an ibr scene manifest, check a manifest, or pack a "
      "scene.",
      tool};
  Options o;
  add_options(app, o);
  ibr::tool::Report report(tool);
  report.add_to(app, false);
  if (int rc = ibr::tool::parse(app, argc, argv); rc >= 0) return rc;

  if (std::string e = validate(o); !e.empty()) return ibr::tool::usage_error(tool, e);
  if (!o.check.empty()) return run_check(tool, o, report);
  if (!o.pack.empty()) return run_pack(tool, o, report);
  return run_convert(tool, o, report);
}
