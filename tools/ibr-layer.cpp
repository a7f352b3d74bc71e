// ibr-layer: list, activate, combine, delete and rename layers; move and scale them with the
// hand tool (thesis §3.5, §3.7, §3.12, §5.8, §5.9, §6.1).
#include <iostream>

#include "common/hand_args.hpp"
#include "common/report_args.hpp"
#include "common/state_args.hpp"
#include "common/tool.hpp"
#include "core/file_io.hpp"
#include "edit/layers.hpp"
#include "edit/view_ops.hpp"
#include "raster/selection.hpp"
#include "state/workspace.hpp"

int main(int argc, char** argv) {
  const std::string tool = "ibr-layer";
  CLI::App app{"List, activate, combine, delete, rename, move and scale layers.", tool};
  ibr::tool::add_version(app);
  app.require_subcommand(1);
  // The tool's own options are accepted before or after the subcommand.
  app.fallthrough();
  std::string scene_path, state_path, output, view;
  ibr::tool::add_scene_state_options(app, scene_path, state_path);
  ibr::tool::add_output_state_option(app, output, "list");
  std::string from_ref;
  auto* view_opt = ibr::tool::add_view_option(app, view, "whose axes a move is typed in");
  ibr::tool::add_from_ref_option(app, from_ref, view_opt, "whose axes a move is typed in");
  std::string which, name, onoff;
  std::vector<std::string> several;
  bool as_json = false;
  auto* list = app.add_subcommand("list", "print the layers (to stdout)");
  list->add_flag("--json", as_json, "print the layers as one JSON object (see the man page)");
  auto* activate = app.add_subcommand("activate", "make layer N the active layer");
  activate->add_option("layer", which, "index or name")->required();
  auto* combine = app.add_subcommand("combine", "group layers into the first one given");
  combine->add_option("layers", several, "indices or names")->required()->expected(2, 1 << 20);
  auto* del = app.add_subcommand("delete", "delete layer N");
  del->add_option("layer", which, "index or name")->required();
  auto* ren = app.add_subcommand("rename", "rename layer N");
  ren->add_option("layer", which, "index or name")->required();
  ren->add_option("name", name, "new name")->required();
  ibr::tool::HandArgs hand;
  hand.add_to(app);
  auto* show = app.add_subcommand("show-only", "render only the active layer: on | off");
  show->add_option("on|off", onoff, "on or off")->required()->check(CLI::IsMember({"on", "off"}));
  auto* dim = app.add_subcommand("dim", "dim inactive layers when rendering: on | off");
  dim->add_option("on|off", onoff, "on or off")->required()->check(CLI::IsMember({"on", "off"}));
  ibr::tool::Report report(tool);
  report.add_to(app);
  if (int rc = ibr::tool::parse(app, argc, argv); rc >= 0) return rc;

  const bool listing = list->parsed();
  if (!listing && output.empty()) return ibr::tool::usage_error(tool, "-o/--output is required");
  if (int rc = hand.check_usage(tool); rc >= 0) return rc;
  if (!output.empty()) {
    if (auto w = ibr::check_writable_target(output); !w) return ibr::tool::report(tool, w.error());
  }
  auto loaded = ibr::open_workspace(scene_path, state_path);
  if (!loaded) return ibr::tool::report(tool, loaded.error());
  auto& [scenes, state] = *loaded;
  auto fail = [&](const ibr::Error& e) { return ibr::tool::report(tool, e); };
  report.stage("load");

  if (listing) {
    ibr::Json d = ibr::describe_state(state);
    std::cout << (as_json ? d.dump() + "\n" : ibr::format_state(d));
    return ibr::tool::kOk;
  }
  ibr::Status done;
  if (activate->parsed() || del->parsed() || ren->parsed()) {
    auto k = ibr::find_layer(state, which);
    if (!k) return fail(k.error());
    if (activate->parsed()) state.active_layer = *k;
    if (del->parsed()) done = ibr::delete_layer(state, *k);
    if (ren->parsed()) done = ibr::rename_layer(state, *k, name);
  } else if (combine->parsed()) {
    std::vector<std::uint32_t> ks;
    for (const std::string& w : several) {
      auto k = ibr::find_layer(state, w);
      if (!k) return fail(k.error());
      ks.push_back(*k);
    }
    done = ibr::combine_layers(state, ks);
  } else if (show->parsed()) {
    state.render.show_only_active = onoff == "on";
  } else if (dim->parsed()) {
    state.render.dim_inactive = onoff == "on";
  } else {  // move, scale: in the view's camera
    auto v = ibr::view_or_reference(scenes, state, view, from_ref);
    if (!v) return fail(v.error());
    auto m = hand.transform(scenes, state, v->camera);
    if (!m) return fail(m.error());
    ibr::transform_layer(state, state.active_layer, *m);
  }
  if (!done) return fail(done.error());
  report.stage("edit");
  if (auto w = ibr::write_state(output, state); !w) return fail(w.error());
  report.stage("write");
  report.counters["layers"] = state.layers.size();
  report.counters["active_layer"] = state.active_layer;
  report.print_stats();
  return ibr::tool::kOk;
}
