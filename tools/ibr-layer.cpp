// ibr-layer: list, activate, combine, delete and rename layers; move and scale them with the
// hand tool (thesis §3.5, §3.7, §3.12, §5.8, §5.9, §6.1).
#include <iostream>
#include <sstream>

#include "common/report_args.hpp"
#include "common/state_args.hpp"
#include "common/tool.hpp"
#include "core/file_io.hpp"
#include "edit/layers.hpp"
#include "edit/view_ops.hpp"
#include "raster/selection.hpp"
#include "state/workspace.hpp"

namespace {

ibr::Result<glm::dvec3> parse_vec3(const std::string& option, const std::string& text) {
  IBR_TRY(v, ibr::parse_numbers(option, text, 3));
  return glm::dvec3(v[0], v[1], v[2]);
}

}  // namespace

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
  ibr::tool::add_view_option(app, view, "whose axes a move is typed in");
  std::string which, name, translate, rotate, pivot = "centroid", about, onoff;
  std::vector<std::string> several;
  double factor = 1;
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
  auto* move =
      app.add_subcommand("move", "hand tool: move the active layer, in the view's camera axes");
  move->add_option("--translate", translate,
                   "x,y,z in scene units (+x right, +y down, +z forward)");
  move->add_option("--rotate", rotate, "AXIS,DEG: x|y|z axis of the view's camera, degrees");
  move->add_option("--pivot", pivot, "rotation center: centroid | eye | x,y,z (default centroid)");
  auto* scale = app.add_subcommand("scale", "scale the active layer");
  scale->add_option("factor", factor, "scale factor")
      ->required()
      ->check(ibr::tool::positive_finite());
  scale->add_option("--pivot", pivot,
                    "scaling center: centroid | eye (the view looks unchanged) | x,y,z (default "
                    "centroid)");
  scale->add_option("--about", about, "deprecated spelling of --pivot (eye | centroid)")
      ->check(CLI::IsMember({"eye", "centroid"}));
  auto* show = app.add_subcommand("show-only", "render only the active layer: on | off");
  show->add_option("on|off", onoff, "on or off")->required()->check(CLI::IsMember({"on", "off"}));
  auto* dim = app.add_subcommand("dim", "dim inactive layers when rendering: on | off");
  dim->add_option("on|off", onoff, "on or off")->required()->check(CLI::IsMember({"on", "off"}));
  ibr::tool::Report report(tool);
  report.add_to(app);
  if (int rc = ibr::tool::parse(app, argc, argv); rc >= 0) return rc;

  const bool listing = list->parsed();
  if (!listing && output.empty()) return ibr::tool::usage_error(tool, "-o/--output is required");
  if (move->parsed() && translate.empty() && rotate.empty()) {
    return ibr::tool::usage_error(tool, "move needs --translate and/or --rotate");
  }
  if (!about.empty()) {
    std::cerr << tool << ": warning: --about is deprecated; use --pivot\n";
    pivot = about;
  }
  glm::dvec3 t(0.0), pivot_point(0.0);
  char axis = 0;
  double degrees = 0;
  if (!translate.empty()) {
    auto v = parse_vec3("--translate", translate);
    if (!v) return ibr::tool::usage_error(tool, v.error().message);
    t = *v;
  }
  if (!rotate.empty()) {
    const auto comma = rotate.find(',');
    auto d = ibr::parse_numbers("--rotate",
                                comma == std::string::npos ? "" : rotate.substr(comma + 1), 1);
    if (comma != 1 || (rotate[0] != 'x' && rotate[0] != 'y' && rotate[0] != 'z') || !d) {
      return ibr::tool::usage_error(tool, "--rotate expects x|y|z,DEG, got \"" + rotate + "\"");
    }
    axis = rotate[0];
    degrees = (*d)[0];
  }
  if (pivot != "centroid" && pivot != "eye") {
    auto v = parse_vec3("--pivot", pivot);
    if (!v) return ibr::tool::usage_error(tool, "--pivot expects centroid, eye or x,y,z");
    pivot_point = *v;
  }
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
    auto v = ibr::find_view_by(state, view);
    if (!v) return fail(v.error());
    const ibr::Camera& cam = (*v)->camera;
    const bool need_centroid = (scale->parsed() || axis) && pivot == "centroid";
    if (need_centroid) {
      auto c = ibr::layer_centroid(scenes, state, state.active_layer);
      if (!c) return fail(c.error());
      pivot_point = *c;
    }
    if (pivot == "eye") pivot_point = cam.eyep;
    glm::dmat4 m(1.0);
    if (move->parsed()) {
      if (axis) m = ibr::rotation_in_camera(cam, axis, degrees, pivot_point);
      m = ibr::translation_in_camera(cam, t) * m;
    } else {
      m = ibr::scaling_about(factor, pivot_point);
    }
    ibr::transform_layer(state, state.active_layer, m);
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
