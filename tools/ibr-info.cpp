// ibr-info: describe a scene (text or JSON) and write a contact sheet of its references.
#include <iostream>
#include <optional>

#include "common/tool.hpp"
#include "core/image.hpp"
#include "render/scene_render.hpp"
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
  app.add_option("-s,--scene", scene_path, "scene manifest")->required();
  app.add_option("-i,--state", state_path, "also describe this edit state ('-' = stdin)");
  app.add_flag("--json", as_json, "print a machine-readable JSON summary instead of text");
  app.add_option("--sheet", sheet,
                 "write a contact sheet of the reference images (.png or .exr); with -i, the "
                 "state's masks over them, a row per layer");
  app.add_option("--thumb", thumb, "contact sheet cell size in pixels (default 256)")
      ->check(CLI::Range(16, 4096));
  if (int rc = ibr::tool::parse(app, argc, argv); rc >= 0) return rc;

  auto scene = ibr::load_scene(scene_path);
  if (!scene) return ibr::tool::report(tool, scene.error());
  std::optional<ibr::Workspace> work;  // the state with the scenes it imported
  if (!state_path.empty()) {
    auto w = ibr::open_workspace(scene_path, state_path);
    if (!w) return ibr::tool::report(tool, w.error());
    work = std::move(*w);
  }
  if (!sheet.empty()) {
    // With a state: its masks over the references (thesis Fig. 5.6), a row per layer.
    auto img = work ? ibr::mask_sheet(work->scenes, work->state, thumb)
                    : ibr::contact_sheet(*scene, thumb);
    if (!img) return ibr::tool::report(tool, img.error());
    if (auto w = ibr::write_image(sheet, *img); !w) return ibr::tool::report(tool, w.error());
  }
  ibr::Json d = ibr::describe_scene(*scene);
  std::string state_text;
  if (work) {
    ibr::Json sd = ibr::describe_state(work->state);
    state_text = ibr::format_state(sd);
    d["state"] = sd;
  }
  std::cout << (as_json ? ibr::dump_json(d) : ibr::format_description(d) + state_text);
  return ibr::tool::kOk;
}
