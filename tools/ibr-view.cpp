// ibr-view: the camera tool and the display views of a state (thesis §3.7, docs/design.md §6.5),
// and camera paths (docs/design.md §5.6).
// The operations are edit/view_ops.hpp's; this main parses and validates the command line.
#include <iostream>

#include "common/context.hpp"
#include "common/path_commands.hpp"
#include "common/report_args.hpp"
#include "common/state_args.hpp"
#include "common/tool.hpp"
#include "core/file_io.hpp"
#include "edit/view_ops.hpp"
#include "raster/selection.hpp"
#include "state/workspace.hpp"

// The camera tool's subcommands: pan, dolly, orbit, spin, twist, look-at.
struct Motion {
  const char* name;
  ibr::ViewMotion motion;
  const char* help;
  const char* arg;
  const char* arg_help;
};
constexpr Motion kMotions[] = {
    {"pan", ibr::ViewMotion::kPan, "move the eye by DX,DY along the camera's x and y axes", "dx_dy",
     "DX,DY in scene units"},
    {"dolly", ibr::ViewMotion::kDolly, "move the eye by D along the optical axis", "D",
     "scene units (+ forward)"},
    {"orbit", ibr::ViewMotion::kOrbit, "rotate the view about a pivot: azimuth, elevation", "az_el",
     "AZ,EL in degrees"},
    {"spin", ibr::ViewMotion::kSpin, "turn the view about its vertical axis", "DEG", "degrees"},
    {"twist", ibr::ViewMotion::kTwist, "roll the view about its optical axis", "DEG", "degrees"},
    {"look-at", ibr::ViewMotion::kLookAt, "turn the view to look at a world point", "point",
     "x,y,z: a world point"},
};

// The command line (add_options): the options, and the subcommands that tell which one ran.
struct Options {
  std::string scene_path, state_path, output, view, arg, pivot, from, from_ref, camera_path, name;
  bool as_json = false;
  std::vector<CLI::App*> moves;  // kMotions' subcommands
  CLI::App *reset = nullptr, *add = nullptr, *remove = nullptr, *activate = nullptr,
           *list = nullptr, *save = nullptr;
  ibr::tool::PathCommands path;
};

static void add_options(CLI::App& app, Options& o) {
  ibr::tool::add_version(app);
  app.require_subcommand(1);
  // The tool's own options are accepted before or after the subcommand.
  app.fallthrough();
  ibr::tool::add_scene_state_options(app, o.scene_path, o.state_path);
  ibr::tool::add_output_state_option(app, o.output, "list");
  ibr::tool::add_view_option(app, o.view, "to move");
  for (const Motion& m : kMotions) {
    o.moves.push_back(app.add_subcommand(m.name, m.help));
    o.moves.back()->add_option(m.arg, o.arg, m.arg_help)->required();
  }
  o.moves[2]->add_option("--pivot", o.pivot,
                         "x,y,z (default: the scene point at the view's center)");
  o.reset = app.add_subcommand("reset", "back to the first component's camera, at the view's size");
  o.add = app.add_subcommand("add", "add a display view");
  o.add->add_option("NAME", o.name, "view name (not empty, not all digits)")->required();
  o.add->add_option("--camera", o.camera_path, "camera file (a camera object plus width, height)");
  o.add->add_option("--from", o.from, "copy of this view (name or index)");
  o.add->add_option("--from-ref", o.from_ref,
                    "the camera of this reference, at its size (name or index)");
  o.remove = app.add_subcommand("remove", "remove a display view");
  o.remove->add_option("VIEW", o.name, "view name or index")->required();
  o.activate = app.add_subcommand("activate", "make a display view the active one");
  o.activate->add_option("VIEW", o.name, "view name or index")->required();
  o.list = app.add_subcommand("list", "print the display views (to stdout)");
  o.list->add_flag("--json", o.as_json,
                   "print a JSON array of {name, index, width, height, eye, active}");
  o.save = app.add_subcommand(
      "export", "write the view (--view, default the active one) to -o as a camera file");
  // Camera paths (nerfstudio's camera_path.json) to -o: ibr-render --path renders them.
  o.path.add_to(app);
}

// Checks the command line and reads the numbers of a move into `move`, with `moving` the
// subcommand that moves (null when none does); returns -1 to continue, else the exit code.
static int check_usage(const std::string& tool, Options& o, ibr::ViewMove& move,
                       const CLI::App*& moving) {
  auto usage = [&](const std::string& m) { return ibr::tool::usage_error(tool, m); };
  if (!o.list->parsed() && o.output.empty()) return usage("-o/--output is required");
  if (o.add->parsed() &&
      int(!o.camera_path.empty()) + int(!o.from.empty()) + int(!o.from_ref.empty()) != 1)
    return usage("add needs exactly one of --camera, --from, --from-ref");
  for (std::size_t k = 0; k < o.moves.size(); ++k) {
    if (!o.moves[k]->parsed()) continue;
    moving = o.moves[k];
    move.motion = kMotions[k].motion;
    const std::size_t want = k == 0 || k == 2 ? 2 : k == 5 ? 3 : 1;
    auto v = ibr::parse_numbers(kMotions[k].name, o.arg, want);
    if (!v) return usage(v.error().message);
    move.numbers = *v;
  }
  if (o.reset->parsed()) moving = o.reset, move.motion = ibr::ViewMotion::kReset;
  if (int rc = o.path.check_usage(tool); rc >= 0) return rc;
  if (!o.pivot.empty()) {
    auto v = ibr::parse_numbers("--pivot", o.pivot, 3);
    if (!v) return usage(v.error().message);
    move.pivot = glm::dvec3((*v)[0], (*v)[1], (*v)[2]);
  }
  return -1;
}

// The edit of add, remove, activate or a move (`moving`) to `state`.
static ibr::Status edit(const Options& o, const ibr::ViewMove& move, const CLI::App* moving,
                        ibr::RenderContext& ctx, std::span<const ibr::Scene> scenes,
                        ibr::State& state) {
  if (o.add->parsed()) {
    ibr::Camera cam;
    if (!o.camera_path.empty()) {
      auto c = ibr::read_camera_file(o.camera_path);
      if (!c) return std::unexpected(c.error());
      cam = *c;
    } else if (!o.from_ref.empty()) {
      auto v = ibr::reference_view(scenes, state, o.from_ref);
      if (!v) return std::unexpected(v.error());
      cam = v->camera;
    } else {
      auto k = ibr::find_view_index(state, o.from);
      if (!k) return std::unexpected(k.error());
      cam = state.views[*k].camera;
    }
    return ibr::add_view(state, o.name, cam);
  }
  if (o.remove->parsed()) return ibr::remove_view(state, o.name);
  if (o.activate->parsed()) return ibr::activate_view(state, o.name);
  if (moving) return ibr::move_view(ctx, scenes, state, o.view, move);
  return {};
}

// Opens the workspace and does the subcommand: a path, an export, the list, or an edit of
// the state written to -o.
static int run(const std::string& tool, const Options& o, const ibr::ViewMove& move,
               const CLI::App* moving, ibr::tool::Report& report) {
  auto fail = [&](const ibr::Error& e) { return ibr::tool::report(tool, e); };
  if (!o.output.empty()) {
    if (auto w = ibr::check_writable_target(o.output); !w) return fail(w.error());
  }
  auto loaded = ibr::open_workspace(o.scene_path, o.state_path);
  if (!loaded) return fail(loaded.error());
  auto& [scenes, state] = *loaded;
  report.stage("load");
  ibr::RenderContext ctx(ibr::tool::context_options());

  if (o.path.parsed()) {
    if (auto w = o.path.write(ctx, scenes, state, o.view, o.output, report); !w)
      return fail(w.error());
    report.print_stats();
    return ibr::tool::kOk;
  }
  if (o.save->parsed()) {  // a camera file: ibr-render --camera, ibr-synth --render, view add
    auto k = ibr::find_view_index(state, o.view);
    if (!k) return fail(k.error());
    const std::string text = ibr::dump_json(ibr::sized_camera_to_json(state.views[*k].camera));
    if (auto w = ibr::write_file_atomic(o.output, text); !w) return fail(w.error());
    report.stage("write");
    report.counters["views"] = state.views.size();
    report.print_stats();
    return ibr::tool::kOk;
  }
  if (o.list->parsed()) {
    std::cout << (o.as_json ? ibr::views_json(state).dump() + "\n" : ibr::views_text(state));
    return ibr::tool::kOk;
  }
  if (ibr::Status done = edit(o, move, moving, ctx, scenes, state); !done)
    return fail(done.error());
  report.stage("edit");
  if (auto w = ibr::write_state(o.output, state); !w) return fail(w.error());
  report.stage("write");
  report.counters["views"] = state.views.size();
  report.print_stats();
  return ibr::tool::kOk;
}

int main(int argc, char** argv) {
  const std::string tool = "ibr-view";
  CLI::App app{"Move a display view (camera tool) and manage the display views of a state.", tool};
  Options o;
  add_options(app, o);
  ibr::tool::Report report(tool);
  report.add_to(app);
  if (int rc = ibr::tool::parse(app, argc, argv); rc >= 0) return rc;

  ibr::ViewMove move;
  const CLI::App* moving = nullptr;
  if (int rc = check_usage(tool, o, move, moving); rc >= 0) return rc;
  return run(tool, o, move, moving, report);
}
