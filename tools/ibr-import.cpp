// ibr-import: import another scene, or an edited scene, as a new layer (thesis §5.10-5.11,
// docs/design.md §6.7).
#include <filesystem>
#include <iostream>

#include "common/report_args.hpp"
#include "common/state_args.hpp"
#include "common/tool.hpp"
#include "core/file_io.hpp"
#include "edit/import.hpp"
#include "edit/view_ops.hpp"
#include "raster/selection.hpp"
#include "state/check.hpp"
#include "state/workspace.hpp"

int main(int argc, char** argv) {
  const std::string tool = "ibr-import";
  CLI::App app{"Import another scene, or an edited scene, as a new layer.", tool};
  ibr::tool::add_version(app);
  std::string scene_path, state_path, output, from, from_state, name, place = "view", transform,
                                                                      view;
  bool keep_layers = false;
  ibr::tool::add_scene_state_options(app, scene_path, state_path);
  ibr::tool::add_output_state_option(app, output);
  app.add_option("--from", from, "the scene manifest to import")->required();
  app.add_option("--from-state", from_state,
                 "an edited state of --from to import (its layers, with their edits)");
  app.add_option("--name", name, "name of the new layer (default: the imported scene's name)");
  auto* p = app.add_option("--place", place,
                           "view: the display view sees the import as the imported scene's "
                           "active view saw it (default); world: keep its world coordinates")
                ->check(CLI::IsMember({"view", "world"}));
  auto* t = app.add_option("--transform", transform,
                           "explicit placement: 16 numbers (spaces or commas between), row-major "
                           "world_from_object (base world from the imported world)");
  std::string from_ref;
  auto* view_opt = ibr::tool::add_view_option(app, view, "for --place view");
  ibr::tool::add_from_ref_option(app, from_ref, view_opt, "for --place view");
  app.add_flag("--keep-layers", keep_layers,
               "one new layer per imported layer (default: one layer for the whole import)");
  ibr::tool::Report report(tool);
  report.add_to(app);
  if (int rc = ibr::tool::parse(app, argc, argv); rc >= 0) return rc;
  if (p->count() && t->count())
    return ibr::tool::usage_error(tool, "give --place or --transform, not both");
  ibr::ImportOptions opt;
  opt.name = name;
  opt.keep_layers = keep_layers;
  opt.place = place == "world" ? ibr::Placement::kWorld : ibr::Placement::kView;
  if (t->count()) {
    std::string csv;  // spaces, commas or semicolons between the numbers
    for (std::size_t k = 0; k < transform.size();) {
      const std::size_t b = transform.find_first_not_of(" \t\n,;", k);
      if (b == std::string::npos) break;
      const std::size_t e = std::min(transform.find_first_of(" \t\n,;", b), transform.size());
      csv += (csv.empty() ? "" : ",") + transform.substr(b, e - b);
      k = e;
    }
    auto v = ibr::parse_numbers("--transform", csv, 16);
    if (!v) {
      return ibr::tool::usage_error(
          tool, "--transform: \"" + transform + "\" is not 16 numbers (spaces or commas between)");
    }
    opt.place = ibr::Placement::kTransform;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) opt.transform[c][r] = (*v)[4 * r + c];
    }
    if (auto s = ibr::check_world_from_object(opt.transform); !s)
      return ibr::tool::usage_error(tool, "--transform: " + s.error().message);
  }
  if (state_path == "-" && from_state == "-")
    return ibr::tool::usage_error(tool, "-i and --from-state cannot both read standard input");
  std::error_code ec;
  if (!from_state.empty() && from_state != "-" && output != "-" &&
      std::filesystem::equivalent(output, from_state, ec)) {
    return ibr::tool::report(
        tool, ibr::Error{"-o " + output + " is the --from-state file (an input: never written)"});
  }
  if (auto w = ibr::check_writable_target(output); !w) return ibr::tool::report(tool, w.error());
  auto base = ibr::open_workspace(scene_path, state_path);
  if (!base) return ibr::tool::report(tool, base.error());
  auto other = ibr::open_workspace(from, from_state);
  if (!other) return ibr::tool::report(tool, other.error());
  report.stage("load");
  const std::size_t layers_before = base->state.layers.size();
  auto v = ibr::view_or_reference(base->scenes, base->state, view, from_ref);
  if (!v) return ibr::tool::report(tool, v.error());
  auto r = ibr::apply_import(*base, *other, *v, opt);
  if (!r) return ibr::tool::report(tool, r.error());
  report.stage("import");
  if (auto w = ibr::write_state(output, base->state); !w) return ibr::tool::report(tool, w.error());
  report.stage("write");
  report.counters["layers"] = base->state.layers.size();
  report.counters["layers_added"] = base->state.layers.size() - layers_before;
  report.print_stats();
  return ibr::tool::kOk;
}
