// ibr-info: describe a scene (text or JSON) and write a contact sheet of its references; or
// (--gl) print the OpenGL backend, renderer and version the rendering tools would get.
#include <iostream>
#include <optional>

#include "common/report_args.hpp"
#include "common/tool.hpp"
#include "core/image.hpp"
#include "edit/extent.hpp"
#include "gl/context.hpp"
#include "pipeline/path_render.hpp"
#include "pipeline/scene_render.hpp"
#include "scene/describe.hpp"
#include "scene/scene.hpp"
#include "state/state.hpp"
#include "state/workspace.hpp"

int main(int argc, char** argv) {
  const std::string tool = "ibr-info";
  CLI::App app{"Describe an ibr scene: components, image sizes, depth, cameras.", tool};
  ibr::tool::add_version(app);
  std::string scene_path, state_path, sheet;
  bool as_json = false;
  int thumb = 256;
  std::string gl_backend;
  app.add_option("-s,--scene", scene_path, "scene manifest (required, but for --gl)");
  app.add_option("-i,--state", state_path, "also describe this edit state ('-' = stdin)");
  app.add_flag("--json", as_json,
               "print a machine-readable JSON summary instead of text, with the bounding box "
               "and centroid of each component and layer (text: of the scene and each layer)");
  app.add_option("--sheet", sheet,
                 "write a contact sheet of the reference images (.png or .exr); with -i, the "
                 "state's masks over them, a row per layer");
  std::vector<std::string> frame_files;
  app.add_option("--frames", frame_files,
                 "with --sheet: a sheet of these images (rendered frames, in order) instead; "
                 "no scene needed; a %05d name or a glob pattern (quoted) gives every file it "
                 "matches")
      ->expected(1, -1);
  app.add_option("--thumb", thumb, "contact sheet cell size in pixels (default 256)")
      ->check(CLI::Range(16, 4096));
  auto* gl = app.add_option("--gl", gl_backend,
                            "print the OpenGL backend, renderer and version (of BACKEND: "
                            "auto, osmesa or egl; default $IBR_GL, else auto) and exit")
                 ->expected(0, 1)
                 ->type_name("[BACKEND]")
                 ->check(ibr::tool::gl_backend_check(true));
  ibr::tool::Report report(tool);
  report.add_to(app, false);
  if (int rc = ibr::tool::parse(app, argc, argv); rc >= 0) return rc;

  if (gl->count() > 0) {  // a context as the rendering tools make it, described
    auto want = ibr::tool::gl_backend_of(gl_backend);
    if (!want) return ibr::tool::report(tool, want.error());
    auto c = ibr::gl::create_context(*want);
    if (!c) return ibr::tool::report(tool, c.error());
    const std::string backend = (*c)->backend_name(), renderer = (*c)->renderer(),
                      version = (*c)->version();
    if (as_json) {
      std::cout << ibr::dump_json(
          ibr::Json{{"backend", backend}, {"renderer", renderer}, {"version", version}});
    } else {
      std::cout << "backend: " << backend << "\nrenderer: " << renderer << "\nversion: " << version
                << "\n";
    }
    return ibr::tool::kOk;
  }
  if (!frame_files.empty()) {
    if (sheet.empty()) return ibr::tool::usage_error(tool, "--frames goes with --sheet");
    if (!scene_path.empty() || !state_path.empty() || as_json)
      return ibr::tool::usage_error(tool, "--frames makes a sheet of images only (no -s, -i, --json)");
    auto files = ibr::expand_frame_files(frame_files);
    if (!files) return ibr::tool::report(tool, files.error());
    auto img = ibr::images_sheet(*files, thumb);
    if (!img) return ibr::tool::report(tool, img.error());
    if (auto w = ibr::write_image(sheet, *img); !w) return ibr::tool::report(tool, w.error());
    report.stage("sheet");
    return ibr::tool::kOk;
  }
  if (scene_path.empty()) return ibr::tool::usage_error(tool, "--scene is required");

  auto scene = ibr::load_scene(scene_path);
  if (!scene) return ibr::tool::report(tool, scene.error());
  report.stage("load scene");
  std::optional<ibr::Workspace> work;  // the state with the scenes it imported
  if (!state_path.empty()) {
    auto w = ibr::open_workspace(scene_path, state_path);
    if (!w) return ibr::tool::report(tool, w.error());
    work = std::move(*w);
    report.stage("load state");
  }
  if (!sheet.empty()) {
    // With a state: its masks over the references (thesis Fig. 5.6), a row per layer.
    auto img = work ? ibr::mask_sheet(work->scenes, work->state, thumb)
                    : ibr::contact_sheet(*scene, thumb);
    if (!img) return ibr::tool::report(tool, img.error());
    if (auto w = ibr::write_image(sheet, *img); !w) return ibr::tool::report(tool, w.error());
    report.stage("sheet");
  }
  ibr::Json d = ibr::describe_scene(*scene);
  // Where the surfaces lie: reads every pixel the state uses.
  if (!work) {
    auto w = ibr::open_workspace(scene_path, "");
    if (!w) return ibr::tool::report(tool, w.error());
    work = std::move(*w);
  }
  auto e = ibr::scene_extents(work->scenes, work->state);
  if (!e) return ibr::tool::report(tool, e.error());
  d["extent"] = ibr::extents_json(*e, work->state);
  report.stage("extent");
  std::string state_text;
  if (!state_path.empty()) {
    ibr::Json sd = ibr::describe_state(work->state);
    state_text = ibr::format_state(sd);
    d["state"] = sd;
  }
  std::cout << (as_json ? ibr::dump_json(d)
                        : ibr::format_description(d) + ibr::format_extents(*e, work->state) +
                              state_text);
  return ibr::tool::kOk;
}
