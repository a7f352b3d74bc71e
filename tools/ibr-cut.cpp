// ibr-cut: cut (or copy) what a display-space selection hits to the clipboard
// (thesis §5.3-5.5, docs/design.md §6.2-6.4).
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "common/report_args.hpp"
#include "common/selection_args.hpp"
#include "common/shown_view.hpp"
#include "common/state_args.hpp"
#include "common/tool.hpp"
#include "core/file_io.hpp"
#include "edit/classify.hpp"
#include "edit/cut.hpp"
#include "edit/take.hpp"
#include "raster/scissors.hpp"
#include "raster/selection.hpp"
#include "state/workspace.hpp"

int main(int argc, char** argv) {
  const std::string tool = "ibr-cut";
  CLI::App app{"Cut or copy the pixels a display-space selection hits to the clipboard.", tool};
  ibr::tool::add_version(app);
  ibr::tool::add_gl_option(app);
  ibr::tool::add_threads_option(app);
  std::string scene_path, state_path, output, view, save_path;
  ibr::tool::SelectionArgs select;
  bool copy = false, more = false, allow_empty = false, whole = false;
  double tolerance = ibr::kDefaultTolerance, whole_limit = -1;
  std::string from_ref;
  std::vector<std::string> ref_masks;
  ibr::tool::add_scene_state_options(app, scene_path, state_path);
  ibr::tool::add_output_state_option(app, output);
  auto* view_opt = ibr::tool::add_view_option(app, view, "the selection is drawn in");
  ibr::tool::add_from_ref_option(app, from_ref, view_opt, "the selection is drawn in");
  select.add_to(app);
  app.add_option("--ref-mask", ref_masks,
                 "NAME=PATH: select the nonzero pixels of a mask of reference NAME's own size "
                 "(repeatable)");
  app.add_flag("--whole", whole,
               "take the whole objects the selection hits, from every reference (man ibr-cut, "
               "Whole objects)");
  app.add_option("--whole-limit", whole_limit,
                 "with --whole: scene units an object reaches beyond the box of its seeds "
                 "(default: the box's largest side)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--copy", copy, "copy to the clipboard; the active layer keeps its pixels");
  app.add_flag("--more", more, "add to the clipboard instead of replacing it");
  ibr::tool::add_tolerance_option(app, tolerance);
  std::string references;
  ibr::tool::add_references_option(app, references);
  app.add_flag("--allow-empty", allow_empty, "an empty selection or no hit is not an error");
  app.add_option("--save-selection", save_path, "write the display-space selection as a PNG");
  ibr::tool::Report report(tool);
  report.add_to(app);
  if (int rc = ibr::tool::parse(app, argc, argv); rc >= 0) return rc;
  const auto choice = ibr::tool::parse_references_option(references);
  if (!choice) return ibr::tool::usage_error(tool, choice.error().message);
  if (!select.given() && ref_masks.empty()) {
    return ibr::tool::usage_error(
        tool, "give a selection: --box, --ellipse, --polygon, --mask, --scissors or --ref-mask");
  }
  if (app.count("--whole-limit") && !whole)
    return ibr::tool::usage_error(tool, "--whole-limit needs --whole");
  for (const std::string& m : ref_masks) {
    if (m.find('=') == std::string::npos || m.front() == '=' || m.back() == '=')
      return ibr::tool::usage_error(tool, "--ref-mask " + m + ": give NAME=PATH");
  }
  if (!save_path.empty() && !select.given())
    return ibr::tool::usage_error(tool, "--save-selection needs a display selection");
  if (std::string e = select.parse(); !e.empty()) return ibr::tool::usage_error(tool, e);
  if (!save_path.empty() && std::filesystem::path(save_path).extension() != ".png") {
    return ibr::tool::usage_error(tool, "--save-selection must end in .png");
  }
  for (const std::string& out : {output, save_path}) {
    if (out.empty()) continue;
    if (auto w = ibr::check_writable_target(out); !w) return ibr::tool::report(tool, w.error());
  }

  auto opened =
      ibr::tool::open_and_render(scene_path, state_path, view, *choice, from_ref, select.given());
  if (!opened) return ibr::tool::report(tool, opened.error());
  ibr::tool::ShownView& o = **opened;
  ibr::State& state = o.work.state;
  report.record("load", o.ms_load);
  report.record("render", o.ms_render);
  ibr::TakeRequest request;
  request.tolerance = tolerance, request.whole = whole, request.whole_limit = whole_limit;
  ibr::Selection sel;
  if (select.given()) {
    auto built = select.build(*o.view, o.shown.color);
    if (!built) return ibr::tool::report(tool, built.error());
    sel = std::move(*built);
    if (sel.count() == 0 && !allow_empty)
      return ibr::tool::report(tool, ibr::Error{select.empty_message()});
    request.view = o.view, request.selection = &sel, request.zbuffer = &o.shown.z;
    request.shown = &o.shown.color;
  }
  for (const std::string& m : ref_masks) {
    auto mask = ibr::tool::read_ref_mask(o.work, m);
    if (!mask) return ibr::tool::report(tool, mask.error());
    request.ref_masks.push_back(std::move(*mask));
  }
  auto taken = ibr::take(o.ctx, state, o.list, request);
  if (!taken) return ibr::tool::report(tool, taken.error());
  ibr::Hits* hits = &taken->hits;
  hits->render = o.shown.stats;
  if (hits->count == 0 && !allow_empty) {
    return ibr::tool::report(tool, ibr::Error{"the selection hits no pixel of the active layer \"" +
                                              state.layers[state.active_layer].name + "\""});
  }
  ibr::apply_cut(state, *hits, {copy, more});
  report.stage("cut");
  if (!save_path.empty()) {
    if (auto s = ibr::save_selection(save_path, sel); !s) return ibr::tool::report(tool, s.error());
  }
  if (auto w = ibr::write_state(output, state); !w) return ibr::tool::report(tool, w.error());
  report.stage("write");
  report.counters = {{"selected_pixels", sel.count()},
                     {"pixels_tested", hits->pixels_tested},
                     {"hits", hits->count},
                     {"components_selected", o.list.data.size()},
                     {"references_tested", hits->references_tested},
                     {"references_reached", hits->references_reached},
                     {"tiles_reached", hits->tiles_reached},
                     {"triangles_drawn", hits->render.triangles_drawn},
                     {"removed_pixels_drawn", taken->removed_drawn},
                     {"whole_seeds", taken->grow.seeds},
                     {"whole_grown", taken->grow.grown},
                     {"whole_carried", taken->grow.carried},
                     {"whole_rounds", taken->grow.rounds},
                     {"whole_references", taken->grow.references}};
  report.print_stats();
  return ibr::tool::kOk;
}
