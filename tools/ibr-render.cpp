// ibr-render: render a scene from a display camera (docs/design.md §6.1, §5.3, §7).
#include <iostream>
#include <set>

#include "common/display_args.hpp"
#include "common/path_args.hpp"
#include "common/report_args.hpp"
#include "common/state_args.hpp"
#include "common/tool.hpp"
#include "core/file_io.hpp"
#include "core/timer.hpp"
#include "edit/view_ops.hpp"
#include "pipeline/scene_render.hpp"
#include "render/disk_cache.hpp"
#include "state/workspace.hpp"

// The command line (add_options).
struct Options {
  std::string scene_path, state_path, view, output, mode = "triangle", blend = "zbuffer", aov_list;
  int point_size = 1, supersample = 1;
  double threshold = ibr::kDefaultSkinThreshold;
  bool fill_holes = false, no_fill = false, shade = false, stats = false, no_prune = false;
  std::vector<std::string> disabled;
  ibr::tool::DisplayArgs shown;
  std::string references;
  ibr::tool::PathArgs path;
  std::string cache_dir;
};

static void add_options(CLI::App& app, Options& o) {
  ibr::tool::add_version(app);
  ibr::tool::add_gl_option(app);
  ibr::tool::add_threads_option(app);
  ibr::tool::add_scene_state_options(app, o.scene_path, o.state_path);
  ibr::tool::add_view_option(app, o.view, "rendered");
  o.shown.add_to(app);
  app.add_option("-o,--output", o.output,
                 "output image: .png (8-bit sRGB RGBA) or .exr (linear float)")
      ->required();
  app.add_option("--mode", o.mode, "point | line | triangle (default triangle)")
      ->check(CLI::IsMember({"point", "line", "triangle"}));
  app.add_option("--threshold", o.threshold,
                 "skin threshold in (0, 1], 1 keeps every quad (default 0.98)");
  app.add_option("--point-size", o.point_size, "point mode: splat size in display pixels (1..64)")
      ->check(CLI::Range(1, 64));
  app.add_option("--supersample", o.supersample, "render N x N samples per pixel (1..8)")
      ->check(CLI::Range(1, 8));
  app.add_option("--blend", o.blend, "zbuffer | weighted: blend components whose depths agree")
      ->check(CLI::IsMember({"zbuffer", "weighted"}));
  app.add_flag("--no-prune", o.no_prune,
               "triangle mode: draw every reference whole, where otherwise a reference leaves "
               "out what one nearer the display draws too");
  auto* fill = app.add_flag("--fill-holes", o.fill_holes,
                            "fill every hole from the background side; without it, only those "
                            "within 1% of the image size of what a reference saw");
  app.add_flag("--no-fill", o.no_fill, "leave every hole empty (alpha 0)")->excludes(fill);
  app.add_flag("--shade-components", o.shade, "color each component with its own hue");
  app.add_option("--disable", o.disabled, "component names not to draw (not read from disk)")
      ->delimiter(',');
  ibr::tool::add_references_option(app, o.references);
  app.add_option("--aov", o.aov_list, "extra EXR channels: any of Z,component,source,layer");
  o.path.add_to(app);
  app.add_option("--cache", o.cache_dir,
                 "folder that keeps the references' topologies and pruning covers for later "
                 "renders and other processes (a path's shards); made if missing");
  app.add_flag("--stats", o.stats,
               "print counters and per-stage times as one JSON object on stderr");
}

// The render settings given on the command line.
static ibr::RenderSettings settings(const Options& o) {
  ibr::RenderSettings s;
  s.mode = ibr::parse_render_mode(o.mode).value_or(ibr::RenderMode::kTriangle);  // IsMember'd
  s.blend = o.blend == "weighted" ? ibr::BlendMode::kWeighted : ibr::BlendMode::kZBuffer;
  s.skin_threshold = o.threshold;
  s.point_size = o.point_size;
  s.supersample = o.supersample;
  s.fill_holes = o.fill_holes ? ibr::HoleFill::kAll
                 : o.no_fill  ? ibr::HoleFill::kNone
                              : ibr::HoleFill::kNear;
  s.shade_components = o.shade;
  s.prune = !o.no_prune;
  return s;
}

// Checks the command line and reads --aov into `s` and --references into `choice`: -1 to
// continue, else the exit code.
static int check_usage(const std::string& tool, const CLI::App& app, Options& o,
                       ibr::RenderSettings& s, ibr::ReferenceChoice& choice) {
  if (!(o.threshold > 0 && o.threshold <= 1))
    return ibr::tool::usage_error(tool, "--threshold must be in (0, 1]");
  if (int rc = ibr::tool::parse_aovs(tool, o.aov_list, s.aovs); rc >= 0) return rc;
  std::string ext = std::filesystem::path(o.output).extension().string();
  if (ext != ".png" && ext != ".exr") {
    return ibr::tool::usage_error(tool, "-o must end in .png or .exr");
  }
  if ((s.aovs.z || s.aovs.ids()) && ext != ".exr") {
    return ibr::tool::usage_error(tool, "--aov needs an .exr output");
  }
  if (int rc = o.shown.check_usage(tool, app, o.view); rc >= 0) return rc;
  const auto parsed = ibr::tool::parse_references_option(o.references);
  if (!parsed) return ibr::tool::usage_error(tool, parsed.error().message);
  choice = *parsed;
  if (int rc = o.path.check_usage(tool, app, o.output); rc >= 0) return rc;
  return -1;
}

// Opens the workspace and renders the view, or the path, with `s` (the state's mode and
// threshold where the command line gives none).
static int run(const std::string& tool, const CLI::App& app, Options& o, ibr::RenderSettings s,
               const ibr::ReferenceChoice& choice, ibr::tool::Report& report) {
  // Disabled components are never opened, nor those the state has off everywhere.
  auto work = ibr::open_workspace(o.scene_path, o.state_path,
                                  std::set<std::string>(o.disabled.begin(), o.disabled.end()));
  if (!work) return ibr::tool::report(tool, work.error());
  const ibr::State& state = work->state;
  if (auto c = ibr::check_component_names(state, o.disabled); !c)
    return ibr::tool::report(tool, ibr::fail_with("--disable", c.error()).error());
  if (auto c = ibr::check_component_names(state, choice.names); !c)
    return ibr::tool::report(tool, ibr::fail_with("--references", c.error()).error());
  // The state's render settings, unless given here.
  if (!app.count("--mode")) s.mode = state.render.mode;
  if (!app.count("--threshold")) s.skin_threshold = state.render.skin_threshold;
  ibr::RenderContext ctx(ibr::tool::context_options(o.cache_dir));
  if (o.path.on()) {
    ibr::PathRenderOptions po;
    po.sequence.settings = s;
    po.sequence.disabled = o.disabled;
    po.sequence.references = choice;
    po.width = o.shown.width, po.height = o.shown.height;
    return o.path.run(tool, report, ctx, work->scenes, state, po, o.stats);
  }
  auto v = ibr::find_view_by(state, o.view);
  if (!v) return ibr::tool::report(tool, v.error());
  ibr::Camera display;
  if (int rc = o.shown.resolve(tool, work->scenes, (*v)->camera, display); rc >= 0) return rc;

  auto r = ibr::render_scene(ctx, work->scenes, state, display, s, o.disabled, choice);
  if (!r) return ibr::tool::report(tool, r.error());
  auto t0 = ibr::Clock::now();
  if (auto w = ibr::write_render(o.output, r->result, s.aovs); !w)
    return ibr::tool::report(tool, w.error());
  r->stats.ms_write = ibr::ms_since(t0);
  const ibr::Json j = ibr::stats_json(r->stats);
  for (const auto& [stage, ms] : j["ms"].items()) report.record(stage, ms.get<double>());
  if (o.stats) std::cerr << j.dump() << "\n";
  return ibr::tool::kOk;
}

int main(int argc, char** argv) {
  const std::string tool = "ibr-render";
  CLI::App app{"Render an ibr scene from a display camera to PNG or EXR.", tool};
  Options o;
  add_options(app, o);
  ibr::tool::Report report(tool);
  report.add_to(app, false);  // --stats is the renderer's own (pipeline/scene_render.hpp)
  if (int rc = ibr::tool::parse(app, argc, argv); rc >= 0) return rc;

  ibr::RenderSettings s = settings(o);
  ibr::ReferenceChoice choice;
  if (int rc = check_usage(tool, app, o, s, choice); rc >= 0) return rc;
  if (!o.cache_dir.empty()) {  // made when first stored to, so a failed command makes nothing
    std::error_code ec;
    if (std::filesystem::exists(o.cache_dir, ec) && !std::filesystem::is_directory(o.cache_dir, ec))
      return ibr::tool::usage_error(tool, "--cache " + o.cache_dir + ": not a folder");
  }
  const std::string first_output = o.path.on() ? ibr::frame_file(o.path.pattern, 0) : o.output;
  if (auto w = ibr::check_writable_target(first_output); !w)
    return ibr::tool::report(tool, w.error());
  // A path is read, and its frames chosen, before any scene file is.
  if (o.path.on()) {
    if (int rc = o.path.load(tool, o.output); rc >= 0) return rc;
  }
  return run(tool, app, o, s, choice, report);
}
