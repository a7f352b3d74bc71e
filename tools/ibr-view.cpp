// ibr-view: the camera tool and the display views of a state (thesis §3.7, docs/design.md §6.5),
// and camera paths (docs/design.md §5.6).
// The operations are edit/view_ops.hpp's; this main parses and validates the command line.
#include <iostream>

#include "common/path_commands.hpp"
#include "common/report_args.hpp"
#include "common/state_args.hpp"
#include "common/tool.hpp"
#include "core/file_io.hpp"
#include "edit/view_ops.hpp"
#include "raster/selection.hpp"
#include "state/workspace.hpp"

int main(int argc, char** argv) {
  const std::string tool = "ibr-view";
  CLI::App app{"Move a display view (camera tool) and manage the display views of a state.", tool};
  ibr::tool::add_version(app);
  app.require_subcommand(1);
  // The tool's own options are accepted before or after the subcommand.
  app.fallthrough();
  std::string scene_path, state_path, output, view, arg, pivot, from, camera_path, name;
  bool as_json = false;
  ibr::tool::add_scene_state_options(app, scene_path, state_path);
  ibr::tool::add_output_state_option(app, output, "list");
  ibr::tool::add_view_option(app, view, "to move");
  struct Motion {
    const char* name;
    ibr::ViewMotion motion;
    const char* help;
    const char* arg;
    const char* arg_help;
  };
  const Motion motions[] = {
      {"pan", ibr::ViewMotion::kPan, "move the eye by DX,DY along the camera's x and y axes",
       "dx_dy", "DX,DY in scene units"},
      {"dolly", ibr::ViewMotion::kDolly, "move the eye by D along the optical axis", "D",
       "scene units (+ forward)"},
      {"orbit", ibr::ViewMotion::kOrbit, "rotate the view about a pivot: azimuth, elevation",
       "az_el", "AZ,EL in degrees"},
      {"spin", ibr::ViewMotion::kSpin, "turn the view about its vertical axis", "DEG", "degrees"},
      {"twist", ibr::ViewMotion::kTwist, "roll the view about its optical axis", "DEG", "degrees"},
      {"look-at", ibr::ViewMotion::kLookAt, "turn the view to look at a world point", "point",
       "x,y,z: a world point"},
  };
  std::vector<CLI::App*> moves;
  for (const Motion& m : motions) {
    moves.push_back(app.add_subcommand(m.name, m.help));
    moves.back()->add_option(m.arg, arg, m.arg_help)->required();
  }
  moves[2]->add_option("--pivot", pivot, "x,y,z (default: the scene point at the view's center)");
  auto* reset =
      app.add_subcommand("reset", "back to the first component's camera, at the view's size");
  auto* add = app.add_subcommand("add", "add a display view");
  add->add_option("NAME", name, "view name (not empty, not all digits)")->required();
  add->add_option("--camera", camera_path, "camera file (a camera object plus width, height)");
  add->add_option("--from", from, "copy of this view (name or index)");
  auto* remove = app.add_subcommand("remove", "remove a display view");
  remove->add_option("VIEW", name, "view name or index")->required();
  auto* activate = app.add_subcommand("activate", "make a display view the active one");
  activate->add_option("VIEW", name, "view name or index")->required();
  auto* list = app.add_subcommand("list", "print the display views (to stdout)");
  list->add_flag("--json", as_json,
                 "print a JSON array of {name, index, width, height, eye, active}");
  auto* save = app.add_subcommand(
      "export", "write the view (--view, default the active one) to -o as a camera file");
  // Camera paths (nerfstudio's camera_path.json) to -o: ibr-render --path renders them.
  ibr::tool::PathCommands path;
  path.add_to(app);
  ibr::tool::Report report(tool);
  report.add_to(app);
  if (int rc = ibr::tool::parse(app, argc, argv); rc >= 0) return rc;
  auto usage = [&](const std::string& m) { return ibr::tool::usage_error(tool, m); };

  if (!list->parsed() && output.empty()) return usage("-o/--output is required");
  if (add->parsed() && camera_path.empty() == from.empty())
    return usage("add needs exactly one of --camera, --from");
  ibr::ViewMove move;
  const CLI::App* moving = nullptr;
  for (std::size_t k = 0; k < moves.size(); ++k) {
    if (!moves[k]->parsed()) continue;
    moving = moves[k];
    move.motion = motions[k].motion;
    const std::size_t want = k == 0 || k == 2 ? 2 : k == 5 ? 3 : 1;
    auto v = ibr::parse_numbers(motions[k].name, arg, want);
    if (!v) return usage(v.error().message);
    move.numbers = *v;
  }
  if (reset->parsed()) moving = reset, move.motion = ibr::ViewMotion::kReset;
  if (int rc = path.check_usage(tool); rc >= 0) return rc;
  if (!pivot.empty()) {
    auto v = ibr::parse_numbers("--pivot", pivot, 3);
    if (!v) return usage(v.error().message);
    move.pivot = glm::dvec3((*v)[0], (*v)[1], (*v)[2]);
  }
  auto fail = [&](const ibr::Error& e) { return ibr::tool::report(tool, e); };
  if (!output.empty()) {
    if (auto w = ibr::check_writable_target(output); !w) return fail(w.error());
  }
  auto loaded = ibr::open_workspace(scene_path, state_path);
  if (!loaded) return fail(loaded.error());
  auto& [scenes, state] = *loaded;
  report.stage("load");

  ibr::Status done;
  if (path.parsed()) {
    if (auto w = path.write(scenes, state, view, output, report); !w) return fail(w.error());
    report.print_stats();
    return ibr::tool::kOk;
  }
  if (save->parsed()) {  // a camera file: ibr-render --camera, ibr-synth --render, view add
    auto k = ibr::find_view_index(state, view);
    if (!k) return fail(k.error());
    const std::string text = ibr::dump_json(ibr::sized_camera_to_json(state.views[*k].camera));
    if (auto w = ibr::write_file_atomic(output, text); !w) return fail(w.error());
    report.stage("write");
    report.counters["views"] = state.views.size();
    report.print_stats();
    return ibr::tool::kOk;
  }
  if (list->parsed()) {
    std::cout << (as_json ? ibr::views_json(state).dump() + "\n" : ibr::views_text(state));
    return ibr::tool::kOk;
  }
  if (add->parsed()) {
    ibr::Camera cam;
    if (!camera_path.empty()) {
      auto c = ibr::read_camera_file(camera_path);
      if (!c) return fail(c.error());
      cam = *c;
    } else {
      auto k = ibr::find_view_index(state, from);
      if (!k) return fail(k.error());
      cam = state.views[*k].camera;
    }
    done = ibr::add_view(state, name, cam);
  } else if (remove->parsed()) {
    done = ibr::remove_view(state, name);
  } else if (activate->parsed()) {
    done = ibr::activate_view(state, name);
  } else if (moving) {
    done = ibr::move_view(scenes, state, view, move);
  }
  if (!done) return fail(done.error());
  report.stage("edit");
  if (auto w = ibr::write_state(output, state); !w) return fail(w.error());
  report.stage("write");
  report.counters["views"] = state.views.size();
  report.print_stats();
  return ibr::tool::kOk;
}
