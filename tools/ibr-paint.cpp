// ibr-paint: paint on surfaces in display space and commit the paint to every reference pixel
// seen under it (thesis §6.2, docs/design.md §6.8); --erase-paint removes paint under a selection.
// The drawing is edit/paint_op.hpp's draw_paint, the commit edit/paint.hpp's.
#include <algorithm>
#include <iostream>

#include "common/paint_args.hpp"
#include "common/report_args.hpp"
#include "common/shown_view.hpp"
#include "common/state_args.hpp"
#include "common/tool.hpp"
#include "core/file_io.hpp"
#include "edit/classify.hpp"
#include "edit/paint.hpp"
#include "edit/paint_op.hpp"
#include "edit/take.hpp"
#include "state/workspace.hpp"

int main(int argc, char** argv) {
  const std::string tool = "ibr-paint";
  CLI::App app{"Paint on surfaces in a display view; the paint holds from every view.", tool};
  ibr::tool::add_version(app);
  ibr::tool::add_gl_option(app);
  ibr::tool::add_threads_option(app);
  std::string scene_path, state_path, output, view, canvas_path;
  double tolerance = ibr::kDefaultTolerance;
  ibr::tool::PaintArgs paint;
  ibr::tool::add_scene_state_options(app, scene_path, state_path);
  ibr::tool::add_output_state_option(app, output);
  std::string from_ref;
  auto* view_opt = ibr::tool::add_view_option(app, view, "painted in");
  ibr::tool::add_from_ref_option(app, from_ref, view_opt, "painted in");
  paint.add_to(app);
  ibr::tool::add_tolerance_option(app, tolerance);
  std::string references;
  ibr::tool::add_references_option(app, references);
  app.add_option("--save-canvas", canvas_path, "write the painted display as a PNG");
  bool whole = false;
  app.add_flag("--whole", whole,
               "paint (or with --erase-paint, unpaint) the whole objects the paint hits, from "
               "every reference, in one color (not with --ops)");
  ibr::tool::Report report(tool);
  report.add_to(app);
  if (int rc = ibr::tool::parse(app, argc, argv); rc >= 0) return rc;
  const auto choice = ibr::tool::parse_references_option(references);
  if (!choice) return ibr::tool::usage_error(tool, choice.error().message);
  if (whole && !paint.ops_path.empty())
    return ibr::tool::usage_error(tool, "--whole paints one color: not with --ops");
  if (int rc = paint.build(tool, state_path == "-", !canvas_path.empty()); rc >= 0) return rc;
  if (!canvas_path.empty() && std::filesystem::path(canvas_path).extension() != ".png")
    return ibr::tool::usage_error(tool, "--save-canvas must end in .png");
  for (const std::string& out : {output, canvas_path}) {
    if (out.empty()) continue;
    if (auto w = ibr::check_writable_target(out); !w) return ibr::tool::report(tool, w.error());
  }

  auto opened = ibr::tool::open_and_render(scene_path, state_path, view, *choice, from_ref);
  if (!opened) return ibr::tool::report(tool, opened.error());
  ibr::tool::ShownView& o = **opened;
  ibr::State& state = o.work.state;
  report.record("load", o.ms_load);
  report.record("render", o.ms_render);
  ibr::Selection sel;
  ibr::Canvas canvas;
  const bool erase = paint.erase;
  if (erase) {
    auto s = paint.select.build(*o.view, o.shown.color);
    if (!s) return ibr::tool::report(tool, s.error());
    sel = std::move(*s);
  } else {
    auto drawn = ibr::draw_paint(o.shown.color, *o.view, paint.drawing);
    if (!drawn) return ibr::tool::report(tool, drawn.error());
    canvas = std::move(*drawn);
    sel = {canvas.width, canvas.height, canvas.painted};
  }
  report.stage("draw");
  // --whole: the objects the paint hits (edit/take.hpp), in the canvas' one color.
  ibr::TakeRequest request;
  request.view = o.view, request.selection = &sel, request.zbuffer = &o.shown.z;
  request.shown = &o.shown.color, request.tolerance = tolerance;
  request.removal = false, request.whole = true;
  auto taken = whole ? ibr::take(o.ctx, state, o.list, request) : ibr::Result<ibr::Taken>{};
  if (!taken) return ibr::tool::report(tool, taken.error());
  auto hits = whole ? ibr::Result<ibr::Hits>(std::move(taken->hits))
                    : ibr::classify_against(o.ctx.pool(), state, o.list, *o.view, sel, tolerance,
                                            o.shown.z, !erase);
  if (!hits) return ibr::tool::report(tool, hits.error());
  if (erase) {
    ibr::erase_paint(state, *hits);
  } else if (whole) {
    const auto first = std::find(canvas.painted.begin(), canvas.painted.end(), 1);
    if (first != canvas.painted.end())
      ibr::commit_flat_paint(state, *hits,
                             canvas.color[std::size_t(first - canvas.painted.begin())]);
  } else {
    ibr::commit_paint(state, *hits, canvas.color);
  }
  report.stage("commit");
  if (!canvas_path.empty()) {
    if (auto w = ibr::write_image(canvas_path, ibr::canvas_image(canvas)); !w)
      return ibr::tool::report(tool, w.error());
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
                     {"triangles_drawn", o.shown.stats.triangles_drawn}};
  report.print_stats();
  return ibr::tool::kOk;
}
